//! The contract between the hybrid simulator and a model: an impacting system whose seat is the
//! plane `y[LIFT] = 0`, whose lift rate in flight is `y[VELOCITY]`, and which may rest on the seat
//! (stick) until a release indicator turns positive.
//!
//! It sits beside the physics it names (states, the bypass verdict, domain errors) and below
//! the simulator, which drives any model implementing it; `crate::sim` re-exports it.

use super::{DomainError, State, VELOCITY, bypass::BypassVerdict};

pub trait HybridModel<const N: usize> {
    /// The vector field in flight, `f(y)`.
    fn flight_field(&self, y: &State<N>) -> State<N>;

    /// The vector field while resting on the seat.
    fn stick_field(&self, y: &State<N>) -> State<N>;

    /// The acceleration `a(y)` of the lift in flight.
    fn acceleration(&self, y: &State<N>) -> f64 {
        self.flight_field(y)[VELOCITY]
    }

    /// The impact reset `g(y)` at a pre-impact state.
    fn impact(&self, y: &State<N>) -> State<N>;

    /// Whether the chatter bypass applies at the pre-impact state `y`, and its outcome.
    fn bypass(&self, y: &State<N>) -> BypassVerdict<N>;

    /// The state entering stick from `y`.
    fn stick_state(&self, y: &State<N>) -> State<N>;

    /// In stick: the acceleration the plug would have if free. Release when it rises through 0.
    fn release_indicator(&self, y: &State<N>) -> f64;

    /// The flight state at release, from the stick state at the release time.
    fn release_state(&self, y: &State<N>) -> State<N>;

    /// Refuses a state outside the model's domain.
    fn check_state(&self, y: &State<N>) -> Result<(), DomainError>;

    /// The Taylor coefficient recurrences of the model's fields, if it has them: what the
    /// Taylor method (`solver::Method::Taylor`) needs. A model without them (the default) is
    /// run with a Runge–Kutta method instead.
    fn series(&self) -> Option<&dyn SeriesModel<N>> {
        None
    }
}

/// The optional capability of [`HybridModel::series`]: Taylor coefficients of the solution in
/// each mode, by the recurrences of `solver::series`. In every method `c[0]` is the state at
/// the start of the expansion and `c.len()` at most `solver::series::MAX_TERMS`.
pub trait SeriesModel<const N: usize> {
    /// Fills `c[1..]` with the Taylor coefficients of the flight solution through `c[0]`.
    fn flight_series(&self, c: &mut [State<N>]);

    /// Fills `c[1..]` with the Taylor coefficients of the stick solution through `c[0]`.
    fn stick_series(&self, c: &mut [State<N>]);

    /// Fills `out[..c.len()]` with the Taylor coefficients of the release indicator along the
    /// solution with coefficients `c`.
    fn release_indicator_series(&self, c: &[State<N>], out: &mut [f64]);
}
