//! Flight: the plug off the seat (spec §2).
//!
//! ```text
//! y1' = y2
//! y2' = −κ·y2 − (y1 + δ) + y3
//! y3' = β·(q − y1·√y3)
//! ```

use super::{State, ValveParams};

/// The valve flow `y1·√y3`.
///
/// The square root is taken of `max(y3, 0)`: importers evaluate the model slightly past events,
/// where a pressure may round below zero; a negative pressure itself is refused by the simulator.
pub fn valve_flow(y: &State<3>) -> f64 {
    y[0] * y[2].max(0.0).sqrt()
}

/// The plug acceleration `a(y) = −κ·y2 − (y1 + δ) + y3` (the second time derivative of the lift).
pub fn acceleration(p: &ValveParams, y: &State<3>) -> f64 {
    -p.kappa * y[1] - (y[0] + p.delta) + y[2]
}

/// The pressure rate `β·(q − y1·√y3)`.
pub fn pressure_rate(p: &ValveParams, y: &State<3>) -> f64 {
    p.beta * (p.q - valve_flow(y))
}

/// The flight vector field `f(y)`.
pub fn flight_field(p: &ValveParams, y: &State<3>) -> State<3> {
    State::<3>::new(y[1], acceleration(p, y), pressure_rate(p, y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_matches_the_spec_at_a_sample_point() {
        let p = ValveParams {
            kappa: 2.0,
            beta: 3.0,
            delta: 5.0,
            q: 0.5,
            ..Default::default()
        };
        let y = State::<3>::new(0.25, -0.5, 4.0);
        let f = flight_field(&p, &y);
        assert_eq!(f[0], -0.5);
        assert_eq!(f[1], -2.0 * -0.5 - (0.25 + 5.0) + 4.0);
        assert_eq!(f[2], 3.0 * (0.5 - 0.25 * 2.0));
    }

    #[test]
    fn flow_is_defined_for_a_pressure_rounded_below_zero() {
        assert_eq!(valve_flow(&State::<3>::new(0.1, 0.0, -1e-300)), 0.0);
    }
}
