//! `Simulator::advance_to_event` (what FMI 3.0 Co-Simulation's early return runs on): stopping
//! at every event and continuing gives exactly the uninterrupted run.

use relief_valve::components::relief_valve::sim_options;
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{Event, Simulator};

fn simulator() -> Simulator<ReliefValve, 3> {
    let params = ValveParams::default();
    let start = State::<3>::new(0.0, 0.0, params.delta);
    Simulator::new(
        ReliefValve::new(params).unwrap(),
        0.0,
        start,
        sim_options(1e-10, 1e-12),
    )
    .unwrap()
}

#[test]
fn stopping_at_every_event_reproduces_the_single_run_bit_for_bit() {
    let mut whole = simulator();
    let mut expected: Vec<Event<3>> = Vec::new();
    whole.advance_to(20.0, &mut expected).unwrap();
    assert!(expected.len() > 50);

    let mut cut = simulator();
    let mut got: Vec<Event<3>> = Vec::new();
    let mut stops = Vec::new();
    // Communication points every 0.1, with an early return at each event in between.
    for k in 1..=200 {
        let target = 0.1 * f64::from(k);
        while let Some(t) = cut.advance_to_event(target, &mut got).unwrap() {
            assert!(t <= target);
            assert_eq!(cut.time(), t);
            stops.push(t);
            if t == target {
                break;
            }
        }
        assert_eq!(cut.time(), target);
    }
    assert_eq!(got, expected);
    // Every stop is an event time, and every event time is a stop (several events may share one).
    let mut times: Vec<f64> = expected.iter().map(|e| e.time).collect();
    times.dedup();
    assert_eq!(stops, times);
    assert_eq!(cut.state(), whole.state());
    assert_eq!(cut.mode(), whole.mode());
}
