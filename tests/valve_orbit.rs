//! The complete-chatter periodic orbit at the thesis's parameters (spec §7).

use relief_valve::analysis::orbit::{OrbitKind, measure_orbit};
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{EventKind, SimOptions, Simulator};
use relief_valve::solver::Method;

#[test]
fn orbit_matches_the_thesis() {
    for method in Method::ALL {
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

#[test]
fn section_crossings_are_located_once_per_period() {
    use relief_valve::model::PRESSURE;
    use relief_valve::sim::{Crossing, Mode, Observer, Section};

    #[derive(Default)]
    struct Crossings(Vec<(f64, State<3>, Mode)>);
    impl Observer<3> for Crossings {
        fn on_section(&mut self, t: f64, y: &State<3>, mode: Mode) {
            self.0.push((t, *y, mode));
        }
    }
    // At q = 0.01 the pressure ranges over about [9.707, 10.07]: 9.8 is crossed falling once
    // per period, in flight.
    let params = ValveParams::default();
    let period = measure_orbit(&params, &SimOptions::default(), 100.0)
        .unwrap()
        .period;
    let section = Section {
        component: PRESSURE,
        value: 9.8,
        direction: Crossing::Falling,
    };
    let options = SimOptions {
        section: Some(section),
        ..SimOptions::default()
    };
    let start = State::<3>::from(params.release_state());
    let mut sim = Simulator::new(ReliefValve::new(params).unwrap(), 0.0, start, options).unwrap();
    let mut seen = Crossings::default();
    sim.advance_to(4.0 * period - 1e-6, &mut seen).unwrap();
    let points = seen.0;
    assert_eq!(points.len(), 4, "{points:?}");
    for (t, y, mode) in &points {
        assert_eq!(*mode, Mode::Flight);
        assert!((y[PRESSURE] - 9.8).abs() < 1e-12, "at {t}: {y:?}");
        assert!(y[1] < 0.0 || y[0] > 0.0, "at {t}: {y:?}");
    }
    for pair in points.windows(2) {
        assert!((pair[1].0 - pair[0].0 - period).abs() < 1e-9, "{points:?}");
    }
}
