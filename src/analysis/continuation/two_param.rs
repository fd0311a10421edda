//! Curves of special points in two parameters: the border orbit `q_c` and the first period
//! doubling `q_PD` against a second parameter (δ, r or κ). Each curve is followed by natural
//! continuation in the second parameter: at each value the point is located in `q` starting
//! from the previous value's point (the border by the bisection of `valve border` in a bracket
//! around the previous `q_c`; the period doubling on a short branch through the previous
//! `q_PD`). A value where the point is not found is kept with its reason and skipped.
//!
//! When the second parameter is δ the section moves with it (`y3 = c + δ − δ₀`, the thesis's
//! 9.7 at δ₀ = 10): the pressure oscillates about δ, and a fixed section would be left behind.

use serde::Serialize;

use super::ContinuationError;
use super::branch::{Settings, SpecialKind, continue_branch};
use super::section_map::MapSetup;
use super::shooting::{attractor, fixed_point};
use crate::analysis::bifurcation::Param;
use crate::analysis::border::{find_border, sticks};
use crate::analysis::family::first_return;
use crate::model::ValveParams;

/// One point of a two-parameter curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvePoint {
    /// The second parameter.
    pub second: f64,
    /// `q` at the special point (NaN where it was not found).
    pub q: f64,
    /// The width of the final bracket in `q`.
    pub width: f64,
    /// The section point of the orbit there.
    pub lift: f64,
    pub velocity: f64,
    /// Why the point was not found (empty if it was).
    pub error: String,
}

impl CurvePoint {
    fn failed(second: f64, error: String) -> Self {
        Self {
            second,
            q: f64::NAN,
            width: f64::NAN,
            lift: f64::NAN,
            velocity: f64::NAN,
            error,
        }
    }
}

/// The setup at the value `v` of the second parameter, the section moved with δ.
fn at_second(setup: &MapSetup, second: Param, v: f64) -> MapSetup {
    let section = match second {
        Param::Delta => setup.section + v - setup.params.delta,
        _ => setup.section,
    };
    MapSetup {
        params: second.set(&setup.params, v),
        section,
        returns: 1,
        ..*setup
    }
}

/// `q_c` against `second` over `values`, starting in the bracket `[q_lo, q_hi]` and then in a
/// bracket of `2·window` around the previous `q_c` (widened until it straddles the border).
pub fn border_curve(
    setup: &MapSetup,
    second: Param,
    values: &[f64],
    q_lo: f64,
    q_hi: f64,
    tolerance: f64,
) -> Vec<CurvePoint> {
    let mut bracket = (q_lo, q_hi);
    let mut out = Vec::with_capacity(values.len());
    for &v in values {
        let at = at_second(setup, second, v);
        match straddle(&at, bracket).and_then(|(lo, hi)| {
            find_border(&at.params, &at.sim, at.section, lo, hi, tolerance)
                .map_err(|e| e.to_string())
        }) {
            Ok(b) => {
                out.push(CurvePoint {
                    second: v,
                    q: b.q_c,
                    width: b.q_hi - b.q_lo,
                    lift: b.lo.section_lift,
                    velocity: b.lo.section_velocity,
                    error: String::new(),
                });
                let w = (1e-3 * b.q_c).max(1e3 * tolerance);
                bracket = (b.q_c - w, b.q_c + w);
            }
            Err(e) => out.push(CurvePoint::failed(v, e)),
        }
    }
    out
}

/// Widens `(lo, hi)` until the orbit from release sticks at `lo` and does not at `hi`: a failing
/// end moves out by a step that starts at the bracket's width and doubles (`lo` at most halfway
/// to 0).
fn straddle(at: &MapSetup, (mut lo, mut hi): (f64, f64)) -> Result<(f64, f64), String> {
    const MAX_TIME: f64 = 100.0;
    let sticks_at = |q: f64| {
        let params = ValveParams { q, ..at.params };
        first_return(&params, &at.sim, at.section, MAX_TIME)
            .map(|r| sticks(&r))
            .map_err(|e| format!("at q = {q}: {e}"))
    };
    let mut step = hi - lo;
    for _ in 0..40 {
        if sticks_at(lo)? {
            break;
        }
        lo = (lo - step).max(0.5 * lo);
        step *= 2.0;
    }
    let mut step = hi - lo;
    for _ in 0..40 {
        if !sticks_at(hi)? {
            return Ok((lo, hi));
        }
        hi += step;
        step *= 2.0;
    }
    Err(format!("no bracket of the border found up to q = {hi}"))
}

/// `q_PD` (the first smooth period doubling of the period-one branch in `q`) against `second`.
/// The period doubling sits just above the border (4.5e-5 in q at the defaults) while both move
/// fast with r (dq_c/dr ≈ −1.5), so it is tracked by its offset from the border: at each value
/// `q_c` is located first, and the branch runs from the forward attractor at
/// `q_c + offset − window` to `q_c + offset + window`, `offset` being the previous value's (at
/// the first value, the branch runs over `[q_from, q_to]`).
pub fn period_doubling_curve(
    setup: &MapSetup,
    second: Param,
    values: &[f64],
    q_from: f64,
    q_to: f64,
    window: f64,
) -> Vec<CurvePoint> {
    let borders = border_curve(setup, second, values, 0.5 * q_from, q_from, 1e-10);
    let mut offset: Option<f64> = None;
    let mut out = Vec::with_capacity(values.len());
    for (&v, border) in values.iter().zip(&borders) {
        let base = at_second(setup, second, v);
        let interval = match offset {
            Some(o) if border.q.is_finite() => (border.q + o - window, border.q + o + window),
            Some(_) => {
                out.push(CurvePoint::failed(
                    v,
                    format!("no border: {}", border.error),
                ));
                continue;
            }
            None => (q_from, q_to),
        };
        let result = first_period_doubling(&base, interval).map(|p| CurvePoint { second: v, ..p });
        match result {
            Ok(point) => {
                if border.q.is_finite() {
                    offset = Some(point.q - border.q);
                }
                out.push(point);
            }
            Err(e) => out.push(CurvePoint::failed(v, e.to_string())),
        }
    }
    out
}

fn first_period_doubling(
    base: &MapSetup,
    (from, to): (f64, f64),
) -> Result<CurvePoint, ContinuationError> {
    let setup = MapSetup {
        param: Param::Q,
        params: Param::Q.set(&base.params, from),
        ..*base
    };
    let x0 = attractor(&setup, 300, 16, 1e-7, 1)?.0;
    let settings = Settings::for_interval(from, to);
    let start = fixed_point(&setup, x0, &settings.newton)?;
    let branch = continue_branch(&setup, &start, &settings, None)?;
    let pd = branch
        .special
        .iter()
        .find(|s| s.kind == SpecialKind::PeriodDoubling && s.smooth && s.located)
        .ok_or_else(|| {
            ContinuationError::Invalid(format!(
                "no period doubling on the branch from q = {from} to {to} (stopped: {:?})",
                branch.stop
            ))
        })?;
    Ok(CurvePoint {
        second: f64::NAN,
        q: pd.value,
        width: (pd.bracket[1] - pd.bracket[0]).abs(),
        lift: pd.point.lift,
        velocity: pd.point.velocity,
        error: String::new(),
    })
}
