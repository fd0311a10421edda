//! The prescribed-flow end (`crate::hydraulics::flow_source`) as a Co-Simulation FMU at the end
//! of a line: a pump of fixed delivery, or a valve closing on a schedule. Inputs the line's wave
//! variable `c` and impedance `zc`; outputs the port's mean pressure and flow over the last step
//! (before the first step: the port at the start), the vapour cavity at this end and the volume
//! the schedule drew. The schedule's times are FMU times: the end's clock starts at the start
//! time of the run.

use serde::{Deserialize, Serialize};

use super::cavitation_rows::{CavitationKeys, cavity_row, outlet_row, switch_row, vapour_row};
use super::units::PIPE_UNITS as UNITS;
use super::units::{
    CAVITATION, Domain, FLOW_SCHEDULE, check, enumeration_parameter, impedance_input, item_of,
    name_of, not_integer, not_settable, si, wave_input,
};
use crate::fmi::description::{Capabilities, Description, Experiment};
use crate::fmi::model_interface::{FmiModel, Kind, ModelError, StepOutcome};
use crate::fmi::variables::{self, Variable, output, parameter, time};
use crate::hydraulics::cavitation::Cavitation;
use crate::hydraulics::flow_source::{FlowSchedule, PrescribedFlow};
use crate::hydraulics::line::{Port, TlmEnd};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Var {
    Time,
    C,
    Zc,
    P,
    Q,
    CavityVolume,
    Drawn,
    Schedule,
    InitialFlow,
    FinalFlow,
    StartTime,
    Duration,
    CavitationSwitch,
    VapourPressure,
    OutletPressure,
}

const CAVITATION_KEYS: CavitationKeys<Var> = CavitationKeys {
    switch: Var::CavitationSwitch,
    vapour: Var::VapourPressure,
    outlet: Var::OutletPressure,
};

pub const VARIABLES: &[Variable<Var>] = &[
    time(Var::Time, 0),
    wave_input(Var::C, 1, 0.0),
    impedance_input(Var::Zc, 2),
    si(
        output(
            Var::P,
            "p",
            3,
            &[Var::C, Var::Zc],
            "mean port pressure over the last step, c - zc*Q (or the vapour floor)",
        ),
        "Pa",
    ),
    si(
        output(
            Var::Q,
            "q",
            4,
            &[Var::C, Var::Zc],
            "mean flow into the line over the last step (-Q, less the cavity's growth)",
        ),
        "m3/s",
    ),
    cavity_row(
        Var::CavityVolume,
        5,
        "vapour cavity at this end after the last step",
    ),
    si(
        output(
            Var::Drawn,
            "drawn",
            6,
            &[],
            "volume the schedule drew out of the line so far",
        ),
        "m3",
    ),
    enumeration_parameter(
        Var::Schedule,
        "schedule",
        7,
        FLOW_SCHEDULE.name,
        0,
        "the flow Q leaving the line: constant, ramp (initial_flow to final_flow) or closure (initial_flow to 0)",
    ),
    si(
        parameter(
            Var::InitialFlow,
            "initial_flow",
            8,
            0.0,
            "flow Q out of the line through this end before start_time",
        ),
        "m3/s",
    ),
    si(
        parameter(
            Var::FinalFlow,
            "final_flow",
            9,
            0.0,
            "flow Q after the ramp (schedule ramp only)",
        ),
        "m3/s",
    ),
    si(
        parameter(
            Var::StartTime,
            "start_time",
            10,
            0.0,
            "when the ramp or closure begins",
        ),
        "s",
    ),
    si(
        parameter(
            Var::Duration,
            "duration",
            11,
            0.0,
            "how long the ramp or closure takes (>= 0; 0: at once)",
        ),
        "s",
    ),
    switch_row(
        Var::CavitationSwitch,
        12,
        "column separation at this end: off, or on (pressure floored at vapour_pressure - outlet_pressure)",
    ),
    vapour_row(Var::VapourPressure, 13),
    outlet_row(Var::OutletPressure, 14),
];

pub const DESCRIPTION: Description = Description {
    model_name: "PrescribedFlow",
    model_identifier: "PrescribedFlow",
    description: "Prescribed flow Q(t) out of a TLM line (constant, ramp or closure): p = c - Zc*Q, with an optional vapour cavity",
    capabilities: Capabilities {
        model_exchange: false,
        co_simulation: true,
        directional_derivatives: false,
        event_mode: false,
        variable_step_size: true,
    },
    default_experiment: Experiment {
        start_time: 0.0,
        stop_time: 0.5,
        tolerance: 1e-10,
        step_size: 5e-4,
    },
    units: UNITS,
    enumerations: &[FLOW_SCHEDULE, CAVITATION],
};

fn start(key: Var) -> f64 {
    variables::start(VARIABLES, key)
}

/// The schedule an item of [`FLOW_SCHEDULE`] stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
enum Schedule {
    Constant,
    Ramp,
    Closure,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PrescribedFlowFmu {
    kind: Schedule,
    initial_flow: f64,
    final_flow: f64,
    start_time: f64,
    duration: f64,
    cavitation: Cavitation,
    c: f64,
    zc: f64,
    /// The end, its clock at 0 at the run's start time (after initialization).
    end: Option<PrescribedFlow>,
    /// The means over the last step (none before the first).
    last: Option<Port>,
}

impl PrescribedFlowFmu {
    /// The schedule in the end's clock, which starts at `t0`.
    fn schedule(&self, t0: f64) -> FlowSchedule {
        let start = self.start_time - t0;
        match self.kind {
            Schedule::Constant => FlowSchedule::Constant(self.initial_flow),
            Schedule::Ramp => FlowSchedule::Ramp {
                from: self.initial_flow,
                to: self.final_flow,
                start,
                duration: self.duration,
            },
            Schedule::Closure => FlowSchedule::closure(self.initial_flow, start, self.duration),
        }
    }

    fn fresh_end(&self, t0: f64) -> Result<PrescribedFlow, ModelError> {
        Ok(PrescribedFlow::with_cavitation(
            self.schedule(t0),
            self.cavitation,
        )?)
    }

    fn port(&self) -> Result<Port, ModelError> {
        if let Some(last) = self.last {
            return Ok(last);
        }
        Ok(match &self.end {
            Some(end) => end.port(self.c, self.zc),
            None => self.fresh_end(0.0)?.port(self.c, self.zc),
        })
    }
}

impl FmiModel for PrescribedFlowFmu {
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
            kind: Schedule::Constant,
            initial_flow: start(Var::InitialFlow),
            final_flow: start(Var::FinalFlow),
            start_time: start(Var::StartTime),
            duration: start(Var::Duration),
            cavitation: CAVITATION_KEYS.start(VARIABLES),
            c: start(Var::C),
            zc: start(Var::Zc),
            end: None,
            last: None,
        }
    }

    fn get_real(&self, key: Var) -> Result<f64, ModelError> {
        if let Some(value) = CAVITATION_KEYS.get_real(&self.cavitation, key) {
            return Ok(value);
        }
        Ok(match key {
            Var::C => self.c,
            Var::Zc => self.zc,
            Var::P => self.port()?.pressure,
            Var::Q => self.port()?.flow,
            Var::CavityVolume => self.end.as_ref().map_or(0.0, PrescribedFlow::cavity),
            Var::Drawn => self.end.as_ref().map_or(0.0, PrescribedFlow::drawn),
            Var::InitialFlow => self.initial_flow,
            Var::FinalFlow => self.final_flow,
            Var::StartTime => self.start_time,
            Var::Duration => self.duration,
            Var::Time
            | Var::Schedule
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
            Var::Schedule => Ok(match self.kind {
                Schedule::Constant => 0,
                Schedule::Ramp => 1,
                Schedule::Closure => 2,
            }),
            _ => CAVITATION_KEYS
                .get_integer(&self.cavitation, key)
                .ok_or_else(|| not_integer(VARIABLES, key)),
        }
    }

    fn set_real(&mut self, key: Var, value: f64) -> Result<(), ModelError> {
        if let Some(done) = CAVITATION_KEYS.set_real(VARIABLES, &mut self.cavitation, key, value) {
            return done;
        }
        let domain = match key {
            Var::C | Var::InitialFlow | Var::FinalFlow | Var::StartTime => Domain::Finite,
            Var::Zc => Domain::Positive,
            Var::Duration => Domain::NonNegative,
            _ => return Err(not_settable(VARIABLES, key)),
        };
        check(VARIABLES, key, value, domain)?;
        match key {
            Var::C => self.c = value,
            Var::Zc => self.zc = value,
            Var::InitialFlow => self.initial_flow = value,
            Var::FinalFlow => self.final_flow = value,
            Var::StartTime => self.start_time = value,
            Var::Duration => self.duration = value,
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
            Var::Schedule => {
                item_of(&FLOW_SCHEDULE, name, value)?;
                self.kind = match value {
                    1 => Schedule::Ramp,
                    2 => Schedule::Closure,
                    _ => Schedule::Constant,
                };
            }
            _ => return Err(not_settable(VARIABLES, key)),
        }
        Ok(())
    }

    fn initialize(&mut self, time: f64) -> Result<(), ModelError> {
        self.end = Some(self.fresh_end(time)?);
        self.last = None;
        Ok(())
    }

    fn do_step(&mut self, from: f64, to: f64, _stop: bool) -> Result<StepOutcome, ModelError> {
        let Some(end) = self.end.as_mut() else {
            return Err(ModelError("the prescribed flow is not initialized".into()));
        };
        self.last = Some(end.advance(self.c, self.zc, to - from)?);
        Ok(StepOutcome::default())
    }
}
