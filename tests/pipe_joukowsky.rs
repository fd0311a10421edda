//! Joukowsky with friction (hydraulics.md §7): tank → laminar oil line → a flow stopped at
//! once. The exact laminar response at the closed end, `Δp(s) = Zc(s)·tanh Γ(s)·q0/s`, inverted
//! wave by wave by the Talbot contour (`LaminarLine::closure_rise`), is checked against what it
//! must be (Joukowsky at the front, the Poiseuille drop at the end, the lossless square wave for
//! a vanishing viscosity, the modes of `tank_closed_modes` in its tail); then the MOC line with
//! each friction model is measured against it: the first peak and the peaks of the following
//! periods. The lossless line's Δp = ρ·a·Δu to 1e-12 and its 4L/a period are in pipe_moc.rs.

use relief_valve::hydraulics::cavitation::Cavitation;
use relief_valve::hydraulics::circuit::LineCircuit;
use relief_valve::hydraulics::flow_source::{FlowSchedule, PrescribedFlow};
use relief_valve::hydraulics::friction::{FrictionModel, FrictionParams};
use relief_valve::hydraulics::laminar_line::LaminarLine;
use relief_valve::hydraulics::line::LineParams;
use relief_valve::hydraulics::moc_line::{MocLine, MocParams};
use relief_valve::hydraulics::tank::Tank;

/// The oil line of pipe_laminar.rs: ν = 40 mm²/s, d = 10 mm, L = 10 m, a = 1300 m/s
/// (T = 7.69 ms); q0 = 1e-5 m³/s is u = 0.127 m/s, Re = 32.
const OIL: LineParams = LineParams {
    length: 10.0,
    diameter: 0.01,
    wave_speed: 1300.0,
    density: 870.0,
};
const NU: f64 = 4e-5;
const Q0: f64 = 1e-5;
/// Periods 4L/a compared.
const PERIODS: usize = 8;

fn exact(viscosity: f64) -> LaminarLine {
    LaminarLine {
        line: OIL,
        viscosity,
    }
}

fn joukowsky() -> f64 {
    OIL.impedance() * Q0
}

/// The Poiseuille drop 8ρνL·q/(Ap·r²) of the steady flow q0.
fn poiseuille() -> f64 {
    let r = OIL.diameter / 2.0;
    8.0 * OIL.density * NU * OIL.length * Q0 / (OIL.area() * r * r)
}

#[test]
fn the_exact_laminar_closure_has_joukowskys_front_the_poiseuille_end_and_the_modes() {
    let line = exact(NU);
    let t = OIL.delay();
    let (jk, drop) = (joukowsky(), poiseuille());
    // Just after the closure the front is Joukowsky's (the line's impedance at s → ∞).
    let front = line.closure_rise(Q0, 1e-6 * t);
    println!("front {front} Pa, Zc0·q0 {jk} Pa");
    assert!((front / jk - 1.0).abs() < 2e-3, "{front} vs {jk}");
    // Long after (the slowest mode decays at ~16 1/s: 2 s is 30 decay times), the stopped flow
    // no longer loses the Poiseuille drop.
    let settled = line.closure_rise(Q0, 2.0);
    println!("settled {settled} Pa, Poiseuille {drop} Pa");
    assert!((settled / drop - 1.0).abs() < 1e-6, "{settled} vs {drop}");
    // A vanishing viscosity: the lossless square wave ±Zc0·q0 in blocks of 2T.
    let lossless = exact(1e-14);
    for (k, sign) in [(0.5, 1.0), (1.5, 1.0), (2.5, -1.0), (3.5, -1.0), (4.5, 1.0)] {
        let got = lossless.closure_rise(Q0, k * t);
        let expected = if sign > 0.0 { jk } else { -jk };
        assert!(
            (got - expected).abs() < 1e-4 * jk,
            "t = {k}T: {got} vs {expected}"
        );
    }
    // The tail holds the first mode of tank_closed_modes (found by root-finding, independent
    // of the inversion): the rise minus its end value, at quarter periods of that mode.
    let mode = line.tank_closed_modes(1)[0];
    let period = 1.0 / mode.frequency;
    let amplitude = |from: f64| {
        (0..16)
            .map(|j| line.closure_rise(Q0, from + j as f64 * period / 16.0) - drop)
            .map(f64::abs)
            .fold(0.0, f64::max)
    };
    // The higher modes decay faster (the second at 23 1/s): by 0.5 s they are below 1 % of
    // the first.
    let (a1, a2) = (amplitude(0.5), amplitude(0.5 + 5.0 * period));
    let decay = (a1 / a2).ln() / (5.0 * period);
    println!(
        "tail decay {decay:.4} 1/s, first mode {:.4} 1/s ({:.4} Hz)",
        mode.decay, mode.frequency
    );
    assert!(
        (decay / mode.decay - 1.0).abs() < 0.01,
        "{decay} vs {mode:?}"
    );
}

/// The peak of `rise` (sampled at `times`) in each period 4T.
fn peaks(times: &[f64], rise: &[f64]) -> Vec<f64> {
    let period = 4.0 * OIL.delay();
    let mut out = vec![f64::NEG_INFINITY; PERIODS];
    for (t, p) in times.iter().zip(rise) {
        let k = (t / period) as usize;
        if k < PERIODS {
            out[k] = out[k].max(*p);
        }
    }
    out
}

#[test]
fn unsteady_friction_follows_the_exact_laminar_peaks_steady_friction_does_not() {
    let line = exact(NU);
    let jk = joukowsky();
    let reaches = 64;
    let t_end = PERIODS as f64 * 4.0 * OIL.delay();
    let mut table = Vec::new();
    for model in [
        FrictionModel::Unsteady,
        FrictionModel::Steady,
        FrictionModel::None,
    ] {
        let params = MocParams {
            line: OIL,
            friction: FrictionParams {
                model,
                viscosity: NU,
                roughness: 0.0,
            },
            reaches,
            cavitation: Cavitation::DEFAULT,
        };
        let h = params.reach_time();
        let moc = MocLine::new(params, 0.0, Q0).unwrap();
        let closed = PrescribedFlow::new(FlowSchedule::Constant(0.0)).unwrap();
        let mut c = LineCircuit::new(Tank::new(0.0).unwrap(), moc, closed, h).unwrap();
        // The closed end's steady pressure before the closure: the line's own (Poiseuille)
        // drop below the tank, none without friction.
        let before = match model {
            FrictionModel::None => 0.0,
            _ => -poiseuille(),
        };
        let (mut times, mut rise) = (Vec::new(), Vec::new());
        c.run_until(t_end, |c| {
            if c.time() > 0.0 {
                // A step mean, set at the middle of its step.
                times.push(c.time() - h / 2.0);
                rise.push(c.ports()[1].pressure - before);
            }
        })
        .unwrap();
        if table.is_empty() {
            let reference: Vec<f64> = times.iter().map(|t| line.closure_rise(Q0, *t)).collect();
            table.push(("exact", peaks(&times, &reference)));
        }
        table.push((
            match model {
                FrictionModel::Unsteady => "unsteady",
                FrictionModel::Steady => "steady",
                FrictionModel::None => "none",
            },
            peaks(&times, &rise),
        ));
    }
    println!("peak rise per period 4L/a, over Zc0·q0 = {jk:.1} Pa (N = {reaches}, h = T/N):");
    for (name, p) in &table {
        let row: Vec<String> = p.iter().map(|x| format!("{:.4}", x / jk)).collect();
        println!("{name:>9}: {}", row.join("  "));
    }
    let worst = |i: usize| {
        table[0]
            .1
            .iter()
            .zip(&table[i].1)
            .map(|(e, g)| (g - e).abs() / jk)
            .fold(0.0, f64::max)
    };
    let (unsteady, steady, none) = (worst(1), worst(2), worst(3));
    println!(
        "largest peak error over Zc0·q0: unsteady {unsteady:.2e}, steady {steady:.2e}, none \
         {none:.2e}"
    );
    // Zielke's weighting by 39 exponentials follows W within 0.3 %: the peaks within 1 % of
    // Joukowsky's rise; quasi-steady friction under-damps (it misses the frequency-dependent
    // wall shear), the lossless line does not damp at all.
    assert!(unsteady < 0.01, "unsteady {unsteady}");
    assert!(steady > 3.0 * unsteady && none > steady, "{steady} {none}");
}
