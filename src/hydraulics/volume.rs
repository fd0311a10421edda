//! A compliant volume fed by a pump (hydraulics.md §1 and §4): `(V/E)·p' = Q − q_out`.
//!
//! It has two port forms:
//! - as a **line end** the outflow is the port flow `(p − c)/Zc`, so with `c` and the pump flow
//!   held over a step the pressure relaxes exponentially, with time constant `τ = V·Zc/E`, towards
//!   `p∞ = c + Zc·Q`. That is solved exactly, together with the step averages the line needs;
//! - with a **flow port** (a pressure-driven valve drawing `q_out`), the rate is constant over the
//!   step and the pressure changes linearly.
//!
//! Both keep the volume balance exact: pump volume in = outflow + (V/E)·Δp − ΔV_c.
//!
//! **Column separation** (switchable, hydraulics.md §7): the pressure cannot fall below the
//! vapour floor `p_v − p_out`. Where it would, the volume is held at the floor and a vapour
//! cavity `V_c` takes up the flow imbalance, `V_c' = q_out − Q`; it collapses when `V_c`
//! returns to 0, and the liquid goes on from the floor. With `c` and `Q` held over a step each
//! phase is solved exactly (the instant the floor is reached, or the cavity closes, inside the
//! step), so the floor holds at every instant and the balance stays exact.

use serde::{Deserialize, Serialize};

use super::cavitation::Cavitation;
use super::line::{EndError, Port, TlmEnd, finite, positive};
use crate::model::DomainError;

/// The volume and the effective bulk modulus of fluid and walls (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VolumeParams {
    /// V (m³).
    pub volume: f64,
    /// E (Pa).
    pub bulk_modulus: f64,
}

impl VolumeParams {
    /// Half a litre of water (E = 2 GPa).
    pub const DEFAULT: VolumeParams = VolumeParams {
        volume: 5e-4,
        bulk_modulus: 2e9,
    };

    pub fn validate(&self) -> Result<(), DomainError> {
        positive("volume", self.volume)?;
        positive("bulk_modulus", self.bulk_modulus)
    }

    /// The capacitance V/E (m³/Pa).
    pub fn capacitance(&self) -> f64 {
        self.volume / self.bulk_modulus
    }
}

impl Default for VolumeParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PumpedVolume {
    params: VolumeParams,
    /// The pressure p (Pa, gauge): the state.
    pressure: f64,
    /// The pump flow Q into the volume (m³/s): an input held over a step.
    pump_flow: f64,
    /// The pump volume delivered and the volume let out through the port since the start (m³).
    pumped: f64,
    let_out: f64,
    /// The vapour floor (Pa, gauge; −∞ without cavitation) and the cavity (m³).
    floor: f64,
    cavity: f64,
}

/// When a cavity of `volume` (m³) growing at `growth` (m³/s) closes: never if it does not
/// shrink.
fn closing_time(volume: f64, growth: f64) -> f64 {
    if growth < 0.0 {
        volume / -growth
    } else {
        f64::INFINITY
    }
}

/// The pressure along a liquid stretch of `s` seconds from `p0`, relaxing towards `target`
/// with time constant `tau`: its end value and its mean.
fn relax(p0: f64, target: f64, tau: f64, s: f64) -> (f64, f64) {
    let decay = (-s / tau).exp_m1(); // e^{−s/τ} − 1, accurate for s ≪ τ
    let end = p0 + (target - p0) * -decay;
    // Mean of p over the stretch: p∞ + (p0 − p∞)·τ/s·(1 − e^{−s/τ}).
    let mean = target + (p0 - target) * (-decay) * tau / s;
    (end, mean)
}

impl PumpedVolume {
    pub fn new(params: VolumeParams, pressure: f64, pump_flow: f64) -> Result<Self, DomainError> {
        Self::with_cavitation(params, pressure, pump_flow, Cavitation::DEFAULT)
    }

    /// With the vapour floor of `cavitation` (the start pressure must be at or above it).
    pub fn with_cavitation(
        params: VolumeParams,
        pressure: f64,
        pump_flow: f64,
        cavitation: Cavitation,
    ) -> Result<Self, DomainError> {
        params.validate()?;
        cavitation.validate()?;
        finite("volume pressure", pressure)?;
        finite("pump flow", pump_flow)?;
        let floor = cavitation.floor();
        if pressure < floor {
            return Err(DomainError {
                name: "volume pressure",
                value: pressure,
                domain: "at or above the vapour floor vapour_pressure - outlet_pressure (Pa)",
            });
        }
        Ok(Self {
            params,
            pressure,
            pump_flow,
            pumped: 0.0,
            let_out: 0.0,
            floor,
            cavity: 0.0,
        })
    }

    /// The vapour cavity (m³; 0 without cavitation).
    pub fn cavity(&self) -> f64 {
        self.cavity
    }

    pub fn params(&self) -> &VolumeParams {
        &self.params
    }

    pub fn pressure(&self) -> f64 {
        self.pressure
    }

    pub fn pump_flow(&self) -> f64 {
        self.pump_flow
    }

    pub fn set_pump_flow(&mut self, q: f64) -> Result<(), DomainError> {
        finite("pump flow", q)?;
        self.pump_flow = q;
        Ok(())
    }

    /// The liquid stored by compression, (V/E)·p, less the vapour cavity (m³).
    pub fn stored_volume(&self) -> f64 {
        self.params.capacitance() * self.pressure - self.cavity
    }

    /// The volume the pump has delivered since the start (m³).
    pub fn pumped(&self) -> f64 {
        self.pumped
    }

    /// The volume let out through the port since the start (m³).
    pub fn let_out(&self) -> f64 {
        self.let_out
    }

    /// Advances over `h` with the flow port drawing `q_out` (held); returns the new pressure.
    pub fn advance_flow(&mut self, q_out: f64, h: f64) -> Result<f64, EndError> {
        let cap = self.params.capacitance();
        // The cavity's growth rate while the volume is at the floor.
        let growth = q_out - self.pump_flow;
        let mut pressure = self.pressure + (self.pump_flow - q_out) * h / cap;
        let mut cavity = 0.0;
        if self.cavity > 0.0 {
            // At the floor: the cavity grows, or closes at t* and the pressure rises from there.
            let closes = closing_time(self.cavity, growth);
            if closes >= h {
                pressure = self.floor;
                cavity = self.cavity + growth * h;
            } else {
                pressure = self.floor - growth * (h - closes) / cap;
            }
        } else if pressure < self.floor {
            // The floor is reached at t1 within the step; the cavity opens there.
            let reached = (self.pressure - self.floor) * cap / growth;
            pressure = self.floor;
            cavity = growth * (h - reached);
        }
        if !(pressure.is_finite() && q_out.is_finite() && cavity.is_finite()) {
            return Err(EndError(format!(
                "volume: pressure {pressure} is not finite (outflow {q_out}, step {h})"
            )));
        }
        self.pressure = pressure;
        self.cavity = cavity;
        self.pumped += self.pump_flow * h;
        self.let_out += q_out * h;
        Ok(pressure)
    }

    /// The end pressure, cavity and mean pressure of a line-end step with the floor in play
    /// (a cavity open at the start, or the floor reached within the step).
    fn floored_step(&self, target: f64, tau: f64, zc: f64, h: f64) -> (f64, f64, f64) {
        let floor = self.floor;
        // The cavity's growth rate at the floor, q_out − Q = (floor − p∞)/Zc.
        let growth = (floor - target) / zc;
        if self.cavity > 0.0 {
            let closes = closing_time(self.cavity, growth);
            if closes >= h {
                return (floor, self.cavity + growth * h, floor);
            }
            let (end, mean) = relax(floor, target, tau, h - closes);
            return (end, 0.0, (closes * floor + (h - closes) * mean) / h);
        }
        // From above the floor towards p∞ below it: the floor is reached at
        // t1 = τ·ln((p0 − p∞)/(floor − p∞)).
        let reached = tau * ((self.pressure - target) / (floor - target)).ln();
        if reached.is_nan() || reached >= h {
            let (end, mean) = relax(self.pressure, target, tau, h);
            // The floor is reached at the end of the step, or not at all (rounding aside).
            return (end.max(floor), 0.0, mean);
        }
        let (_, mean) = relax(self.pressure, target, tau, reached);
        (
            floor,
            growth * (h - reached),
            (reached * mean + (h - reached) * floor) / h,
        )
    }
}

impl TlmEnd for PumpedVolume {
    fn port(&self, c: f64, zc: f64) -> Port {
        Port {
            pressure: self.pressure,
            flow: (self.pressure - c) / zc,
        }
    }

    fn advance(&mut self, c: f64, zc: f64, h: f64) -> Result<Port, EndError> {
        let tau = self.params.capacitance() * zc;
        let target = c + zc * self.pump_flow;
        let (end, cavity, mean) = if self.cavity > 0.0 || target < self.floor {
            self.floored_step(target, tau, zc, h)
        } else {
            let (end, mean) = relax(self.pressure, target, tau, h);
            (end, 0.0, mean)
        };
        let port = Port {
            pressure: mean,
            flow: (mean - c) / zc,
        };
        if !(end.is_finite() && port.flow.is_finite()) {
            return Err(EndError(format!(
                "volume: pressure {end} is not finite (c = {c}, Zc = {zc}, step {h})"
            )));
        }
        self.pressure = end;
        self.cavity = cavity;
        self.pumped += self.pump_flow * h;
        self.let_out += port.flow * h;
        Ok(port)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact solution against many small explicit steps of the same ODE, and the balance.
    #[test]
    fn the_line_end_step_is_the_exact_solution() {
        let params = VolumeParams::DEFAULT;
        let zc = 3.98e9;
        let (c, q, h) = (3e5, 2e-4, 2e-3);
        let mut v = PumpedVolume::new(params, 1e5, q).unwrap();
        let port = v.advance(c, zc, h).unwrap();

        let (mut p, mut out) = (1e5, 0.0);
        let n = 200_000;
        let dt = h / n as f64;
        for _ in 0..n {
            // Midpoint rule: second order, so 2e5 steps are far below 1e-9 relative.
            let f = |p: f64| (q - (p - c) / zc) / params.capacitance();
            let mid = p + 0.5 * dt * f(p);
            out += dt * (mid - c) / zc;
            p += dt * f(mid);
        }
        assert!(
            (v.pressure() - p).abs() < 1e-9 * p,
            "{} vs {p}",
            v.pressure()
        );
        assert!((port.flow * h - out).abs() < 1e-9 * out.abs());
        let balance = v.pumped() - v.let_out() - (v.stored_volume() - params.capacitance() * 1e5);
        assert!(balance.abs() < 1e-12 * v.pumped(), "balance {balance}");
    }

    /// The floored line-end step (the floor reached inside the step, a cavity growing, then
    /// closing inside a later step) against many small explicit steps of the same piecewise
    /// ODE: the pressure held at the floor while the cavity takes the net outflow.
    #[test]
    fn the_floored_line_end_step_is_the_exact_solution() {
        let cavitation = Cavitation {
            enabled: true,
            ..Cavitation::DEFAULT
        };
        let floor = cavitation.floor();
        let params = VolumeParams::DEFAULT;
        let cap = params.capacitance();
        let zc = 3.98e9;
        let h = 2e-3;
        // p∞ = c + Zc·Q: far below the floor for two steps, then far above it.
        let waves = [-6e5, -6e5, 4e5, 4e5];
        let q = 1e-5;
        let mut v = PumpedVolume::with_cavitation(params, 1e5, q, cavitation).unwrap();
        let (mut p, mut cavity) = (1e5, 0.0);
        let n = 400_000;
        let dt = h / n as f64;
        for c in waves {
            let port = v.advance(c, zc, h).unwrap();
            let mut out = 0.0;
            for _ in 0..n {
                // Euler on the liquid; at the floor the cavity takes the imbalance.
                let rate = (q - (p - c) / zc) / cap;
                if cavity > 0.0 || p + dt * rate < floor {
                    cavity += dt * ((floor - c) / zc - q);
                    p = floor;
                    if cavity < 0.0 {
                        cavity = 0.0;
                    }
                } else {
                    p += dt * rate;
                }
                out += dt * (p - c) / zc;
            }
            assert!(v.pressure() >= floor);
            assert!(
                (v.pressure() - p).abs() < 1e-4 * (p - floor).abs().max(1e3),
                "c = {c}: {} vs {p}",
                v.pressure()
            );
            assert!(
                (v.cavity() - cavity).abs() < 1e-4 * cavity.max(1e-9),
                "c = {c}: cavity {} vs {cavity}",
                v.cavity()
            );
            assert!((port.flow * h - out).abs() < 1e-4 * out.abs(), "c = {c}");
        }
        assert_eq!(v.cavity(), 0.0, "the cavity closed in the last steps");
        let balance = v.pumped() - v.let_out() - (v.stored_volume() - cap * 1e5);
        assert!(balance.abs() < 1e-12 * v.pumped().abs().max(v.let_out().abs()));
        assert!(
            PumpedVolume::with_cavitation(params, 2.0 * floor, q, cavitation).is_err(),
            "a start below the floor"
        );
    }

    #[test]
    fn the_flow_port_keeps_the_balance() {
        let mut v = PumpedVolume::new(VolumeParams::DEFAULT, 0.0, 1e-4).unwrap();
        for k in 0..100 {
            v.advance_flow(5e-5 * (k % 3) as f64, 1e-3).unwrap();
        }
        let balance = v.pumped() - v.let_out() - v.stored_volume();
        assert!(balance.abs() < 1e-15, "{balance}");
        assert!(v.advance_flow(f64::NAN, 1e-3).is_err());
        assert!(
            PumpedVolume::new(
                VolumeParams {
                    volume: -1.0,
                    ..VolumeParams::DEFAULT
                },
                0.0,
                0.0
            )
            .is_err()
        );
    }
}
