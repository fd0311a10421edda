//! Regime classification with a lift stop (issue 18): an orbit that strikes the stop counts
//! those impacts apart from the seat's, and a plug held at rest on the stop is "resting on the
//! stop". The valve is the reservoir + valve case of `hydraulics.md` §6 with the issue's
//! 10 m³ reservoir (m = 0.2 kg, D = 50 mm, p_set = 3 bar, x_max = 10 mm,
//! k = A·0.1·p_set/x_max, c = 9.73 N·s/m, Cd = 0.7, r = r_s = 0.8, water with a = 1400 m/s),
//! scaled as in §2 with x_ref = x0/10 (which here is x_max: x0 = A·p_set/k = 10·x_max).
//! Each class is checked against a plain run of the simulator, read without the section.

use std::f64::consts::PI;

use relief_valve::analysis::equilibrium::shaped_equilibrium_point;
use relief_valve::analysis::regime::{RegimeKind, RegimeOptions, classify, classify_valve};
use relief_valve::model::{ReliefValve, Side, State, ValveParams, ValveShape};
use relief_valve::sim::{Event, EventKind, Mode, SimOptions, Simulator};

/// The dimensionless valve of the case at `fraction` of Q_nom, with its stop or without.
fn valve(fraction: f64, stop: bool) -> ReliefValve {
    let (m, d, p_set, x_max, c, cd, rho, a, volume) =
        (0.2, 0.05, 3e5, 0.01, 9.73, 0.7, 1000.0, 1400.0, 10.0);
    let area = PI * d * d / 4.0;
    let k = area * 0.1 * p_set / x_max;
    let cq = cd * PI * d * (2.0f64 / rho).sqrt();
    let x0 = p_set * area / k;
    // Evaluated at 1.1·p_set and full lift (§6).
    let q_nom = cq * x_max * (1.1f64 * p_set).sqrt();
    let (x_ref, t_ref) = (x0 / 10.0, (m / k).sqrt());
    let p_ref = k * x_ref / area;
    let q_ref = cq * x_ref * p_ref.sqrt();
    let params = ValveParams {
        kappa: c / (k * m).sqrt(),
        beta: rho * a * a * q_ref * t_ref / (volume * p_ref),
        delta: x0 / x_ref,
        q: fraction * q_nom / q_ref,
        r: 0.8,
        bypass_tolerance: 1e-6,
    };
    let shape = ValveShape {
        max_lift: if stop { x_max / x_ref } else { f64::INFINITY },
        stop_restitution: 0.8,
        ..ValveShape::THESIS
    };
    ReliefValve::with_shape(params, shape).unwrap()
}

/// A plain run from release to `t_end`, with its events.
fn run(valve: ReliefValve, t_end: f64) -> (Simulator<ReliefValve, 3>, Vec<Event<3>>) {
    let start = State::<3>::from(valve.params.release_state());
    let mut sim = Simulator::new(valve, 0.0, start, SimOptions::default()).unwrap();
    let mut events = Vec::new();
    sim.advance_to(t_end, &mut events).unwrap();
    (sim, events)
}

#[test]
fn at_and_above_rated_flow_the_plug_comes_to_rest_on_the_stop() {
    // At Q_nom the flow through the full lift passes at p = 1.1·p_set (Q_nom's definition),
    // and the spring at the stop balances k·(x_max + x0)/A = p_set·(1 + x_max/x0) = 1.1·p_set:
    // the open equilibrium lies on the stop, y3 = 1.1·δ = 11. Above Q_nom the stop's
    // pressure (q/y1_max)² exceeds the balance and presses the plug on.
    for (fraction, pressure) in [(1.0, 11.0), (1.1, 11.0 * 1.1 * 1.1)] {
        let valve = valve(fraction, true);
        let eq = shaped_equilibrium_point(&valve);
        assert!(eq.on_stop, "{eq:?}");
        assert!((eq.pressure - pressure).abs() < 1e-12 * pressure, "{eq:?}");
        let r = classify_valve(&valve, &SimOptions::default(), &RegimeOptions::default());
        assert_eq!(r.kind, RegimeKind::RestingOnStop, "{fraction}: {r:?}");
        assert_eq!((r.impacts, r.stop_impacts, r.period), (0, 0, None));
        // A plain run ends held on the stop at that pressure.
        let (sim, events) = run(valve, 2000.0);
        assert_eq!((sim.mode(), sim.contact()), (Mode::Stick, Side::Upper));
        let y = sim.state();
        assert_eq!((y[0], y[1]), (1.0, 0.0));
        assert!((y[2] - pressure).abs() < 1e-9 * pressure, "{y:?}");
        assert!(events.iter().all(|e| e.time < 1000.0), "it moves on late");
    }
}

#[test]
fn just_below_rated_flow_the_plug_chatters_against_the_stop() {
    // At 95 % of Q_nom the open equilibrium (y1* ≈ 0.95 < y1_max = 1) is unstable with this
    // reservoir: the regime is a periodic orbit striking the stop once per period, never the
    // seat. Its whole pressure range lies above the equilibrium's (the stop's impulses push
    // the plug shut, so more pressure holds it open on average), so the classification uses
    // the section midway in the swept range.
    let valve = valve(0.95, true);
    let eq = shaped_equilibrium_point(&valve);
    assert!(!eq.on_stop && eq.lift < 1.0, "{eq:?}");
    let r = classify_valve(&valve, &SimOptions::default(), &RegimeOptions::default());
    assert_eq!(r.kind, RegimeKind::IncompleteChatter, "{r:?}");
    assert_eq!(
        (r.period, r.impacts, r.stop_impacts),
        (Some(1), 0, 1),
        "{r:?}"
    );
    // Read off a plain run: in its second half only impacts on the stop, evenly spaced
    // (one per period of a period-1 orbit) and above the equilibrium's pressure.
    let (_, events) = run(valve, 3000.0);
    let late: Vec<&Event<3>> = events.iter().filter(|e| e.time > 1500.0).collect();
    assert!(late.len() > 50, "{} events", late.len());
    assert!(
        late.iter()
            .all(|e| e.kind == EventKind::Impact && e.side == Side::Upper),
        "{late:?}"
    );
    let gaps: Vec<f64> = late.windows(2).map(|w| w[1].time - w[0].time).collect();
    let first = gaps[0];
    assert!(
        gaps.iter().all(|g| (g - first).abs() <= 1e-6 * first),
        "{gaps:?}"
    );
    assert!(late.iter().all(|e| e.before[2] > eq.pressure), "{late:?}");
    // Without the stop the same valve chatters on the seat instead.
    let free = classify_valve(
        &self::valve(0.95, false),
        &SimOptions::default(),
        &RegimeOptions::default(),
    );
    assert!(free.impacts > 0 && free.stop_impacts == 0, "{free:?}");
}

#[test]
fn a_stop_the_orbit_never_reaches_changes_no_thesis_regime() {
    // The thesis valve through the shaped code path, with a stop at y1_max = 1000 far above
    // every lift of these orbits (complete chatter, incomplete chatter, oscillation, stable):
    // the same regime as the thesis valve's own path; and the thesis shape given explicitly
    // takes the thesis path itself, bit for bit.
    let far = ValveShape {
        max_lift: 1000.0,
        ..ValveShape::THESIS
    };
    for q in [0.01, 2.0, 8.0, 10.0] {
        let params = ValveParams {
            q,
            ..Default::default()
        };
        let (options, regime) = (SimOptions::default(), RegimeOptions::default());
        let thesis = classify(&params, &options, &regime);
        let same = ReliefValve::with_shape(params, ValveShape::THESIS).unwrap();
        assert_eq!(classify_valve(&same, &options, &regime), thesis);
        let shaped = ReliefValve::with_shape(params, far).unwrap();
        let r = classify_valve(&shaped, &options, &regime);
        assert_eq!(
            (r.kind, r.period, r.impacts, r.stop_impacts),
            (thesis.kind, thesis.period, thesis.impacts, 0),
            "q = {q}: {r:?} vs {thesis:?}"
        );
    }
}
