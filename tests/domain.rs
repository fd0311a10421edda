//! Out-of-domain parameters and initial states are refused with the quantity's name.

use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{SimError, SimOptions, Simulator};
use relief_valve::solver::Tolerances;

#[test]
fn out_of_domain_parameters_are_refused() {
    let spoiled: [(&str, ValveParams); 5] = [
        (
            "r",
            ValveParams {
                r: 1.0,
                ..Default::default()
            },
        ),
        (
            "beta",
            ValveParams {
                beta: 0.0,
                ..Default::default()
            },
        ),
        (
            "q",
            ValveParams {
                q: -0.01,
                ..Default::default()
            },
        ),
        (
            "delta",
            ValveParams {
                delta: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "kappa",
            ValveParams {
                kappa: -1.0,
                ..Default::default()
            },
        ),
    ];
    for (name, p) in spoiled {
        let err = ReliefValve::new(p).unwrap_err();
        assert_eq!(err.name, name);
        assert!(err.to_string().contains(name));
    }
}

#[test]
fn out_of_domain_states_and_tolerances_are_refused() {
    let valve = ReliefValve::default();
    for (name, y) in [
        ("lift", State::<3>::new(-1e-3, 0.0, 10.0)),
        ("pressure", State::<3>::new(0.0, 0.0, -1.0)),
        ("velocity", State::<3>::new(0.0, f64::NAN, 10.0)),
        ("lift", State::<3>::new(f64::INFINITY, 0.0, 10.0)),
    ] {
        match Simulator::new(valve, 0.0, y, SimOptions::default()) {
            Err(SimError::Domain { source, .. }) => assert_eq!(source.name, name),
            other => panic!("{name}: expected a domain error, got {other:?}"),
        }
    }
    let bad = SimOptions {
        tolerances: Tolerances {
            rtol: f64::NAN,
            atol: 1e-12,
        },
        ..Default::default()
    };
    assert!(Simulator::new(valve, 0.0, State::<3>::new(0.0, 0.0, 10.0), bad).is_err());
}

#[test]
fn bad_targets_are_refused_and_lose_nothing() {
    let mut sim = Simulator::new(
        ReliefValve::default(),
        0.0,
        State::<3>::new(0.0, 0.0, 10.0),
        SimOptions::default(),
    )
    .unwrap();
    sim.advance_to(1.0, &mut ()).unwrap();
    let before = (sim.time(), *sim.state());
    for target in [f64::NAN, f64::INFINITY, 0.5] {
        assert!(sim.advance_to(target, &mut ()).is_err());
        assert_eq!((sim.time(), *sim.state()), before);
    }
}
