//! The bouncing ball of spec §8 through the same event loop as the valve: closed-form answers.

use relief_valve::model::bypass::BypassVerdict;
use relief_valve::model::{BouncingBall, State, VELOCITY};
use relief_valve::sim::{Event, EventKind, HybridModel, ImpactPolicy, SimOptions, Simulator};
use relief_valve::solver::Method;

const T_INF: f64 = 1.3552618543578767;

fn ball() -> BouncingBall {
    BouncingBall {
        gravity: 9.8,
        r: 0.5,
        bypass_tolerance: 1e-6,
    }
}

fn run(method: Method, impacts: ImpactPolicy) -> Vec<Event<2>> {
    let options = SimOptions {
        method,
        impacts,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(ball(), 0.0, State::<2>::new(1.0, 0.0), options).unwrap();
    let mut events = Vec::new();
    sim.advance_to(2.0, &mut events).unwrap();
    events
}

#[test]
fn closed_form_accumulation_time() {
    assert!((ball().accumulation_time(1.0) - T_INF).abs() < 1e-15);
}

#[test]
fn bypass_lands_on_the_accumulation_time() {
    for method in Method::ALL {
        let events = run(method, ImpactPolicy::default());
        // Constant acceleration: the bypass applies at the very first impact.
        assert_eq!(events.len(), 1, "{method}: {events:?}");
        let bypass = &events[0];
        assert_eq!(bypass.kind, EventKind::Bypass);
        assert!((bypass.time - ball().first_impact_time(1.0)).abs() < 1e-12);
        let end = bypass.chatter_end.unwrap();
        eprintln!("{method}: bypass lands {:.3e} from t_inf", end.time - T_INF);
        assert!(
            (end.time - T_INF).abs() <= 1e-9,
            "{method}: {} vs {T_INF}",
            end.time
        );
        assert_eq!(end.state[VELOCITY], 0.0);
    }
}

#[test]
fn resolved_impacts_approach_the_accumulation_time_geometrically() {
    let policy = ImpactPolicy {
        bypass: false,
        settle_speed: 1e-9,
    };
    for method in Method::ALL {
        let events = run(method, policy);
        let impacts: Vec<&Event<2>> = events
            .iter()
            .filter(|e| e.kind == EventKind::Impact)
            .collect();
        let last = events.last().unwrap();
        assert_eq!(
            last.kind,
            EventKind::Settle,
            "{method}: the sequence must end settling"
        );
        assert!(last.before[VELOCITY].abs() < 1e-9);
        assert!(impacts.len() >= 30, "{method}: {} impacts", impacts.len());
        // Distance to t∞ shrinks by exactly r per impact: t_k = t∞ − (t∞ − t0)·r^k. Checked in
        // time (round-off in t is a few 1e-16), and as a ratio while the distance is large.
        let t0 = ball().first_impact_time(1.0);
        for (k, e) in impacts.iter().enumerate() {
            let exact = T_INF - (T_INF - t0) * 0.5f64.powi(k as i32);
            assert!(
                (e.time - exact).abs() < 1e-12,
                "{method}: impact {k} at {} vs {exact}",
                e.time
            );
        }
        for pair in impacts.windows(2).filter(|p| T_INF - p[1].time > 1e-6) {
            let ratio = (T_INF - pair[1].time) / (T_INF - pair[0].time);
            assert!(
                (ratio - 0.5).abs() < 1e-6,
                "{method}: ratio {ratio} at t = {}",
                pair[1].time
            );
        }
        // The bypass map evaluated at any resolved impact predicts t∞.
        for e in &impacts {
            let BypassVerdict::Apply(b) = ball().bypass(&e.before) else {
                panic!("bypass must apply under constant acceleration");
            };
            assert!(
                (e.time + b.chatter_time - T_INF).abs() < 1e-9,
                "{method}: at t = {}",
                e.time
            );
        }
        eprintln!(
            "{method}: {} impacts resolved, settled {:.3e} from t_inf",
            impacts.len(),
            last.time - T_INF
        );
        assert!(
            (last.time - T_INF).abs() < 1e-9,
            "{method}: settled at {}",
            last.time
        );
    }
}
