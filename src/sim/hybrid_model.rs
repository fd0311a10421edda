//! The contract between the hybrid simulator and a model: an impacting system whose seat is the
//! plane `y[LIFT] = 0`, whose lift rate in flight is `y[VELOCITY]`, and which may rest on the seat
//! (stick) until a release indicator turns positive.

use crate::model::{DomainError, State, VELOCITY, bypass::BypassVerdict};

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
}
