//! The analytic Jacobian (spec §2) against central finite differences at random states, in
//! flight and in stick, and the `ModelStructure` dependencies of both FMUs against its sparsity.

use relief_valve::components::relief_valve::variables::{Var, row};
use relief_valve::model::jacobian::{
    flight_field_jacobian, stick_field_jacobian, valve_flow_gradient,
};
use relief_valve::model::{State, ValveParams, flight, stick};

/// A fixed-seed generator (xorshift64*), so the test is reproducible.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        a + (b - a) * u
    }
}

/// The four unknowns (der(lift), der(velocity), der(pressure), valve_flow) as functions of
/// (y, q), in a mode.
fn unknowns(stick_mode: bool, p: &ValveParams, y: &State<3>) -> [f64; 4] {
    let f = if stick_mode {
        stick::stick_field(p)
    } else {
        flight::flight_field(p, y)
    };
    [f[0], f[1], f[2], flight::valve_flow(y)]
}

/// The exact Jacobian, rows = unknowns, columns = (lift, velocity, pressure, q).
fn exact(stick_mode: bool, p: &ValveParams, y: &State<3>) -> [[f64; 4]; 4] {
    let j = if stick_mode {
        stick_field_jacobian(p)
    } else {
        flight_field_jacobian(p, y)
    };
    let g = valve_flow_gradient(y);
    let mut m = [[0.0; 4]; 4];
    for (r, row) in m.iter_mut().enumerate().take(3) {
        for (c, slot) in row.iter_mut().enumerate().take(3) {
            *slot = j.wrt_state[(r, c)];
        }
        row[3] = j.wrt_q[r];
    }
    m[3] = [g.wrt_state[0], g.wrt_state[1], g.wrt_state[2], g.wrt_q];
    m
}

fn random_point(rng: &mut Rng) -> (ValveParams, State<3>) {
    let p = ValveParams {
        kappa: rng.uniform(0.0, 3.0),
        beta: rng.uniform(1.0, 50.0),
        delta: rng.uniform(5.0, 15.0),
        q: rng.uniform(0.001, 0.05),
        ..ValveParams::default()
    };
    let y = State::<3>::new(
        rng.uniform(1e-4, 0.05),
        rng.uniform(-0.2, 0.2),
        rng.uniform(0.5, 20.0),
    );
    (p, y)
}

#[test]
fn the_jacobian_matches_central_differences_in_flight_and_in_stick() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut checked = 0;
    for stick_mode in [false, true] {
        for _ in 0..500 {
            let (p, y) = random_point(&mut rng);
            let j = exact(stick_mode, &p, &y);
            for c in 0..4 {
                let x = if c < 3 { y[c] } else { p.q };
                let h = 1e-6 * x.abs().max(1e-3);
                let (mut yp, mut ym, mut pp, mut pm) = (y, y, p, p);
                if c < 3 {
                    yp[c] += h;
                    ym[c] -= h;
                } else {
                    pp.q += h;
                    pm.q -= h;
                }
                let (fp, fm) = (
                    unknowns(stick_mode, &pp, &yp),
                    unknowns(stick_mode, &pm, &ym),
                );
                for r in 0..4 {
                    let fd = (fp[r] - fm[r]) / (2.0 * h);
                    let scale = j[r][c].abs().max(fd.abs()).max(1.0);
                    assert!(
                        (j[r][c] - fd).abs() <= 1e-6 * scale,
                        "stick {stick_mode}, ({r}, {c}) at {y:?}: exact {} vs {fd}",
                        j[r][c]
                    );
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 2 * 500 * 16);
}

#[test]
fn declared_dependencies_are_the_sparsity_of_the_jacobian_over_both_modes() {
    let mut rng = Rng(0x0dd_ba11);
    let mut pattern = [[false; 4]; 4];
    for _ in 0..200 {
        let (p, y) = random_point(&mut rng);
        for stick_mode in [false, true] {
            let j = exact(stick_mode, &p, &y);
            for r in 0..4 {
                for c in 0..4 {
                    pattern[r][c] |= j[r][c] != 0.0;
                }
            }
        }
    }
    let knowns = [Var::Lift, Var::Velocity, Var::Pressure, Var::Q];
    let rows = [
        Var::DerLift,
        Var::DerVelocity,
        Var::DerPressure,
        Var::ValveFlow,
    ];
    for (r, key) in rows.iter().enumerate() {
        let declared = row(*key)
            .and_then(|v| v.depends_on)
            .expect("dependencies declared");
        let expected: Vec<Var> = knowns
            .iter()
            .enumerate()
            .filter(|(c, _)| pattern[r][*c])
            .map(|(_, k)| *k)
            .collect();
        let mut declared = declared.to_vec();
        declared.sort_by_key(|k| knowns.iter().position(|x| x == k));
        assert_eq!(declared, expected, "{key:?}");
    }
}
