//! The family of complete-chatter orbits and its border orbit (issue 4, thesis ch. 3).

use relief_valve::analysis::border::{find_border, sticks};
use relief_valve::analysis::family::{family, first_return, linspace};
use relief_valve::analysis::poincare::THESIS_SECTION;
use relief_valve::model::ValveParams;
use relief_valve::sim::SimOptions;

fn default_family() -> Vec<relief_valve::analysis::family::FirstReturn> {
    // The default grid: q from 0.014 to 0.0205, 30 values.
    let qs = linspace(0.014, 0.0205, 30);
    family(
        &ValveParams::default(),
        &SimOptions::default(),
        &qs,
        THESIS_SECTION,
        100.0,
    )
    .into_iter()
    .map(Result::unwrap)
    .collect()
}

#[test]
fn stick_time_decreases_monotonically_and_the_period_is_smooth() {
    let fam = default_family();
    let complete: Vec<_> = fam.iter().filter(|r| r.complete_chatter).collect();
    // The thesis: about 0.1 at q = 0.014, falling to 0 at q_c inside the grid.
    assert!(complete.len() >= 20, "{} complete orbits", complete.len());
    assert!(
        (0.08..0.13).contains(&complete[0].stick_time),
        "{:?}",
        complete[0]
    );
    assert!(
        !fam.last().unwrap().complete_chatter,
        "the grid should pass q_c"
    );
    // Complete chatter is a prefix of the grid: once lost, it does not come back.
    let first_lost = fam.iter().position(|r| !r.complete_chatter).unwrap();
    assert!(fam[first_lost..].iter().all(|r| !r.complete_chatter));
    for w in complete.windows(2) {
        assert!(
            w[1].stick_time < w[0].stick_time,
            "stick time rises from q = {} to q = {}",
            w[0].q,
            w[1].q
        );
        assert!(w[1].stick_time > 0.0);
    }
    // Smooth period: second differences small against first differences' scale, and no jump
    // larger than a few times the typical step.
    let periods: Vec<f64> = complete.iter().map(|r| r.period).collect();
    let steps: Vec<f64> = periods.windows(2).map(|w| w[1] - w[0]).collect();
    let typical = steps.iter().map(|s| s.abs()).sum::<f64>() / steps.len() as f64;
    for s in &steps {
        assert!(
            s.abs() <= 3.0 * typical,
            "period step {s} against typical {typical}"
        );
    }
    for w in steps.windows(2) {
        assert!((w[1] - w[0]).abs() <= typical, "period curvature {:?}", w);
    }
    // The thesis's period is about 3.56 along the family.
    assert!(
        periods.iter().all(|p| (p - 3.55).abs() < 0.1),
        "{periods:?}"
    );
}

#[test]
fn border_bracket_is_consistent_and_shrinks_to_the_tolerance() {
    let base = ValveParams::default();
    let options = SimOptions::default();
    for tol in [1e-6, 1e-10] {
        let b = find_border(&base, &options, THESIS_SECTION, 0.014, 0.0205, tol).unwrap();
        assert!(b.q_hi - b.q_lo <= tol, "width {} > {tol}", b.q_hi - b.q_lo);
        assert!(b.q_lo < b.q_c && b.q_c < b.q_hi);
        assert!(b.lo.complete_chatter && b.lo.stick_time > 0.0, "{:?}", b.lo);
        assert!(!sticks(&b.hi), "{:?}", b.hi);
        // Re-measure the ends independently of the bisection's bookkeeping.
        let at = |q| first_return(&ValveParams { q, ..base }, &options, THESIS_SECTION, 100.0);
        assert!(sticks(&at(b.q_lo).unwrap()));
        assert!(!sticks(&at(b.q_hi).unwrap()));
        // Between the grid values of the family where stick time is last positive / first zero.
        assert!(b.q_c > 0.0195 && b.q_c < 0.0205, "q_c = {}", b.q_c);
        // The stick time vanishes at the border.
        assert!(b.lo.stick_time < 1e-2, "{:?}", b.lo);
    }
}

#[test]
fn border_refuses_a_bracket_that_does_not_straddle() {
    let base = ValveParams::default();
    let options = SimOptions::default();
    assert!(find_border(&base, &options, THESIS_SECTION, 0.014, 0.016, 1e-8).is_err());
    assert!(find_border(&base, &options, THESIS_SECTION, 0.0203, 0.0205, 1e-8).is_err());
    assert!(find_border(&base, &options, THESIS_SECTION, 0.02, 0.014, 1e-8).is_err());
}
