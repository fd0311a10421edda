//! The valve with a quadratic form of `y − E` as a fourth state, so that a level of the form (a
//! sphere about E, or a cylinder about its stable eigenvector) is a section the simulator
//! locates. Forwards it is the valve itself; backwards ([`Reversed`]) the time is reversed and
//! the seat is crossed by the inverse impact law.

use nalgebra::Matrix3;

use crate::model::{
    DomainError, ReliefValve, State, bypass::Bypass, bypass::BypassVerdict, flight, impact,
};
use crate::sim::HybridModel;

fn state3(s: &State<4>) -> State<3> {
    State::<3>::new(s[0], s[1], s[2])
}

/// The form `(y − E)ᵀ P (y − E)` and its rate along `dy/dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Form {
    pub centre: State<3>,
    pub matrix: Matrix3<f64>,
}

impl Form {
    /// The Euclidean squared distance to `centre`.
    pub fn sphere(centre: State<3>) -> Self {
        Self {
            centre,
            matrix: Matrix3::identity(),
        }
    }

    pub fn value(&self, y: &State<3>) -> f64 {
        let d = y - self.centre;
        d.dot(&(self.matrix * d))
    }

    fn rate(&self, y: &State<3>, dy: &State<3>) -> f64 {
        2.0 * (y - self.centre).dot(&(self.matrix * dy))
    }
}

/// Forwards in time: the valve (through impacts, bypass, stick and release) with the form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forward {
    pub valve: ReliefValve,
    pub form: Form,
}

impl Forward {
    pub fn lift(&self, y: State<3>) -> State<4> {
        State::<4>::new(y[0], y[1], y[2], self.form.value(&y))
    }

    fn with_rate(&self, y: &State<3>, f: State<3>) -> State<4> {
        State::<4>::new(f[0], f[1], f[2], self.form.rate(y, &f))
    }
}

impl HybridModel<4> for Forward {
    fn flight_field(&self, s: &State<4>) -> State<4> {
        let y = state3(s);
        self.with_rate(&y, self.valve.flight_field(&y))
    }

    fn stick_field(&self, s: &State<4>) -> State<4> {
        let y = state3(s);
        self.with_rate(&y, self.valve.stick_field(&y))
    }

    fn acceleration(&self, s: &State<4>) -> f64 {
        self.valve.acceleration(&state3(s))
    }

    fn impact(&self, s: &State<4>) -> State<4> {
        self.lift(self.valve.impact(&state3(s)))
    }

    fn bypass(&self, s: &State<4>) -> BypassVerdict<4> {
        match self.valve.bypass(&state3(s)) {
            BypassVerdict::Apply(b) => BypassVerdict::Apply(Bypass {
                chatter_time: b.chatter_time,
                end_state: self.lift(b.end_state),
            }),
            BypassVerdict::NotAccumulating => BypassVerdict::NotAccumulating,
            BypassVerdict::WouldLeave => BypassVerdict::WouldLeave,
            BypassVerdict::NotConverged { difference } => {
                BypassVerdict::NotConverged { difference }
            }
        }
    }

    fn stick_state(&self, s: &State<4>) -> State<4> {
        self.lift(self.valve.stick_state(&state3(s)))
    }

    fn release_indicator(&self, s: &State<4>) -> f64 {
        self.valve.release_indicator(&state3(s))
    }

    fn release_state(&self, s: &State<4>) -> State<4> {
        self.lift(self.valve.release_state(&state3(s)))
    }

    fn check_state(&self, s: &State<4>) -> Result<(), DomainError> {
        self.valve.check_state(&state3(s))
    }
}

/// Backwards in time `τ = −t`, in the coordinates `(y1, −y2, y3, form)`: the second component
/// is again the rate of the first, so the simulator's seat events apply unchanged. Reaching the
/// seat backwards (`y1 → 0` with the forward velocity `y2 > 0`) is arriving at a post-impact
/// state; the inverse impact law gives the pre-impact one, `y2 → −y2 / r`. Backwards the
/// impacts grow by `1/r`, so they never accumulate: there is no chatter, bypass or stick (run
/// it with the bypass off and a settle speed of 0), and a backward orbit reaching the seat at
/// rest would be a release, which has probability zero and is refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reversed {
    pub valve: ReliefValve,
    pub form: Form,
}

impl Reversed {
    /// The forward state of a backward one.
    pub fn physical(s: &State<4>) -> State<3> {
        State::<3>::new(s[0], -s[1], s[2])
    }

    /// The backward state of a forward one.
    pub fn lift(&self, y: State<3>) -> State<4> {
        State::<4>::new(y[0], -y[1], y[2], self.form.value(&y))
    }
}

impl HybridModel<4> for Reversed {
    fn flight_field(&self, s: &State<4>) -> State<4> {
        let y = Self::physical(s);
        let f = self.valve.flight_field(&y);
        // d/dτ of (y1, −y2, y3) is (−f1, f2, −f3); the form's rate along −f.
        let back = -f;
        State::<4>::new(back[0], f[1], back[2], self.form.rate(&y, &back))
    }

    fn stick_field(&self, _s: &State<4>) -> State<4> {
        // Never entered: backwards there is no stick (see the type's comment).
        State::<4>::zeros()
    }

    fn acceleration(&self, s: &State<4>) -> f64 {
        flight::acceleration(&self.valve.params, &Self::physical(s))
    }

    fn impact(&self, s: &State<4>) -> State<4> {
        // Arriving backwards at a post-impact state: the pre-impact one continues backwards.
        self.lift(impact::inverse_impact(
            self.valve.params.r,
            &Self::physical(s),
        ))
    }

    fn bypass(&self, _s: &State<4>) -> BypassVerdict<4> {
        BypassVerdict::NotAccumulating
    }

    fn stick_state(&self, s: &State<4>) -> State<4> {
        *s
    }

    fn release_indicator(&self, _s: &State<4>) -> f64 {
        -1.0
    }

    fn release_state(&self, s: &State<4>) -> State<4> {
        *s
    }

    fn check_state(&self, s: &State<4>) -> Result<(), DomainError> {
        self.valve.check_state(&Self::physical(s))
    }
}
