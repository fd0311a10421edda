//! The bouncing ball under constant acceleration (spec §8): `y1' = y2`, `y2' = −g`, impact
//! `y2 → −r·y2`. Its impacts accumulate at `t∞ = t0·(1 + r)/(1 − r)` with `t0 = √(2·h0/g)`, and
//! the bypass is exact for it, so it checks the event loop against a closed form.

use super::{DomainError, State, bypass, impact};
use crate::sim::HybridModel;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BouncingBall {
    /// Gravity g > 0.
    pub gravity: f64,
    /// Restitution 0 < r < 1.
    pub r: f64,
    /// Bypass tolerance ε.
    pub bypass_tolerance: f64,
}

impl BouncingBall {
    /// Time of the first impact from rest at height `h0`.
    pub fn first_impact_time(&self, h0: f64) -> f64 {
        (2.0 * h0 / self.gravity).sqrt()
    }

    /// Time at which the impacts from rest at height `h0` accumulate.
    pub fn accumulation_time(&self, h0: f64) -> f64 {
        self.first_impact_time(h0) * (1.0 + self.r) / (1.0 - self.r)
    }
}

impl HybridModel<2> for BouncingBall {
    fn flight_field(&self, y: &State<2>) -> State<2> {
        State::<2>::new(y[1], -self.gravity)
    }

    fn stick_field(&self, _y: &State<2>) -> State<2> {
        State::<2>::zeros()
    }

    fn impact(&self, y: &State<2>) -> State<2> {
        impact::impact(self.r, y)
    }

    fn bypass(&self, y: &State<2>) -> bypass::BypassVerdict<2> {
        bypass::decide(
            y,
            &self.flight_field(y),
            self.r,
            self.bypass_tolerance,
            |_| -self.gravity,
        )
    }

    fn stick_state(&self, _y: &State<2>) -> State<2> {
        State::<2>::zeros()
    }

    fn release_indicator(&self, _y: &State<2>) -> f64 {
        -self.gravity
    }

    fn release_state(&self, y: &State<2>) -> State<2> {
        *y
    }

    fn check_state(&self, y: &State<2>) -> Result<(), DomainError> {
        if y[0] >= 0.0 && y.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(DomainError {
                name: "height",
                value: y[0],
                domain: "height >= 0, finite",
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accumulation_time_matches_the_spec() {
        let ball = BouncingBall {
            gravity: 9.8,
            r: 0.5,
            bypass_tolerance: 1e-6,
        };
        assert!((ball.accumulation_time(1.0) - 1.3552618543578767).abs() < 1e-15);
    }
}
