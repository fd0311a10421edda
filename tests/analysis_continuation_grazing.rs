//! Continuation across grazings on fixed impact itineraries (issue 10): the branch crosses the
//! grazings where the number of impacts per period changes, each located and the itineraries
//! agreeing there, its stable orbits are the simulator's, and the restricted map's Jacobian is
//! its derivative.

use nalgebra::{Vector2, Vector4};
use relief_valve::analysis::continuation::branch::{Settings, SpecialKind, Stop};
use relief_valve::analysis::continuation::grazing::{ItineraryBranch, continue_from};
use relief_valve::analysis::continuation::itinerary::{Feature, FeatureKind};
use relief_valve::analysis::continuation::section_map::MapSetup;
use relief_valve::analysis::continuation::shooting::{NewtonOptions, attractor, fixed_point};
use relief_valve::analysis::map::section_map;
use relief_valve::sim::SimOptions;
use relief_valve::solver::Tolerances;

mod continuation_setup;
use continuation_setup::SECTION;

/// The continuation's map at rtol 1e-12. At the default 1e-10 its integration error, amplified
/// near the grazings, sets the orbits on the branch from 0.0195 off the plain simulator's by a
/// gap that grows from 3.4e-9 at the second grazing to 1.03e-8 at the ninth (the plain
/// simulator's own part of it is the same to four digits at rtol 1e-10 … 1e-13); at 1e-12 no
/// point is 7e-9 off through seventeen grazings. How many grazings the branch crosses before
/// it is lost depends on rounding, so at the default tolerance `check_the_simulators` would
/// test the integration error, not the continuation.
fn setup(q: f64) -> MapSetup {
    let mut s = continuation_setup::setup(q);
    s.sim.tolerances = Tolerances {
        rtol: 1e-12,
        atol: 1e-14,
    };
    s
}

fn settings(from: f64, to: f64) -> Settings {
    Settings {
        step: 3e-8,
        step_max: 3e-7,
        step_min: 1e-13,
        max_points: 20_000,
        ..Settings::for_interval(from, to)
    }
}

/// The branch from the attractor at `from`, across the grazings towards `to`.
fn across(from: f64, to: f64) -> (Option<(usize, Stop)>, ItineraryBranch) {
    let s = setup(from);
    let (x0, period) = attractor(&s, 300, 16, 1e-7, 8).unwrap();
    assert_eq!(period, 1);
    let start = fixed_point(&s, x0, &NewtonOptions::default()).unwrap();
    let (plain, b) = continue_from(&s, &start, &settings(from, to)).unwrap();
    (plain.map(|p| (p.points.len(), p.stop)), b)
}

/// Each grazing located to 1e-10 in q, with the two itineraries' section points agreeing there
/// and the impacts per period changing by one.
fn check_grazings(b: &ItineraryBranch) {
    for (c, s) in b.crossings.iter().zip(
        b.branch
            .special
            .iter()
            .filter(|s| s.kind == SpecialKind::Grazing),
    ) {
        assert!(s.located, "{}", s.detail);
        assert!(
            c.bracket[1] - c.bracket[0] <= 1e-10 + 1e-18,
            "{:?}",
            c.bracket
        );
        assert!(c.bracket[0] <= c.value && c.value <= c.bracket[1]);
        assert!(c.newton_step <= 1e-10, "{}", c.newton_step);
        assert!(c.itinerary_gap <= 1e-9, "{}", c.itinerary_gap);
        assert_eq!(c.impacts[0], c.impacts[1] + 1, "{:?}", c.impacts);
        assert_eq!(s.impacts, Some(c.impacts));
    }
}

/// The plain simulator from `x` (perturbed) after `returns` returns.
fn simulate(q: f64, x: Vector2<f64>, returns: usize) -> Vector2<f64> {
    let s = setup(q);
    let mut y = x;
    for _ in 0..returns {
        let p = section_map(&s.params, &s.sim, SECTION, y[0], y[1]).unwrap();
        y = Vector2::new(p.lift, p.velocity);
    }
    y
}

#[test]
fn the_branch_from_0_0201_crosses_the_grazings_to_the_interval_end() {
    let (plain, b) = across(0.0201, 0.0202);
    assert!(plain.is_none());
    assert_eq!(b.branch.stop, Stop::ReachedEnd, "{:?}", b.branch.stop);
    // Measured: 42 → 41 → 40 → 39 → 38, each a nonsmooth fold followed by a saddle-node.
    assert!(b.crossings.len() >= 4, "{} grazings", b.crossings.len());
    check_grazings(&b);
    let counts: Vec<u64> = b.crossings.iter().map(|c| c.impacts[0]).collect();
    assert_eq!(counts, vec![42, 41, 40, 39]);
    assert!(b.crossings.iter().all(|c| c.turns_back));
    // Between two grazings the orbit passes a saddle-node and is stable until a period
    // doubling: the most stable point of each piece is the simulator's attractor (started off
    // it by 1e-7, it comes back to within 1e-9).
    let mut compared = 0;
    for w in b.crossings.windows(2) {
        let (lo, hi) = (w[0].value.min(w[1].value), w[0].value.max(w[1].value));
        let piece: Vec<_> = b
            .branch
            .points
            .iter()
            .zip(&b.features)
            .filter(|(p, f)| {
                p.stable && p.value > lo - 1e-5 && p.value < hi && f.kind == FeatureKind::Plain
            })
            .collect();
        let Some((best, _)) = piece.into_iter().min_by(|a, c| {
            let m = |p: &relief_valve::analysis::continuation::branch::BranchPoint| {
                p.multipliers[0][0].hypot(p.multipliers[0][1])
            };
            m(a.0).total_cmp(&m(c.0))
        }) else {
            continue;
        };
        let x = Vector2::new(best.lift, best.velocity);
        let mu = best.multipliers[0][0].hypot(best.multipliers[0][1]);
        let n = ((1e-12f64).ln() / mu.ln()).ceil().clamp(5.0, 400.0) as usize;
        let back = simulate(best.value, x + Vector2::new(1e-7, 0.0), n);
        println!(
            "q = {:.10}: |mu| {mu:.3}, {n} returns, back to {:.1e}",
            best.value,
            (back - x).amax()
        );
        assert!(
            (back - x).amax() < 1e-9,
            "q = {}: |mu| {mu}, after {n} returns {:e} off",
            best.value,
            (back - x).amax()
        );
        compared += 1;
    }
    assert!(compared >= 3, "{compared} stable pieces compared");
    // Just past each grazing the orbit on the new itinerary is admissible, so it is a periodic
    // orbit of the simulator itself: one plain return from it comes back to it.
    for c in &b.crossings {
        let i = b
            .branch
            .points
            .iter()
            .position(|p| p.value == c.value && p.lift == c.lift)
            .unwrap();
        let p = &b.branch.points[i + 1];
        assert_eq!(b.features[i + 1], c.after);
        let x = Vector2::new(p.lift, p.velocity);
        let once = simulate(p.value, x, 1);
        println!(
            "past {:.10}: q {:.10}, mu {:.4}, one return {:.1e} off",
            c.value,
            p.value,
            p.multipliers[0][0],
            (once - x).amax()
        );
        assert!((once - x).amax() < 1e-9, "{:e}", (once - x).amax());
    }
    // Where the skipped flight clears the seat most (its lowest lift largest), the unstable
    // orbit is left at the rate of its multiplier.
    let (far, _) = b
        .branch
        .points
        .iter()
        .zip(&b.tests)
        .zip(&b.features)
        .filter(|(_, f)| f.kind == FeatureKind::Skip)
        .map(|(pt, _)| pt)
        .max_by(|x, y| x.1.total_cmp(y.1))
        .unwrap();
    let x = Vector2::new(far.lift, far.velocity);
    let mu = far.multipliers[0][0];
    let n = 4;
    let off = x + Vector2::new(1e-12, 0.0);
    let d0 = (simulate(far.value, off, 1) - simulate(far.value, x, 1)).norm();
    let dn = (simulate(far.value, off, n + 1) - simulate(far.value, x, n + 1)).norm();
    let rate = (dn / d0).powf(1.0 / n as f64);
    println!(
        "q {:.10}: mu {mu:.4}, left at {rate:.4} per return",
        far.value
    );
    assert!(
        mu > 1.0 && (rate / mu - 1.0).abs() < 0.1,
        "mu {mu}, rate {rate}"
    );
}

/// Every point of the branch is a periodic orbit of the plain simulator (one return from it
/// comes back within 1e-8: measured at most 1e-10 on the branch from 0.0201, 7e-8 and more on
/// the virtual family followed before), and the impacts per period change only at a located
/// grazing, by one.
fn check_the_simulators(b: &ItineraryBranch) {
    for (p, f) in b.branch.points.iter().zip(&b.features) {
        let x = Vector2::new(p.lift, p.velocity);
        let gap = (simulate(p.value, x, 1) - x).amax();
        assert!(
            gap < 1e-8,
            "point {} ({:?}), q = {}: one return {gap:e} off",
            p.index,
            f,
            p.value
        );
    }
    let total = |p: &relief_valve::analysis::continuation::branch::BranchPoint| -> u64 {
        p.impacts.iter().sum()
    };
    for w in b.branch.points.windows(2) {
        if total(&w[0]) == total(&w[1]) {
            continue;
        }
        let at = b
            .crossings
            .iter()
            .find(|c| c.value == w[0].value && c.lift == w[0].lift)
            .unwrap_or_else(|| {
                panic!(
                    "impacts {} → {} between q = {} and {} without a grazing",
                    total(&w[0]),
                    total(&w[1]),
                    w[0].value,
                    w[1].value
                )
            });
        assert_eq!(at.impacts, [total(&w[0]), total(&w[1])]);
    }
}

/// The plain branch stops at the first change in the impacts per return past the border,
/// where the itineraries take over.
fn check_handover(plain: Option<(usize, Stop)>) {
    let (points, stop) = plain.unwrap();
    assert!(points > 60, "{points} plain points");
    let Stop::HandedOver { reason } = &stop else {
        panic!("{stop:?}");
    };
    assert!(reason.contains("the impacts per return change"), "{reason}");
}

/// Where the branch stopped short of the end, it says why (named, never silent).
fn check_stop(b: &ItineraryBranch) {
    match &b.branch.stop {
        Stop::ReachedEnd => {}
        Stop::Failed { reason } => assert!(reason.contains("lost the branch"), "{reason}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_branch_from_0_0195_crosses_the_border_and_then_the_grazings() {
    let (plain, b) = across(0.0195, 0.0201);
    println!(
        "{} grazings, {:?} → {:?}, stop {:?}",
        b.crossings.len(),
        b.crossings.first().map(|c| (c.value, c.impacts)),
        b.crossings.last().map(|c| (c.value, c.impacts)),
        b.branch.stop
    );
    check_handover(plain);
    check_grazings(&b);
    check_the_simulators(&b);
    check_stop(&b);
    // Measured: 75 → 74 at q = 0.0200560420, … 44 → 43 at 0.0200951633, 32 grazings one at a
    // time, to the interval's end. (At the default rtol 1e-10 the branch was lost after 15 or
    // 16, where the plain return is 6e-9 from the held itinerary's orbit.)
    assert!(b.crossings.len() >= 15, "{} grazings", b.crossings.len());
    for w in b.crossings.windows(2) {
        assert_eq!(w[1].impacts[0], w[0].impacts[1]);
    }
}

#[test]
fn with_the_default_steps_every_grazing_past_the_border_is_located() {
    let s = setup(0.0195);
    let (x0, _) = attractor(&s, 300, 16, 1e-7, 8).unwrap();
    let start = fixed_point(&s, x0, &NewtonOptions::default()).unwrap();
    let (plain, b) = continue_from(&s, &start, &Settings::for_interval(0.0195, 0.0202)).unwrap();
    println!(
        "{} grazings {:?}, stop {:?}",
        b.crossings.len(),
        b.crossings
            .iter()
            .map(|c| (c.value, c.impacts))
            .collect::<Vec<_>>(),
        b.branch.stop
    );
    check_handover(plain.map(|p| (p.points.len(), p.stop)));
    check_grazings(&b);
    check_the_simulators(&b);
    check_stop(&b);
    // Measured: 17 grazings, 55 → 54 at q = 0.0200592550 … 39 → 38 at 0.0201781450, to the
    // interval's end (at the default rtol 1e-10: lost after 6 or 9, by rounding).
    assert!(b.crossings.len() >= 4, "{} grazings", b.crossings.len());
    assert_eq!(b.crossings[0].impacts, [55, 54]);
}

/// Central differences of `F(u)` in each unknown against `∂F/∂u`: the error per column,
/// relative to the largest entry.
fn jacobian_errors(s: &MapSetup, f: &Feature, u: Vector4<f64>) -> [f64; 4] {
    let v = s.eval_itinerary(f, &u).unwrap();
    // Steps in the range where the differences have converged (measured on h = 1e-6 … 1e-10:
    // x1 is curved beyond 1e-9; τ's differences are rounding-limited below 1e-7, the lift
    // near the seat being a difference of the shifted lift and the shift).
    let steps = [1e-9, 1e-8, 1e-7, 5e-9];
    let mut out = [0.0; 4];
    let central = |k: usize, h: f64| {
        let mut up = u;
        let mut down = u;
        up[k] += h;
        down[k] -= h;
        let fu = s.eval_itinerary(f, &up).unwrap().residual;
        let fd = s.eval_itinerary(f, &down).unwrap().residual;
        (fu - fd) / (2.0 * h)
    };
    for (k, &h) in steps.iter().enumerate() {
        // Richardson's extrapolation of the central differences at h and 2h: the map is
        // strongly curved at a grazing, and this cancels the h² term.
        let fd_col = (central(k, h) * 4.0 - central(k, 2.0 * h)) / 3.0;
        let col = v.jac.column(k).into_owned();
        // Relative to the largest entry of the matrix, as the plain map's test: the τ column
        // is small (2e-3 of it), and its differences carry the integration noise over h.
        out[k] = (fd_col - col).amax() / v.jac.amax();
    }
    out
}

#[test]
fn the_fixed_itinerary_map_jacobian_matches_central_differences() {
    // The first grazing of the branch from 0.0201 (42 → 41 impacts), and both itineraries at
    // it and 1e-9 to either side in q: admissible on one side, virtual on the other.
    let (_, b) = across(0.0201, 0.020118);
    let c = &b.crossings[0];
    let fine = SimOptions {
        tolerances: Tolerances {
            rtol: 1e-13,
            atol: 1e-15,
        },
        ..SimOptions::default()
    };
    let s = MapSetup {
        sim: fine,
        ..setup(c.value)
    };
    for f in [c.before, c.after] {
        for dq in [-1e-9, 0.0, 1e-9] {
            let u = Vector4::new(c.lift, c.velocity, c.tau, c.value + dq);
            let e = jacobian_errors(&s, &f, u);
            println!("{:?} dq {dq:e}: relative errors {e:?}", f.kind);
            assert!(e.iter().all(|&r| r < 1e-6), "{:?} dq {dq:e}: {e:?}", f.kind);
        }
    }
}
