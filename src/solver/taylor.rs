//! The Taylor-series method: one step is the Taylor polynomial of the solution at the step's
//! start, its coefficients from the system's own recurrences ([`super::OdeSystem::series`]);
//! the order and the step size come from the tolerance and the last two coefficients
//! (Jorba & Zou, "A software package for the numerical integration of ODEs by means of
//! high-order Taylor methods", Exp. Math. 14, 2005, §3.2). The dense output is the polynomial
//! itself, exact to the step's accuracy over the whole step, so events are located on it by
//! root isolation ([`super::poly`]).

use super::series::{self, MAX_TERMS};
use super::{
    H_MAX, Integrator, OdeSystem, SolverError, State, Tolerances, all_finite, min_step, ratio,
};

/// The Taylor coefficients of one step: `y(t0 + τ) ≈ Σ_{k=0..=order} c[k]·τ^k`.
pub(super) type Coefficients<const N: usize> = [State<N>; MAX_TERMS];

/// Jorba–Zou's order for the tolerance `ε`: `⌈−½·ln ε + 1⌉`, with `ε` the absolute tolerance
/// where it dominates at the current state (`rtol·‖y‖∞ ≤ atol`) and the relative one elsewhere.
pub(super) fn order<const N: usize>(tol: &Tolerances, y: &State<N>) -> usize {
    let size = y.amax();
    let eps = if tol.rtol * size <= tol.atol {
        tol.atol
    } else {
        tol.rtol
    };
    // Below the double precision's own accuracy a higher order buys nothing.
    let eps = eps.max(f64::EPSILON);
    let p = (-0.5 * eps.ln() + 1.0).ceil();
    (p as usize).clamp(2, MAX_TERMS - 1)
}

/// The error scale `atol·w_i + rtol·|y_i|` of each component at the step's start.
fn error_scale<const N: usize>(c: &Coefficients<N>, tol: &Tolerances, w: &State<N>) -> State<N> {
    State::<N>::from_fn(|i, _| tol.atol * w[i] + tol.rtol * c[0][i].abs())
}

/// Whether the term `c[k]·h^k` (given `hk = h^k`) is within the error scale of every
/// component (`|c[k]_i|·h^k ≤ scale_i`, false for NaN).
#[inline]
fn term_within<const N: usize>(c: &Coefficients<N>, k: usize, hk: f64, scale: &State<N>) -> bool {
    (0..N).all(|i| c[k][i].abs() * hk <= scale[i])
}

/// Jorba–Zou's step size: the largest `h` with `|c[p−1]|·h^(p−1)` and `|c[p]|·h^p` both within
/// the error scale `atol·w_i + rtol·|y_i|` of every component (their first control, taken per
/// component). Infinite when both coefficients vanish (a polynomial solution).
pub(super) fn step_size<const N: usize>(c: &Coefficients<N>, p: usize, scale: &State<N>) -> f64 {
    let mut r_last = 0.0f64;
    let mut r_prev = 0.0f64;
    for i in 0..N {
        r_last = r_last.max(ratio(c[p][i].abs(), scale[i]));
        r_prev = r_prev.max(ratio(c[p - 1][i].abs(), scale[i]));
    }
    // min(r_last^(−1/p), r_prev^(−1/(p−1))) with two logarithms and one exponential, cheaper
    // than two powers (r = 0 gives an infinite step, r = ∞ a zero one, as the powers would).
    let log_last = -r_last.ln() / p as f64;
    let log_prev = -r_prev.ln() / (p - 1) as f64;
    log_last.min(log_prev).exp()
}

/// Whether the last two terms of the order-`p` polynomial at the step `cap` are within the
/// error scale (then Jorba–Zou's step at that order is at least `cap`).
fn cap_within<const N: usize>(c: &Coefficients<N>, p: usize, scale: &State<N>, cap: f64) -> bool {
    let h_prev = cap.powi(p as i32 - 1);
    term_within(c, p - 1, h_prev, scale) && term_within(c, p, h_prev * cap, scale)
}

/// The lowest order `q ≤ p` whose last two terms at the step `h` are within the error scale, as
/// in [`step_size`]: a step cut short of Jorba–Zou's (by a caller that knows an event is near)
/// needs fewer terms, and the dense output, the root isolation and the next such step are
/// cheaper for it.
pub(super) fn sufficient_order<const N: usize>(
    c: &Coefficients<N>,
    p: usize,
    h: f64,
    scale: &State<N>,
) -> usize {
    let mut h_prev = h;
    let mut prev_within = term_within(c, 1, h_prev, scale);
    for q in 2..p {
        let h_q = h_prev * h;
        let within = term_within(c, q, h_q, scale);
        if prev_within && within {
            return q;
        }
        (h_prev, prev_within) = (h_q, within);
    }
    p
}

/// Component `i` of the polynomial at `τ`: that component of [`value`], by the same
/// operations.
#[inline]
pub(super) fn component<const N: usize>(c: &Coefficients<N>, p: usize, i: usize, tau: f64) -> f64 {
    series::horner_even_odd_by(&c[..=p], 0.0, |ck| ck[i], tau)
}

/// The polynomial at `τ`, every component by even and odd parts as
/// [`series::horner_even_odd`] evaluates it: two chains of half the length.
pub(super) fn value<const N: usize>(c: &Coefficients<N>, p: usize, tau: f64) -> State<N> {
    series::horner_even_odd_vector(&c[..=p], tau)
}

impl<const N: usize> Integrator<N> {
    /// The coefficients of the last accepted step (the active one of the two buffers).
    pub(super) fn coefficients(&self) -> &Coefficients<N> {
        &self.series[self.active]
    }

    /// [`order`] at the current state, from the two orders the tolerances give (relative and
    /// absolute), computed once per tolerances.
    fn jorba_zou_order(&mut self) -> usize {
        let tol = self.tol;
        let orders = match self.orders {
            Some((of, orders)) if of == tol => orders,
            _ => {
                let relative = order(&tol, &State::<N>::repeat(f64::INFINITY));
                let absolute = order(&tol, &State::<N>::zeros());
                self.orders = Some((tol, [relative, absolute]));
                [relative, absolute]
            }
        };
        if tol.rtol * self.y.amax() <= tol.atol {
            orders[1]
        } else {
            orders[0]
        }
    }

    /// One Taylor step from `(t, y)`: of length `fixed` if given, else Jorba–Zou's step, capped
    /// by a [`Integrator::limit_next_step`] and clipped to land on `t_max` as the Runge–Kutta
    /// steps are. There is no error estimate to fail, so no step is rejected; on error the
    /// last step stays as it was.
    pub(super) fn taylor_step<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        fixed: Option<f64>,
        t_max: f64,
    ) -> Result<(), SolverError> {
        if !self.t.is_finite() || !all_finite(&self.y) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        // Jorba–Zou's order, or, for a step the caller caps (a short flight), the order the last
        // such step needed: the flights of a chatter sequence shrink, so it usually suffices
        // and the series costs O(p²) of a small p. If the cap's last two terms at that order
        // are not within the error scale, the series is expanded again at Jorba–Zou's order.
        let cap = if fixed.is_none() {
            self.h_next.take()
        } else {
            None
        };
        let p_full = self.jorba_zou_order();
        let mut p = match cap {
            Some(_) if self.order >= 2 => p_full.min(self.order),
            _ => p_full,
        };
        // Into the spare buffer: on error the last step's polynomial stays as it was.
        let spare = 1 - self.active;
        let (scale, cap_holds) = loop {
            let c = &mut self.series[spare];
            c[0] = self.y;
            if !sys.series(self.t, &mut c[..=p]) {
                return Err(SolverError::NoSeries);
            }
            self.stats.evaluations += 1;
            let c = &self.series[spare];
            // One sum of magnitudes is finite exactly when every coefficient is (short of
            // an overflow of the sum, which is no usable step either).
            let magnitude: f64 = c[..=p].iter().map(|ck| ck.abs().sum()).sum();
            if !magnitude.is_finite() {
                return Err(SolverError::NonFinite { t: self.t });
            }
            let scale = error_scale(c, &self.tol, &self.w);
            let holds = cap.is_some_and(|h| cap_within(c, p, &scale, h.min(H_MAX)));
            if cap.is_some() && !holds && p < p_full {
                p = p_full;
                continue;
            }
            break (scale, holds);
        };
        let c = &self.series[spare];
        let (h, t_new) = match fixed {
            Some(h) => (h, self.t + h),
            None => {
                let h = match cap {
                    Some(cap) if cap_holds => cap.min(H_MAX),
                    Some(cap) => step_size(c, p, &scale).min(cap.min(H_MAX)),
                    None => step_size(c, p, &scale).min(H_MAX),
                };
                if h.is_nan() || h < min_step(self.t) {
                    return Err(SolverError::StepSizeUnderflow { t: self.t, h });
                }
                // As the Runge–Kutta steps: land on t_max exactly, stretching by up to 1%.
                if 1.01 * h >= t_max - self.t {
                    (t_max - self.t, t_max)
                } else {
                    (h, self.t + h)
                }
            }
        };
        if t_new.is_nan() || t_new <= self.t {
            return Err(SolverError::InvalidTarget {
                t: self.t,
                t_max: t_new,
            });
        }
        let p = if cap.is_some() {
            sufficient_order(c, p, h, &scale)
        } else {
            p
        };
        let y_new = value(c, p, h);
        if !t_new.is_finite() || !all_finite(&y_new) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        self.t_prev = self.t;
        self.y_prev = self.y;
        self.dy_prev = c[1];
        self.t = t_new;
        self.y = y_new;
        self.dy = State::<N>::repeat(f64::NAN);
        self.dy_valid = false;
        self.y_end = y_new;
        self.h_step = h;
        self.active = spare;
        self.order = p;
        self.dense_ready = true;
        self.stats.steps += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::series::horner;

    #[test]
    fn order_follows_the_tolerance() {
        let tol = |rtol, atol| Tolerances { rtol, atol };
        let y = State::<2>::new(10.0, 0.0);
        // ε = 1e-10 (relative, since 1e-10·10 > 1e-12): ⌈11.51 + 1⌉ = 13.
        assert_eq!(order(&tol(1e-10, 1e-12), &y), 13);
        assert_eq!(order(&tol(1e-6, 1e-12), &y), 8);
        // Near zero the absolute tolerance decides.
        assert_eq!(order(&tol(1e-6, 1e-12), &State::<2>::zeros()), 15);
        let c = [State::<2>::new(1.0, 2.0); MAX_TERMS];
        assert_eq!(horner(&[1.0, 1.0], 2.0), 3.0);
        assert_eq!(component(&c, 2, 1, 1.0), 6.0);
        assert_eq!(value(&c, 2, 1.0), State::<2>::new(3.0, 6.0));
        // 1 + 2τ + 3τ² at τ = 2: 17.
        let mut c = [State::<1>::zeros(); MAX_TERMS];
        (c[0][0], c[1][0], c[2][0]) = (1.0, 2.0, 3.0);
        assert_eq!(value(&c, 2, 2.0), State::<1>::new(17.0));
    }
}
