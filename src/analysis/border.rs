//! The border orbit (thesis ch. 3): the pump flow `q_c` at which the stick time of the
//! complete-chatter family goes to zero. Below it the orbit from release ends in complete chatter
//! with a positive stick time; above it the first oscillation does not complete its chatter.
//! Located by bisection on that predicate, which needs nothing of the stick time's shape near
//! `q_c` (it vanishes like a square root there, so a secant would gain little).

use serde::Serialize;

use super::family::{FirstReturn, first_return};
use super::poincare::AnalysisError;
use crate::model::ValveParams;
use crate::sim::SimOptions;

/// The located border orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Border {
    /// The middle of the final bracket.
    pub q_c: f64,
    pub q_lo: f64,
    pub q_hi: f64,
    pub iterations: u32,
    pub tolerance: f64,
    /// The orbit at the low end (complete chatter, positive stick time).
    pub lo: FirstReturn,
    /// The oscillation at the high end (no complete chatter).
    pub hi: FirstReturn,
}

/// Whether the orbit from release is a complete-chatter orbit with a positive stick time.
pub fn sticks(r: &FirstReturn) -> bool {
    r.complete_chatter && r.stick_time > 0.0
}

/// Bisects `[q_lo, q_hi]` until it is no wider than `tol`. The ends must straddle the border:
/// complete chatter with a positive stick time at `q_lo`, none at `q_hi`.
pub fn find_border(
    base: &ValveParams,
    options: &SimOptions,
    section: f64,
    q_lo: f64,
    q_hi: f64,
    tol: f64,
) -> Result<Border, AnalysisError> {
    if !(q_lo.is_finite() && q_hi.is_finite() && q_lo < q_hi) {
        return Err(AnalysisError::Invalid(format!(
            "the bracket [{q_lo}, {q_hi}] must be finite with q_lo < q_hi"
        )));
    }
    if !(tol.is_finite() && tol > 0.0) {
        return Err(AnalysisError::Invalid(format!(
            "tolerance {tol} must be positive and finite"
        )));
    }
    const MAX_TIME: f64 = 100.0;
    let at = |q: f64| first_return(&ValveParams { q, ..*base }, options, section, MAX_TIME);
    let (mut lo, mut hi) = (at(q_lo)?, at(q_hi)?);
    if !sticks(&lo) {
        return Err(AnalysisError::Invalid(format!(
            "no complete chatter with positive stick time at q_lo = {q_lo}: lower it"
        )));
    }
    if sticks(&hi) {
        return Err(AnalysisError::Invalid(format!(
            "complete chatter with positive stick time at q_hi = {q_hi}: raise it"
        )));
    }
    let (mut a, mut b) = (q_lo, q_hi);
    let mut iterations = 0;
    while b - a > tol {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break; // adjacent doubles
        }
        let r = at(m)?;
        if sticks(&r) {
            (a, lo) = (m, r);
        } else {
            (b, hi) = (m, r);
        }
        iterations += 1;
    }
    Ok(Border {
        q_c: 0.5 * (a + b),
        q_lo: a,
        q_hi: b,
        iterations,
        tolerance: tol,
        lo,
        hi,
    })
}
