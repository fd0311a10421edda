//! Continuation of a real valve's periodic orbit that hits its lift stop (issue 18,
//! hydraulics.md §6): the §6 valve (m = 0.2 kg, D = 50 mm, p_set = 3 bar, a 10 mm stop,
//! r = r_s = 0.8) on a small volume (V = 0.1 l·10³, β ≈ 32.4), where the plug strikes the seat
//! and the stop once each per period. Every point of the branch is checked to be a periodic
//! orbit by an independent simulation of the valve itself (not the linearised one the map
//! runs), its itinerary counts the stop's impacts, the map's Jacobian with the stop's
//! saltation matches differences of the map, and where the orbit stops reaching the stop the
//! branch locates the change like a seat grazing.

use nalgebra::Vector2;
use relief_valve::analysis::bifurcation::Param;
use relief_valve::analysis::continuation::branch::{Settings, SpecialKind, Stop, continue_branch};
use relief_valve::analysis::continuation::section_map::MapSetup;
use relief_valve::analysis::continuation::shooting::{NewtonOptions, attractor, fixed_point};
use relief_valve::analysis::poincare::{ReturnOptions, section_returns, with_section};
use relief_valve::model::{ReliefValve, Side, State, ValveParams, ValveShape};
use relief_valve::sim::{Event, EventKind, SimOptions, Simulator};
use relief_valve::solver::Tolerances;

/// The groups of the §6 valve on V = 0.1 m³ with x_ref = x0/10 = x_max (so y1_max = 1):
/// κ = c/√(k·m) = 9.73/√(5890.486·0.2), β = E·q_ref·t_ref/(V·p_ref) — as `valve scale`
/// prints them for tests/python/test_package_stop.py's file (β = 32.424089112564914,
/// κ = 0.28347989945762475); δ = 10 by the convention.
const KAPPA: f64 = 0.28347989945762475;
const BETA: f64 = 32.424089112564914;
/// A falling section the orbits cross once per period (their pressure spans about 2 to 12).
const SECTION: f64 = 6.5;

fn shape() -> ValveShape {
    ValveShape {
        max_lift: 1.0,
        stop_restitution: 0.8,
        ..ValveShape::THESIS
    }
}

fn params(q: f64) -> ValveParams {
    ValveParams {
        q,
        kappa: KAPPA,
        beta: BETA,
        ..ValveParams::default()
    }
}

fn setup(q: f64) -> MapSetup {
    MapSetup {
        params: params(q),
        shape: Some(shape()),
        param: Param::Q,
        section: SECTION,
        returns: 1,
        max_return_time: 50.0,
        sim: SimOptions {
            tolerances: Tolerances {
                rtol: 1e-12,
                atol: 1e-14,
            },
            ..SimOptions::default()
        },
    }
}

/// The valve itself from `(lift, velocity, SECTION)` to its next falling crossing of the
/// section: the section point and the impacts on the way at the seat and at the stop.
fn simulated_return(q: f64, x: Vector2<f64>) -> (Vector2<f64>, u64, u64) {
    let valve = ReliefValve::with_shape(params(q), shape()).unwrap();
    let options = with_section(&setup(q).sim, SECTION);
    let start = State::<3>::new(x[0], x[1], SECTION);
    let mut sim = Simulator::new(valve, 0.0, start, options).unwrap();
    let points = section_returns(
        &mut sim,
        &ReturnOptions {
            transient: 0,
            samples: 1,
            max_return_time: 50.0,
        },
    )
    .unwrap();
    // The same run again, for its events (section_returns keeps only the crossing).
    let valve = ReliefValve::with_shape(params(q), shape()).unwrap();
    let mut events: Vec<Event<3>> = Vec::new();
    let mut again = Simulator::new(valve, 0.0, start, options).unwrap();
    again.advance_to(points[0].time, &mut events).unwrap();
    let at = |side: Side| {
        events
            .iter()
            .filter(|e| e.kind == EventKind::Impact && e.side == side)
            .count() as u64
    };
    (
        Vector2::new(points[0].lift, points[0].velocity),
        at(Side::Lower),
        at(Side::Upper),
    )
}

#[test]
fn a_branch_of_orbits_against_the_stop_is_periodic_in_the_valve_itself() {
    let (from, to) = (1.4, 1.2);
    let s = setup(from);
    let (x0, period) = attractor(&s, 200, 8, 1e-7, 4).unwrap();
    assert_eq!(period, 1);
    let start = fixed_point(&s, x0, &NewtonOptions::default()).unwrap();
    let b = continue_branch(&s, &start, &Settings::for_interval(from, to), None).unwrap();
    assert_eq!(b.stop, Stop::ReachedEnd, "{:?}", b.stop);
    assert!(b.points.len() > 20, "{} points", b.points.len());
    let mut worst: f64 = 0.0;
    for p in &b.points {
        // One seat impact and one stop impact per period, told apart by the itinerary.
        assert_eq!(p.impacts, vec![2], "q = {}: {:?}", p.value, p.impacts);
        assert_eq!(p.stop_impacts, vec![1], "q = {}", p.value);
        let x = Vector2::new(p.lift, p.velocity);
        let (back, seat, stop) = simulated_return(p.value, x);
        let gap = (back - x).amax();
        worst = worst.max(gap);
        assert!(
            gap < 1e-8,
            "q = {}: the orbit returns {gap:e} away",
            p.value
        );
        assert_eq!((seat, stop), (1, 1), "q = {}", p.value);
    }
    println!(
        "{} points from q = {from} to {to}: worst return {worst:e}; multipliers at the ends {:?} {:?}",
        b.points.len(),
        b.points[0].multipliers,
        b.points.last().unwrap().multipliers
    );
}

#[test]
fn the_map_jacobian_with_stop_impacts_matches_its_differences() {
    let s = setup(1.3);
    let (x0, _) = attractor(&s, 200, 8, 1e-7, 4).unwrap();
    let fp = fixed_point(&s, x0, &NewtonOptions::default()).unwrap();
    assert_eq!(fp.map.stop_impacts, vec![1]);
    let value = s.eval(&fp.x).unwrap();
    for j in 0..3 {
        let h = 1e-6;
        let (plus, minus) = if j < 2 {
            let mut d = Vector2::zeros();
            d[j] = h;
            (s.eval(&(fp.x + d)).unwrap(), s.eval(&(fp.x - d)).unwrap())
        } else {
            let q = s.value();
            (
                s.at(q + h).eval(&fp.x).unwrap(),
                s.at(q - h).eval(&fp.x).unwrap(),
            )
        };
        let column = (plus.point - minus.point) / (2.0 * h);
        let exact = if j < 2 {
            value.jac_x.column(j).into_owned()
        } else {
            value.jac_p
        };
        let error = (column - exact).amax() / exact.amax();
        println!("column {j}: exact {exact:?}, differences {column:?}, relative {error:e}");
        assert!(error < 1e-5, "column {j}: {exact:?} vs {column:?}");
    }
}

/// Whether the valve's own attractor at `q` (after 300 returns from release) strikes the stop.
fn attractor_strikes_the_stop(q: f64) -> bool {
    let (x, _) = attractor(&setup(q), 300, 8, 1e-7, 8).unwrap();
    simulated_return(q, x).2 > 0
}

#[test]
fn towards_the_stop_s_grazing_the_branch_ends_where_the_valve_stops_reaching_it() {
    // Below q ≈ 1.134 the orbit no longer reaches the stop (at q = 0.94 its lift peaks at
    // 0.73). Approaching that grazing from above, the stop impact's speed falls to 0, the
    // saltation (∝ 1/speed) grows without bound, a multiplier passes through −1 on its way
    // (located as a period doubling) and the corrector loses the branch at the grazing: the
    // plain branch does not cross a stop grazing (the itineraries across a grazing are the
    // seat's only). Where it ends is checked against the grazing found by simulation.
    let (from, to) = (1.25, 0.9);
    let s = setup(from);
    let (x0, _) = attractor(&s, 200, 8, 1e-7, 4).unwrap();
    let start = fixed_point(&s, x0, &NewtonOptions::default()).unwrap();
    let b = continue_branch(&s, &start, &Settings::for_interval(from, to), None).unwrap();
    assert!(matches!(b.stop, Stop::Failed { .. }), "{:?}", b.stop);
    let (first, last) = (&b.points[0], b.points.last().unwrap());
    assert_eq!(last.stop_impacts, vec![1]);
    // The grazing by bisection on the valve's own attractor.
    let (mut lo, mut hi) = (1.1, 1.2);
    assert!(!attractor_strikes_the_stop(lo) && attractor_strikes_the_stop(hi));
    while hi - lo > 1e-7 {
        let mid = 0.5 * (lo + hi);
        if attractor_strikes_the_stop(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let pd = b
        .special
        .iter()
        .find(|p| p.kind == SpecialKind::PeriodDoubling);
    println!(
        "branch from q = {from}: lost at q = {} (slowest impact {:e}, at the start {:e}); \
         the valve's attractor stops striking the stop in [{lo}, {hi}]; period doubling at {:?}; {:?}",
        last.value,
        last.min_impact_speed,
        first.min_impact_speed,
        pd.map(|p| p.value),
        b.stop
    );
    assert!(
        (last.value - hi).abs() < 1e-4,
        "lost at {} vs the grazing in [{lo}, {hi}]",
        last.value
    );
    assert!(last.min_impact_speed < 0.1 * first.min_impact_speed);
    // The branch reports it: an unlocated grazing of the stop at its last point.
    let grazing = b
        .special
        .iter()
        .find(|p| p.kind == SpecialKind::Grazing)
        .unwrap_or_else(|| panic!("no grazing reported: {:?}", b.special));
    assert!(!grazing.located && grazing.value == last.value);
    assert!(
        grazing.detail.contains("grazes the lift stop"),
        "{}",
        grazing.detail
    );
}
