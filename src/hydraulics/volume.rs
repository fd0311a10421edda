//! A compliant volume fed by a pump (hydraulics.md §1 and §4): `(V/E)·p' = Q − q_out`.
//!
//! It has two port forms:
//! - as a **line end** the outflow is the port flow `(p − c)/Zc`, so with `c` and the pump flow
//!   held over a step the pressure relaxes exponentially, with time constant `τ = V·Zc/E`, towards
//!   `p∞ = c + Zc·Q`. That is solved exactly, together with the step averages the line needs;
//! - with a **flow port** (a pressure-driven valve drawing `q_out`), the rate is constant over the
//!   step and the pressure changes linearly.
//!
//! Both keep the volume balance exact: pump volume in = outflow + (V/E)·Δp.

use serde::{Deserialize, Serialize};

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
}

impl PumpedVolume {
    pub fn new(params: VolumeParams, pressure: f64, pump_flow: f64) -> Result<Self, DomainError> {
        params.validate()?;
        finite("volume pressure", pressure)?;
        finite("pump flow", pump_flow)?;
        Ok(Self {
            params,
            pressure,
            pump_flow,
            pumped: 0.0,
            let_out: 0.0,
        })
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

    /// The fluid stored by compression, (V/E)·p (m³).
    pub fn stored_volume(&self) -> f64 {
        self.params.capacitance() * self.pressure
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
        let pressure = self.pressure + (self.pump_flow - q_out) * h / self.params.capacitance();
        if !(pressure.is_finite() && q_out.is_finite()) {
            return Err(EndError(format!(
                "volume: pressure {pressure} is not finite (outflow {q_out}, step {h})"
            )));
        }
        self.pressure = pressure;
        self.pumped += self.pump_flow * h;
        self.let_out += q_out * h;
        Ok(pressure)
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
        let decay = (-h / tau).exp_m1(); // e^{−h/τ} − 1, accurate for h ≪ τ
        let end = self.pressure + (target - self.pressure) * -decay;
        // Mean of p over the step: p∞ + (p0 − p∞)·τ/h·(1 − e^{−h/τ}).
        let mean = target + (self.pressure - target) * (-decay) * tau / h;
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
