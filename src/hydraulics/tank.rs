//! A tank (hydraulics.md §4): a reservoir large enough that its pressure does not depend on the
//! flow. As a line end it imposes `p = p_t`, so the port equation gives `q = (p_t − c)/Zc`.

use serde::{Deserialize, Serialize};

use super::line::{EndError, Port, TlmEnd, finite};
use crate::model::DomainError;

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Tank {
    /// The tank pressure p_t (Pa, gauge); an input that may change between steps.
    pressure: f64,
    /// The volume delivered into the line since the start (m³).
    delivered: f64,
}

impl Tank {
    pub fn new(pressure: f64) -> Result<Self, DomainError> {
        finite("tank pressure", pressure)?;
        Ok(Self {
            pressure,
            delivered: 0.0,
        })
    }

    pub fn pressure(&self) -> f64 {
        self.pressure
    }

    /// Sets the tank pressure for the following steps.
    pub fn set_pressure(&mut self, pressure: f64) -> Result<(), DomainError> {
        finite("tank pressure", pressure)?;
        self.pressure = pressure;
        Ok(())
    }

    /// The volume the tank has delivered into the line (m³).
    pub fn delivered(&self) -> f64 {
        self.delivered
    }
}

impl TlmEnd for Tank {
    fn port(&self, c: f64, zc: f64) -> Port {
        Port {
            pressure: self.pressure,
            flow: (self.pressure - c) / zc,
        }
    }

    fn advance(&mut self, c: f64, zc: f64, h: f64) -> Result<Port, EndError> {
        let port = self.port(c, zc);
        if !port.flow.is_finite() {
            return Err(EndError(format!(
                "tank: flow (p_t − c)/Zc = {} is not finite (c = {c}, Zc = {zc})",
                port.flow
            )));
        }
        self.delivered += port.flow * h;
        Ok(port)
    }
}
