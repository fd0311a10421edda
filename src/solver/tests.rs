//! Tests of the integrator (the root finder and the tableaux are tested in their modules).

use super::*;

/// y' = y cos t, y(0) = 1: y = exp(sin t).
struct ExpSin;
impl OdeSystem<1> for ExpSin {
    fn rhs(&self, t: f64, y: &State<1>) -> State<1> {
        State::<1>::new(y[0] * t.cos())
    }
}
fn exp_sin(t: f64) -> f64 {
    t.sin().exp()
}

/// y'' = -y: (cos t, -sin t) from (1, 0).
struct Oscillator;
impl OdeSystem<2> for Oscillator {
    fn rhs(&self, _t: f64, y: &State<2>) -> State<2> {
        State::<2>::new(y[1], -y[0])
    }
}

/// Free fall: (height, velocity)' = (v, -g).
struct Fall;
const G: f64 = 9.81;
impl OdeSystem<2> for Fall {
    fn rhs(&self, _t: f64, y: &State<2>) -> State<2> {
        State::<2>::new(y[1], -G)
    }
}

const METHODS: [Method; 2] = [Method::Dopri5, Method::Dop853];

fn started<S: OdeSystem<N>, const N: usize>(
    m: Method,
    tol: Tolerances,
    sys: &S,
    y0: State<N>,
) -> Integrator<N> {
    let mut ig = Integrator::new(m, tol);
    ig.restart(sys, 0.0, y0);
    ig
}

/// Global error at t = 2 of fixed steps h.
fn fixed_global_error(m: Method, h: f64) -> f64 {
    let mut ig = started(m, Tolerances::default(), &ExpSin, State::<1>::new(1.0));
    let n = (2.0 / h).round() as usize;
    for _ in 0..n {
        ig.fixed_step(&ExpSin, h).unwrap();
    }
    (ig.y()[0] - exp_sin(ig.t())).abs()
}

/// Local error of the dense output at theta in the first step of size h from t0 = 0.3.
fn dense_local_error(m: Method, h: f64) -> f64 {
    let t0 = 0.3;
    let mut ig = Integrator::new(m, Tolerances::default());
    ig.restart(&ExpSin, t0, State::<1>::new(exp_sin(t0)));
    ig.fixed_step(&ExpSin, h).unwrap();
    ig.prepare_dense(&ExpSin);
    [0.3, 0.5, 0.7]
        .iter()
        .map(|th| {
            let t = t0 + th * h;
            (ig.dense_component(0, t) - exp_sin(t)).abs()
        })
        .fold(0.0, f64::max)
}

fn observed_orders(errs: &[f64]) -> Vec<f64> {
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn dopri5_is_fifth_order() {
    let errs: Vec<f64> = [0.1, 0.05, 0.025]
        .iter()
        .map(|&h| fixed_global_error(Method::Dopri5, h))
        .collect();
    let p = observed_orders(&errs);
    eprintln!("dopri5 errors {errs:?} orders {p:?}");
    assert!(p.iter().all(|p| (p - 5.0).abs() < 0.3), "{p:?}");
}

#[test]
fn dop853_is_eighth_order() {
    let errs: Vec<f64> = [0.4, 0.2, 0.1]
        .iter()
        .map(|&h| fixed_global_error(Method::Dop853, h))
        .collect();
    let p = observed_orders(&errs);
    eprintln!("dop853 errors {errs:?} orders {p:?}");
    assert!(p.iter().all(|p| (p - 8.0).abs() < 0.3), "{p:?}");
}

#[test]
fn dense_output_orders() {
    // A continuous extension of order q has local error O(h^(q+1)).
    for (m, q, hs) in [
        (Method::Dopri5, 4.0, [0.1, 0.05, 0.025]),
        (Method::Dop853, 7.0, [0.4, 0.2, 0.1]),
    ] {
        let errs: Vec<f64> = hs.iter().map(|&h| dense_local_error(m, h)).collect();
        let p = observed_orders(&errs);
        eprintln!("{m} dense local errors {errs:?} orders {p:?}");
        assert!(p.iter().all(|p| (p - 1.0 - q).abs() < 0.3), "{m}: {p:?}");
    }
}

#[test]
fn hermite_fallback_is_only_third_order() {
    // Without prepare_dense, DOP853 interpolates by cubic Hermite: a mid-step test fails the
    // 7th-order expectation, so the dense-order test above really measures contd8.
    let h = 0.2;
    let t0 = 0.3;
    let mut ig = Integrator::new(Method::Dop853, Tolerances::default());
    ig.restart(&ExpSin, t0, State::<1>::new(exp_sin(t0)));
    ig.fixed_step(&ExpSin, h).unwrap();
    let e_herm = (ig.dense_component(0, t0 + 0.5 * h) - exp_sin(t0 + 0.5 * h)).abs();
    ig.prepare_dense(&ExpSin);
    let e_dense = (ig.dense_component(0, t0 + 0.5 * h) - exp_sin(t0 + 0.5 * h)).abs();
    assert!(e_dense < 1e-3 * e_herm, "{e_dense} vs {e_herm}");
}

/// Error of an oscillator run from (1, 0) at its current time.
fn oscillator_error(ig: &Integrator<2>) -> f64 {
    let t = ig.t();
    (ig.y()[0] - t.cos()).abs().max((ig.y()[1] + t.sin()).abs())
}

/// Relative error of an exp(sin t) run from 1 at its current time.
fn exp_sin_error(ig: &Integrator<1>) -> f64 {
    (ig.y()[0] - exp_sin(ig.t())).abs() / exp_sin(ig.t())
}

fn run_to<S: OdeSystem<N>, const N: usize>(ig: &mut Integrator<N>, sys: &S, t_end: f64) {
    while ig.t() < t_end {
        ig.step(sys, t_end).unwrap();
    }
}

#[test]
fn adaptive_runs_meet_the_tolerance_and_dop853_is_cheaper() {
    let tol = Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
    };
    let t_end = 20.0;
    let mut evals = [0u64; 2];
    for (i, m) in METHODS.into_iter().enumerate() {
        let mut ig = started(m, tol, &Oscillator, State::<2>::new(1.0, 0.0));
        run_to(&mut ig, &Oscillator, t_end);
        assert_eq!(ig.t(), t_end);
        let err = oscillator_error(&ig);
        let s = ig.stats();
        eprintln!("{m}: error {err:e}, {s:?}");
        assert!(err < 50.0 * tol.rtol, "{m}: error {err:e}");
        evals[i] = s.evaluations;

        let mut ig = started(m, tol, &ExpSin, State::<1>::new(1.0));
        run_to(&mut ig, &ExpSin, t_end);
        let err = exp_sin_error(&ig);
        eprintln!("{m}: exp(sin t) relative error {err:e}, {:?}", ig.stats());
        assert!(err < 50.0 * tol.rtol, "{m}: error {err:e}");
    }
    let ratio = evals[1] as f64 / evals[0] as f64;
    eprintln!("dop853/dopri5 evaluations: {ratio}");
    assert!(
        ratio < 0.6,
        "dop853 {} vs dopri5 {} evaluations",
        evals[1],
        evals[0]
    );
}

#[test]
fn tighter_tolerance_gives_smaller_error() {
    for m in METHODS {
        let err = |rtol: f64| {
            let mut ig = started(
                m,
                Tolerances {
                    rtol,
                    atol: rtol * 1e-2,
                },
                &ExpSin,
                State::<1>::new(1.0),
            );
            run_to(&mut ig, &ExpSin, 10.0);
            (ig.y()[0] - exp_sin(10.0)).abs()
        };
        let (e6, e10) = (err(1e-6), err(1e-10));
        assert!(e10 < 1e-2 * e6, "{m}: {e6:e} {e10:e}");
    }
}

#[test]
fn dense_is_exact_at_both_ends_of_the_step() {
    for m in METHODS {
        let mut ig = started(
            m,
            Tolerances::default(),
            &Oscillator,
            State::<2>::new(1.0, 0.0),
        );
        for _ in 0..5 {
            ig.step(&Oscillator, 10.0).unwrap();
            // Fallback (before prepare_dense) and real dense output alike.
            assert_eq!(ig.dense(ig.t()), *ig.y());
            assert_eq!(ig.dense(ig.t_prev()), *ig.y_prev());
            ig.prepare_dense(&Oscillator);
            assert_eq!(ig.dense(ig.t()), *ig.y());
            assert_eq!(ig.dense(ig.t_prev()), *ig.y_prev());
            assert_eq!(ig.dense_component(1, ig.t()), ig.y()[1]);
            assert_eq!(ig.dense_component(0, ig.t_prev()), ig.y_prev()[0]);
            // Interior: accurate.
            let tm = 0.5 * (ig.t_prev() + ig.t());
            assert!((ig.dense_component(0, tm) - tm.cos()).abs() < 1e-9);
        }
        assert!(ig.dense_component(2, ig.t()).is_nan());
    }
}

#[test]
fn prepare_dense_costs_three_evaluations_for_dop853_once() {
    for (m, extra) in [(Method::Dopri5, 0), (Method::Dop853, 3)] {
        let mut ig = started(
            m,
            Tolerances::default(),
            &Oscillator,
            State::<2>::new(1.0, 0.0),
        );
        ig.step(&Oscillator, 10.0).unwrap();
        let before = ig.stats().evaluations;
        ig.prepare_dense(&Oscillator);
        let once = ig.dense(0.5 * (ig.t_prev() + ig.t()));
        ig.prepare_dense(&Oscillator);
        assert_eq!(ig.dense(0.5 * (ig.t_prev() + ig.t())), once);
        assert_eq!(ig.stats().evaluations - before, extra, "{m}");
    }
}

#[test]
fn evaluation_counts_per_step() {
    // restart without a proposal: f + hinit's probe; each accepted step without rejection:
    // 6 (DOPRI5, FSAL) or 12 (DOP853: 11 stages + f(y_new)).
    for (m, per_step) in [(Method::Dopri5, 6), (Method::Dop853, 12)] {
        let mut ig = started(
            m,
            Tolerances::default(),
            &Oscillator,
            State::<2>::new(1.0, 0.0),
        );
        assert_eq!(ig.stats().evaluations, 2);
        ig.step(&Oscillator, 100.0).unwrap();
        let s = ig.stats();
        assert_eq!(s.evaluations, 2 + per_step * (1 + s.rejected), "{m}: {s:?}");
        // A restart with a proposal costs one evaluation.
        let (t, y) = (ig.t(), *ig.y());
        ig.restart(&Oscillator, t, y);
        assert_eq!(ig.stats().evaluations, s.evaluations + 1);
        ig.reset_step_size();
        ig.restart(&Oscillator, t, y);
        assert_eq!(ig.stats().evaluations, s.evaluations + 3);
    }
}

#[test]
fn steps_land_on_t_max_exactly_without_shrinking_the_proposal() {
    for m in METHODS {
        let mut ig = started(
            m,
            Tolerances::default(),
            &Oscillator,
            State::<2>::new(1.0, 0.0),
        );
        // Warm up so the proposal is large.
        for _ in 0..5 {
            ig.step(&Oscillator, 100.0).unwrap();
        }
        let h = ig.step_size().unwrap();
        let t_max = ig.t() + 0.01 * h;
        ig.step(&Oscillator, t_max).unwrap();
        assert_eq!(ig.t(), t_max);
        assert!(ig.step_size().unwrap() >= h, "{m}: proposal shrank");
        // A sequence of odd targets: never passes one, lands on each bit-exactly.
        let targets = [0.1 * 3.0 + 1.0, 1.7, 2.0 / 3.0 + 2.0, 3.3];
        let mut ig = started(
            m,
            Tolerances::default(),
            &Oscillator,
            State::<2>::new(1.0, 0.0),
        );
        for &tm in &targets {
            while ig.t() < tm {
                ig.step(&Oscillator, tm).unwrap();
                assert!(ig.t() <= tm);
            }
            assert_eq!(ig.t(), tm);
        }
        assert!((ig.y()[0] - 3.3f64.cos()).abs() < 1e-9);
    }
}

/// Bouncing ball with restitution 0.8 from height 1: impact times are known in closed form.
fn bounce(m: Method) -> (Vec<f64>, SolverStats) {
    let e = 0.8;
    let mut ig = started(m, Tolerances::default(), &Fall, State::<2>::new(1.0, 0.0));
    let mut impacts = Vec::new();
    while impacts.len() < 4 {
        // Short steps, so that no step both leaves the ground and comes back (the event
        // function starts each flight at exactly 0).
        let t_max = ig.t() + 0.05;
        ig.step(&Fall, t_max).unwrap();
        if ig.y()[0] < 0.0 {
            ig.prepare_dense(&Fall);
            let (a, b) = (ig.t_prev(), ig.t());
            let r = root::find_root(
                |t| ig.dense_component(0, t),
                a,
                b,
                ig.y_prev()[0],
                ig.y()[0],
                root::RootOptions::default(),
            )
            .unwrap();
            let y_cut = ig.dense(r.after);
            ig.truncate(r.after, y_cut);
            assert_eq!(ig.t(), r.after);
            assert_eq!(*ig.y(), y_cut);
            // Still interpolates the cut step.
            assert_eq!(ig.dense(ig.t()), y_cut);
            impacts.push(r.after);
            ig.restart(&Fall, r.after, State::<2>::new(0.0, -e * y_cut[1]));
            assert_eq!(ig.t_prev(), ig.t());
        }
    }
    (impacts, ig.stats())
}

#[test]
fn truncate_and_restart_locate_bounces() {
    let e: f64 = 0.8;
    let t1 = (2.0 / G).sqrt();
    let exact: Vec<f64> = (0..4)
        .map(|k| t1 * (1.0 + 2.0 * (1..=k).map(|j| e.powi(j)).sum::<f64>()))
        .collect();
    for m in METHODS {
        let (impacts, stats) = bounce(m);
        eprintln!("{m}: impacts {impacts:?}, {stats:?}");
        for (a, b) in impacts.iter().zip(&exact) {
            assert!((a - b).abs() < 1e-12, "{m}: {a} vs {b}");
        }
    }
}

#[test]
fn step_after_truncate_without_restart_reevaluates_f() {
    let mut ig = started(
        Method::Dopri5,
        Tolerances::default(),
        &Oscillator,
        State::<2>::new(1.0, 0.0),
    );
    ig.step(&Oscillator, 10.0).unwrap();
    let tc = 0.5 * (ig.t_prev() + ig.t());
    ig.prepare_dense(&Oscillator);
    let yc = ig.dense(tc);
    ig.truncate(tc, yc);
    assert!(ig.dy()[0].is_nan());
    ig.step(&Oscillator, 10.0).unwrap();
    assert_eq!(ig.t_prev(), tc);
    assert!((ig.y()[0] - ig.t().cos()).abs() < 1e-9);
    assert!((ig.dy_prev()[1] + tc.cos()).abs() < 1e-9);
}

#[test]
fn snapshot_restores_bit_identically() {
    for m in METHODS {
        let mut a = started(m, Tolerances::default(), &ExpSin, State::<1>::new(1.0));
        a.set_atol_weights(State::<1>::new(0.37));
        for _ in 0..7 {
            a.step(&ExpSin, 50.0).unwrap();
        }
        for prepared in [false, true] {
            let mut a = a.clone();
            if prepared {
                a.prepare_dense(&ExpSin);
            }
            let json = serde_json::to_string(&a).unwrap();
            let mut b: Integrator<1> = serde_json::from_str(&json).unwrap();
            assert_eq!(a.stats(), b.stats());
            let tm = 0.5 * (a.t_prev() + a.t());
            a.prepare_dense(&ExpSin);
            b.prepare_dense(&ExpSin);
            assert_eq!(a.dense(tm)[0].to_bits(), b.dense(tm)[0].to_bits());
            for _ in 0..40 {
                a.step(&ExpSin, 50.0).unwrap();
                b.step(&ExpSin, 50.0).unwrap();
                assert_eq!(a.t().to_bits(), b.t().to_bits());
                assert_eq!(a.y()[0].to_bits(), b.y()[0].to_bits());
                assert_eq!(
                    a.step_size().map(f64::to_bits),
                    b.step_size().map(f64::to_bits)
                );
            }
            assert_eq!(a.stats(), b.stats());
        }
    }
}

#[test]
fn snapshot_rejects_wrong_dimension() {
    let a = started(
        Method::Dopri5,
        Tolerances::default(),
        &ExpSin,
        State::<1>::new(1.0),
    );
    let json = serde_json::to_string(&a).unwrap();
    assert!(serde_json::from_str::<Integrator<2>>(&json).is_err());
}

struct NanAfter(f64);
impl OdeSystem<1> for NanAfter {
    fn rhs(&self, t: f64, y: &State<1>) -> State<1> {
        State::<1>::new(if t > self.0 { f64::NAN } else { y[0] })
    }
}

#[test]
fn errors_instead_of_panics() {
    let mut ig: Integrator<1> = Integrator::new(Method::Dopri5, Tolerances::default());
    assert_eq!(ig.step(&ExpSin, 1.0), Err(SolverError::NotStarted));
    ig.restart(&ExpSin, 0.0, State::<1>::new(1.0));
    assert!(matches!(
        ig.step(&ExpSin, 0.0),
        Err(SolverError::InvalidTarget { .. })
    ));
    assert!(matches!(
        ig.step(&ExpSin, f64::NAN),
        Err(SolverError::InvalidTarget { .. })
    ));
    ig.set_tolerances(Tolerances {
        rtol: 0.0,
        atol: 1e-12,
    });
    assert!(matches!(
        ig.step(&ExpSin, 1.0),
        Err(SolverError::InvalidTolerances(_))
    ));

    for m in METHODS {
        // NaN from f: error, state at the last good point.
        let mut ig = started(
            m,
            Tolerances::default(),
            &NanAfter(0.5),
            State::<1>::new(1.0),
        );
        let mut res = Ok(());
        while res.is_ok() && ig.t() < 2.0 {
            let (t, y) = (ig.t(), *ig.y());
            res = ig.step(&NanAfter(0.5), 2.0);
            if res.is_err() {
                assert_eq!((ig.t(), *ig.y()), (t, y));
            }
        }
        assert!(
            matches!(res, Err(SolverError::NonFinite { .. })),
            "{m}: {res:?}"
        );
        assert!(ig.y()[0].is_finite());

        // Blow-up of y' = y^2 at t = 1: an error, never a panic nor a pass.
        struct Blow;
        impl OdeSystem<1> for Blow {
            fn rhs(&self, _t: f64, y: &State<1>) -> State<1> {
                State::<1>::new(y[0] * y[0])
            }
        }
        let mut ig = started(m, Tolerances::default(), &Blow, State::<1>::new(1.0));
        let res = loop {
            if let Err(e) = ig.step(&Blow, 2.0) {
                break e;
            }
            // The numerical solution lags the exact one a little, so it may pass t = 1 slightly.
            assert!(ig.t() < 1.01, "{m}: t = {}", ig.t());
        };
        assert!(
            matches!(
                res,
                SolverError::StepSizeUnderflow { .. } | SolverError::NonFinite { .. }
            ),
            "{m}: {res:?}"
        );
    }
    // NaN initial state: step reports it.
    let mut ig = started(
        Method::Dop853,
        Tolerances::default(),
        &ExpSin,
        State::<1>::new(f64::NAN),
    );
    assert!(matches!(
        ig.step(&ExpSin, 1.0),
        Err(SolverError::NonFinite { .. })
    ));
    // Dense before any step is the current point.
    assert!(ig.dense(0.3)[0].is_nan());
}

#[test]
fn atol_weights_scale_the_error() {
    // A component near 0 under pure-absolute control: a smaller weight means more steps.
    let count = |w: f64| {
        let tol = Tolerances {
            rtol: 1e-6,
            atol: 1e-6,
        };
        let mut ig = started(Method::Dopri5, tol, &Oscillator, State::<2>::new(1e-3, 0.0));
        ig.set_atol_weights(State::<2>::new(w, w));
        run_to(&mut ig, &Oscillator, 10.0);
        ig.stats().steps
    };
    assert!(count(1e-4) > 2 * count(1.0));
    // Bad weights are sanitised to 1.
    let mut ig: Integrator<2> = Integrator::new(Method::Dopri5, Tolerances::default());
    ig.set_atol_weights(State::<2>::new(f64::NAN, -1.0));
    assert_eq!(*ig.atol_weights(), State::<2>::new(1.0, 1.0));
}

#[test]
fn method_names_and_tolerance_validation() {
    for m in METHODS {
        assert_eq!(m.to_string().parse::<Method>().unwrap(), m);
    }
    assert_eq!("DOP853".parse::<Method>().unwrap(), Method::Dop853);
    assert!("rk4".parse::<Method>().is_err());
    assert_eq!(Method::default(), Method::Taylor);
    assert!(Tolerances::default().validate().is_ok());
    for (rtol, atol) in [
        (0.0, 1e-12),
        (1.0, 0.0),
        (f64::NAN, 0.0),
        (1e-17, 1e-12),
        (1e-8, -1.0),
        (1e-8, f64::INFINITY),
    ] {
        assert!(
            Tolerances { rtol, atol }.validate().is_err(),
            "{rtol} {atol}"
        );
    }
    assert!(
        Tolerances {
            rtol: 1e-14,
            atol: 0.0
        }
        .validate()
        .is_ok()
    );
}

// The Taylor method: the test systems' coefficient recurrences.

/// y'' = −y with its recurrence `c[k+1] = (c[k][1], −c[k][0]) / (k + 1)`.
struct SeriesOscillator;
impl OdeSystem<2> for SeriesOscillator {
    fn rhs(&self, t: f64, y: &State<2>) -> State<2> {
        Oscillator.rhs(t, y)
    }
    fn series(&self, _t: f64, c: &mut [State<2>]) -> bool {
        for k in 0..c.len() - 1 {
            c[k + 1] = Oscillator.rhs(0.0, &c[k]) / (k + 1) as f64;
        }
        true
    }
}

/// y' = y·cos t: the product of y's series with cos's, `cos(t0 + τ) = Σ cos(t0 + kπ/2)/k!·τ^k`.
struct SeriesExpSin;
impl OdeSystem<1> for SeriesExpSin {
    fn rhs(&self, t: f64, y: &State<1>) -> State<1> {
        ExpSin.rhs(t, y)
    }
    fn series(&self, t: f64, c: &mut [State<1>]) -> bool {
        let n = c.len();
        let mut cos = [0.0; series::MAX_TERMS];
        let mut factorial = 1.0;
        for (k, ck) in cos.iter_mut().enumerate().take(n) {
            if k > 0 {
                factorial *= k as f64;
            }
            *ck = (t + k as f64 * std::f64::consts::FRAC_PI_2).cos() / factorial;
        }
        let mut y = [0.0; series::MAX_TERMS];
        for k in 0..n - 1 {
            y[k] = c[k][0];
            c[k + 1][0] = series::integrate(series::product(&y, &cos, k), k);
        }
        true
    }
}

/// Global error at t = 2 of fixed Taylor steps h, at the order the tolerance gives.
fn taylor_fixed_error(rtol: f64, h: f64) -> f64 {
    let tol = Tolerances { rtol, atol: 0.0 };
    let mut ig = started(
        Method::Taylor,
        tol,
        &SeriesOscillator,
        State::<2>::new(1.0, 0.0),
    );
    let n = (2.0 / h).round() as usize;
    for _ in 0..n {
        ig.fixed_step(&SeriesOscillator, h).unwrap();
    }
    (ig.y()[0] - ig.t().cos()).abs()
}

#[test]
fn taylor_converges_at_the_order_jorba_zou_give() {
    // rtol 1e-3 → ⌈3.45 + 1⌉ = 5; rtol 1e-6 → ⌈6.9 + 1⌉ = 8 (the state is of size 1).
    for (rtol, order, hs) in [(1e-3, 5.0, [0.2, 0.1, 0.05]), (1e-6, 8.0, [0.4, 0.2, 0.1])] {
        let errs: Vec<f64> = hs.iter().map(|&h| taylor_fixed_error(rtol, h)).collect();
        let orders = observed_orders(&errs);
        eprintln!("taylor rtol {rtol:e}: errors {errs:?}, orders {orders:?}");
        for o in orders {
            assert!((o - order).abs() < 0.5, "order {o} vs {order}");
        }
    }
}

#[test]
fn taylor_adaptive_runs_meet_the_tolerance_without_rejections() {
    let tol = Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
    };
    let t_end = 20.0;
    let mut ig = started(
        Method::Taylor,
        tol,
        &SeriesOscillator,
        State::<2>::new(1.0, 0.0),
    );
    run_to(&mut ig, &SeriesOscillator, t_end);
    assert_eq!(ig.t(), t_end);
    let err = oscillator_error(&ig);
    let s = ig.stats();
    eprintln!("taylor: error {err:e}, {s:?}");
    assert!(err < 50.0 * tol.rtol, "error {err:e}");
    assert_eq!(s.rejected, 0);
    // One series per step, and no evaluation of the field at the start.
    assert_eq!(s.evaluations, s.steps);

    let mut ig = started(Method::Taylor, tol, &SeriesExpSin, State::<1>::new(1.0));
    run_to(&mut ig, &SeriesExpSin, t_end);
    let err = exp_sin_error(&ig);
    eprintln!(
        "taylor: exp(sin t) relative error {err:e}, {:?}",
        ig.stats()
    );
    assert!(err < 50.0 * tol.rtol, "error {err:e}");
}

/// The Taylor method on exp(sin t) after `steps` steps at the default tolerance.
fn taylor_exp_sin(steps: usize) -> Integrator<1> {
    let tol = Tolerances::default();
    let mut ig = started(Method::Taylor, tol, &SeriesExpSin, State::<1>::new(1.0));
    for _ in 0..steps {
        ig.step(&SeriesExpSin, 50.0).unwrap();
    }
    ig
}

#[test]
fn taylor_dense_output_is_the_polynomial_of_the_step() {
    let ig = taylor_exp_sin(4);
    let (t0, t1) = (ig.t_prev(), ig.t());
    let c = ig.polynomial().unwrap();
    for theta in [0.0, 0.3, 0.7, 1.0] {
        let t = t0 + theta * (t1 - t0);
        let horner = c.iter().rev().fold(0.0, |v, ck| v * (t - t0) + ck[0]);
        assert!((ig.dense(t)[0] - horner).abs() <= 1e-15 * horner.abs());
        assert!((ig.dense(t)[0] - exp_sin(t)).abs() < 1e-8, "at {t}");
    }
    assert_eq!(ig.dense(t1), *ig.y());
    // Runge–Kutta methods have no polynomial.
    let mut rk = started(
        Method::Dop853,
        Tolerances::default(),
        &Oscillator,
        State::<2>::new(1.0, 0.0),
    );
    rk.step(&Oscillator, 1.0).unwrap();
    assert!(rk.polynomial().is_none());
}

#[test]
fn taylor_refuses_a_system_without_series_and_restores_bit_identically() {
    let mut ig = started(
        Method::Taylor,
        Tolerances::default(),
        &Oscillator,
        State::<2>::new(1.0, 0.0),
    );
    assert_eq!(ig.step(&Oscillator, 1.0), Err(SolverError::NoSeries));
    assert_eq!(ig.t(), 0.0);

    let mut a = taylor_exp_sin(7);
    let json = serde_json::to_string(&a).unwrap();
    let mut b: Integrator<1> = serde_json::from_str(&json).unwrap();
    let tm = 0.5 * (a.t_prev() + a.t());
    assert_eq!(a.dense(tm)[0].to_bits(), b.dense(tm)[0].to_bits());
    for _ in 0..40 {
        a.step(&SeriesExpSin, 50.0).unwrap();
        b.step(&SeriesExpSin, 50.0).unwrap();
        assert_eq!(a.t().to_bits(), b.t().to_bits());
        assert_eq!(a.y()[0].to_bits(), b.y()[0].to_bits());
    }
    assert_eq!(a.stats(), b.stats());
}
