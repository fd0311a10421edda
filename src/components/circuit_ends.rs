//! The valve FMUs of `relief_valve_port` as circuit components of `crate::hydraulics::circuit`
//! (a valve at the end of a native line): the very adapters the FMUs run, driven through the
//! model contract as a master drives them (set inputs, step, read outputs). And the native runs
//! of the quarter-wave and split thesis systems, from their one description in
//! [`circuits`].

use crate::fmi::model_interface::{FmiModel, Kind, ModelError};
use crate::hydraulics::PoppetValve;
use crate::hydraulics::circuit::{LineCircuit, PressureDriven as PressureDrivenEnd};
use crate::hydraulics::line::{EndError, Port, TlmEnd};
use crate::hydraulics::moc_line::MocLine;
use crate::hydraulics::pipe::TlmLine;
use crate::hydraulics::pipe_file::PipeSpec;
use crate::hydraulics::si_params::SiShape;
use crate::hydraulics::stability::{Equilibrium, LinearValve, QuarterWave};
use crate::hydraulics::tank::Tank;

use super::circuits::{self, QuarterWaveCase};
pub use super::circuits::{THESIS_SPLIT_STEP, thesis_pump_flow};
use super::relief_valve_port::{PortFmu, PressureDriven, Tlm};
use super::si_variables::{ShapeSettings, SiVar};
use super::system_run::NativeRun;

fn end_error(e: ModelError) -> EndError {
    EndError(e.0)
}

/// Sets the valve's SI parameters on an adapter, its shape (hydraulics.md §6) included: the
/// stop and cap switches (on where `v.shape` has them finite) and the values behind them.
/// The shape's whole domain is checked when the adapter is initialized.
fn set_valve<M: FmiModel<Key = SiVar>>(m: &mut M, v: &PoppetValve) -> Result<(), ModelError> {
    let shape = ShapeSettings::of(&v.shape);
    for (key, on) in [
        (SiVar::LiftStop, shape.lift_stop),
        (SiVar::AreaCapped, shape.area_capped),
    ] {
        m.set_integer(key, i32::from(on))?;
    }
    let [a1, a2, a3] = shape.area_coefficients;
    let [b1, b2] = shape.discharge_coefficients;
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
        (SiVar::MaxLift, shape.max_lift),
        (SiVar::StopRestitution, shape.stop_restitution),
        (SiVar::AreaCoefficient1, a1),
        (SiVar::AreaCoefficient2, a2),
        (SiVar::AreaCoefficient3, a3),
        (SiVar::AreaCap, shape.area_cap),
        (SiVar::DischargeCoefficient1, b1),
        (SiVar::DischargeCoefficient2, b2),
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

/// The quarter-wave circuit with the user's valve and pipe (`valve circuit --params --pipe`):
/// tank → method-of-characteristics line ([`MocLine`], the pipe's friction, reaches and
/// cavitation) → TLM valve, communication step T/`steps_per_delay` (a whole multiple of the
/// reaches, [`PipeSpec::check_steps_per_delay`]). The linearisation returned carries the pipe's
/// friction ([`PipeSpec::pipe_friction`], `None` for a lossless pipe). With `kick` the run starts
/// at its operating point: the valve open at the equilibrium behind the line's mean friction
/// drop ([`QuarterWave::operating`]), the line in the steady flow of that equilibrium with its
/// friction profile, the lift disturbed by the relative `kick`; with `None`, from rest (valve
/// shut, line at the tank pressure). The valve and the pipe must carry one fluid (the same
/// density). A real valve's shape (hydraulics.md §6) reaches the valve FMU ([`set_valve`]);
/// the linearisation is the thesis valve's, so the start at the equilibrium (and the linear
/// analysis) is refused for a shape that moves it (f(x), Cd(x), or a stop at or below the open
/// lift), which runs from rest.
pub fn quarter_wave_pipe(
    valve: &PoppetValve,
    pipe: &PipeSpec,
    tank_pressure: f64,
    steps_per_delay: f64,
    kick: Option<f64>,
) -> Result<(LineCircuit<Tank, TlmValve, MocLine>, QuarterWave), String> {
    let linear = pipe_linearisation(valve, pipe, tank_pressure)?;
    pipe.check_steps_per_delay(steps_per_delay)
        .map_err(|e| e.to_string())?;
    let params = pipe.moc_params();
    let (flow, lift) = match kick {
        Some(kick) => {
            let eq = linear_equilibrium(valve, &linear, pipe.length)?;
            (eq.flow, eq.lift * (1.0 + kick))
        }
        None => (0.0, 0.0),
    };
    let line = MocLine::new(params, tank_pressure, flow).map_err(|e| e.to_string())?;
    let [_, c2] = line.wave_variables();
    let end = TlmValve::new(
        valve,
        lift,
        0.0,
        [(SiVar::Wave, c2), (SiVar::Impedance, line.impedance())],
    )
    .map_err(|e| e.0)?;
    let tank = Tank::new(tank_pressure).map_err(|e| e.to_string())?;
    let step = params.line.delay() / steps_per_delay;
    let circuit = LineCircuit::new(tank, line, end, step).map_err(|e| e.to_string())?;
    Ok((circuit, linear))
}

/// The linearisation of [`quarter_wave_pipe`]'s circuit alone (`valve circuit --stability
/// --pipe`), which needs no communication step: the pipe's friction included, a valve whose
/// shape moves its open equilibrium refused.
pub fn quarter_wave_pipe_linear(
    valve: &PoppetValve,
    pipe: &PipeSpec,
    tank_pressure: f64,
) -> Result<QuarterWave, String> {
    let linear = pipe_linearisation(valve, pipe, tank_pressure)?;
    linear_equilibrium(valve, &linear, pipe.length)?;
    Ok(linear)
}

/// Checks valve and pipe (one fluid) and linearises them about the tank pressure.
fn pipe_linearisation(
    valve: &PoppetValve,
    pipe: &PipeSpec,
    tank_pressure: f64,
) -> Result<QuarterWave, String> {
    valve.validate().map_err(|e| e.to_string())?;
    pipe.validate().map_err(|e| e.to_string())?;
    if (valve.density - pipe.density).abs() > 1e-12 * pipe.density {
        return Err(format!(
            "the valve's density = {} kg/m3 and the pipe's density = {} kg/m3 differ: the \
             circuit carries one fluid",
            valve.density, pipe.density
        ));
    }
    let lossless = QuarterWave::new(
        LinearValve::from(valve),
        pipe.line_impedance(),
        tank_pressure,
    )
    .map_err(|e| e.to_string())?;
    Ok(match pipe.pipe_friction(true) {
        Some(friction) => lossless.with_friction(friction),
        None => lossless,
    })
}

/// The open equilibrium behind the line's mean friction drop, refused for a valve whose shape
/// moves it (the linearisation is the thesis valve's).
fn linear_equilibrium(
    valve: &PoppetValve,
    linear: &QuarterWave,
    length: f64,
) -> Result<Equilibrium, String> {
    let eq = linear.operating(length);
    if !linear_as_thesis(&valve.shape, eq.lift) {
        return Err(format!(
            "the valve's shape (area_coefficients, discharge_coefficients, or max_lift = {} m \
             at or below the open lift {} m) moves its open equilibrium, which the \
             linearisation does not include yet: start from rest",
            valve.shape.max_lift, eq.lift
        ));
    }
    Ok(eq)
}

/// Whether a valve of this shape has the thesis valve's open equilibrium and linearisation at
/// the lift `lift` (m): f ≡ 1, a constant Cd, and no stop at or below the lift.
fn linear_as_thesis(shape: &SiShape, lift: f64) -> bool {
    shape.area_coefficients == [0.0; 3]
        && shape.discharge_coefficients == [0.0; 2]
        && shape.max_lift > lift
}

/// The split thesis system of [`circuits::thesis_split`] with communication step `step`, run
/// natively: what the ThesisSplit system file runs.
pub fn thesis_split(step: f64) -> Result<NativeRun, String> {
    NativeRun::new(&circuits::thesis_split(step)).map_err(|e| e.0)
}
