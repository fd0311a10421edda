//! Continuation of the valve's periodic orbits (issue 10): the continued orbits are the
//! simulator's orbits, their multipliers predict what the simulator does, the period doubling
//! brackets the brute-force diagram's period change far more finely, the border equals
//! `valve border`, and failures are named.

use nalgebra::{Matrix2, Vector2};
use relief_valve::analysis::bifurcation::{Param, Sweep, sweep};
use relief_valve::analysis::border::find_border;
use relief_valve::analysis::continuation::branch::{
    Branch, Settings, SpecialKind, Stop, continue_branch, doubled_start,
};
use relief_valve::analysis::continuation::section_map::MapSetup;
use relief_valve::analysis::continuation::shooting::{NewtonOptions, attractor, fixed_point};
use relief_valve::analysis::poincare::{
    ReturnOptions, detect_period, release_simulator, section_returns,
};
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{SimOptions, Simulator};
use relief_valve::solver::Tolerances;

mod continuation_setup;
use continuation_setup::{SECTION, setup};

/// The branch from the attractor at `from` towards `to`.
fn branch(from: f64, to: f64) -> (MapSetup, Branch) {
    branch_of(setup(from), from, to)
}

/// The branch of a set-up from the attractor at `from` towards `to`.
fn branch_of(s: MapSetup, from: f64, to: f64) -> (MapSetup, Branch) {
    let (x0, period) = attractor(&s, 300, 16, 1e-7, 8).unwrap();
    assert_eq!(period, 1);
    let start = fixed_point(&s, x0, &NewtonOptions::default()).unwrap();
    let b = continue_branch(&s, &start, &Settings::for_interval(from, to), None).unwrap();
    (s, b)
}

/// The forward simulation's section point after `transient` returns from release.
fn forward_attractor(q: f64, transient: usize) -> Vector2<f64> {
    let s = setup(q);
    let mut sim = release_simulator(&s.params, &s.sim, SECTION).unwrap();
    let points = section_returns(
        &mut sim,
        &ReturnOptions {
            transient,
            samples: 1,
            max_return_time: 50.0,
        },
    )
    .unwrap();
    Vector2::new(points[0].lift, points[0].velocity)
}

fn largest_multiplier(j: &Matrix2<f64>) -> f64 {
    relief_valve::analysis::continuation::floquet::multipliers(j)[0].re
}

#[test]
fn a_stable_orbit_of_the_branch_is_the_forward_attractor() {
    // Above q_c, before the first period doubling: incomplete chatter, 42 impacts per return.
    let (_, b) = branch(0.0201, 0.0201012);
    assert_eq!(b.stop, Stop::ReachedEnd, "{:?}", b.stop);
    let last = b.points.last().unwrap();
    assert!(last.stable);
    let mu = last.multipliers;
    assert!(mu[0][0].hypot(mu[0][1]) < 1.0 && mu[1][0].hypot(mu[1][1]) < 1.0);
    // The multiplier is about −0.8 there, so 400 returns bring the simulation to 1e-30.
    let x = forward_attractor(last.value, 400);
    let gap = (x - Vector2::new(last.lift, last.velocity)).amax();
    println!(
        "q = {}: branch point vs attractor {gap:e}, multipliers {mu:?}",
        last.value
    );
    assert!(
        gap < 1e-9,
        "branch point differs from the attractor by {gap:e}"
    );
}

#[test]
fn the_simulation_leaves_an_unstable_orbit_at_the_rate_of_its_multiplier() {
    // The orbit's own impacts are as slow as 4e-7, and at the default rtol 1e-10 the map is
    // noisy at about 1e-10, the size of the offsets followed here (larger offsets reach the
    // grazing nonlinearity within a few returns): the branch and the run use rtol 1e-12.
    let tight = MapSetup {
        sim: SimOptions {
            tolerances: Tolerances {
                rtol: 1e-12,
                atol: 1e-14,
            },
            ..SimOptions::default()
        },
        ..setup(0.0201)
    };
    let (s, b) = branch_of(tight, 0.0201, 0.0201030);
    let p = b.points.iter().rev().find(|p| !p.stable).unwrap();
    let mu = largest_multiplier(&p.jac_x);
    assert!(mu < -1.5, "multiplier {mu}");
    // The second multiplier is about 1e-11: after one return any offset lies along the first
    // eigenvector, and grows by |μ| per return while it is small.
    let at = s.at(p.value);
    let valve = ReliefValve::new(at.params).unwrap();
    let x = Vector2::new(p.lift, p.velocity);
    let start = State::<3>::new(x[0] + 1e-11, x[1], SECTION);
    let sim = Simulator::new(
        valve,
        0.0,
        start,
        relief_valve::analysis::poincare::with_section(&at.sim, SECTION),
    );
    let mut sim = sim.unwrap();
    let points = section_returns(
        &mut sim,
        &ReturnOptions {
            transient: 0,
            samples: 8,
            max_return_time: 50.0,
        },
    )
    .unwrap();
    let d: Vec<f64> = points
        .iter()
        .map(|q| (Vector2::new(q.lift, q.velocity) - x).norm())
        .collect();
    // Rates from the second return on, while the offset is still small (< 1e-5). Single
    // returns scatter by a few per cent (measured 2.37–2.65 for |μ| = 2.447: the map's
    // integration noise and its curvature near the slow impacts, speed 4e-7); their geometric
    // mean is the rate.
    let kept: Vec<f64> = d.iter().skip(1).copied().filter(|&x| x < 1e-5).collect();
    assert!(kept.len() >= 5, "distances {d:?}");
    let rate = (kept[kept.len() - 1] / kept[0]).powf(1.0 / (kept.len() - 1) as f64);
    println!("q = {}: growth {rate} per return, multiplier {mu}", p.value);
    assert!(
        (rate - mu.abs()).abs() < 0.02 * mu.abs(),
        "growth {rate} per return vs |μ| = {}; distances {d:?}",
        mu.abs()
    );
    for w in kept.windows(2) {
        let r = w[1] / w[0];
        assert!(
            (r - mu.abs()).abs() < 0.15 * mu.abs(),
            "one return grew by {r}: {d:?}"
        );
    }
}

#[test]
fn the_period_doubling_brackets_the_brute_force_period_change_far_more_finely() {
    let (s, b) = branch(0.0201, 0.0201030);
    let pd: Vec<_> = b
        .special
        .iter()
        .filter(|p| p.kind == SpecialKind::PeriodDoubling && p.smooth)
        .collect();
    assert_eq!(pd.len(), 1, "{:?}", b.special);
    let pd = pd[0];
    assert!(pd.located);
    let width = (pd.bracket[1] - pd.bracket[0]).abs();
    assert!(width <= 1e-10, "bracket {:?}", pd.bracket);
    assert!(
        (pd.multipliers[0][0] + 1.0).abs() < 1e-3,
        "{:?}",
        pd.multipliers
    );
    // The brute-force diagram on a grid of 1e-6 around it.
    let values: Vec<f64> = (0..8).map(|i| 0.020097 + 1e-6 * i as f64).collect();
    let spec = Sweep {
        param: Param::Q,
        values: values.clone(),
        section: SECTION,
        returns: ReturnOptions {
            transient: 300,
            samples: 16,
            max_return_time: 50.0,
        },
        continuation: false,
        chains: 1,
    };
    let columns = sweep(&s.params, &s.sim, &spec, true, &|| {});
    let periods: Vec<Option<usize>> = columns
        .iter()
        .map(|c| detect_period(&c.points, 1e-7, 8))
        .collect();
    let change = periods
        .windows(2)
        .position(|w| w[0] == Some(1) && w[1] != Some(1))
        .unwrap_or_else(|| panic!("no period change in {periods:?}"));
    let (lo, hi) = (values[change], values[change + 1]);
    println!(
        "PD at {} (bracket {width:e}); brute force: period 1 at {lo}, {:?} at {hi}",
        pd.value,
        periods[change + 1]
    );
    assert!(
        lo < pd.value && pd.value < hi,
        "PD at {} outside the brute-force bracket [{lo}, {hi}] ({periods:?})",
        pd.value
    );
    assert!(width * 1000.0 <= hi - lo);
}

#[test]
fn branch_switching_at_the_period_doubling_finds_a_doubled_orbit() {
    let (s, b) = branch(0.0201, 0.0201030);
    let pd = b
        .special
        .iter()
        .find(|p| p.kind == SpecialKind::PeriodDoubling && p.smooth)
        .unwrap();
    let settings = Settings::for_interval(0.0200, 0.0201030);
    let (doubled, start, away) = doubled_start(&s, pd, 1e-7, &settings).unwrap();
    assert_eq!(doubled.returns, 2);
    // A fixed point of P² that is not one of P.
    let once = s.at(doubled.value()).eval(&start.x).unwrap();
    assert!((once.point - start.x).amax() > 1e-8);
    assert!(start.residual < 1e-10);
    // Supercritical, as the brute-force diagram shows (period 2 just above the doubling): the
    // doubled branch starts just above it.
    assert!(doubled.value() > pd.value && doubled.value() - pd.value < 1e-7);
    let b2 = continue_branch(&doubled, &start, &settings, Some(away)).unwrap();
    assert_eq!(b2.stop, Stop::ReachedEnd, "{:?}", b2.stop);
    assert!(b2.points.iter().all(|p| p.returns == 2));
    // The next doubling of the cascade, period 2 → 4.
    let next: Vec<_> = b2
        .special
        .iter()
        .filter(|p| p.kind == SpecialKind::PeriodDoubling && p.smooth && p.located)
        .collect();
    assert_eq!(next.len(), 1, "{:?}", b2.special);
    assert!(next[0].value > pd.value);
    println!("PD 1 → 2 at {}, 2 → 4 at {}", pd.value, next[0].value);
}

#[test]
fn the_border_of_the_continuation_equals_valve_border() {
    let (_, b) = branch(0.0199, 0.02006);
    let border: Vec<_> = b
        .special
        .iter()
        .filter(|p| p.kind == SpecialKind::Border)
        .collect();
    assert_eq!(border.len(), 1, "{:?}", b.special);
    let border = border[0];
    assert!(border.located && border.point.complete_chatter);
    assert!(border.point.stick_time > 0.0 && border.point.stick_time < 1e-5);
    // Below the border the orbit sticks, and stick forgets the start: multipliers 0.
    assert!(border.point.multipliers[0][0].abs() < 1e-9);
    let reference = find_border(
        &ValveParams::default(),
        &SimOptions::default(),
        SECTION,
        0.014,
        0.0205,
        1e-10,
    )
    .unwrap();
    let gap = (border.value - reference.q_c).abs();
    println!(
        "border {} (bracket {:?}), valve border {} (bracket [{}, {}]): gap {gap:e}",
        border.value, border.bracket, reference.q_c, reference.q_lo, reference.q_hi
    );
    assert!(
        gap < 1e-9,
        "border {} vs valve border {}",
        border.value,
        reference.q_c
    );
}

/// How far one return of the map carries the branch's last point from itself.
fn last_point_residual(s: &MapSetup, b: &Branch) -> f64 {
    let last = b.points.last().unwrap();
    let x = Vector2::new(last.lift, last.velocity);
    (s.at(last.value).eval(&x).unwrap().point - x).amax()
}

#[test]
fn a_branch_that_cannot_go_on_says_why_and_keeps_its_last_point() {
    // Beyond q ≈ 0.02011 the orbit's slowest impact grazes (speed 1e-9): the map has a
    // square-root singularity and Newton cannot follow it.
    let (s, b) = branch(0.0201, 0.0205);
    let Stop::Failed { reason } = &b.stop else {
        panic!("expected a failure, got {:?}", b.stop);
    };
    assert!(reason.contains("lost the branch"), "{reason}");
    let residual = last_point_residual(&s, &b);
    assert!(
        residual < 1e-10,
        "the last point kept is a fixed point: {residual:e}"
    );
}

#[test]
fn a_plain_branch_that_jumps_across_a_grazing_says_so_and_keeps_its_last_point() {
    // From complete chatter with the default steps: past the border the step lands across the
    // grazing 55 → 54 impacts (measured: q ∈ [0.0200590252, 0.0200592379]), which bisection
    // cannot locate (the map has a square-root singularity there).
    let (s, b) = branch(0.0195, 0.0202);
    let Stop::Failed { reason } = &b.stop else {
        panic!("expected a failure, got {:?}", b.stop);
    };
    assert!(reason.contains("jumped across a grazing"), "{reason}");
    assert!(reason.contains("--through-grazings"), "{reason}");
    // The grazing that stopped it is reported unlocated, after the located border.
    let kinds: Vec<_> = b.special.iter().map(|p| (p.kind, p.located)).collect();
    assert!(kinds.contains(&(SpecialKind::Border, true)), "{kinds:?}");
    assert_eq!(
        kinds.last(),
        Some(&(SpecialKind::Grazing, false)),
        "{kinds:?}"
    );
    // No point across it: the last point is a fixed point with the impacts before the grazing.
    let residual = last_point_residual(&s, &b);
    assert!(residual < 1e-10, "{residual:e}");
    let last = b.points.last().unwrap();
    let g = b.special.last().unwrap();
    assert_eq!(last.impacts, g.point.impacts);
    assert!(last.value <= g.bracket[0].min(g.bracket[1]));
}
