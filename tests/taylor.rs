//! The Taylor method alone against closed forms and against DOP853 at a tight tolerance
//! (issue 12): the bouncing ball's accumulation time, the orbit and the border orbit, the
//! event sequence on t ∈ [0, 100], and events of which one step spans several.

use relief_valve::analysis::border::find_border;
use relief_valve::analysis::orbit::measure_orbit;
use relief_valve::analysis::poincare::THESIS_SECTION;
use relief_valve::model::bypass::BypassVerdict;
use relief_valve::model::{
    BouncingBall, DomainError, HybridModel, ReliefValve, SeriesModel, State, ValveParams,
};
use relief_valve::sim::{
    Crossing, Event, EventKind, ImpactPolicy, Mode, Observer, Section, SimOptions, Simulator,
};
use relief_valve::solver::{Method, Tolerances};

fn options(method: Method, rtol: f64) -> SimOptions {
    SimOptions {
        method,
        tolerances: Tolerances {
            rtol,
            ..Tolerances::default()
        },
        ..SimOptions::default()
    }
}

#[test]
fn the_ball_reaches_its_accumulation_time_to_1e_15() {
    let ball = BouncingBall {
        gravity: 9.8,
        r: 0.5,
        bypass_tolerance: 1e-6,
    };
    let exact = ball.accumulation_time(1.0);
    let mut sim = Simulator::new(
        ball,
        0.0,
        State::<2>::new(1.0, 0.0),
        options(Method::Taylor, 1e-10),
    )
    .unwrap();
    let mut events: Vec<Event<2>> = Vec::new();
    sim.advance_to(2.0, &mut events).unwrap();
    assert_eq!(events.len(), 1, "{events:?}");
    let end = events[0].chatter_end.unwrap();
    assert!(
        (end.time - exact).abs() <= 1e-15,
        "t∞ = {:.17} vs {exact:.17}",
        end.time
    );
    // The flight polynomial is exact for the ball: the impact is where the closed form says.
    assert!((events[0].time - ball.first_impact_time(1.0)).abs() <= 1e-15);
}

/// The events of t ∈ [0, 100] at q = 0.01 from release.
fn events_to_100(method: Method, rtol: f64) -> Vec<Event<3>> {
    let params = ValveParams::default();
    let start = State::<3>::from(params.release_state());
    let valve = ReliefValve::new(params).unwrap();
    let mut sim = Simulator::new(valve, 0.0, start, options(method, rtol)).unwrap();
    let mut events = Vec::new();
    sim.advance_to(100.0, &mut events).unwrap();
    events
}

#[test]
fn events_to_100_agree_with_dop853_at_a_tight_tolerance() {
    let reference = events_to_100(Method::Dop853, 1e-12);
    let taylor = events_to_100(Method::Taylor, 1e-10);
    let count = |e: &[Event<3>], kind| e.iter().filter(|x| x.kind == kind).count();
    for kind in [EventKind::Impact, EventKind::Bypass, EventKind::Release] {
        assert_eq!(count(&taylor, kind), count(&reference, kind), "{kind:?}");
    }
    assert_eq!(count(&taylor, EventKind::Impact), 1092);
    assert_eq!(count(&taylor, EventKind::Bypass), 28);
    let releases = |e: &[Event<3>]| -> Vec<f64> {
        e.iter()
            .filter(|x| x.kind == EventKind::Release)
            .map(|x| x.time)
            .collect()
    };
    let worst = releases(&taylor)
        .iter()
        .zip(releases(&reference))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "release times differ by up to {worst:e}");
}

#[test]
fn the_orbit_at_q_001_has_the_digits_of_dop853() {
    let params = ValveParams::default();
    let reference = measure_orbit(&params, &options(Method::Dop853, 1e-12), 100.0).unwrap();
    let taylor = measure_orbit(&params, &options(Method::Taylor, 1e-10), 100.0).unwrap();
    assert_eq!(taylor.kind, reference.kind);
    assert_eq!(taylor.impacts, reference.impacts);
    for (name, a, b) in [
        ("period", taylor.period, reference.period),
        ("stick time", taylor.stick_time, reference.stick_time),
        ("max lift", taylor.max_lift, reference.max_lift),
        ("pressure min", taylor.pressure_min, reference.pressure_min),
        ("pressure max", taylor.pressure_max, reference.pressure_max),
    ] {
        assert!((a - b).abs() < 1e-8, "{name}: {a} vs {b}");
    }
}

#[test]
fn the_border_orbit_has_the_digits_of_dop853() {
    let base = ValveParams::default();
    let tol = 1e-10;
    let border = |o: &SimOptions| {
        find_border(&base, o, THESIS_SECTION, 0.014, 0.0205, tol)
            .unwrap()
            .q_c
    };
    let reference = border(&options(Method::Dop853, 1e-12));
    let taylor = border(&options(Method::Taylor, 1e-10));
    // The README's q_c = 0.0200560064 to the bisection's tolerance.
    assert!(
        (taylor - reference).abs() <= 2.0 * tol,
        "{taylor} vs {reference}"
    );
    assert!((taylor - 0.0200560064).abs() < 1e-9, "{taylor}");
}

/// A test system whose section coordinate is a cubic in time, `s(t) = −(t − 1)(t − 2)(t − 4)`,
/// with the lift held at 1: the Taylor polynomial is exact, so one step spans the whole run.
/// The state is (lift, velocity, s, s', s'').
#[derive(Clone, Copy, PartialEq)]
struct Cubic;

const S3: f64 = -6.0; // s''' of −(t − 1)(t − 2)(t − 4)

impl HybridModel<5> for Cubic {
    fn flight_field(&self, y: &State<5>) -> State<5> {
        State::<5>::from_column_slice(&[0.0, 0.0, y[3], y[4], S3])
    }
    fn stick_field(&self, y: &State<5>) -> State<5> {
        self.flight_field(y)
    }
    fn impact(&self, y: &State<5>) -> State<5> {
        *y
    }
    fn bypass(&self, _y: &State<5>) -> BypassVerdict<5> {
        BypassVerdict::NotAccumulating
    }
    fn stick_state(&self, y: &State<5>) -> State<5> {
        *y
    }
    fn release_indicator(&self, _y: &State<5>) -> f64 {
        1.0
    }
    fn release_state(&self, y: &State<5>) -> State<5> {
        *y
    }
    fn check_state(&self, _y: &State<5>) -> Result<(), DomainError> {
        Ok(())
    }
    fn series(&self) -> Option<&dyn SeriesModel<5>> {
        Some(self)
    }
}

impl SeriesModel<5> for Cubic {
    fn flight_series(&self, c: &mut [State<5>]) {
        // The field is linear but for the constant s''', which counts at order 0 only.
        for k in 0..c.len() - 1 {
            let mut f = self.flight_field(&c[k]);
            if k > 0 {
                f[4] = 0.0;
            }
            c[k + 1] = f / (k + 1) as f64;
        }
    }
    fn stick_series(&self, c: &mut [State<5>]) {
        self.flight_series(c);
    }
    fn release_indicator_series(&self, _c: &[State<5>], out: &mut [f64]) {
        out.fill(0.0);
        out[0] = 1.0;
    }
}

#[derive(Default)]
struct Sections(Vec<(f64, f64)>);

impl Observer<5> for Sections {
    fn on_section(&mut self, t: f64, y: &State<5>, _mode: Mode) {
        self.0.push((t, y[2]));
    }
}

#[test]
fn one_step_spanning_two_falls_reports_both_in_order() {
    // s(0) = 8, s'(0) = −14, s''(0) = 14: falls through 0 at t = 1 and t = 4, rises at 2.
    let start = State::<5>::from_column_slice(&[1.0, 0.0, 8.0, -14.0, 14.0]);
    let options = SimOptions {
        method: Method::Taylor,
        max_step: 10.0,
        section: Some(Section {
            component: 2,
            value: 0.0,
            direction: Crossing::Falling,
        }),
        ..SimOptions::default()
    };
    let mut sim = Simulator::new(Cubic, 0.0, start, options).unwrap();
    let mut seen = Sections::default();
    sim.advance_to(5.0, &mut seen).unwrap();
    assert_eq!(sim.counts().steps, 1, "the cubic is one step");
    let times: Vec<f64> = seen.0.iter().map(|p| p.0).collect();
    assert_eq!(times.len(), 2, "{times:?}");
    assert!(
        (times[0] - 1.0).abs() < 1e-14 && (times[1] - 4.0).abs() < 1e-14,
        "{times:?}"
    );
    // s(0) = 8 > 0 and s(5) = −12 < 0: a test of the ends alone would see one crossing. The
    // rising crossing between them is reported only to a rising section.
    let rising = SimOptions {
        section: Some(Section {
            component: 2,
            value: 0.0,
            direction: Crossing::Rising,
        }),
        ..options
    };
    let mut sim = Simulator::new(Cubic, 0.0, start, rising).unwrap();
    let mut seen = Sections::default();
    sim.advance_to(5.0, &mut seen).unwrap();
    assert_eq!(seen.0.len(), 1, "{:?}", seen.0);
    assert!((seen.0[0].0 - 2.0).abs() < 1e-14);
}

/// The bouncing ball without its series recurrences: a model that does not opt in.
#[derive(Clone, Copy, PartialEq)]
struct PlainBall(BouncingBall);

impl HybridModel<2> for PlainBall {
    fn flight_field(&self, y: &State<2>) -> State<2> {
        self.0.flight_field(y)
    }
    fn stick_field(&self, y: &State<2>) -> State<2> {
        self.0.stick_field(y)
    }
    fn impact(&self, y: &State<2>) -> State<2> {
        self.0.impact(y)
    }
    fn bypass(&self, y: &State<2>) -> BypassVerdict<2> {
        self.0.bypass(y)
    }
    fn stick_state(&self, y: &State<2>) -> State<2> {
        self.0.stick_state(y)
    }
    fn release_indicator(&self, y: &State<2>) -> f64 {
        self.0.release_indicator(y)
    }
    fn release_state(&self, y: &State<2>) -> State<2> {
        self.0.release_state(y)
    }
    fn check_state(&self, y: &State<2>) -> Result<(), DomainError> {
        self.0.check_state(y)
    }
}

#[test]
fn a_model_without_series_runs_dop853_under_the_taylor_method() {
    let ball = PlainBall(BouncingBall {
        gravity: 9.8,
        r: 0.8,
        bypass_tolerance: 1e-9,
    });
    let run = |method| {
        // Every impact resolved (the ball's bypass would apply at the first).
        let options = SimOptions {
            impacts: ImpactPolicy {
                bypass: false,
                settle_speed: 1e-3,
            },
            ..options(method, 1e-10)
        };
        let mut sim = Simulator::new(ball, 0.0, State::<2>::new(1.0, 0.0), options).unwrap();
        let mut events: Vec<Event<2>> = Vec::new();
        sim.advance_to(5.0, &mut events).unwrap();
        (events, sim.counts())
    };
    assert_eq!(Method::default(), Method::Taylor);
    let (taylor, taylor_counts) = run(Method::Taylor);
    let (dop853, dop853_counts) = run(Method::Dop853);
    assert!(taylor.len() > 3, "{taylor:?}");
    assert_eq!(taylor, dop853);
    assert_eq!(taylor_counts, dop853_counts);
}
