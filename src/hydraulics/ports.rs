//! The valve without its volume, for circuits (hydraulics.md §3.2 and §3.3), in the
//! dimensionless variables of `model.md` (through [`super::scaling`]): a hybrid model of the
//! 2-D mechanical state (lift, velocity) whose force comes from the inlet, held constant over a
//! communication step.
//!
//! - **Pressure-driven** (§3.2): the inlet gives the pressure difference `y3 = (p − p_back)/p_ref`.
//! - **TLM** (§3.3): the line end gives the wave variable `c` and the impedance `Zc`, and imposes
//!   `p = c − Zc·Qv`; with `Qv = Cq·x·√p` this is the quadratic `s² + b·s − c = 0` in `s = √p`,
//!   `b = Zc·Cq·x`, solved in closed form by [`tlm_pressure`]. Scaled: `c̃ = c/p_ref`,
//!   `z̃ = Zc·q_ref/p_ref`, `b̃ = z̃·y1`.
//!
//! The flight, impact, stick and bypass equations are those of `crate::model`, evaluated at the
//! 3-D valve state `(y1, y2, y3(inlet, y1))`: nothing is written twice.

use serde::{Deserialize, Serialize};

use crate::model::{
    Constraint, Constraints, DomainError, LIFT, State, Switching, VELOCITY, ValveParams,
    ValveShape, bypass, flight, impact, stick,
};
use crate::sim::HybridModel;

/// `p` of the TLM port (§3.3): the positive root `s = (−b + √(b² + 4c))/2` squared, computed
/// as `s = 2c/(b + √(b² + 4c))` (the same number, without cancellation when `b² ≫ c`); `p = 0`
/// when `c ≤ 0` (the valve cannot pull fluid out of the line). With no flow term (`b = 0`: the
/// seat closed, or no impedance) it is `c` exactly, as §3.3 says, not `c` rounded through the root.
pub fn tlm_pressure(c: f64, b: f64) -> f64 {
    if c <= 0.0 {
        return 0.0;
    }
    if b == 0.0 {
        return c;
    }
    let s = 2.0 * c / (b + (b * b + 4.0 * c).sqrt());
    s * s
}

/// `p` of the TLM port with the liquid allowed below the outlet's pressure: [`tlm_pressure`]
/// for `c > 0`, and `c` itself for `c ≤ 0`, where the valve passes no flow (it does not draw
/// from its outlet) and the end is a closed one.
pub fn floored_tlm_pressure(c: f64, b: f64) -> f64 {
    if c <= 0.0 {
        c
    } else {
        tlm_pressure(c, b.max(0.0))
    }
}

/// What drives the valve, dimensionless and held over a step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Inlet {
    /// The pressure difference across the valve, `(p − p_back)/p_ref`.
    Pressure(f64),
    /// A line end: wave variable `c/p_ref` and impedance `Zc·q_ref/p_ref`. With `c ≤ 0` the
    /// plug feels 0 (the ideal liquid without a vapour floor: today's valve).
    Line { wave: f64, impedance: f64 },
    /// A line end whose liquid may be pulled below the outlet's pressure, down to the vapour
    /// floor (column separation switched on, hydraulics.md §7): as [`Inlet::Line`], but with
    /// `c ≤ 0` the plug, the seat flow (none) and the line all see `p = c`. The caller keeps
    /// `c` at or above the floor ([`crate::hydraulics::cavitation::end_step`]); below it the
    /// end is at the floor, an [`Inlet::Pressure`].
    FlooredLine { wave: f64, impedance: f64 },
}

impl Inlet {
    /// The pressure `y3` the plug feels at lift `y1`.
    pub fn pressure(&self, lift: f64) -> f64 {
        match *self {
            Inlet::Pressure(p) => p,
            Inlet::Line { wave, impedance } => tlm_pressure(wave, impedance * lift.max(0.0)),
            Inlet::FlooredLine { wave, impedance } => floored_tlm_pressure(wave, impedance * lift),
        }
    }
}

/// The valve at a port: its dimensionless parameters (κ, δ, r, ε of model.md; β and q do not
/// enter), its inlet and, for a real valve, its shape (hydraulics.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PortValve {
    pub params: ValveParams,
    pub inlet: Inlet,
    /// A real valve's stop, flow force and discharge; `None` is the thesis valve, run on the
    /// thesis's own code path (as `crate::model::ReliefValve`'s).
    #[serde(default)]
    pub shape: Option<ValveShape>,
}

impl PortValve {
    /// The opening the flow sees, `g(y1)·y1` (`y1` for the thesis valve): what the line end's
    /// quadratic takes as the lift.
    fn opening(&self, lift: f64) -> f64 {
        match &self.shape {
            None => lift,
            Some(shape) => shape.discharge_factor(lift) * lift,
        }
    }

    /// The 3-D valve state of model.md at the mechanical state `y`.
    pub fn valve_state(&self, y: &State<2>) -> State<3> {
        State::<3>::new(
            y[LIFT],
            y[VELOCITY],
            self.inlet.pressure(self.opening(y[LIFT])),
        )
    }

    /// The valve flow `g(y1)·y1·√y3` (dimensionless; times q_ref in SI).
    pub fn valve_flow(&self, y: &State<2>) -> f64 {
        match &self.shape {
            None => flight::valve_flow(&self.valve_state(y)),
            Some(shape) => flight::shaped_valve_flow(shape, &self.valve_state(y)),
        }
    }

    /// The stop, where the valve has one.
    fn stop(&self) -> Option<Constraint> {
        match &self.shape {
            Some(s) if s.has_stop() => Some(Constraint::stop(s.max_lift, s.stop_restitution)),
            _ => None,
        }
    }

    /// The seat and, with a shape that has one, the stop (the thesis valve keeps the
    /// contract's default, the seat alone).
    fn surfaces(&self, default: Constraints) -> Constraints {
        match self.stop() {
            None => default,
            Some(stop) => Constraints {
                lower: Constraint::seat(self.params.r),
                upper: Some(stop),
            },
        }
    }

    /// The lifts where the effective-area factor meets its cap.
    fn cap_switching(&self) -> Switching {
        let Some(shape) = &self.shape else {
            return Switching::NONE;
        };
        let (values, count) = shape.cap_lifts();
        Switching {
            component: LIFT,
            values,
            count,
        }
    }

    /// Refuses a lift past the stop (beyond rounding, as `ReliefValve::check_state`).
    fn check_stop(&self, lift: f64) -> Result<(), DomainError> {
        match self.stop() {
            Some(stop) if lift > stop.position * (1.0 + 8.0 * f64::EPSILON) => Err(DomainError {
                name: "lift",
                value: lift,
                domain: "lift <= max_lift",
            }),
            _ => Ok(()),
        }
    }

    /// The pressure `y3` at the inlet (dimensionless; times p_ref in SI).
    pub fn pressure(&self, y: &State<2>) -> f64 {
        self.inlet.pressure(self.opening(y[LIFT]))
    }

    fn accel(&self, y: &State<2>) -> f64 {
        match &self.shape {
            None => flight::acceleration(&self.params, &self.valve_state(y)),
            Some(shape) => flight::shaped_acceleration(&self.params, shape, &self.valve_state(y)),
        }
    }
}

impl HybridModel<2> for PortValve {
    fn constraints(&self) -> Constraints {
        self.surfaces(Constraints {
            lower: Constraint::seat(f64::NAN),
            upper: None,
        })
    }

    fn upper_bypass(&self, y: &State<2>) -> bypass::BypassVerdict<2> {
        let Some(stop) = self.stop() else {
            return bypass::BypassVerdict::NotAccumulating;
        };
        let p = &self.params;
        bypass::decide_at(&stop, y, &self.flight_field(y), p.bypass_tolerance, |s| {
            self.accel(s)
        })
    }

    fn switching(&self) -> Switching {
        self.cap_switching()
    }

    fn flight_field(&self, y: &State<2>) -> State<2> {
        State::<2>::new(y[VELOCITY], self.accel(y))
    }

    /// At rest on the seat.
    fn stick_field(&self, _y: &State<2>) -> State<2> {
        State::<2>::zeros()
    }

    fn acceleration(&self, y: &State<2>) -> f64 {
        self.accel(y)
    }

    fn impact(&self, y: &State<2>) -> State<2> {
        impact::impact(self.params.r, y)
    }

    fn bypass(&self, y: &State<2>) -> bypass::BypassVerdict<2> {
        let p = &self.params;
        bypass::decide(y, &self.flight_field(y), p.r, p.bypass_tolerance, |s| {
            self.accel(s)
        })
    }

    fn stick_state(&self, _y: &State<2>) -> State<2> {
        State::<2>::zeros()
    }

    /// The free acceleration on the seat: the inlet pressure there (`c` for a line) minus δ.
    fn release_indicator(&self, y: &State<2>) -> f64 {
        stick::release_indicator(&self.params, &self.valve_state(y))
    }

    fn release_state(&self, _y: &State<2>) -> State<2> {
        State::<2>::zeros()
    }

    fn check_state(&self, y: &State<2>) -> Result<(), DomainError> {
        let d = |name, value, domain| {
            Err(DomainError {
                name,
                value,
                domain,
            })
        };
        if !(y[LIFT].is_finite() && y[LIFT] >= 0.0) {
            return d("lift", y[LIFT], "lift >= 0");
        }
        if !y[VELOCITY].is_finite() {
            return d("velocity", y[VELOCITY], "finite");
        }
        self.check_stop(y[LIFT])
    }
}

/// A [`PortValve`] whose state also carries the volume it has vented, `(y1, y2, V)` with
/// `V' = y1·√y3` (scaled by `q_ref·t_ref`): the flow's integral then comes out of the same
/// error-controlled integration as the motion, exact to the solver tolerance, where a
/// quadrature of sampled flows would not be. The mechanics are the [`PortValve`]'s; impacts,
/// the seat and the bypass leave `V` continuous (the bypass map advances it by its flow, zero
/// on the seat).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VentingValve(pub PortValve);

/// The index of the vented volume in a [`VentingValve`]'s state.
pub const VENTED: usize = 2;

fn mechanical(y: &State<3>) -> State<2> {
    State::<2>::new(y[LIFT], y[VELOCITY])
}

fn with_vented(m: State<2>, vented: f64) -> State<3> {
    State::<3>::new(m[LIFT], m[VELOCITY], vented)
}

impl HybridModel<3> for VentingValve {
    fn constraints(&self) -> Constraints {
        self.0.constraints()
    }

    fn upper_bypass(&self, y: &State<3>) -> bypass::BypassVerdict<3> {
        let Some(stop) = self.0.stop() else {
            return bypass::BypassVerdict::NotAccumulating;
        };
        let p = &self.0.params;
        bypass::decide_at(&stop, y, &self.flight_field(y), p.bypass_tolerance, |s| {
            self.acceleration(s)
        })
    }

    fn switching(&self) -> Switching {
        self.0.cap_switching()
    }

    fn flight_field(&self, y: &State<3>) -> State<3> {
        let m = mechanical(y);
        with_vented(self.0.flight_field(&m), self.0.valve_flow(&m))
    }

    fn stick_field(&self, y: &State<3>) -> State<3> {
        let m = mechanical(y);
        with_vented(self.0.stick_field(&m), self.0.valve_flow(&m))
    }

    fn acceleration(&self, y: &State<3>) -> f64 {
        self.0.acceleration(&mechanical(y))
    }

    fn impact(&self, y: &State<3>) -> State<3> {
        impact::impact(self.0.params.r, y)
    }

    fn bypass(&self, y: &State<3>) -> bypass::BypassVerdict<3> {
        let p = &self.0.params;
        bypass::decide(y, &self.flight_field(y), p.r, p.bypass_tolerance, |s| {
            self.acceleration(s)
        })
    }

    fn stick_state(&self, y: &State<3>) -> State<3> {
        with_vented(self.0.stick_state(&mechanical(y)), y[VENTED])
    }

    fn release_indicator(&self, y: &State<3>) -> f64 {
        self.0.release_indicator(&mechanical(y))
    }

    fn release_state(&self, y: &State<3>) -> State<3> {
        with_vented(self.0.release_state(&mechanical(y)), y[VENTED])
    }

    fn check_state(&self, y: &State<3>) -> Result<(), DomainError> {
        self.0.check_state(&mechanical(y))?;
        if !y[VENTED].is_finite() {
            return Err(DomainError {
                name: "vented volume",
                value: y[VENTED],
                domain: "finite",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tlm_pressure_solves_the_port_equation() {
        for (c, b) in [(10.0, 0.0), (10.0, 0.3), (2.0, 50.0), (1e-3, 1e3)] {
            let p = tlm_pressure(c, b);
            // p = c − b·√p.
            assert!((p + b * p.sqrt() - c).abs() <= 1e-12 * c, "c {c} b {b}");
        }
        // Where the textbook form does not cancel, the two agree.
        for (c, b) in [(10.0f64, 0.3f64), (2.0, 1.0)] {
            let s = (-b + (b * b + 4.0 * c).sqrt()) / 2.0;
            assert!((tlm_pressure(c, b) - s * s).abs() <= 1e-13 * c);
        }
        assert_eq!(tlm_pressure(-1.0, 0.5), 0.0);
        assert_eq!(tlm_pressure(4.0, 0.0), 4.0);
        // With the floor the suction reaches the plug; above 0 nothing changes.
        assert_eq!(floored_tlm_pressure(-1.0, 0.5), -1.0);
        assert_eq!(floored_tlm_pressure(2.0, 50.0), tlm_pressure(2.0, 50.0));
    }
}
