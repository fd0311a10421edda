//! The structures spec §5 asks the simulator to handle besides release and complete chatter:
//! incomplete chatter (the plug leaves before the impacts accumulate) and grazing impacts
//! (incoming velocity → 0 with the plug accelerating away from the seat).

use relief_valve::model::{ReliefValve, State, VELOCITY, ValveParams};
use relief_valve::sim::{Event, EventKind, ImpactPolicy, Mode, Observer, SimOptions, Simulator};

fn run(params: ValveParams, start: State<3>, t_end: f64, impacts: ImpactPolicy) -> Vec<Event<3>> {
    let options = SimOptions {
        impacts,
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(ReliefValve::new(params).unwrap(), 0.0, start, options).unwrap();
    let mut events = Vec::new();
    sim.advance_to(t_end, &mut events).unwrap();
    events
}

/// Above the border orbit (q = 0.025) chatter sequences break off: the bypass must refuse
/// them, and resolving every impact must give the same run.
#[test]
fn incomplete_chatter_is_left_to_the_impacts() {
    let params = ValveParams {
        q: 0.025,
        ..ValveParams::default()
    };
    let start = State::<3>::from(params.release_state());
    let with_bypass = run(params, start, 20.0, ImpactPolicy::default());
    assert!(
        with_bypass.iter().all(|e| e.kind == EventKind::Impact),
        "only impacts expected"
    );
    // Sequences of impacts with shrinking speeds that end in a long flight.
    let mut broken_off = 0;
    for w in with_bypass.windows(7) {
        let speeds: Vec<f64> = w.iter().map(|e| -e.before[VELOCITY]).collect();
        let flights: Vec<f64> = w.windows(2).map(|p| p[1].time - p[0].time).collect();
        let shrinking = speeds[..6].windows(2).all(|s| s[1] < s[0]);
        if shrinking && flights[5] > 10.0 * flights[4] {
            broken_off += 1;
        }
    }
    assert!(broken_off >= 2, "no incomplete chatter sequence found");
    let brute = run(
        params,
        start,
        20.0,
        ImpactPolicy {
            bypass: false,
            settle_speed: 1e-9,
        },
    );
    assert_eq!(
        brute, with_bypass,
        "the bypass changed a run it never applied in"
    );
}

/// The plug falls towards the seat against a positive acceleration: it turns round just above
/// the seat or touches it with an incoming speed that vanishes at the grazing velocity.
#[test]
fn grazing_impacts_have_vanishing_speed() {
    let params = ValveParams::default();
    let lift = 1e-4;
    let pressure = params.delta + 0.5; // a ≈ 0.5 > 0 on the seat
    let impact = |v0: f64| {
        let events = run(
            params,
            State::<3>::new(lift, v0, pressure),
            0.04,
            ImpactPolicy::default(),
        );
        assert!(events.len() <= 1, "v0 = {v0}: {events:?}");
        events.first().map(|e| {
            assert_eq!(e.kind, EventKind::Impact);
            -e.before[VELOCITY]
        })
    };
    // Bisect the grazing velocity: below it (in magnitude) no impact.
    let (mut miss, mut hit) = (0.0, -0.02);
    assert!(impact(miss).is_none() && impact(hit).is_some());
    for _ in 0..60 {
        let mid = 0.5 * (miss + hit);
        if impact(mid).is_some() {
            hit = mid
        } else {
            miss = mid
        }
    }
    let graze = hit;
    assert!(
        (graze + 0.01).abs() < 2e-3,
        "grazing velocity {graze} far from -sqrt(2·a·lift)"
    );
    // Impact speed² grows linearly with the distance past grazing: ×10 distance, ×√10 speed.
    let speeds: Vec<f64> = (2..=8)
        .map(|k| impact(graze * (1.0 + 10f64.powi(-k))).expect("past grazing it must hit"))
        .collect();
    for pair in speeds.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (ratio - 10f64.sqrt()).abs() < 0.1 * 10f64.sqrt(),
            "speeds {speeds:?}"
        );
    }
    // Short of grazing the plug never goes below the seat.
    #[derive(Default)]
    struct Lowest(f64);
    impl Observer<3> for Lowest {
        fn on_sample(&mut self, _t: f64, y: &State<3>, _m: Mode) {
            self.0 = self.0.min(y[0]);
        }
    }
    for k in 2..=8 {
        let v0 = graze * (1.0 - 10f64.powi(-k));
        let mut sim = Simulator::new(
            ReliefValve::new(params).unwrap(),
            0.0,
            State::<3>::new(lift, v0, pressure),
            SimOptions::default(),
        )
        .unwrap();
        let mut lowest = Lowest(lift);
        sim.advance_sampled(0.04, 1e-5, &mut lowest).unwrap();
        assert!(lowest.0 >= 0.0, "v0 = {v0}: lift reached {}", lowest.0);
        assert_eq!(sim.counts().impacts, 0);
    }
}
