//! Bracketing scalar root finder: Anderson–Björck (modified regula falsi) with a bisection safeguard,
//! run until the bracket is as narrow as floating point allows (adjacent doubles) unless a
//! coarser `x_tol` is asked for.
//!
//! The two ends are kept apart by side: `before` always has the sign of f(a) (the side the
//! search started on), `after` the opposite sign or zero. An event locator takes `after` to
//! be sure the crossing has happened, or `before` to be sure it has not.

/// Options of [`find_root`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootOptions {
    /// Cap on evaluations of f.
    pub max_iter: u32,
    /// Stop when |after - before| <= x_tol; 0 means "until adjacent doubles".
    pub x_tol: f64,
}

impl Default for RootOptions {
    fn default() -> Self {
        // Bisection alone needs ~60 halvings from a unit-scale bracket to adjacent doubles;
        // the cap leaves room for wide brackets near 0.
        RootOptions {
            max_iter: 200,
            x_tol: 0.0,
        }
    }
}

/// A located sign change. If f was exactly zero somewhere, `before == after` there and both
/// f values are 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    /// Point on the starting side: f(before) has the sign of f(a).
    pub before: f64,
    pub f_before: f64,
    /// Point on the crossed side: f(after) has the sign of f(b) or is 0.
    pub after: f64,
    pub f_after: f64,
    /// Evaluations of f spent (the endpoint values are given, not evaluated).
    pub iterations: u32,
}

impl Root {
    /// Whether an exact zero of f was hit.
    pub fn is_exact(&self) -> bool {
        self.f_after == 0.0
    }

    fn exact(x: f64, iterations: u32) -> Root {
        Root {
            before: x,
            f_before: 0.0,
            after: x,
            f_after: 0.0,
            iterations,
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RootError {
    #[error("f({a:e}) = {fa:e} and f({b:e}) = {fb:e} do not bracket a root")]
    NotBracketed { a: f64, b: f64, fa: f64, fb: f64 },
    #[error("non-finite value: f({x:e}) = {fx:e}")]
    NonFinite { x: f64, fx: f64 },
    /// The cap was reached; `best` is the bracket found so far (still valid, just wider).
    #[error("no convergence in {} evaluations (bracket [{:e}, {:e}])", best.iterations, best.before, best.after)]
    MaxIterations { best: Root },
}

/// Find a root of `f` between `a` and `b` (either order) given `fa = f(a)`, `fb = f(b)` of
/// opposite signs, or one of them zero (then that endpoint is returned at once, `a` first).
pub fn find_root<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    opts: RootOptions,
) -> Result<Root, RootError> {
    if !a.is_finite() || fa.is_nan() {
        return Err(RootError::NonFinite { x: a, fx: fa });
    }
    if !b.is_finite() || fb.is_nan() {
        return Err(RootError::NonFinite { x: b, fx: fb });
    }
    if fa == 0.0 {
        return Ok(Root::exact(a, 0));
    }
    if fb == 0.0 {
        return Ok(Root::exact(b, 0));
    }
    if (fa > 0.0) == (fb > 0.0) {
        return Err(RootError::NotBracketed { a, b, fa, fb });
    }
    // x0: "before" side (sign of fa); x1: "after" side. g0, g1 are the (Anderson–Björck
    // scaled) values used for interpolation; f0, f1 the true ones for the report.
    let (mut x0, mut f0, mut g0) = (a, fa, fa);
    let (mut x1, mut f1, mut g1) = (b, fb, fb);
    // The side the last new point replaced: Some(true) for "after".
    let mut last_after: Option<bool> = None;
    // Safeguard: every 3 evaluations the bracket must have halved, or the next point bisects.
    let mut checked_width = (x1 - x0).abs();
    let mut since_check = 0u32;
    let mut it = 0u32;
    loop {
        let mid = 0.5 * x0 + 0.5 * x1;
        let report = Root {
            before: x0,
            f_before: f0,
            after: x1,
            f_after: f1,
            iterations: it,
        };
        // Converged: nothing representable strictly between, or narrow enough.
        let width = (x1 - x0).abs();
        if mid == x0 || mid == x1 || width <= opts.x_tol {
            return Ok(report);
        }
        if it >= opts.max_iter {
            return Err(RootError::MaxIterations { best: report });
        }
        let mut x = x1 - g1 * (x1 - x0) / (g1 - g0);
        let inside = if x0 < x1 {
            x > x0 && x < x1
        } else {
            x < x0 && x > x1
        };
        let slow = since_check >= 3 && width > 0.5 * checked_width;
        if since_check >= 3 {
            checked_width = width;
            since_check = 0;
        }
        if slow {
            x = mid;
        } else if !inside {
            // The interpolant rounds onto (or past) an end: that end is within round-off of
            // the root, so probe a few ulps inside the bracket from it rather than bisecting.
            let near = if (x - x0).abs() <= (x - x1).abs() {
                x0
            } else {
                x1
            };
            let nudge = (4.0 * f64::EPSILON * near.abs()).max(f64::MIN_POSITIVE);
            x = if (mid - near).abs() > nudge {
                near + nudge.copysign(mid - near)
            } else {
                mid
            };
        }
        let fx = f(x);
        it += 1;
        since_check += 1;
        if fx.is_nan() {
            return Err(RootError::NonFinite { x, fx });
        }
        if fx == 0.0 {
            return Ok(Root::exact(x, it));
        }
        let after = (fx > 0.0) != (f0 > 0.0);
        // Anderson–Björck: when the same end is replaced twice running, the end that stays
        // is weighted down by 1 − f_new/f_old (halved if that is not positive), which keeps
        // regula falsi from creeping up on the root from one side.
        let m = |f_new: f64, f_old: f64| {
            let m = 1.0 - f_new / f_old;
            if m > 0.0 { m } else { 0.5 }
        };
        if after {
            if last_after == Some(true) {
                g0 *= m(fx, f1);
            }
            (x1, f1, g1) = (x, fx, fx);
        } else {
            if last_after == Some(false) {
                g1 *= m(fx, f0);
            }
            (x0, f0, g0) = (x, fx, fx);
        }
        last_after = Some(after);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulp(x: f64) -> f64 {
        let x = x.abs();
        f64::from_bits(x.to_bits() + 1) - x
    }

    #[test]
    fn cubic_root_to_a_few_ulps() {
        let r = find_root(
            |x| x * x * x - 2.0,
            1.0,
            2.0,
            -1.0,
            6.0,
            RootOptions::default(),
        )
        .unwrap();
        let exact = 2f64.cbrt();
        assert!(r.before <= r.after);
        assert!(r.after - r.before <= ulp(exact), "bracket {r:?}");
        assert!(
            (r.after - exact).abs() <= 4.0 * ulp(exact),
            "{} vs {exact}",
            r.after
        );
        assert!(r.f_before < 0.0 || r.is_exact());
        assert!(r.f_after >= 0.0);
        assert!(r.iterations < 40, "{r:?}");
    }

    #[test]
    fn reversed_interval_and_decreasing_function() {
        // Root of 1 - x^2 at 1, searched from 3 down to 0.5: before stays on the x > 1 side.
        let f = |x: f64| 1.0 - x * x;
        let r = find_root(f, 3.0, 0.5, f(3.0), f(0.5), RootOptions::default()).unwrap();
        assert!(r.before >= 1.0 - 2.0 * f64::EPSILON && r.after <= 1.0 + 2.0 * f64::EPSILON);
        assert!(
            r.before >= r.after,
            "before stays on the side of a = 3: {r:?}"
        );
        assert!(r.f_before < 0.0 || r.is_exact());
        assert!(r.f_after >= 0.0);
        assert!((r.before - r.after).abs() <= 2.0 * f64::EPSILON);
    }

    #[test]
    fn endpoint_root() {
        let r = find_root(|x| x - 1.0, 0.0, 1.0, -1.0, 0.0, RootOptions::default()).unwrap();
        assert!(r.is_exact() && r.after == 1.0 && r.iterations == 0);
        let r = find_root(|x| x, 0.0, 1.0, 0.0, 1.0, RootOptions::default()).unwrap();
        assert!(r.is_exact() && r.before == 0.0);
    }

    #[test]
    fn refuses_non_bracket_and_nan() {
        let e = find_root(|x| x * x + 1.0, -1.0, 1.0, 2.0, 2.0, RootOptions::default());
        assert!(matches!(e, Err(RootError::NotBracketed { .. })));
        let e = find_root(|_| f64::NAN, 0.0, 1.0, -1.0, 1.0, RootOptions::default());
        assert!(matches!(e, Err(RootError::NonFinite { .. })));
    }

    #[test]
    fn iteration_cap_reports_a_valid_bracket() {
        let opts = RootOptions {
            max_iter: 3,
            x_tol: 0.0,
        };
        let e = find_root(|x| x.powi(9) - 0.5, 0.0, 1.0, -0.5, 0.5, opts);
        match e {
            Err(RootError::MaxIterations { best }) => {
                assert!(best.f_before < 0.0 && best.f_after > 0.0);
                assert_eq!(best.iterations, 3);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn stiff_one_sided_function_still_narrows() {
        // x^20 is very flat near 0: plain regula falsi stalls on one side.
        let f = |x: f64| x.powi(20) - 1e-3;
        let r = find_root(f, 0.0, 1.0, f(0.0), f(1.0), RootOptions::default()).unwrap();
        let exact = 1e-3f64.powf(1.0 / 20.0);
        assert!((r.after - exact).abs() < 1e-14, "{r:?}");
        assert!(r.after - r.before <= ulp(exact));
    }
}
