//! Step-cutting invariance (spec §8): one long run and many short ones give the same events.

use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{Event, SimOptions, Simulator};
use relief_valve::solver::Method;

fn events(method: Method, pieces: u32) -> Vec<Event<3>> {
    let params = ValveParams::default();
    let start = State::<3>::from(params.release_state());
    let options = SimOptions {
        method,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(ReliefValve::new(params).unwrap(), 0.0, start, options).unwrap();
    let mut events = Vec::new();
    for k in 1..=pieces {
        sim.advance_to(20.0 * f64::from(k) / f64::from(pieces), &mut events)
            .unwrap();
    }
    assert_eq!(sim.time(), 20.0);
    events
}

#[test]
fn one_call_and_twenty_thousand_calls_agree() {
    for method in Method::ALL {
        let whole = events(method, 1);
        let cut = events(method, 20_000);
        assert!(whole.len() > 50, "{method}: only {} events", whole.len());
        assert_eq!(whole.len(), cut.len(), "{method}: event counts differ");
        for (a, b) in whole.iter().zip(&cut) {
            assert_eq!(a.kind, b.kind, "{method}: at t = {}", a.time);
            assert!(
                (a.time - b.time).abs() < 1e-9,
                "{method}: {} vs {}",
                a.time,
                b.time
            );
            // Stronger than the spec asks: the integrator steps through output times, so with an
            // unchanged input the pieces reproduce the single run exactly.
            assert_eq!(a, b, "{method}: events differ");
        }
    }
}
