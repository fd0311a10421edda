//! The complete-chatter periodic orbit at the thesis's parameters (spec §7).

use relief_valve::analysis::orbit::{OrbitKind, measure_orbit};
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{EventKind, SimOptions, Simulator};
use relief_valve::solver::Method;

#[test]
fn orbit_matches_the_thesis() {
    for method in [Method::Dopri5, Method::Dop853] {
        let options = SimOptions {
            method,
            ..SimOptions::default()
        };
        let o = measure_orbit(&ValveParams::default(), &options, 100.0).unwrap();
        eprintln!("{method}: {o:?}");
        assert_eq!(o.kind, OrbitKind::CompleteChatter);
        assert!(
            (o.period - 3.56).abs() <= 0.01 * 3.56,
            "{method}: period {}",
            o.period
        );
        assert!(
            o.max_lift > 0.0 && o.max_lift <= 0.02,
            "{method}: max lift {}",
            o.max_lift
        );
        assert!(
            o.pressure_min >= 9.6 && o.pressure_max <= 10.1,
            "{method}: {o:?}"
        );
        assert!(o.stick_time > 0.0 && o.stick_time < o.period);
        assert!(o.bypass_time < o.chatter_end_time && o.chatter_end_time < o.period);
        assert!(o.impacts > 5);
    }
}

#[test]
fn successive_orbits_have_the_same_period() {
    let params = ValveParams::default();
    let start = State::<3>::from(params.release_state());
    let mut sim = Simulator::new(
        ReliefValve::new(params).unwrap(),
        0.0,
        start,
        SimOptions::default(),
    )
    .unwrap();
    let mut events = Vec::new();
    sim.advance_to(12.0, &mut events).unwrap();
    let releases: Vec<f64> = events
        .iter()
        .filter(|e| e.kind == EventKind::Release)
        .map(|e| e.time)
        .collect();
    assert!(releases.len() >= 3, "{releases:?}");
    let periods = [
        releases[0],
        releases[1] - releases[0],
        releases[2] - releases[1],
    ];
    for p in &periods[1..] {
        assert!((p - periods[0]).abs() < 1e-9, "periods {periods:?}");
    }
}
