//! The valve's first chatter sequence from release (q = 0.01, δ = 10, r = 0.8): the bypass
//! prediction against brute-force resolution of the same sequence (spec §8).

use relief_valve::model::bypass::chatter_time;
use relief_valve::model::{PRESSURE, ReliefValve, State, VELOCITY, ValveParams};
use relief_valve::sim::{ChatterEnd, EventKind, ImpactPolicy, SimOptions, Simulator};
use relief_valve::solver::Method;

/// End of the first chatter sequence, with the bypass at tolerance `eps`, or resolved impact by
/// impact (`eps = None`) down to an incoming speed of 1e-9, the last bit summed by the series.
fn chatter_end(method: Method, eps: Option<f64>) -> (ChatterEnd<3>, usize) {
    let params = ValveParams {
        bypass_tolerance: eps.unwrap_or(1e-6),
        ..ValveParams::default()
    };
    let impacts = ImpactPolicy {
        bypass: eps.is_some(),
        settle_speed: 1e-9,
    };
    let options = SimOptions {
        method,
        impacts,
        ..SimOptions::default()
    };
    let start = State::<3>::from(params.release_state());
    let mut sim = Simulator::new(ReliefValve::new(params).unwrap(), 0.0, start, options).unwrap();
    let mut events = Vec::new();
    while !events
        .iter()
        .any(|e: &relief_valve::sim::Event<3>| e.kind != EventKind::Impact)
    {
        let t = sim.time() + 0.5;
        sim.advance_to(t, &mut events).unwrap();
        assert!(sim.time() < 10.0, "no end of chatter");
    }
    let n = events
        .iter()
        .filter(|e| e.kind == EventKind::Impact)
        .count();
    let last = events.iter().find(|e| e.kind != EventKind::Impact).unwrap();
    let end = match last.kind {
        EventKind::Bypass => last.chatter_end.unwrap(),
        EventKind::Settle => {
            let y = last.before;
            let a = relief_valve::model::flight::acceleration(&params, &y);
            let dt = chatter_time(params.r, a, y[VELOCITY]);
            let mut state = State::<3>::new(0.0, 0.0, y[PRESSURE]);
            state[PRESSURE] += params.beta * params.q * dt;
            ChatterEnd {
                time: last.time + dt,
                state,
            }
        }
        other => panic!("unexpected {other:?}"),
    };
    (end, n)
}

#[test]
fn bypass_agrees_with_brute_force_to_about_eps() {
    for method in Method::ALL {
        let (truth, n_brute) = chatter_end(method, None);
        assert!(
            n_brute > 50,
            "{method}: brute force resolved only {n_brute} impacts"
        );
        let mut errors = Vec::new();
        for eps in [1e-4, 1e-6, 1e-8] {
            let (end, n) = chatter_end(method, Some(eps));
            assert!(
                n < n_brute,
                "{method}: bypass at eps {eps} after {n} impacts"
            );
            let dt = (end.time - truth.time).abs();
            let dp = (end.state[PRESSURE] - truth.state[PRESSURE]).abs();
            eprintln!("{method} eps {eps:e}: {n} impacts, |dt| = {dt:.3e}, |dp| = {dp:.3e}");
            assert!(
                dt <= 10.0 * eps && dp <= 10.0 * eps,
                "{method} eps {eps}: dt {dt:e} dp {dp:e}"
            );
            errors.push(dt.max(dp));
        }
        // The error scales with eps: each factor 100 in eps buys at least a factor 10.
        for pair in errors.windows(2) {
            assert!(
                pair[1] < pair[0] / 10.0,
                "{method}: errors {errors:?} do not scale with eps"
            );
        }
    }
}
