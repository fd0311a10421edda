//! The valve FMUs of `relief_valve_port` as circuit components of `crate::hydraulics::circuit`
//! (a valve at the end of a native line): the very adapters the FMUs run, driven through the
//! model contract as a master drives them (set inputs, step, read outputs). And the native runs
//! of the quarter-wave and split thesis systems, from their one description in
//! [`circuits`].

use crate::fmi::model_interface::{FmiModel, Kind, ModelError};
use crate::hydraulics::PoppetValve;
use crate::hydraulics::circuit::PressureDriven as PressureDrivenEnd;
use crate::hydraulics::line::{EndError, Port, TlmEnd};
use crate::hydraulics::stability::QuarterWave;

use super::circuits::{self, QuarterWaveCase};
pub use super::circuits::{THESIS_SPLIT_STEP, thesis_pump_flow};
use super::relief_valve_port::{PortFmu, PressureDriven, Tlm};
use super::si_variables::SiVar;
use super::system_run::NativeRun;

fn end_error(e: ModelError) -> EndError {
    EndError(e.0)
}

/// Sets the valve's SI parameters on an adapter.
fn set_valve<M: FmiModel<Key = SiVar>>(m: &mut M, v: &PoppetValve) -> Result<(), ModelError> {
    for (key, value) in [
        (SiVar::Mass, v.mass),
        (SiVar::Stiffness, v.stiffness),
        (SiVar::Damping, v.damping),
        (SiVar::SetPressure, v.set_pressure),
        (SiVar::SeatDiameter, v.seat_diameter),
        (SiVar::DischargeCoefficient, v.discharge_coefficient),
        (SiVar::Density, v.density),
        (SiVar::Restitution, v.restitution),
        (SiVar::BypassTolerance, v.bypass_tolerance),
    ] {
        m.set_real(key, value)?;
    }
    Ok(())
}

/// A port valve FMU with its clock.
#[derive(Debug, Clone)]
pub struct ValveEnd<M> {
    pub fmu: M,
    time: f64,
}

impl<M: FmiModel<Key = SiVar>> ValveEnd<M> {
    /// The valve at lift `lift` (m) and velocity `velocity` (m/s), initialized at time 0 with
    /// the given inputs.
    pub fn new(
        valve: &PoppetValve,
        lift: f64,
        velocity: f64,
        inputs: [(SiVar, f64); 2],
    ) -> Result<Self, ModelError> {
        let mut fmu = M::new(Kind::CoSimulation);
        set_valve(&mut fmu, valve)?;
        fmu.set_real(SiVar::Lift, lift)?;
        fmu.set_real(SiVar::Velocity, velocity)?;
        for (key, value) in inputs {
            fmu.set_real(key, value)?;
        }
        fmu.initialize(0.0)?;
        Ok(Self { fmu, time: 0.0 })
    }

    pub fn lift(&self) -> f64 {
        self.fmu.get_real(SiVar::Lift).unwrap_or(f64::NAN)
    }

    pub fn impacts(&self) -> i32 {
        self.fmu.get_integer(SiVar::ImpactCount).unwrap_or(0)
    }

    fn step(&mut self, inputs: [(SiVar, f64); 2], h: f64) -> Result<(), EndError> {
        for (key, value) in inputs {
            self.fmu.set_real(key, value).map_err(end_error)?;
        }
        self.fmu
            .do_step(self.time, self.time + h, false)
            .map_err(end_error)?;
        self.time += h;
        Ok(())
    }
}

/// The TLM valve at the far end of a line: after a step it reports the step means of its port
/// (`mean_pressure`, `mean_flow`, from the integrated vented volume), so the line's
/// `Sampling::Mean` exchange is exactly conservative.
pub type TlmValve = ValveEnd<PortFmu<Tlm>>;

fn tlm_port(fmu: &PortFmu<Tlm>) -> Port {
    Port {
        pressure: fmu.get_real(SiVar::Pressure).unwrap_or(f64::NAN),
        flow: -fmu.get_real(SiVar::ValveFlow).unwrap_or(f64::NAN),
    }
}

impl TlmEnd for TlmValve {
    fn port(&self, c: f64, zc: f64) -> Port {
        let mut fmu = self.fmu.clone();
        if fmu.set_real(SiVar::Wave, c).is_err() || fmu.set_real(SiVar::Impedance, zc).is_err() {
            return Port {
                pressure: f64::NAN,
                flow: f64::NAN,
            };
        }
        tlm_port(&fmu)
    }

    fn advance(&mut self, c: f64, zc: f64, h: f64) -> Result<Port, EndError> {
        self.step([(SiVar::Wave, c), (SiVar::Impedance, zc)], h)?;
        Ok(Port {
            pressure: self.fmu.get_real(SiVar::MeanPressure).map_err(end_error)?,
            flow: -self.fmu.get_real(SiVar::MeanFlow).map_err(end_error)?,
        })
    }
}

/// The pressure-driven valve on a volume's flow port (back pressure 0).
pub type PressureValve = ValveEnd<PortFmu<PressureDriven>>;

impl PressureDrivenEnd for PressureValve {
    fn flow(&self, p: f64) -> f64 {
        let mut fmu = self.fmu.clone();
        match fmu.set_real(SiVar::InletPressure, p) {
            Ok(()) => fmu.get_real(SiVar::ValveFlow).unwrap_or(f64::NAN),
            Err(_) => f64::NAN,
        }
    }

    fn advance(&mut self, p: f64, h: f64) -> Result<f64, EndError> {
        self.step([(SiVar::InletPressure, p), (SiVar::BackPressure, 0.0)], h)?;
        self.fmu.get_real(SiVar::ValveFlow).map_err(end_error)
    }
}

/// The quarter-wave circuit of [`circuits::quarter_wave`], run natively: tank → line
/// (`LineParams::DEFAULT` but for its length) → TLM valve, at the valve's open equilibrium
/// for the tank pressure with the lift disturbed by the relative `kick`, or with `kick = None`
/// from rest (the valve shut, the line at the tank pressure: what QuarterWave.ssp does);
/// communication step T/`steps_per_delay`. With the linearisation about that equilibrium.
pub fn quarter_wave(
    length: f64,
    tank_pressure: f64,
    steps_per_delay: f64,
    kick: Option<f64>,
) -> Result<(NativeRun, QuarterWave), String> {
    let case = QuarterWaveCase {
        length,
        tank_pressure,
        steps_per_delay,
        kick,
    };
    let linear = case.linearisation().map_err(|e| e.0)?;
    let run = NativeRun::new(&circuits::quarter_wave(&case).map_err(|e| e.0)?).map_err(|e| e.0)?;
    Ok((run, linear))
}

/// The split thesis system of [`circuits::thesis_split`] with communication step `step`, run
/// natively: what the ThesisSplit system file runs.
pub fn thesis_split(step: f64) -> Result<NativeRun, String> {
    NativeRun::new(&circuits::thesis_split(step)).map_err(|e| e.0)
}
