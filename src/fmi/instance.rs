//! The generic FMI instance: life cycle and state machine, logging, variable access through the
//! table, FMU state, the Model Exchange calls and the Co-Simulation driver. Generic over
//! [`FmiModel`]; the C adapters in `fmi2.rs` only translate arguments and call in here.

use serde::{Deserialize, Serialize};

use super::fmu_state;
use super::logging::{Category, Logger};
use super::model_description;
use super::model_interface::{FmiModel, Kind, ModelError};
use super::state_machine::{Function, Interface, MachineState};
use super::variables::{Causality, Initial, VarType, Variability, Variable};

/// `fmi2Status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// A refused call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    pub status: Status,
    pub message: String,
    /// Whether the instance moves to the error state (a call refused for its arguments or its
    /// state before anything was changed does not move it).
    pub poisons: bool,
}

impl Fault {
    /// A refusal before anything changed: the instance stays as it was.
    pub fn refuse(message: impl Into<String>) -> Self {
        Fault {
            status: Status::Error,
            message: message.into(),
            poisons: false,
        }
    }

    /// A failure that leaves the instance in the error state.
    pub fn error(message: impl Into<String>) -> Self {
        Fault {
            status: Status::Error,
            message: message.into(),
            poisons: true,
        }
    }
}

impl From<ModelError> for Fault {
    fn from(e: ModelError) -> Self {
        Fault::refuse(e.0)
    }
}

pub type Outcome<T = ()> = Result<T, Fault>;

/// What `fmi2NewDiscreteStates` reports.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_changed: bool,
    pub values_changed: bool,
}

/// Everything an FMU state captures: the instance's FMI data and the model.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound(
    serialize = "M: Serialize",
    deserialize = "M: serde::de::DeserializeOwned"
))]
pub struct Snapshot<M> {
    kind: Kind,
    state: MachineState,
    time: f64,
    stop_time: Option<f64>,
    model: M,
}

pub struct Instance<M: FmiModel> {
    kind: Kind,
    logger: Logger,
    state: MachineState,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    model: M,
    guid: String,
}

/// Communication points closer than this (relative to the time scale) are the same point.
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

impl<M: FmiModel> Instance<M> {
    /// `fmi2Instantiate` after the C adapter has checked the pointers.
    pub fn new(kind: Kind, guid: &str, logger: Logger) -> Result<Self, String> {
        let own = model_description::guid();
        if guid != own {
            let message = format!("fmi2Instantiate: GUID {guid} does not match this FMU's {own}");
            logger.log(Status::Error as i32, Category::StatusError, &message);
            return Err(message);
        }
        Ok(Self {
            kind,
            logger,
            state: MachineState::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            model: M::new(kind),
            guid: own,
        })
    }

    pub fn kind(&self) -> Kind {
        self.kind
    }

    pub fn state(&self) -> MachineState {
        self.state
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        self.logger.log(status as i32, category, message);
    }

    pub fn log_enabled(&self, category: Category) -> bool {
        self.logger.is_enabled(category)
    }

    /// Runs `body` as function `f`: checks the interface and the state table first, logs and
    /// maps a fault, and moves to the error state when the fault says so.
    pub fn call(&mut self, f: Function, body: impl FnOnce(&mut Self) -> Outcome<Status>) -> Status {
        let rule = f.rule();
        if self.log_enabled(Category::All) {
            self.log(
                Status::Ok,
                Category::All,
                &format!("{} in state {}", rule.name, self.state.name()),
            );
        }
        let interface_ok = matches!(
            (rule.interface, self.kind),
            (Interface::Common, _)
                | (Interface::ModelExchange, Kind::ModelExchange)
                | (Interface::CoSimulation, Kind::CoSimulation)
        );
        if !interface_ok {
            let message = format!(
                "{}: not available in {:?} (this instance is {:?})",
                rule.name, rule.interface, self.kind
            );
            self.log(Status::Error, Category::StatusError, &message);
            return Status::Error;
        }
        if !f.allowed_in(self.state) {
            let message = format!("{}: not allowed in state {}", rule.name, self.state.name());
            self.log(Status::Error, Category::StatusError, &message);
            return Status::Error;
        }
        match body(self) {
            Ok(status) => status,
            Err(fault) => {
                let category = if fault.status == Status::Fatal {
                    Category::StatusFatal
                } else {
                    Category::StatusError
                };
                self.log(
                    fault.status,
                    category,
                    &format!("{}: {}", rule.name, fault.message),
                );
                if fault.status == Status::Fatal {
                    self.state = MachineState::Fatal;
                } else if fault.poisons {
                    self.state = MachineState::Error;
                }
                fault.status
            }
        }
    }

    /// After a panic was caught in an entry point: nothing about the instance can be trusted.
    pub fn fatal(&mut self, what: &str) {
        self.state = MachineState::Fatal;
        self.log(
            Status::Fatal,
            Category::StatusFatal,
            &format!("{what}: internal error (panic); the instance is lost"),
        );
    }

    pub fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Outcome<Status> {
        self.logger.set(on, names).map_err(Fault::refuse)?;
        Ok(Status::Ok)
    }

    // Life cycle.

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome<Status> {
        if !start.is_finite() {
            return Err(Fault::refuse(format!("start time {start} is not finite")));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(Fault::refuse(format!(
                "stop time {stop} is not a finite time at or after the start {start}"
            )));
        }
        if let Some(tol) = tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return Err(Fault::refuse(format!(
                "tolerance {tol} is not a positive finite number"
            )));
        }
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        Ok(Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome<Status> {
        self.state = MachineState::InitializationMode;
        Ok(Status::Ok)
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome<Status> {
        self.model
            .initialize(self.time)
            .map_err(|e| Fault::error(e.0))?;
        self.state = match self.kind {
            Kind::ModelExchange => MachineState::EventMode,
            Kind::CoSimulation => MachineState::StepComplete,
        };
        Ok(Status::Ok)
    }

    pub fn terminate(&mut self) -> Outcome<Status> {
        self.state = MachineState::Terminated;
        Ok(Status::Ok)
    }

    pub fn reset(&mut self) -> Outcome<Status> {
        self.model = M::new(self.kind);
        self.state = MachineState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        Ok(Status::Ok)
    }

    // Variables.

    fn lookup(&self, ty: VarType, vr: u32) -> Outcome<&'static Variable> {
        M::variables()
            .iter()
            .find(|v| v.ty == ty && v.vr == vr)
            .ok_or_else(|| {
                Fault::refuse(format!(
                    "no {} variable has value reference {vr}",
                    ty.name()
                ))
            })
    }

    /// Whether a variable may be set in the current state (FMI 2.0 §2.2.7, table of setters).
    fn check_settable(&self, v: &Variable) -> Outcome {
        let before_init = matches!(
            self.state,
            MachineState::Instantiated | MachineState::InitializationMode
        );
        let ok = match (v.causality, v.variability) {
            (Causality::Input, _) => true,
            (Causality::Parameter, Variability::Fixed) => before_init,
            (Causality::Parameter, Variability::Tunable) => {
                before_init
                    || matches!(
                        self.state,
                        MachineState::EventMode | MachineState::StepComplete
                    )
            }
            _ => before_init && v.initial == Initial::Exact,
        };
        if ok {
            return Ok(());
        }
        let why = match (v.causality, v.variability) {
            (Causality::Parameter, Variability::Fixed) => {
                "a fixed parameter can only be set before fmi2ExitInitializationMode"
            }
            (Causality::Local, _) if v.initial == Initial::Exact => {
                "a start value can only be set before fmi2ExitInitializationMode (ME: use fmi2SetContinuousStates)"
            }
            _ => "it is computed by the FMU",
        };
        Err(Fault::refuse(format!(
            "cannot set {} in state {}: {why}",
            v.name,
            self.state.name()
        )))
    }

    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Outcome<Status> {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = self.lookup(VarType::Real, *vr)?;
            *slot = self.model.get_real(v.key)?;
        }
        Ok(Status::Ok)
    }

    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> Outcome<Status> {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = self.lookup(VarType::Integer, *vr)?;
            *slot = self.model.get_integer(v.key)?;
        }
        Ok(Status::Ok)
    }

    /// Sets all or nothing: every reference and value is checked on a copy first.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome<Status> {
        let mut model = self.model.clone();
        for (vr, value) in vrs.iter().zip(values) {
            let v = self.lookup(VarType::Real, *vr)?;
            self.check_settable(v)?;
            if !value.is_finite() {
                return Err(Fault::refuse(format!(
                    "{} = {value} is not a finite number",
                    v.name
                )));
            }
            model
                .set_real(v.key, *value)
                .map_err(|e| Fault::refuse(format!("{}: {}", v.name, e.0)))?;
        }
        self.model = model;
        Ok(Status::Ok)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome<Status> {
        let mut model = self.model.clone();
        for (vr, value) in vrs.iter().zip(values) {
            let v = self.lookup(VarType::Integer, *vr)?;
            self.check_settable(v)?;
            model.set_integer(v.key, *value)?;
        }
        self.model = model;
        Ok(Status::Ok)
    }

    /// Boolean and String: this FMU has none, so any reference is invalid.
    pub fn no_variables_of(&self, ty: &str, vrs: &[u32]) -> Outcome<Status> {
        match vrs.first() {
            None => Ok(Status::Ok),
            Some(vr) => Err(Fault::refuse(format!(
                "no {ty} variable has value reference {vr}"
            ))),
        }
    }

    // FMU state.

    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            kind: self.kind,
            state: self.state,
            time: self.time,
            stop_time: self.stop_time,
            model: self.model.clone(),
        }
    }

    pub fn restore(&mut self, s: &Snapshot<M>) -> Outcome<Status> {
        if s.kind != self.kind {
            return Err(Fault::refuse(format!(
                "the FMU state is of a {:?} instance, this is {:?}",
                s.kind, self.kind
            )));
        }
        self.state = s.state;
        self.time = s.time;
        self.stop_time = s.stop_time;
        self.model = s.model.clone();
        Ok(Status::Ok)
    }

    fn identity(&self) -> String {
        format!("{} {} {}", M::MODEL_IDENTIFIER, M::MODEL_VERSION, self.guid)
    }

    pub fn serialize(&self, s: &Snapshot<M>) -> Outcome<Vec<u8>> {
        fmu_state::encode(&self.identity(), s).map_err(Fault::refuse)
    }

    pub fn deserialize(&self, blob: &[u8]) -> Outcome<Snapshot<M>> {
        let s: Snapshot<M> = fmu_state::decode(&self.identity(), blob).map_err(Fault::refuse)?;
        if s.kind != self.kind {
            return Err(Fault::refuse(format!(
                "the FMU state is of a {:?} instance, this is {:?}",
                s.kind, self.kind
            )));
        }
        Ok(s)
    }

    // Model Exchange.

    pub fn set_time(&mut self, time: f64) -> Outcome<Status> {
        if !time.is_finite() {
            return Err(Fault::refuse(format!("time {time} is not finite")));
        }
        self.time = time;
        Ok(Status::Ok)
    }

    pub fn enter_event_mode(&mut self) -> Outcome<Status> {
        self.state = MachineState::EventMode;
        Ok(Status::Ok)
    }

    pub fn enter_continuous_time_mode(&mut self) -> Outcome<Status> {
        self.state = MachineState::ContinuousTimeMode;
        Ok(Status::Ok)
    }

    pub fn new_discrete_states(&mut self) -> Outcome<EventInfo> {
        let outcome = self
            .model
            .event_update(self.time)
            .map_err(|e| Fault::error(e.0))?;
        if self.log_enabled(Category::Events) {
            for m in &outcome.messages {
                self.log(Status::Ok, Category::Events, m);
            }
        }
        Ok(EventInfo {
            values_changed: outcome.states_changed,
            ..EventInfo::default()
        })
    }

    fn check_len(&self, n: usize, expected: usize, what: &str) -> Outcome {
        if n == expected {
            Ok(())
        } else {
            Err(Fault::refuse(format!(
                "{what}: got {n} elements, this FMU has {expected}"
            )))
        }
    }

    pub fn continuous_states(&self, x: &mut [f64]) -> Outcome<Status> {
        self.check_len(x.len(), M::NUMBER_OF_STATES, "continuous states")?;
        self.model.continuous_states(x);
        Ok(Status::Ok)
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome<Status> {
        self.check_len(x.len(), M::NUMBER_OF_STATES, "continuous states")?;
        self.model.set_continuous_states(x)?;
        Ok(Status::Ok)
    }

    pub fn nominals(&self, x: &mut [f64]) -> Outcome<Status> {
        self.check_len(x.len(), M::NUMBER_OF_STATES, "nominals")?;
        self.model.nominals(x);
        Ok(Status::Ok)
    }

    pub fn derivatives(&self, dx: &mut [f64]) -> Outcome<Status> {
        self.check_len(dx.len(), M::NUMBER_OF_STATES, "derivatives")?;
        self.model.derivatives(dx);
        Ok(Status::Ok)
    }

    pub fn event_indicators(&self, z: &mut [f64]) -> Outcome<Status> {
        self.check_len(z.len(), M::NUMBER_OF_EVENT_INDICATORS, "event indicators")?;
        self.model.event_indicators(z);
        Ok(Status::Ok)
    }

    // Co-Simulation.

    pub fn do_step(&mut self, current: f64, h: f64) -> Outcome<Status> {
        if !h.is_finite() || h <= 0.0 {
            return Err(Fault::refuse(format!(
                "communication step size {h} is not a positive finite number"
            )));
        }
        if !current.is_finite() || !same_time(current, self.time) {
            return Err(Fault::refuse(format!(
                "communication point {current} does not match the FMU's time {}",
                self.time
            )));
        }
        let target = current + h;
        if let Some(stop) = self.stop_time
            && target > stop
            && !same_time(target, stop)
        {
            return Err(Fault::refuse(format!(
                "a step to {target} goes past the declared stop time {stop}"
            )));
        }
        let target = target.max(self.time);
        let events = self
            .model
            .do_step(self.time, target)
            .map_err(|e| Fault::error(e.0))?;
        self.time = target;
        if self.log_enabled(Category::Events) {
            for m in &events {
                self.log(Status::Ok, Category::Events, m);
            }
        }
        Ok(Status::Ok)
    }

    pub fn start_time(&self) -> f64 {
        self.start_time
    }
}
