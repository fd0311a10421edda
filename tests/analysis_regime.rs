//! Regime classification (issue 11): one point per class, each chosen for a physical reason
//! and checked against something computed another way (the equilibrium's eigenvalues, the
//! orbit measured release to release, the event counts of a plain run).

use relief_valve::analysis::equilibrium::equilibrium;
use relief_valve::analysis::orbit::{OrbitKind, measure_orbit};
use relief_valve::analysis::poincare::{ReturnOptions, THESIS_SECTION, poincare, summarize};
use relief_valve::analysis::regime::{Regime, RegimeKind, RegimeOptions, classify};
use relief_valve::model::{ReliefValve, State, ValveParams};
use relief_valve::sim::{SimOptions, Simulator};

fn at(q: f64) -> ValveParams {
    ValveParams {
        q,
        ..Default::default()
    }
}

fn regime(q: f64) -> Regime {
    classify(&at(q), &SimOptions::default(), &RegimeOptions::default())
}

#[test]
fn far_above_the_hopf_point_the_valve_comes_to_rest_open() {
    // At q = 10 the free-flight equilibrium is linearly stable (every eigenvalue has a negative
    // real part) and the trajectory from release spirals into it.
    let eq = equilibrium(&at(10.0));
    assert!(eq.eigenvalues.iter().all(|z| z[0] < 0.0), "{eq:?}");
    let r = regime(10.0);
    assert_eq!(r.kind, RegimeKind::StableEquilibrium, "{r:?}");
    assert_eq!(r.impacts, 0);
}

#[test]
fn just_below_the_hopf_point_the_valve_oscillates_off_the_seat() {
    // At q = 8 the complex pair has crossed to the right half-plane (a Hopf bifurcation
    // between q = 8 and 9): the equilibrium repels and a small limit cycle about it, at a
    // lift of about 2.3, never reaches the seat.
    let eq = equilibrium(&at(8.0));
    assert!(
        eq.complex_real_part > 0.0 && eq.real_eigenvalue < 0.0,
        "{eq:?}"
    );
    let r = regime(8.0);
    assert_eq!(r.kind, RegimeKind::Oscillation, "{r:?}");
    assert_eq!(r.period, Some(1));
    assert_eq!(r.impacts, 0);
}

#[test]
fn at_the_thesis_point_the_orbit_is_complete_chatter_with_the_orbit_s_impacts() {
    // Spec §7: at q = 0.01 the steady state is the complete-chatter orbit from release to
    // release. Its impacts, counted by the orbit measurement, are those of one period here.
    let orbit = measure_orbit(&at(0.01), &SimOptions::default(), 100.0).unwrap();
    assert_eq!(orbit.kind, OrbitKind::CompleteChatter);
    let r = regime(0.01);
    assert_eq!(r.kind, RegimeKind::CompleteChatter, "{r:?}");
    assert_eq!(r.period, Some(1));
    assert_eq!(r.impacts, orbit.impacts);
    assert_eq!(r.distinct_points, 1);
}

#[test]
fn at_high_flow_the_valve_bounces_off_the_seat_without_complete_chatter() {
    // At q = 2 the equilibrium is unstable and the oscillation grows until the plug strikes the
    // seat; the pressure is then far above δ, the plug is pushed off the seat, and the chatter
    // breaks off after a single impact. A plain run shows impacts but no bypass or settle.
    let r = regime(2.0);
    assert_eq!(r.kind, RegimeKind::IncompleteChatter, "{r:?}");
    let p = r.period.unwrap();
    assert!(r.impacts >= p as u64, "{r:?}");
    let params = at(2.0);
    let start = State::<3>::from(params.release_state());
    let mut sim = Simulator::new(
        ReliefValve::new(params).unwrap(),
        0.0,
        start,
        SimOptions::default(),
    )
    .unwrap();
    sim.advance_to(200.0, &mut ()).unwrap();
    let counts = sim.counts();
    assert!(counts.impacts > 10, "{counts:?}");
    assert_eq!(counts.bypasses + counts.settles, 0, "{counts:?}");
}

#[test]
fn beyond_the_border_the_returns_have_no_period() {
    // Spec §7: above q_c ≈ 0.02006 a cascade of period doublings and chaotic windows follows;
    // at q = 0.022 the thesis's own section y3 = 9.7 shows no period either.
    let r = regime(0.022);
    assert_eq!(r.kind, RegimeKind::Impacting, "{r:?}");
    assert_eq!(r.period, None);
    assert!(r.distinct_points > 10, "{r:?}");
    let returns = ReturnOptions {
        transient: 300,
        samples: 64,
        ..Default::default()
    };
    let points = poincare(&at(0.022), &SimOptions::default(), THESIS_SECTION, &returns).unwrap();
    assert_eq!(
        summarize(&points, THESIS_SECTION, &returns, 1e-6).period,
        None
    );
}

#[test]
fn without_pump_flow_the_valve_never_opens_and_is_unresolved() {
    // q = 0: the pressure stays at δ and the plug never leaves the seat.
    let r = regime(0.0);
    assert_eq!(r.kind, RegimeKind::Unresolved, "{r:?}");
    assert!(r.error.unwrap().contains("no section crossing"));
}

#[test]
fn options_that_cannot_classify_are_refused() {
    let bad = [
        RegimeOptions {
            tol: f64::NAN,
            ..Default::default()
        },
        RegimeOptions {
            section: Some(f64::INFINITY),
            ..Default::default()
        },
        RegimeOptions {
            max_period: 0,
            ..Default::default()
        },
    ];
    for o in bad {
        assert!(o.validate().is_err(), "{o:?}");
        let r = classify(&at(0.01), &SimOptions::default(), &o);
        assert_eq!(r.kind, RegimeKind::Unresolved);
    }
}
