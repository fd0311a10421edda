//! One-step integrators with dense output.
//!
//! Two explicit Runge–Kutta methods of Hairer & Wanner ("Solving ODEs I", codes `dopri5.f` and
//! `dop853.f`) and a Taylor-series method:
//! - [`Method::Dopri5`]: Dormand–Prince 5(4), FSAL, 4th-order continuous extension (free);
//! - [`Method::Dop853`]: Dormand–Prince 8(5,3), 7th-order dense output (3 extra evaluations,
//!   computed only when [`Integrator::prepare_dense`] is called);
//! - [`Method::Taylor`]: Taylor series of variable order and step (Jorba–Zou), for a system that
//!   supplies its coefficient recurrences ([`OdeSystem::series`]); its dense output is the
//!   polynomial ([`Integrator::polynomial`]), on which [`poly::first_fall`] isolates roots.
//!
//! The module knows nothing about valves. The caller drives it one accepted step at a time
//! ([`Integrator::step`]), locates events on the dense output (with [`root::find_root`]),
//! cuts the step ([`Integrator::truncate`]) and restarts after a jump ([`Integrator::restart`]).

mod dop853;
mod dopri5;
pub mod poly;
pub mod root;
pub mod series;
mod snapshot;
mod taylor;

use std::fmt;
use std::str::FromStr;

/// State vector of a system with `N` components.
pub type State<const N: usize> = nalgebra::SVector<f64, N>;

/// A first-order ODE system.
pub trait OdeSystem<const N: usize> {
    /// y' = f(t, y)
    fn rhs(&self, t: f64, y: &State<N>) -> State<N>;

    /// The Taylor coefficients of the solution through `(t, c[0])`: fills `c[1..]` (at most
    /// [`series::MAX_TERMS`] entries), using the recurrences of [`series`]. Returns false if the
    /// system does not supply them (the default); [`Method::Taylor`] needs them.
    fn series(&self, _t: f64, _c: &mut [State<N>]) -> bool {
        false
    }
}

/// Which integration method to use.
///
/// The default is the method measured fastest at the default tolerance on the valve
/// (`valve bench`: t ∈ [0, 100], q = 0.01, rtol 1e-10): the Taylor method. A caller whose
/// system lacks the series recurrences gets [`SolverError::NoSeries`] from it; the hybrid
/// simulator then runs DOP853, the fastest of the Runge–Kutta methods, instead.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Method {
    /// Dormand–Prince 5(4) with 4th-order dense output.
    Dopri5,
    /// Dormand–Prince 8(5,3) with 7th-order dense output.
    Dop853,
    /// Taylor series of variable order and step size; needs [`OdeSystem::series`].
    #[default]
    Taylor,
}

impl Method {
    /// Every method, in the order `valve bench` reports them.
    pub const ALL: [Method; 3] = [Method::Dopri5, Method::Dop853, Method::Taylor];
}

impl Method {
    /// The name used by [`FromStr`] and [`fmt::Display`].
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::Taylor => "taylor",
        }
    }

    /// Order of the propagated solution (used by the step-size control and `hinit`); for the
    /// Taylor method, which chooses its order per step, 0.
    pub fn order(self) -> u32 {
        match self {
            Method::Dopri5 => 5,
            Method::Dop853 => 8,
            Method::Taylor => 0,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = SolverError;
    /// Accepts "dopri5", "dop853" and "taylor" (ASCII case-insensitive, surrounding blanks
    /// ignored).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        Method::ALL
            .into_iter()
            .find(|m| s.eq_ignore_ascii_case(m.name()))
            .ok_or_else(|| SolverError::UnknownMethod(s.to_string()))
    }
}

/// Error tolerances: component i is accepted when its local error is below
/// `atol * w_i + rtol * max(|y_i|, |y_new_i|)` in the RMS sense (`w` = atol weights).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
}

impl Tolerances {
    /// The defaults, rtol 1e-10 and atol 1e-12.
    pub const DEFAULT: Tolerances = Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
    };
}

impl Default for Tolerances {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Tolerances {
    /// Smallest accepted `rtol`: below ~10 ulp the error estimate is round-off noise and the
    /// controller would shrink the step until it underflows.
    pub const RTOL_MIN: f64 = 10.0 * f64::EPSILON;
    /// Largest accepted `rtol` (exclusive): at 1 the "error" is as large as the solution.
    pub const RTOL_MAX: f64 = 1.0;

    /// The test of [`Tolerances::validate`] alone, cheap enough for every step.
    #[inline]
    fn is_valid(&self) -> bool {
        (Self::RTOL_MIN..Self::RTOL_MAX).contains(&self.rtol)
            && self.atol.is_finite()
            && self.atol >= 0.0
    }

    /// Accepts `rtol` finite in `[RTOL_MIN, 1)` and `atol` finite and `>= 0`.
    /// (`atol == 0` is pure relative control; it fails only if a component is exactly 0
    /// with a non-zero error, which then shows as step-size underflow.)
    pub fn validate(&self) -> Result<(), SolverError> {
        if self.is_valid() {
            return Ok(());
        }
        let Tolerances { rtol, atol } = *self;
        if !rtol.is_finite() || !(Self::RTOL_MIN..Self::RTOL_MAX).contains(&rtol) {
            return Err(SolverError::InvalidTolerances(format!(
                "rtol = {rtol:e} must be finite and in [{:e}, 1)",
                Self::RTOL_MIN
            )));
        }
        if !atol.is_finite() || atol < 0.0 {
            return Err(SolverError::InvalidTolerances(format!(
                "atol = {atol:e} must be finite and >= 0"
            )));
        }
        Ok(())
    }
}

/// Work counters since [`Integrator::new`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts.
    pub rejected: u64,
    /// Evaluations of `OdeSystem::rhs`.
    pub evaluations: u64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    #[error("step size underflow at t = {t:e} (h = {h:e})")]
    StepSizeUnderflow { t: f64, h: f64 },
    #[error("non-finite state or derivative in a step from t = {t:e}")]
    NonFinite { t: f64 },
    #[error("invalid tolerances: {0}")]
    InvalidTolerances(String),
    /// `step` was called before `restart`.
    #[error("integrator not started: call restart first")]
    NotStarted,
    /// `step` was called with `t_max` not after the current time (or NaN).
    #[error("t_max = {t_max:e} is not after t = {t:e}")]
    InvalidTarget { t: f64, t_max: f64 },
    #[error("unknown method {0:?} (expected \"dopri5\", \"dop853\" or \"taylor\")")]
    UnknownMethod(String),
    /// [`Method::Taylor`] on a system without [`OdeSystem::series`].
    #[error("the Taylor method needs the system's series recurrences, which it does not supply")]
    NoSeries,
}

// Hairer's step-size control constants.
const SAFE: f64 = 0.9;
/// `x^e` for the step-size controller, which calls it on every attempt: DOP853's exponents
/// (1/8 and 0) are done with square roots, several times cheaper than `powf`.
fn power(x: f64, e: f64) -> f64 {
    if e == 0.0 {
        1.0
    } else if e == 0.125 {
        x.sqrt().sqrt().sqrt()
    } else {
        x.powf(e)
    }
}

/// Lower bound on facold (Hairer: `max(err, 1e-4)`).
const FACOLD_MIN: f64 = 1e-4;
/// Upper bound on a step size, so that `t + h` stays finite even for f = 0.
const H_MAX: f64 = f64::MAX / 8.0;
/// Number of stage vectors kept (DOP853: 12 stages + f(t+h, y_new) + 3 dense-output stages).
const N_STAGES: usize = 16;
/// Number of dense-output coefficient vectors (DOP853 needs 8, DOPRI5 5).
const N_CONT: usize = 8;

/// Step-size control parameters of one method (`dopri5.f` / `dop853.f` defaults).
struct Control {
    /// Exponent of err in the new-step factor: 1/q - 0.75 beta (DOPRI5), 1/8 - 0.2 beta (DOP853).
    expo1: f64,
    /// Lund stabilisation exponent.
    beta: f64,
    /// 1/fac1: largest shrink factor.
    facc1: f64,
    /// 1/fac2: largest growth factor.
    facc2: f64,
}

impl Control {
    fn of(method: Method) -> Control {
        match method {
            Method::Dopri5 | Method::Taylor => Control {
                expo1: 0.2 - 0.04 * 0.75,
                beta: 0.04,
                facc1: 1.0 / 0.2,
                facc2: 1.0 / 10.0,
            },
            Method::Dop853 => Control {
                expo1: 1.0 / 8.0,
                beta: 0.0,
                facc1: 1.0 / 0.333,
                facc2: 1.0 / 6.0,
            },
        }
    }
}

/// Error scale of component i: `atol*w_i + rtol*max(|y_i|, |y_new_i|)`.
#[inline]
fn scale<const N: usize>(
    tol: &Tolerances,
    w: &State<N>,
    y: &State<N>,
    y_new: &State<N>,
) -> State<N> {
    State::<N>::from_fn(|i, _| tol.atol * w[i] + tol.rtol * y[i].abs().max(y_new[i].abs()))
}

/// `e / sk`, with 0/0 = 0 and e/0 = inf (pure relative control on an exact zero).
#[inline]
fn ratio(e: f64, sk: f64) -> f64 {
    if sk > 0.0 {
        e / sk
    } else if e == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

/// Mean of squares of `err_i / sk_i` (the shared error norm is its square root).
#[inline]
fn mean_sq<const N: usize>(err: &State<N>, sk: &State<N>) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let mut s = 0.0;
    for i in 0..N {
        let r = ratio(err[i], sk[i]);
        s += r * r;
    }
    s / N as f64
}

/// The error norm `sqrt(mean((err_i / (atol*w_i + rtol*max(|y_i|,|ynew_i|)))^2))`.
pub fn error_norm<const N: usize>(
    err: &State<N>,
    y: &State<N>,
    y_new: &State<N>,
    tol: &Tolerances,
    w: &State<N>,
) -> f64 {
    mean_sq(err, &scale(tol, w, y, y_new)).sqrt()
}

/// `y + h * sum_j a_j k_j` over the sparse row `(j, a_j)`.
#[inline]
fn stage_point<const N: usize>(
    y: &State<N>,
    h: f64,
    k: &[State<N>; N_STAGES],
    row: &[(usize, f64)],
) -> State<N> {
    let mut acc = State::<N>::zeros();
    for &(j, a) in row {
        acc.axpy(a, &k[j], 1.0);
    }
    y + acc * h
}

#[inline]
fn all_finite<const N: usize>(v: &State<N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Smallest step allowed at t: ~16 ulp of t (Hairer stops at 10 ulp).
#[inline]
fn min_step(t: f64) -> f64 {
    16.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE)
}

/// Result of one step attempt.
struct Trial<const N: usize> {
    y_new: State<N>,
    /// Scaled error estimate (accept when <= 1).
    err: f64,
    /// Right-hand-side evaluations spent.
    evals: u64,
}

/// The integrator. Clone + Serialize + Deserialize; the serialized form stores every f64 as
/// its bit pattern, so a restored copy continues bit-identically with any serde format.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
#[serde(into = "snapshot::Snapshot", try_from = "snapshot::Snapshot")]
pub struct Integrator<const N: usize> {
    method: Method,
    tol: Tolerances,
    /// Per-component atol multipliers.
    w: State<N>,
    started: bool,
    t: f64,
    y: State<N>,
    /// f(t, y); invalid (NaN) after `truncate` until the next `restart`/`step`.
    dy: State<N>,
    /// false after `truncate`: `step` re-evaluates f(t, y) first.
    dy_valid: bool,
    t_prev: f64,
    y_prev: State<N>,
    dy_prev: State<N>,
    /// Length of the last accepted step (0 after a restart: no dense output).
    h_step: f64,
    /// y at the end of the last accepted step (differs from `y` after `truncate`).
    y_end: State<N>,
    /// Step-size proposal for the next step.
    h_next: Option<f64>,
    /// Lund stabilisation memory (err of the last accepted step, >= 1e-4).
    facold: f64,
    /// Stage derivatives of the last accepted step.
    k: [State<N>; N_STAGES],
    dense_ready: bool,
    /// Dense-output coefficients of the last accepted step (valid when `dense_ready`).
    cont: [State<N>; N_CONT],
    /// Taylor method: two buffers of coefficients, `series[active]` those of the last accepted
    /// step, of order `order`; the next step is expanded into the other one.
    series: [taylor::Coefficients<N>; 2],
    active: usize,
    order: usize,
    /// Taylor method: Jorba–Zou's relative and absolute orders of these tolerances.
    orders: Option<(Tolerances, [usize; 2])>,
    stats: SolverStats,
}

impl<const N: usize> Integrator<N> {
    /// A new integrator; not started: call [`Integrator::restart`] first.
    /// Invalid tolerances are reported by the first [`Integrator::step`].
    pub fn new(method: Method, tol: Tolerances) -> Self {
        Integrator {
            method,
            tol,
            w: State::<N>::repeat(1.0),
            started: false,
            t: 0.0,
            y: State::<N>::zeros(),
            dy: State::<N>::zeros(),
            dy_valid: false,
            t_prev: 0.0,
            y_prev: State::<N>::zeros(),
            dy_prev: State::<N>::zeros(),
            h_step: 0.0,
            y_end: State::<N>::zeros(),
            h_next: None,
            facold: FACOLD_MIN,
            k: [State::<N>::zeros(); N_STAGES],
            dense_ready: false,
            cont: [State::<N>::zeros(); N_CONT],
            series: [[State::<N>::zeros(); series::MAX_TERMS]; 2],
            active: 0,
            order: 0,
            orders: None,
            stats: SolverStats::default(),
        }
    }

    pub fn method(&self) -> Method {
        self.method
    }

    pub fn tolerances(&self) -> Tolerances {
        self.tol
    }

    /// Takes effect from the next step; invalid values make `step` return `InvalidTolerances`.
    pub fn set_tolerances(&mut self, tol: Tolerances) {
        self.tol = tol;
    }

    /// Per-component multiplier of atol in the error norm (default all 1). Takes effect from
    /// the next step. Entries that are negative or not finite are replaced by 1 (a negative
    /// or NaN scale would make the norm meaningless).
    pub fn set_atol_weights(&mut self, w: State<N>) {
        self.w = w.map(|x| if x.is_finite() && x >= 0.0 { x } else { 1.0 });
    }

    pub fn atol_weights(&self) -> &State<N> {
        &self.w
    }

    /// Start (or restart after a discontinuity) at (t, y): evaluates f once (not for the Taylor
    /// method, whose series starts from `y` alone), forgets the dense output, keeps the last
    /// step-size proposal if there is one, else chooses one with Hairer's `hinit` (one more
    /// evaluation).
    pub fn restart<S: OdeSystem<N>>(&mut self, sys: &S, t: f64, y: State<N>) {
        self.started = true;
        self.t = t;
        self.y = y;
        if self.method == Method::Taylor {
            self.dy = State::<N>::repeat(f64::NAN);
            self.dy_valid = false;
        } else {
            self.dy = sys.rhs(t, &y);
            self.stats.evaluations += 1;
            self.dy_valid = true;
        }
        self.forget_step();
        // The step history ends at a discontinuity: restart Lund stabilisation as Hairer does.
        self.facold = FACOLD_MIN;
        // The Taylor method chooses each step from its coefficients: no initial guess.
        if self.h_next.is_none() && self.method != Method::Taylor {
            self.h_next = Some(self.hinit(sys));
        }
    }

    /// Forget the step-size proposal too (the next restart, or step, uses `hinit`).
    pub fn reset_step_size(&mut self) {
        self.h_next = None;
    }

    /// Caps the step-size proposal at `h_max`, for a caller that knows the next discontinuity
    /// is near (the end of a short flight). A smaller proposal, or a cap that is not a positive
    /// finite number, is left as it is. (The Taylor method has no proposal: the cap applies to
    /// its next step only.)
    pub fn limit_next_step(&mut self, h_max: f64) {
        if h_max.is_finite() && h_max > 0.0 {
            self.h_next = Some(self.h_next.map_or(h_max, |h| h.min(h_max)));
        }
    }

    /// The current step-size proposal, if any.
    pub fn step_size(&self) -> Option<f64> {
        self.h_next
    }

    pub fn t(&self) -> f64 {
        self.t
    }

    pub fn y(&self) -> &State<N> {
        &self.y
    }

    /// f(t, y) at the current point (FSAL). NaN after `truncate` until `restart`/`step`, and
    /// always for the Taylor method, which never needs it (its series holds f at a step's
    /// start: `dy_prev`).
    pub fn dy(&self) -> &State<N> {
        &self.dy
    }

    /// Start of the last accepted step (== t() right after a restart).
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    pub fn y_prev(&self) -> &State<N> {
        &self.y_prev
    }

    pub fn dy_prev(&self) -> &State<N> {
        &self.dy_prev
    }

    pub fn stats(&self) -> SolverStats {
        self.stats
    }

    /// Whether `dense` uses the method's own continuous extension (after `prepare_dense`)
    /// rather than the cubic-Hermite fallback.
    pub fn has_dense(&self) -> bool {
        self.dense_ready
    }

    /// Take ONE accepted step (retrying rejected attempts internally), never beyond `t_max`.
    /// A step that would pass `t_max` is shortened to land on it exactly; the proposal for the
    /// next step is then not shrunk by that clipping. On error (t, y) stay at the last good
    /// point and the last step's dense output stays usable.
    pub fn step<S: OdeSystem<N>>(&mut self, sys: &S, t_max: f64) -> Result<(), SolverError> {
        if !self.tol.is_valid() {
            self.tol.validate()?;
        }
        if !self.started {
            return Err(SolverError::NotStarted);
        }
        // Also rejects a NaN t_max.
        if t_max.is_nan() || t_max <= self.t {
            return Err(SolverError::InvalidTarget { t: self.t, t_max });
        }
        if self.method == Method::Taylor {
            return self.taylor_step(sys, None, t_max);
        }
        if !self.dy_valid {
            self.dy = sys.rhs(self.t, &self.y);
            self.stats.evaluations += 1;
            self.dy_valid = true;
        }
        if !self.t.is_finite() || !all_finite(&self.y) || !all_finite(&self.dy) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        let h_proposed = match self.h_next {
            Some(h) => h,
            None => {
                let h = self.hinit(sys);
                self.h_next = Some(h);
                h
            }
        };
        let ctl = Control::of(self.method);
        let mut h = h_proposed;
        let mut rejected = false;
        // Stages of the attempt live on the stack so that a failed step leaves the previous
        // step's dense output intact.
        let mut k = [State::<N>::zeros(); N_STAGES];
        loop {
            // Clip to land on t_max exactly (set t = t_max rather than t + h: no round-off).
            // As in Hairer's codes, stretch by up to 1% rather than leave a sliver step.
            let clipped = 1.01 * h >= t_max - self.t;
            let (h_try, t_new) = if clipped {
                (t_max - self.t, t_max)
            } else {
                (h, self.t + h)
            };
            if !t_new.is_finite() {
                return Err(SolverError::NonFinite { t: self.t });
            }
            let trial = self.attempt(sys, h_try, t_new, &mut k);
            self.stats.evaluations += trial.evals;
            if trial.err.is_nan() || !all_finite(&trial.y_new) {
                return Err(SolverError::NonFinite { t: self.t });
            }
            let err = trial.err;
            // Hairer: fac11 = err^expo1, Lund stabilisation, fac1 <= hnew/h <= fac2.
            let fac11 = power(err, ctl.expo1);
            let fac = (fac11 / power(self.facold, ctl.beta) / SAFE).clamp(ctl.facc2, ctl.facc1);
            if err <= 1.0 {
                let f_new = self.end_derivative(sys, t_new, &trial.y_new, &mut k);
                if !all_finite(&f_new) {
                    return Err(SolverError::NonFinite { t: self.t });
                }
                let mut h_new = h_try / fac;
                if rejected {
                    // Hairer: no growth right after a rejection.
                    h_new = h_new.min(h_try);
                } else if clipped {
                    // The clipped step says nothing against the proposal it replaced.
                    h_new = h_new.max(h_proposed);
                }
                self.facold = err.max(FACOLD_MIN);
                self.h_next = Some(h_new.min(H_MAX));
                self.accept(t_new, h_try, trial.y_new, f_new, &k);
                return Ok(());
            }
            // Rejected: shrink (at least by 1/SAFE, at most by fac1).
            h = h_try / ctl.facc1.min(fac11 / SAFE);
            rejected = true;
            self.stats.rejected += 1;
            if h.is_nan() || h < min_step(self.t) {
                return Err(SolverError::StepSizeUnderflow { t: self.t, h });
            }
        }
    }

    /// Take one step of exactly `h` (> 0) without error control, as if accepted; the step-size
    /// proposal and controller memory are left alone. For convergence-order tests.
    #[doc(hidden)]
    pub fn fixed_step<S: OdeSystem<N>>(&mut self, sys: &S, h: f64) -> Result<(), SolverError> {
        if !self.started {
            return Err(SolverError::NotStarted);
        }
        if self.method == Method::Taylor {
            return self.taylor_step(sys, Some(h), self.t + h);
        }
        if !self.dy_valid {
            self.dy = sys.rhs(self.t, &self.y);
            self.stats.evaluations += 1;
            self.dy_valid = true;
        }
        let t_new = self.t + h;
        if t_new.is_nan() || t_new <= self.t {
            return Err(SolverError::InvalidTarget {
                t: self.t,
                t_max: t_new,
            });
        }
        let mut k = [State::<N>::zeros(); N_STAGES];
        let trial = self.attempt(sys, h, t_new, &mut k);
        self.stats.evaluations += trial.evals;
        let f_new = self.end_derivative(sys, t_new, &trial.y_new, &mut k);
        if !all_finite(&trial.y_new) || !all_finite(&f_new) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        self.accept(t_new, h, trial.y_new, f_new, &k);
        Ok(())
    }

    /// Make dense output of the last accepted step available (DOPRI5: free; DOP853: 3 extra
    /// evaluations, counted, done at most once per step). Idempotent.
    pub fn prepare_dense<S: OdeSystem<N>>(&mut self, sys: &S) {
        if self.dense_ready || self.h_step == 0.0 {
            return;
        }
        match self.method {
            // The polynomial is the dense output: ready when the step is.
            Method::Taylor => {}
            Method::Dopri5 => {
                dopri5::dense_coefficients(
                    &self.y_prev,
                    &self.y_end,
                    self.h_step,
                    &self.k,
                    &mut self.cont,
                );
            }
            Method::Dop853 => {
                let evals = dop853::dense_coefficients(
                    sys,
                    self.t_prev,
                    &self.y_prev,
                    &self.y_end,
                    self.h_step,
                    &mut self.k,
                    &mut self.cont,
                );
                self.stats.evaluations += evals;
            }
        }
        self.dense_ready = true;
    }

    /// Dense output at t in [t_prev, t]: exactly `y()` at `t()` and `y_prev()` at `t_prev()`.
    /// Without `prepare_dense` it falls back to cubic Hermite interpolation (3rd order); outside
    /// the step it extrapolates (inaccurately). Right after a restart it returns `y()`.
    pub fn dense(&self, t: f64) -> State<N> {
        if t == self.t || self.h_step == 0.0 {
            return self.y;
        }
        if t == self.t_prev {
            return self.y_prev;
        }
        if self.method == Method::Taylor {
            return taylor::value(self.coefficients(), self.order, t - self.t_prev);
        }
        State::<N>::from_fn(|i, _| self.interpolate(i, t))
    }

    /// Component `i` of [`Integrator::dense`]; NaN for `i >= N`.
    pub fn dense_component(&self, i: usize, t: f64) -> f64 {
        if i >= N {
            return f64::NAN;
        }
        if t == self.t || self.h_step == 0.0 {
            return self.y[i];
        }
        if t == self.t_prev {
            return self.y_prev[i];
        }
        self.interpolate(i, t)
    }

    /// Cut the last accepted step at `t_cut` in (t_prev, t] (clamped into [t_prev, t]; NaN means
    /// t): the current point becomes (t_cut, y_cut). dy() is unknown until the next
    /// `restart` (usual, after a jump) or `step` (which then evaluates f once). The dense output
    /// on [t_prev, t_cut] stays valid; the step-size proposal is kept.
    pub fn truncate(&mut self, t_cut: f64, y_cut: State<N>) {
        let t_cut = if t_cut.is_nan() {
            self.t
        } else {
            t_cut.clamp(self.t_prev, self.t)
        };
        self.t = t_cut;
        self.y = y_cut;
        self.dy = State::<N>::repeat(f64::NAN);
        self.dy_valid = false;
    }

    /// The Taylor polynomial of the last accepted step (`Method::Taylor` only, and not right
    /// after a restart): its coefficients, which read `y(t_prev + τ) = Σ c[k]·τ^k`.
    pub fn polynomial(&self) -> Option<&[State<N>]> {
        (self.method == Method::Taylor && self.h_step != 0.0)
            .then(|| &self.coefficients()[..=self.order])
    }

    /// Forget the last step (dense output collapses to the current point).
    fn forget_step(&mut self) {
        self.t_prev = self.t;
        self.y_prev = self.y;
        self.dy_prev = self.dy;
        self.y_end = self.y;
        self.h_step = 0.0;
        self.dense_ready = false;
    }

    /// f(t_new, y_new) of an accepted attempt: DOPRI5 has it as its last stage (FSAL); DOP853
    /// evaluates it only for accepted steps.
    fn end_derivative<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        t_new: f64,
        y_new: &State<N>,
        k: &mut [State<N>; N_STAGES],
    ) -> State<N> {
        match self.method {
            Method::Dopri5 | Method::Taylor => k[dopri5::FNEW],
            Method::Dop853 => {
                let f = sys.rhs(t_new, y_new);
                self.stats.evaluations += 1;
                k[dop853::FNEW] = f;
                f
            }
        }
    }

    fn accept(
        &mut self,
        t_new: f64,
        h: f64,
        y_new: State<N>,
        f_new: State<N>,
        k: &[State<N>; N_STAGES],
    ) {
        self.t_prev = self.t;
        self.y_prev = self.y;
        self.dy_prev = self.dy;
        self.t = t_new;
        self.y = y_new;
        self.dy = f_new;
        self.y_end = y_new;
        self.h_step = h;
        self.k = *k;
        self.dense_ready = false;
        self.stats.steps += 1;
    }

    fn attempt<S: OdeSystem<N>>(
        &self,
        sys: &S,
        h: f64,
        t_new: f64,
        k: &mut [State<N>; N_STAGES],
    ) -> Trial<N> {
        match self.method {
            Method::Dopri5 | Method::Taylor => dopri5::attempt(
                sys, self.t, &self.y, &self.dy, h, t_new, &self.tol, &self.w, k,
            ),
            Method::Dop853 => dop853::attempt(
                sys, self.t, &self.y, &self.dy, h, t_new, &self.tol, &self.w, k,
            ),
        }
    }

    fn interpolate(&self, i: usize, t: f64) -> f64 {
        if self.method == Method::Taylor {
            return taylor::component(self.coefficients(), self.order, i, t - self.t_prev);
        }
        let theta = (t - self.t_prev) / self.h_step;
        let th1 = 1.0 - theta;
        let c = &self.cont;
        if !self.dense_ready {
            // Cubic Hermite on (y_prev, dy_prev, y_end, f_end), written in the same
            // Hairer form as contd5 without its last term.
            let f_end = match self.method {
                Method::Dopri5 | Method::Taylor => self.k[dopri5::FNEW][i],
                Method::Dop853 => self.k[dop853::FNEW][i],
            };
            let ydiff = self.y_end[i] - self.y_prev[i];
            let bspl = self.h_step * self.dy_prev[i] - ydiff;
            let c3 = ydiff - self.h_step * f_end - bspl;
            return self.y_prev[i] + theta * (ydiff + th1 * (bspl + theta * c3));
        }
        match self.method {
            // Hairer's contd5 (the Taylor method returned above).
            Method::Dopri5 | Method::Taylor => {
                c[0][i] + theta * (c[1][i] + th1 * (c[2][i] + theta * (c[3][i] + th1 * c[4][i])))
            }
            // Hairer's contd8.
            Method::Dop853 => {
                let conpar = c[4][i] + theta * (c[5][i] + th1 * (c[6][i] + theta * c[7][i]));
                c[0][i] + theta * (c[1][i] + th1 * (c[2][i] + theta * (c[3][i] + th1 * conpar)))
            }
        }
    }

    /// Hairer's `hinit` (one evaluation): h such that h^q * max(|f0|, |f''|) ~ 0.01 in the
    /// scaled norm, at most 100 times the explicit-Euler probe step. Always finite and > 0.
    fn hinit<S: OdeSystem<N>>(&mut self, sys: &S) -> f64 {
        let order = f64::from(self.method.order());
        let sk = scale(&self.tol, &self.w, &self.y, &self.y);
        let dnf = mean_sq(&self.dy, &sk);
        let dny = mean_sq(&self.y, &sk);
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 || !dnf.is_finite() || !dny.is_finite() {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(H_MAX);
        // Explicit Euler probe to estimate the second derivative.
        let y1 = self.y + self.dy * h;
        let f1 = sys.rhs(self.t + h, &y1);
        self.stats.evaluations += 1;
        let der2 = mean_sq(&(f1 - self.dy), &sk).sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 || !der12.is_finite() {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / order)
        };
        let h = (100.0 * h).min(h1).min(H_MAX);
        if h.is_finite() && h > 0.0 { h } else { 1e-6 }
    }
}

#[cfg(test)]
mod tests;
