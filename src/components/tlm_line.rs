//! The TLM line as a Co-Simulation FMU: inputs the two ends' step-mean pressure and flow,
//! outputs the wave variables and Zc for the ends, with the delay buffer inside. A
//! communication step longer than half the delay, or one that changes, is refused with the
//! reason.
//!
//! Behind it runs one of two pipe models ([`Pipe`]): with friction `none`, one reach and
//! cavitation off (the defaults) the lossless delay [`Line`], exactly as before the friction
//! parameters existed; otherwise the method of characteristics [`MocLine`] with N reaches,
//! friction and column separation. The lossless line stays the default not only because it is
//! bit-identical to the old FMU: it interpolates its delay and so takes any step h <= T/2,
//! where the MOC line needs the reach time L/(N·a) to be a whole number of steps; a system
//! whose step does not divide the delay keeps running.

use serde::{Deserialize, Serialize};

use super::cavitation_rows::{CavitationKeys, cavity_row, outlet_row, switch_row, vapour_row};
use super::units::PIPE_UNITS as UNITS;
use super::units::{
    CAVITATION, Domain, FRICTION_MODEL, SAMPLING, check, enumeration_parameter, integer_parameter,
    item_of, name_of, not_integer, not_settable, refuse_combination, si,
};
use crate::fmi::description::{Capabilities, Description, Experiment};
use crate::fmi::model_interface::{FmiModel, Kind, ModelError, StepOutcome};
use crate::fmi::variables::{self, Variable, input, output, parameter, time};
use crate::hydraulics::cavitation::Cavitation;
use crate::hydraulics::friction::{FrictionModel, FrictionParams};
use crate::hydraulics::line::{Line, LineParams, Port, Sampling};
use crate::hydraulics::moc_line::{MocLine, MocParams};
use crate::hydraulics::pipe::TlmLine;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Var {
    Time,
    Length,
    Diameter,
    WaveSpeed,
    Density,
    InitialPressure,
    InitialFlow,
    Port1Sampling,
    Port2Sampling,
    P1,
    Q1,
    P2,
    Q2,
    C1,
    C2,
    Zc,
    Delay,
    StoredVolume,
    Friction,
    Reaches,
    Viscosity,
    Roughness,
    CavitationSwitch,
    VapourPressure,
    OutletPressure,
    CavityVolume,
}

const L: LineParams = LineParams::DEFAULT;
const F: FrictionParams = FrictionParams::DEFAULT;
const CAVITATION_KEYS: CavitationKeys<Var> = CavitationKeys {
    switch: Var::CavitationSwitch,
    vapour: Var::VapourPressure,
    outlet: Var::OutletPressure,
};

/// The most reaches a line may have (the MOC line keeps two wave rings per reach).
pub const MAX_REACHES: i32 = 100_000;
/// The most wave cells the MOC line may hold, reaches × (steps per reach + 1) × 2: a step far
/// shorter than the reach time would otherwise ask for gigabytes.
pub const MAX_CELLS: f64 = 1.6e7;

pub const VARIABLES: &[Variable<Var>] = &[
    time(Var::Time, 0),
    si(
        parameter(Var::Length, "length", 1, L.length, "pipe length L (> 0)"),
        "m",
    ),
    si(
        parameter(
            Var::Diameter,
            "diameter",
            2,
            L.diameter,
            "inner diameter (> 0)",
        ),
        "m",
    ),
    si(
        parameter(
            Var::WaveSpeed,
            "wave_speed",
            3,
            L.wave_speed,
            "speed of sound in the filled pipe a (> 0)",
        ),
        "m/s",
    ),
    si(
        parameter(Var::Density, "density", 4, L.density, "fluid density (> 0)"),
        "kg/m3",
    ),
    si(
        parameter(
            Var::InitialPressure,
            "initial_pressure",
            5,
            0.0,
            "pressure of the line at rest at the start",
        ),
        "Pa",
    ),
    si(
        parameter(
            Var::InitialFlow,
            "initial_flow",
            6,
            0.0,
            "uniform flow from port 1 to port 2 at the start",
        ),
        "m3/s",
    ),
    enumeration_parameter(
        Var::Port1Sampling,
        "port1_sampling",
        16,
        SAMPLING.name,
        0,
        "what the end at port 1 reports: mean (means over the step) or point (values at its end)",
    ),
    enumeration_parameter(
        Var::Port2Sampling,
        "port2_sampling",
        17,
        SAMPLING.name,
        0,
        "what the end at port 2 reports: mean (means over the step) or point (values at its end)",
    ),
    si(
        input(
            Var::P1,
            "p1",
            7,
            0.0,
            "mean pressure at port 1 over the last step",
        ),
        "Pa",
    ),
    si(
        input(
            Var::Q1,
            "q1",
            8,
            0.0,
            "mean flow into the line at port 1 over the last step",
        ),
        "m3/s",
    ),
    si(
        input(
            Var::P2,
            "p2",
            9,
            0.0,
            "mean pressure at port 2 over the last step",
        ),
        "Pa",
    ),
    si(
        input(
            Var::Q2,
            "q2",
            10,
            0.0,
            "mean flow into the line at port 2 over the last step",
        ),
        "m3/s",
    ),
    si(
        output(
            Var::C1,
            "c1",
            11,
            &[],
            "wave variable at port 1 for the coming step: p1 = c1 + Zc*q1",
        ),
        "Pa",
    ),
    si(
        output(
            Var::C2,
            "c2",
            12,
            &[],
            "wave variable at port 2 for the coming step: p2 = c2 + Zc*q2",
        ),
        "Pa",
    ),
    si(
        output(
            Var::Zc,
            "zc",
            13,
            &[],
            "characteristic impedance rho*a/area",
        ),
        "Pa.s/m3",
    ),
    si(output(Var::Delay, "delay", 14, &[], "delay T = L/a"), "s"),
    si(
        output(
            Var::StoredVolume,
            "stored_volume",
            15,
            &[],
            "fluid stored by compression, as of the last step whose port means the line has received",
        ),
        "m3",
    ),
    enumeration_parameter(
        Var::Friction,
        "friction_model",
        18,
        FRICTION_MODEL.name,
        0,
        "wall friction: none (lossless), steady (Darcy-Weisbach) or unsteady (plus Zielke's frequency-dependent term)",
    ),
    integer_parameter(
        Var::Reaches,
        "reaches",
        19,
        1,
        "number of reaches N of the method of characteristics (1 ... 100000); the reach time L/(N*a) must be a whole number of communication steps unless the line is lossless with N = 1",
    ),
    si(
        parameter(
            Var::Viscosity,
            "viscosity",
            20,
            F.viscosity,
            "kinematic viscosity of the fluid (> 0)",
        ),
        "m2/s",
    ),
    si(
        parameter(
            Var::Roughness,
            "roughness",
            21,
            F.roughness,
            "wall roughness (>= 0, < diameter/2)",
        ),
        "m",
    ),
    switch_row(
        Var::CavitationSwitch,
        22,
        "column separation at the interior sections: off, or on (pressure floored at vapour_pressure - outlet_pressure)",
    ),
    vapour_row(Var::VapourPressure, 23),
    outlet_row(Var::OutletPressure, 24),
    cavity_row(
        Var::CavityVolume,
        25,
        "vapour cavities at the interior sections after the last step",
    ),
];

pub const DESCRIPTION: Description = Description {
    model_name: "TlmLine",
    model_identifier: "TlmLine",
    description: "Hydraulic transmission line (TLM): lossless delay L/a by default, or N reaches by the method of characteristics with friction and column separation; impedance rho*a/area; ends solve p = c + Zc*q",
    capabilities: Capabilities {
        model_exchange: false,
        co_simulation: true,
        directional_derivatives: false,
        event_mode: false,
        variable_step_size: false,
    },
    default_experiment: Experiment {
        start_time: 0.0,
        stop_time: 0.5,
        tolerance: 1e-10,
        step_size: 5e-4,
    },
    units: UNITS,
    enumerations: &[SAMPLING, FRICTION_MODEL, CAVITATION],
};

fn start(key: Var) -> f64 {
    variables::start(VARIABLES, key)
}

/// The domain of each Real the line lets an importer set, checked when it is set.
fn domain(key: Var) -> Option<Domain> {
    match key {
        Var::Length | Var::Diameter | Var::WaveSpeed | Var::Density | Var::Viscosity => {
            Some(Domain::Positive)
        }
        Var::Roughness => Some(Domain::NonNegative),
        Var::InitialPressure | Var::InitialFlow | Var::P1 | Var::Q1 | Var::P2 | Var::Q2 => {
            Some(Domain::Finite)
        }
        _ => None,
    }
}

/// The sampling of a start value of the enumeration (its item's value).
fn sampling_of(value: i32) -> Sampling {
    if value == 1 {
        Sampling::Point
    } else {
        Sampling::Mean
    }
}

fn sampling_value(sampling: Sampling) -> i32 {
    match sampling {
        Sampling::Mean => 0,
        Sampling::Point => 1,
    }
}

fn friction_of(value: i32) -> FrictionModel {
    match value {
        1 => FrictionModel::Steady,
        2 => FrictionModel::Unsteady,
        _ => FrictionModel::None,
    }
}

fn friction_value(model: FrictionModel) -> i32 {
    match model {
        FrictionModel::None => 0,
        FrictionModel::Steady => 1,
        FrictionModel::Unsteady => 2,
    }
}

/// The pipe model the FMU runs (see the module doc for which and why).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum Pipe {
    Lossless(Line),
    Moc(Box<MocLine>),
}

impl Pipe {
    fn as_line(&self) -> &dyn TlmLine {
        match self {
            Pipe::Lossless(line) => line,
            Pipe::Moc(line) => line.as_ref(),
        }
    }

    fn as_line_mut(&mut self) -> &mut dyn TlmLine {
        match self {
            Pipe::Lossless(line) => line,
            Pipe::Moc(line) => line.as_mut(),
        }
    }

    fn delay(&self) -> f64 {
        match self {
            Pipe::Lossless(line) => line.delay(),
            Pipe::Moc(line) => line.params().line.delay(),
        }
    }

    /// The vapour cavities in the line (m³; none in the lossless line).
    fn cavity_volume(&self) -> f64 {
        match self {
            Pipe::Lossless(_) => 0.0,
            Pipe::Moc(line) => line.cavity_volume(),
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LineFmu {
    params: LineParams,
    friction: FrictionParams,
    reaches: usize,
    cavitation: Cavitation,
    initial: (f64, f64),
    sampling: [Sampling; 2],
    ports: [Port; 2],
    /// The running line (after initialization).
    line: Option<Pipe>,
}

impl LineFmu {
    /// A value of the running line, or before initialization of the line the parameters
    /// describe.
    fn read(&self, f: impl Fn(&Pipe) -> f64) -> Result<f64, ModelError> {
        match &self.line {
            Some(line) => Ok(f(line)),
            None => Ok(f(&self.fresh_line()?)),
        }
    }

    fn moc_params(&self) -> MocParams {
        MocParams {
            line: self.params,
            friction: self.friction,
            reaches: self.reaches,
            cavitation: self.cavitation,
        }
    }

    /// Whether the parameters describe today's lossless line.
    fn lossless(&self) -> bool {
        self.friction.model == FrictionModel::None && self.reaches == 1 && !self.cavitation.enabled
    }

    /// The line the parameters describe, at the start.
    fn fresh_line(&self) -> Result<Pipe, ModelError> {
        let (pressure, flow) = self.initial;
        let mut line = if self.lossless() {
            Pipe::Lossless(Line::new(self.params, pressure, flow)?)
        } else {
            Pipe::Moc(Box::new(MocLine::new(self.moc_params(), pressure, flow)?))
        };
        for (port, sampling) in self.sampling.iter().enumerate() {
            line.as_line_mut().set_sampling(port, *sampling);
        }
        Ok(line)
    }

    /// The parameters that must agree with one another, checked when one of them is set:
    /// roughness below half the diameter (the vapour and outlet pressures: [`CAVITATION_KEYS`]).
    fn check_combination(&self, key: Var, value: f64) -> Result<(), ModelError> {
        let (rule, other, other_value, ok) = match key {
            Var::Roughness => (
                "roughness < diameter/2",
                Var::Diameter,
                self.params.diameter,
                value < self.params.diameter / 2.0,
            ),
            Var::Diameter => (
                "diameter > 2*roughness",
                Var::Roughness,
                self.friction.roughness,
                value > 2.0 * self.friction.roughness,
            ),
            _ => return Ok(()),
        };
        if ok {
            Ok(())
        } else {
            Err(refuse_combination(
                VARIABLES,
                key,
                value,
                rule,
                other,
                other_value,
            ))
        }
    }

    /// Refuses, before the first step of a MOC line, a step that would need more wave cells than
    /// [`MAX_CELLS`] (the line itself refuses one the reaches cannot take, naming both times).
    fn check_cells(&self, h: f64) -> Result<(), ModelError> {
        if self.lossless() || h.is_nan() || h <= 0.0 {
            return Ok(());
        }
        let params = self.moc_params();
        let cells = 2.0 * params.reaches as f64 * (params.reach_time() / h + 1.0);
        if cells > MAX_CELLS {
            return Err(ModelError(format!(
                "communication step {h} s is too short for a line of {} reaches with reach \
                 time L/(N*a) = {} s: it needs {cells:.3e} wave cells, at most {MAX_CELLS:e}",
                params.reaches,
                params.reach_time()
            )));
        }
        Ok(())
    }
}

impl FmiModel for LineFmu {
    type Key = Var;
    const MODEL_VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const NUMBER_OF_STATES: usize = 0;
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;

    fn variables() -> &'static [Variable<Var>] {
        VARIABLES
    }

    fn description() -> &'static Description {
        &DESCRIPTION
    }

    fn new(_kind: Kind) -> Self {
        Self {
            params: LineParams {
                length: start(Var::Length),
                diameter: start(Var::Diameter),
                wave_speed: start(Var::WaveSpeed),
                density: start(Var::Density),
            },
            friction: FrictionParams {
                model: friction_of(start(Var::Friction) as i32),
                viscosity: start(Var::Viscosity),
                roughness: start(Var::Roughness),
            },
            reaches: start(Var::Reaches) as usize,
            cavitation: CAVITATION_KEYS.start(VARIABLES),
            initial: (start(Var::InitialPressure), start(Var::InitialFlow)),
            sampling: [Var::Port1Sampling, Var::Port2Sampling]
                .map(|key| sampling_of(start(key) as i32)),
            ports: [Port::default(); 2],
            line: None,
        }
    }

    fn get_real(&self, key: Var) -> Result<f64, ModelError> {
        if let Some(value) = CAVITATION_KEYS.get_real(&self.cavitation, key) {
            return Ok(value);
        }
        let p = &self.params;
        Ok(match key {
            Var::Length => p.length,
            Var::Diameter => p.diameter,
            Var::WaveSpeed => p.wave_speed,
            Var::Density => p.density,
            Var::InitialPressure => self.initial.0,
            Var::InitialFlow => self.initial.1,
            Var::Viscosity => self.friction.viscosity,
            Var::Roughness => self.friction.roughness,
            Var::P1 => self.ports[0].pressure,
            Var::Q1 => self.ports[0].flow,
            Var::P2 => self.ports[1].pressure,
            Var::Q2 => self.ports[1].flow,
            Var::C1 => self.read(|l| l.as_line().wave_variables()[0])?,
            Var::C2 => self.read(|l| l.as_line().wave_variables()[1])?,
            Var::Zc => self.read(|l| l.as_line().impedance())?,
            Var::Delay => self.read(Pipe::delay)?,
            Var::StoredVolume => self.read(|l| l.as_line().stored_volume())?,
            Var::CavityVolume => self.read(Pipe::cavity_volume)?,
            Var::Time
            | Var::Port1Sampling
            | Var::Port2Sampling
            | Var::Friction
            | Var::Reaches
            | Var::CavitationSwitch
            | Var::VapourPressure
            | Var::OutletPressure => {
                return Err(ModelError(format!(
                    "{} is not a Real variable",
                    name_of(VARIABLES, key)
                )));
            }
        })
    }

    fn get_integer(&self, key: Var) -> Result<i32, ModelError> {
        match key {
            Var::Port1Sampling => Ok(sampling_value(self.sampling[0])),
            Var::Port2Sampling => Ok(sampling_value(self.sampling[1])),
            Var::Friction => Ok(friction_value(self.friction.model)),
            // At most MAX_REACHES, so it fits.
            Var::Reaches => Ok(self.reaches as i32),
            _ => CAVITATION_KEYS
                .get_integer(&self.cavitation, key)
                .ok_or_else(|| not_integer(VARIABLES, key)),
        }
    }

    fn set_real(&mut self, key: Var, value: f64) -> Result<(), ModelError> {
        if let Some(done) = CAVITATION_KEYS.set_real(VARIABLES, &mut self.cavitation, key, value) {
            return done;
        }
        let Some(domain) = domain(key) else {
            return Err(not_settable(VARIABLES, key));
        };
        check(VARIABLES, key, value, domain)?;
        self.check_combination(key, value)?;
        match key {
            Var::Length => self.params.length = value,
            Var::Diameter => self.params.diameter = value,
            Var::WaveSpeed => self.params.wave_speed = value,
            Var::Density => self.params.density = value,
            Var::InitialPressure => self.initial.0 = value,
            Var::InitialFlow => self.initial.1 = value,
            Var::Viscosity => self.friction.viscosity = value,
            Var::Roughness => self.friction.roughness = value,
            Var::P1 => self.ports[0].pressure = value,
            Var::Q1 => self.ports[0].flow = value,
            Var::P2 => self.ports[1].pressure = value,
            Var::Q2 => self.ports[1].flow = value,
            _ => return Err(not_settable(VARIABLES, key)),
        }
        Ok(())
    }

    fn set_integer(&mut self, key: Var, value: i32) -> Result<(), ModelError> {
        if let Some(done) = CAVITATION_KEYS.set_integer(VARIABLES, &mut self.cavitation, key, value)
        {
            return done;
        }
        let name = name_of(VARIABLES, key);
        match key {
            Var::Port1Sampling | Var::Port2Sampling => {
                item_of(&SAMPLING, name, value)?;
                let port = usize::from(key == Var::Port2Sampling);
                self.sampling[port] = sampling_of(value);
            }
            Var::Friction => {
                item_of(&FRICTION_MODEL, name, value)?;
                self.friction.model = friction_of(value);
            }
            Var::Reaches => {
                if !(1..=MAX_REACHES).contains(&value) {
                    return Err(ModelError(format!(
                        "{name} = {value} is outside its domain: a whole number 1 <= {name} <= \
                         {MAX_REACHES}"
                    )));
                }
                self.reaches = value as usize;
            }
            _ => return Err(not_settable(VARIABLES, key)),
        }
        Ok(())
    }

    fn initialize(&mut self, _time: f64) -> Result<(), ModelError> {
        self.line = Some(self.fresh_line()?);
        Ok(())
    }

    fn do_step(&mut self, from: f64, to: f64, _stop: bool) -> Result<StepOutcome, ModelError> {
        let h = to - from;
        // Cheap, and what the first step passed every later (equal) step passes too.
        self.check_cells(h)?;
        let Some(line) = self.line.as_mut() else {
            return Err(ModelError("the line is not initialized".into()));
        };
        line.as_line_mut().advance(h, self.ports)?;
        Ok(StepOutcome::default())
    }
}
