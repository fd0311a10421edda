//! Curves of special points in two parameters: the border orbit `q_c` and the first period
//! doubling `q_PD` against a second parameter (δ, r or κ). Each curve is followed by natural
//! continuation in the second parameter: at each value the point is located in `q` starting
//! from the previous value's point (the border by the bisection of `valve border` in a bracket
//! around the previous `q_c`; the period doubling by Newton on its defining system). A value where the point is not found is kept with its reason and skipped.
//!
//! When the second parameter is δ the section moves with it (`y3 = c + δ − δ₀`, the thesis's
//! 9.7 at δ₀ = 10): the pressure oscillates about δ, and a fixed section would be left behind.

use serde::Serialize;

use super::ContinuationError;
use nalgebra::{Matrix3, Vector2, Vector3};

use super::branch::{Settings, SpecialKind, continue_branch};
use super::floquet::period_doubling_test;
use super::section_map::MapSetup;
use super::section_map::MapValue;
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
/// At the first value it is located on the branch from the forward attractor at `q_from` to
/// `q_to`; from there the curve is followed by Newton on the defining system
/// `P(x) − x = 0, det(∂P/∂x + I) = 0` in `(x, q)` at each value, predicted by the secant
/// through the two previous points (the test function's gradient by differences of the exact
/// Jacobian). The values should be close: the doubling moves fast (dq/dr ≈ −1.5).
pub fn period_doubling_curve(
    setup: &MapSetup,
    second: Param,
    values: &[f64],
    q_from: f64,
    q_to: f64,
    newton_tolerance: f64,
) -> Vec<CurvePoint> {
    let mut found: Vec<(f64, Vector3<f64>)> = Vec::new();
    let mut out = Vec::with_capacity(values.len());
    for &v in values {
        let base = at_second(setup, second, v);
        let result = if found.is_empty() {
            first_period_doubling(&base, (q_from, q_to))
        } else {
            follow(setup, second, &mut found, v, newton_tolerance)
        };
        match result {
            Ok(point) => {
                if found.last().is_none_or(|f| f.0 != v) {
                    found.push((v, Vector3::new(point.lift, point.velocity, point.q)));
                }
                out.push(CurvePoint { second: v, ..point });
            }
            Err(e) => out.push(CurvePoint::failed(v, e.to_string())),
        }
    }
    out
}

/// From the last point of `found` to the value `v`: Newton from the secant prediction, the
/// step in the second parameter halved (up to 16 times) while Newton fails or lands far from
/// the prediction; the points on the way are appended to `found`.
fn follow(
    setup: &MapSetup,
    second: Param,
    found: &mut Vec<(f64, Vector3<f64>)>,
    v: f64,
    tolerance: f64,
) -> Result<CurvePoint, ContinuationError> {
    let mut target = v;
    let mut halvings = 0;
    loop {
        let n = found.len();
        let (v1, u1) = found[n - 1];
        let guess = if n >= 2 {
            let (v0, u0) = found[n - 2];
            u1 + (u1 - u0) * ((target - v1) / (v1 - v0))
        } else {
            u1
        };
        let solved = period_doubling_newton(&at_second(setup, second, target), guess, tolerance)
            .and_then(|point| {
                // Newton may converge to another doubling of the cascade (measured: from steps
                // of 5e-5 in r the slope dq/dr jumped between −10 and +20 where it is −1.48):
                // the point must lie near the prediction.
                let u = Vector3::new(point.lift, point.velocity, point.q);
                let allowed = (0.2 * (guess - u1).amax()).max(1e-6);
                if (u - guess).amax() <= allowed {
                    Ok(point)
                } else {
                    Err(ContinuationError::Invalid(format!(
                        "the period doubling at {} = {target} is {:e} from its prediction \
                         (another doubling of the cascade?)",
                        second.name(),
                        (u - guess).amax()
                    )))
                }
            });
        match solved {
            Ok(point) => {
                found.push((target, Vector3::new(point.lift, point.velocity, point.q)));
                if target == v {
                    return Ok(point);
                }
                target = v;
            }
            Err(e) => {
                halvings += 1;
                if halvings > 16 {
                    return Err(e);
                }
                target = 0.5 * (v1 + target);
            }
        }
    }
}

/// `|det(A + I)|` at a located period doubling: the multiplier within about 1e-7 of −1.
const PSI_TOLERANCE: f64 = 1e-7;
const ITERATIONS: usize = 40;

/// Newton on `(P(x; q) − x, det(∂P/∂x + I)) = 0` in `u = (x1, x2, q)` from `guess`.
fn period_doubling_newton(
    base: &MapSetup,
    guess: Vector3<f64>,
    tolerance: f64,
) -> Result<CurvePoint, ContinuationError> {
    let at = |u: &Vector3<f64>| -> Result<(Vector2<f64>, f64, MapValue), ContinuationError> {
        let s = MapSetup {
            param: Param::Q,
            params: Param::Q.set(&base.params, u[2]),
            ..*base
        };
        let m = s.eval(&Vector2::new(u[0], u[1]))?;
        Ok((
            m.point - Vector2::new(u[0], u[1]),
            period_doubling_test(&m.jac_x),
            m,
        ))
    };
    let mut u = guess;
    let mut residual = f64::INFINITY;
    for _ in 0..ITERATIONS {
        let (f, psi, m) = at(&u)?;
        residual = f.amax().max(psi.abs());
        if f.amax() < tolerance && psi.abs() < PSI_TOLERANCE {
            return Ok(CurvePoint {
                second: f64::NAN,
                q: u[2],
                width: 0.0,
                lift: u[0],
                velocity: u[1],
                error: String::new(),
            });
        }
        // The test function's gradient by forward differences of the exact Jacobian. The test
        // function is very curved here (the orbit's slowest impacts are near grazing), so the
        // iteration converges only linearly (measured rate 0.4; central differences with
        // steps of 1e-8 diverged).
        let steps = [1e-9, 1e-9, 1e-10];
        let mut grad = Vector3::zeros();
        for k in 0..3 {
            let mut du = Vector3::zeros();
            du[k] = steps[k];
            grad[k] = (at(&(u + du))?.1 - psi) / steps[k];
        }
        let a = m.jac_x;
        let j = Matrix3::new(
            a[(0, 0)] - 1.0,
            a[(0, 1)],
            m.jac_p[0],
            a[(1, 0)],
            a[(1, 1)] - 1.0,
            m.jac_p[1],
            grad[0],
            grad[1],
            grad[2],
        );
        let du =
            j.lu()
                .solve(&Vector3::new(f[0], f[1], psi))
                .ok_or(ContinuationError::Singular {
                    value: u[2],
                    x: [u[0], u[1]],
                })?;
        u -= du;
    }
    Err(ContinuationError::NewtonFailed {
        value: u[2],
        x: [u[0], u[1]],
        iterations: ITERATIONS,
        residual,
    })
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
