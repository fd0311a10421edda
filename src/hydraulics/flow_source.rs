//! A prescribed flow at the end of a line (hydraulics.md §7): the flow `Q(t)` leaving the line
//! through this end is imposed (a pump of fixed delivery, or a valve closing on a schedule), and
//! the port equation gives the pressure, `p = c − Zc·Q`. The step averages are exact: `Q(t)` is
//! piecewise linear and its mean over a step is integrated in closed form.

use serde::{Deserialize, Serialize};

use super::cavitation::{Cavitation, EndStep, end_step};
use super::line::{EndError, Port, TlmEnd, finite};
use crate::model::DomainError;

/// The flow out of the line through this end (m³/s) as a function of time (s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FlowSchedule {
    Constant(f64),
    /// From `from` to `to`, linearly over `[start, start + duration]` (`duration` 0: a step).
    Ramp {
        from: f64,
        to: f64,
        start: f64,
        duration: f64,
    },
}

impl FlowSchedule {
    /// A closure from `flow` to 0 starting at `start`, over `duration` (0: instant).
    pub const fn closure(flow: f64, start: f64, duration: f64) -> Self {
        FlowSchedule::Ramp {
            from: flow,
            to: 0.0,
            start,
            duration,
        }
    }

    pub fn validate(&self) -> Result<(), DomainError> {
        match *self {
            FlowSchedule::Constant(q) => finite("flow (m³/s)", q),
            FlowSchedule::Ramp {
                from,
                to,
                start,
                duration,
            } => {
                finite("flow before the ramp (m³/s)", from)?;
                finite("flow after the ramp (m³/s)", to)?;
                finite("ramp start (s)", start)?;
                if !(duration.is_finite() && duration >= 0.0) {
                    return Err(DomainError {
                        name: "ramp duration",
                        value: duration,
                        domain: "a finite number >= 0 (s)",
                    });
                }
                Ok(())
            }
        }
    }

    /// `Q(t)`.
    pub fn flow(&self, t: f64) -> f64 {
        match *self {
            FlowSchedule::Constant(q) => q,
            FlowSchedule::Ramp {
                from,
                to,
                start,
                duration,
            } => {
                if t < start {
                    from
                } else if t >= start + duration {
                    to
                } else {
                    from + (to - from) * (t - start) / duration
                }
            }
        }
    }

    /// `∫ Q dt` from 0 to `t`.
    fn volume(&self, t: f64) -> f64 {
        match *self {
            FlowSchedule::Constant(q) => q * t,
            FlowSchedule::Ramp {
                from,
                to,
                start,
                duration,
            } => {
                let before = from * t.min(start);
                let within = (t.min(start + duration) - start).max(0.0);
                let ramp = if duration > 0.0 {
                    within * (from + 0.5 * (to - from) * within / duration)
                } else {
                    0.0
                };
                let after = to * (t - start - duration).max(0.0);
                before + ramp + after
            }
        }
    }

    /// The mean of `Q` over `[t, t + h]`.
    pub fn mean(&self, t: f64, h: f64) -> f64 {
        match *self {
            FlowSchedule::Constant(q) => q,
            _ => (self.volume(t + h) - self.volume(t)) / h,
        }
    }
}

/// The prescribed-flow end, with its clock.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PrescribedFlow {
    schedule: FlowSchedule,
    time: f64,
    /// The volume drawn by the schedule since the start (m³).
    drawn: f64,
    /// The vapour floor (Pa, gauge; −∞ without cavitation) and the cavity at this end (m³).
    floor: f64,
    cavity: f64,
}

impl PrescribedFlow {
    pub fn new(schedule: FlowSchedule) -> Result<Self, DomainError> {
        Self::with_cavitation(schedule, Cavitation::DEFAULT)
    }

    /// With the vapour floor of `cavitation` at this end (a valve drawing more than the line
    /// brings in when the pressure is at the floor opens a cavity there, DVCM).
    pub fn with_cavitation(
        schedule: FlowSchedule,
        cavitation: Cavitation,
    ) -> Result<Self, DomainError> {
        schedule.validate()?;
        cavitation.validate()?;
        Ok(Self {
            schedule,
            time: 0.0,
            drawn: 0.0,
            floor: cavitation.floor(),
            cavity: 0.0,
        })
    }

    /// The vapour cavity at this end (m³).
    pub fn cavity(&self) -> f64 {
        self.cavity
    }

    pub fn schedule(&self) -> &FlowSchedule {
        &self.schedule
    }

    /// The volume drawn by the schedule (m³): what left the line plus the cavity's growth.
    pub fn drawn(&self) -> f64 {
        self.drawn
    }
}

impl TlmEnd for PrescribedFlow {
    fn port(&self, c: f64, zc: f64) -> Port {
        let q = self.schedule.flow(self.time);
        Port {
            pressure: c - zc * q,
            flow: -q,
        }
    }

    fn advance(&mut self, c: f64, zc: f64, h: f64) -> Result<Port, EndError> {
        let q = self.schedule.mean(self.time, h);
        let (pressure, cavity) = match end_step(c, zc, self.cavity, self.floor, h, |w| w - zc * q) {
            EndStep::Liquid { wave } => (wave - zc * q, 0.0),
            // The schedule draws on at the floor; the cavity takes what the line does not bring.
            EndStep::Vapour => (self.floor, self.cavity + h * (q + (self.floor - c) / zc)),
        };
        let flow = (pressure - c) / zc;
        if !(pressure.is_finite() && flow.is_finite()) {
            return Err(EndError(format!(
                "prescribed flow: pressure {pressure} Pa is not finite (c = {c} Pa, \
                 Zc = {zc} Pa·s/m³, Q = {q} m³/s)"
            )));
        }
        self.time += h;
        self.drawn += q * h;
        self.cavity = cavity;
        Ok(Port { pressure, flow })
    }
}
