//! Circuits coupled in one process, exactly as a fixed-step co-simulation master couples the
//! same components as FMUs: at each communication point every component first receives what
//! the others output at the end of the last step, then all take the step with their inputs held
//! (Jacobi). It couples the library's own components (no FMI), for the tests and benchmarks of
//! the pipe models; the native reference of the system files, which runs the FMUs' adapters
//! from the systems' one description, is `crate::components::system_run::NativeRun`. It owns
//! no equation of its own, only the exchange.
//!
//! Two couplings:
//! - [`LineCircuit`]: a line with a [`TlmEnd`] at each port (tank → line → TLM valve, or
//!   pump-fed volume → line → tank);
//! - [`VolumeCircuit`]: a pump-fed volume with a valve on its flow port (the thesis model split
//!   into two components).

use serde::Serialize;

use super::line::{EndError, Line, LineError, Port, TlmEnd, positive};
use super::pipe::TlmLine;
use super::volume::PumpedVolume;
use crate::model::DomainError;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CircuitError {
    #[error(transparent)]
    Domain(#[from] DomainError),
    #[error("line: {0}")]
    Line(#[from] LineError),
    #[error("at t = {time} s, {component}: {error}")]
    End {
        time: f64,
        component: &'static str,
        error: EndError,
    },
}

/// The volumes that crossed the circuit's boundaries and those stored in it (m³).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Balance {
    /// Into the line through port 1 and port 2, from the ends' step averages.
    pub into_port: [f64; 2],
    /// Stored in the line by compression.
    pub line_stored: f64,
}

/// A line with a component at each end; the line is any pipe model behind the TLM contract
/// (the lossless [`Line`] unless said otherwise).
#[derive(Debug, Clone)]
pub struct LineCircuit<A, B, L = Line> {
    pub upstream: A,
    pub line: L,
    pub downstream: B,
    step: f64,
    steps: u64,
    /// What the ends output at the last communication point (their averages over the last
    /// step; before the first step, their ports at the start).
    ports: [Port; 2],
    /// The flows into the line summed over the steps the line has received.
    received: [f64; 2],
    /// The same, over all steps the ends have taken.
    taken: [f64; 2],
}

impl<A: TlmEnd, B: TlmEnd, L: TlmLine> LineCircuit<A, B, L> {
    /// Couples the components for a run with communication step `step`. As a master's
    /// initialisation does, the ends first see the line's initial wave variables.
    pub fn new(upstream: A, line: L, downstream: B, step: f64) -> Result<Self, CircuitError> {
        line.check_step(step)?;
        let [c1, c2] = line.wave_variables();
        let zc = line.impedance();
        let ports = [upstream.port(c1, zc), downstream.port(c2, zc)];
        Ok(Self {
            upstream,
            line,
            downstream,
            step,
            steps: 0,
            ports,
            received: [0.0; 2],
            taken: [0.0; 2],
        })
    }

    pub fn time(&self) -> f64 {
        self.steps as f64 * self.step
    }

    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// What the ends output at the last communication point.
    pub fn ports(&self) -> [Port; 2] {
        self.ports
    }

    /// One communication step.
    pub fn step(&mut self) -> Result<(), CircuitError> {
        let h = self.step;
        let time = self.time();
        let [c1, c2] = self.line.wave_variables();
        let zc = self.line.impedance();
        if self.steps > 0 {
            for (sum, port) in self.received.iter_mut().zip(&self.ports) {
                *sum += port.flow * h;
            }
        }
        self.line.advance(h, self.ports)?;
        let end = |component, error| CircuitError::End {
            time,
            component,
            error,
        };
        let a = self
            .upstream
            .advance(c1, zc, h)
            .map_err(|e| end("upstream", e))?;
        let b = self
            .downstream
            .advance(c2, zc, h)
            .map_err(|e| end("downstream", e))?;
        self.ports = [a, b];
        for (sum, port) in self.taken.iter_mut().zip(&self.ports) {
            *sum += port.flow * h;
        }
        self.steps += 1;
        Ok(())
    }

    /// Steps until `t_end` (the last step ends at the first communication point at or past it).
    pub fn run_until(&mut self, t_end: f64, each: impl FnMut(&Self)) -> Result<(), CircuitError> {
        run_stepped(self, t_end, Self::time, Self::step, each)
    }

    /// The volume balance as of the last step the line has received.
    pub fn balance(&self) -> Balance {
        Balance {
            into_port: self.received,
            line_stored: self.line.stored_volume(),
        }
    }

    /// The volumes the ends let into the line over all steps taken (m³).
    pub fn delivered(&self) -> [f64; 2] {
        self.taken
    }
}

/// A component that draws a flow from a volume at the pressure it is given, held over a step
/// (the pressure-driven valve).
pub trait PressureDriven {
    /// The flow drawn at the present state with inlet pressure `p` (before a step).
    fn flow(&self, p: f64) -> f64;
    /// Advances over `h` with `p` held; returns the flow it outputs at the end of the step.
    fn advance(&mut self, p: f64, h: f64) -> Result<f64, EndError>;
}

/// A pump-fed volume with a pressure-driven component on its flow port.
#[derive(Debug, Clone)]
pub struct VolumeCircuit<V> {
    pub volume: PumpedVolume,
    pub valve: V,
    step: f64,
    steps: u64,
    /// The outputs at the last communication point: the volume's pressure, the valve's flow.
    pressure: f64,
    flow: f64,
}

impl<V: PressureDriven> VolumeCircuit<V> {
    pub fn new(volume: PumpedVolume, valve: V, step: f64) -> Result<Self, CircuitError> {
        positive("communication step", step)?;
        let pressure = volume.pressure();
        let flow = valve.flow(pressure);
        Ok(Self {
            volume,
            valve,
            step,
            steps: 0,
            pressure,
            flow,
        })
    }

    pub fn time(&self) -> f64 {
        self.steps as f64 * self.step
    }

    /// The volume's pressure and the valve's flow at the last communication point.
    pub fn outputs(&self) -> (f64, f64) {
        (self.pressure, self.flow)
    }

    pub fn step(&mut self) -> Result<(), CircuitError> {
        let (h, time) = (self.step, self.time());
        let end = |component, error| CircuitError::End {
            time,
            component,
            error,
        };
        let pressure = self
            .volume
            .advance_flow(self.flow, h)
            .map_err(|e| end("volume", e))?;
        let flow = self
            .valve
            .advance(self.pressure, h)
            .map_err(|e| end("valve", e))?;
        (self.pressure, self.flow) = (pressure, flow);
        self.steps += 1;
        Ok(())
    }

    pub fn run_until(&mut self, t_end: f64, each: impl FnMut(&Self)) -> Result<(), CircuitError> {
        run_stepped(self, t_end, Self::time, Self::step, each)
    }
}

/// Steps a circuit until `t_end` (the last step ends at the first communication point at or past
/// it), showing `each` the start and every step: the one loop of both circuits.
fn run_stepped<C>(
    circuit: &mut C,
    t_end: f64,
    time: impl Fn(&C) -> f64,
    mut step: impl FnMut(&mut C) -> Result<(), CircuitError>,
    mut each: impl FnMut(&C),
) -> Result<(), CircuitError> {
    positive("end time", t_end)?;
    each(circuit);
    while time(circuit) < t_end * (1.0 - 1e-12) {
        step(circuit)?;
        each(circuit);
    }
    Ok(())
}
