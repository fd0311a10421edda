//! The exact Jacobians of the flow map and of the Poincaré map against central finite
//! differences, across flights, impacts, the bypass, stick and release (issue 10).

use nalgebra::Vector2;
use relief_valve::analysis::bifurcation::Param;
use relief_valve::analysis::continuation::section_map::MapSetup;
use relief_valve::analysis::continuation::variational::flow;
use relief_valve::model::{State, ValveParams};
use relief_valve::sim::{EventKind, SimOptions, Simulator};
use relief_valve::solver::Tolerances;

/// Tight tolerances: a central difference with step h carries the integration error / h.
fn options() -> SimOptions {
    SimOptions {
        tolerances: Tolerances {
            rtol: 1e-13,
            atol: 1e-15,
        },
        ..SimOptions::default()
    }
}

fn relative_error(exact: f64, fd: f64, scale: f64) -> f64 {
    (exact - fd).abs() / scale
}

/// Central differences of the flow to `t_end`, every column, against the variational flow.
fn check_flow(params: &ValveParams, param: Param, y0: State<3>, t_end: f64, kinds: &[EventKind]) {
    let opts = options();
    // The run really does pass the events it is meant to test.
    let mut events = Vec::new();
    let valve = relief_valve::model::ReliefValve::new(*params).unwrap();
    let mut sim = Simulator::new(valve, 0.0, y0, opts).unwrap();
    sim.advance_to(t_end, &mut events).unwrap();
    for kind in kinds {
        assert!(
            events.iter().any(|e| e.kind == *kind),
            "no {kind:?} in the run"
        );
    }
    let (_, m) = flow(params, param, &y0, t_end, &opts).unwrap();
    let scale = m.amax();
    for col in 0..4 {
        let base = if col < 3 { y0[col] } else { param.get(params) };
        let h = 1e-6 * base.abs().max(1e-2);
        let at = |s: f64| {
            let mut y = y0;
            let mut p = *params;
            if col < 3 {
                y[col] += s;
            } else {
                p = param.set(params, base + s);
            }
            flow(&p, param, &y, t_end, &opts).unwrap().0
        };
        let fd = (at(h) - at(-h)) / (2.0 * h);
        for row in 0..3 {
            let err = relative_error(m[(row, col)], fd[row], scale);
            println!(
                "{param:?} ({row},{col}): exact {:e} fd {:e} rel {err:e}",
                m[(row, col)],
                fd[row]
            );
            assert!(
                err < 1e-6,
                "({row},{col}): {} vs {}",
                m[(row, col)],
                fd[row]
            );
        }
    }
}

#[test]
fn flow_jacobian_across_impacts_bypass_stick_and_release() {
    let params = ValveParams::default();
    let y0 = State::<3>::new(0.005, 0.05, 9.9);
    for param in [Param::Q, Param::Delta, Param::R, Param::Kappa] {
        check_flow(
            &params,
            param,
            y0,
            4.0,
            &[EventKind::Impact, EventKind::Bypass, EventKind::Release],
        );
    }
}

/// `P` at a section point, through a return of incomplete chatter (above q_c: 20 impacts, no
/// stick) and through one with complete chatter, bypass and stick (below q_c). The map is very
/// curved above q_c (its slowest impacts are near grazing, curvature ~ 1/speed: at q = 0.0201
/// the slowest is 8e-7 and a step of 1e-7 already changes the number of impacts), so the
/// differences take a small absolute step, and the points are where the slowest impact is
/// above 1e-4.
#[test]
fn section_map_jacobian_matches_central_differences() {
    for (q, stuck) in [(0.025, false), (0.03, false), (0.016, true)] {
        for param in [Param::Q, Param::R] {
            let params = ValveParams {
                q,
                ..ValveParams::default()
            };
            let setup = MapSetup {
                params,
                shape: None,
                param,
                section: 9.7,
                returns: 1,
                max_return_time: 50.0,
                sim: options(),
            };
            // A point of the attractor, after two returns from release.
            let from_release = relief_valve::analysis::poincare::poincare(
                &params,
                &options(),
                9.7,
                &relief_valve::analysis::poincare::ReturnOptions {
                    transient: 2,
                    samples: 1,
                    max_return_time: 50.0,
                },
            )
            .unwrap();
            let x = Vector2::new(from_release[0].lift, from_release[0].velocity);
            let v = setup.eval(&x).unwrap();
            assert_eq!(v.complete_chatters > 0, stuck);
            assert!(v.impacts[0] >= 17, "{:?}", v.impacts);
            assert!(stuck || v.min_impact_speed > 1e-4);
            let scale = v.jac_x.amax().max(v.jac_p.amax()).max(1.0);
            for col in 0..3 {
                let base = if col < 2 { x[col] } else { param.get(&params) };
                let h = 1e-8;
                let at = |s: f64| {
                    let mut y = x;
                    let mut m = setup;
                    if col < 2 {
                        y[col] += s;
                    } else {
                        m = setup.at(base + s);
                    }
                    m.eval(&y).unwrap().point
                };
                let fd = (at(h) - at(-h)) / (2.0 * h);
                for row in 0..2 {
                    let exact = if col < 2 {
                        v.jac_x[(row, col)]
                    } else {
                        v.jac_p[row]
                    };
                    let err = relative_error(exact, fd[row], scale);
                    println!(
                        "q {q} {param:?} ({row},{col}): exact {exact:e} fd {:e} rel {err:e}",
                        fd[row]
                    );
                    assert!(err < 1e-6, "q {q} ({row},{col}): {exact} vs {}", fd[row]);
                }
            }
            if stuck {
                // Stick forgets the start: the release state is (0, 0, δ) whatever came before
                // (zero up to the integration error of the flight after the release).
                assert!(v.jac_x.amax() < 1e-10, "{}", v.jac_x);
            }
        }
    }
}
