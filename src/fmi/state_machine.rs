//! The FMI state machines as tables: one bitmask of allowed states per function, as in the
//! Reference-FMUs' `fmi2Functions.c`/`fmi3Functions.c` — FMI 2.0 (ME §3.2.3, CS §4.2.4) in
//! [`Function`], FMI 3.0 (§3.2, §4.2 of the 3.0 standard) in [`Function3`]. A call outside its
//! mask is refused with an error status before it reaches the instance.
//!
//! The states are shared: FMI 3.0's Step Mode is FMI 2.0's `StepComplete`; FMI 3.0's
//! Configuration, Intermediate Update, Clock Activation and Step Discarded states are never
//! entered by this FMU (no structural parameters, no intermediate update, no clocks, no discard).

/// The states of an instance, as bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[repr(u32)]
pub enum MachineState {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    EventMode = 1 << 2,
    ContinuousTimeMode = 1 << 3,
    StepComplete = 1 << 4,
    StepInProgress = 1 << 5,
    StepFailed = 1 << 6,
    StepCanceled = 1 << 7,
    Terminated = 1 << 8,
    Error = 1 << 9,
    Fatal = 1 << 10,
}

impl MachineState {
    pub fn bit(self) -> u32 {
        self as u32
    }

    /// The name in FMI 3.0's terms.
    pub fn name3(self) -> &'static str {
        match self {
            MachineState::StepComplete => "StepMode",
            MachineState::StepFailed => "StepDiscarded",
            other => other.name(),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "Instantiated",
            MachineState::InitializationMode => "InitializationMode",
            MachineState::EventMode => "EventMode",
            MachineState::ContinuousTimeMode => "ContinuousTimeMode",
            MachineState::StepComplete => "StepComplete",
            MachineState::StepInProgress => "StepInProgress",
            MachineState::StepFailed => "StepFailed",
            MachineState::StepCanceled => "StepCanceled",
            MachineState::Terminated => "Terminated",
            MachineState::Error => "Error",
            MachineState::Fatal => "Fatal",
        }
    }
}

use MachineState as S;

const ANY: u32 = !(S::Fatal as u32);
const INSTANTIATED: u32 = S::Instantiated as u32;
const INIT: u32 = S::InitializationMode as u32;
const EVENT: u32 = S::EventMode as u32;
const CONT: u32 = S::ContinuousTimeMode as u32;
const STEP_COMPLETE: u32 = S::StepComplete as u32;
const STEP_IN_PROGRESS: u32 = S::StepInProgress as u32;
const STEP_FAILED: u32 = S::StepFailed as u32;
const STEP_CANCELED: u32 = S::StepCanceled as u32;
const TERMINATED: u32 = S::Terminated as u32;
const ERROR: u32 = S::Error as u32;

const GET: u32 =
    INIT | EVENT | CONT | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;

/// Which interface a function belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    Common,
    ModelExchange,
    CoSimulation,
}

/// The functions of `fmi2Functions.h` that take an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

/// A function of a state table.
pub trait Entry: Copy {
    fn rule(self) -> Rule;

    fn allowed_in(self, state: MachineState) -> bool {
        self.rule().allowed & state.bit() != 0
    }
}

/// One row of the table: the C name, the interface, the allowed states.
pub struct Rule {
    pub name: &'static str,
    pub interface: Interface,
    pub allowed: u32,
}

const fn rule(name: &'static str, interface: Interface, allowed: u32) -> Rule {
    Rule {
        name,
        interface,
        allowed,
    }
}

impl Entry for Function {
    /// The table.
    fn rule(self) -> Rule {
        use Function as F;
        use Interface::{CoSimulation as Cs, Common as C, ModelExchange as Me};
        match self {
            F::SetDebugLogging => rule("fmi2SetDebugLogging", C, ANY),
            F::FreeInstance => rule("fmi2FreeInstance", C, ANY | S::Fatal as u32),
            F::SetupExperiment => rule("fmi2SetupExperiment", C, INSTANTIATED),
            F::EnterInitializationMode => rule("fmi2EnterInitializationMode", C, INSTANTIATED),
            F::ExitInitializationMode => rule("fmi2ExitInitializationMode", C, INIT),
            F::Terminate => rule(
                "fmi2Terminate",
                C,
                EVENT | CONT | STEP_COMPLETE | STEP_FAILED,
            ),
            F::Reset => rule("fmi2Reset", C, ANY),
            F::GetReal => rule("fmi2GetReal", C, GET),
            F::GetInteger => rule("fmi2GetInteger", C, GET),
            F::GetBoolean => rule("fmi2GetBoolean", C, GET),
            F::GetString => rule("fmi2GetString", C, GET),
            F::SetReal => rule(
                "fmi2SetReal",
                C,
                INSTANTIATED | INIT | EVENT | CONT | STEP_COMPLETE,
            ),
            F::SetInteger => rule(
                "fmi2SetInteger",
                C,
                INSTANTIATED | INIT | EVENT | STEP_COMPLETE,
            ),
            F::SetBoolean => rule(
                "fmi2SetBoolean",
                C,
                INSTANTIATED | INIT | EVENT | STEP_COMPLETE,
            ),
            F::SetString => rule(
                "fmi2SetString",
                C,
                INSTANTIATED | INIT | EVENT | STEP_COMPLETE,
            ),
            F::GetFmuState => rule("fmi2GetFMUstate", C, ANY),
            F::SetFmuState => rule("fmi2SetFMUstate", C, ANY),
            F::FreeFmuState => rule("fmi2FreeFMUstate", C, ANY),
            F::SerializedFmuStateSize => rule("fmi2SerializedFMUstateSize", C, ANY),
            F::SerializeFmuState => rule("fmi2SerializeFMUstate", C, ANY),
            F::DeSerializeFmuState => rule("fmi2DeSerializeFMUstate", C, ANY),
            F::GetDirectionalDerivative => rule("fmi2GetDirectionalDerivative", C, GET),
            F::EnterEventMode => rule("fmi2EnterEventMode", Me, EVENT | CONT),
            F::NewDiscreteStates => rule("fmi2NewDiscreteStates", Me, EVENT),
            F::EnterContinuousTimeMode => rule("fmi2EnterContinuousTimeMode", Me, EVENT),
            F::CompletedIntegratorStep => rule("fmi2CompletedIntegratorStep", Me, CONT),
            F::SetTime => rule("fmi2SetTime", Me, EVENT | CONT),
            // Also in event mode (Reference-FMUs issue #618).
            F::SetContinuousStates => rule("fmi2SetContinuousStates", Me, EVENT | CONT),
            F::GetDerivatives => rule("fmi2GetDerivatives", Me, EVENT | CONT | TERMINATED | ERROR),
            F::GetEventIndicators => rule(
                "fmi2GetEventIndicators",
                Me,
                INIT | EVENT | CONT | TERMINATED | ERROR,
            ),
            F::GetContinuousStates => rule(
                "fmi2GetContinuousStates",
                Me,
                INIT | EVENT | CONT | TERMINATED | ERROR,
            ),
            F::GetNominalsOfContinuousStates => rule(
                "fmi2GetNominalsOfContinuousStates",
                Me,
                INSTANTIATED | EVENT | CONT | TERMINATED | ERROR,
            ),
            F::SetRealInputDerivatives => rule(
                "fmi2SetRealInputDerivatives",
                Cs,
                INSTANTIATED | INIT | STEP_COMPLETE,
            ),
            F::GetRealOutputDerivatives => rule(
                "fmi2GetRealOutputDerivatives",
                Cs,
                STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR,
            ),
            F::DoStep => rule("fmi2DoStep", Cs, STEP_COMPLETE),
            F::CancelStep => rule("fmi2CancelStep", Cs, STEP_IN_PROGRESS),
            F::GetStatus => rule(
                "fmi2GetStatus",
                Cs,
                STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED,
            ),
            F::GetRealStatus => rule(
                "fmi2GetRealStatus",
                Cs,
                STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED,
            ),
            F::GetIntegerStatus => rule(
                "fmi2GetIntegerStatus",
                Cs,
                STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED,
            ),
            F::GetBooleanStatus => rule(
                "fmi2GetBooleanStatus",
                Cs,
                STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED,
            ),
            F::GetStringStatus => rule(
                "fmi2GetStringStatus",
                Cs,
                STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED,
            ),
        }
    }
}

/// The functions of `fmi3Functions.h` that take an instance (FMI 3.0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function3 {
    SetDebugLogging,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat64,
    GetInt32,
    /// Every other getter of a type this FMU has no variable of.
    GetOther(&'static str),
    SetFloat64,
    SetInt32,
    SetOther(&'static str),
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeserializeFmuState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    /// Clock functions: this FMU has no clocks.
    Clock(&'static str),
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
}

const STEP: u32 = STEP_COMPLETE;
const GET3: u32 = INIT | EVENT | CONT | STEP | STEP_FAILED | TERMINATED | ERROR;
const SET3_FLOAT: u32 = INSTANTIATED | INIT | EVENT | CONT | STEP | TERMINATED;
const SET3_OTHER: u32 = INSTANTIATED | INIT | EVENT | STEP | TERMINATED;

impl Entry for Function3 {
    fn rule(self) -> Rule {
        use Function3 as F;
        use Interface::{CoSimulation as Cs, Common as C, ModelExchange as Me};
        match self {
            F::SetDebugLogging => rule("fmi3SetDebugLogging", C, ANY),
            F::EnterInitializationMode => rule("fmi3EnterInitializationMode", C, INSTANTIATED),
            F::ExitInitializationMode => rule("fmi3ExitInitializationMode", C, INIT),
            F::EnterEventMode => rule("fmi3EnterEventMode", C, CONT | STEP),
            F::Terminate => rule("fmi3Terminate", C, EVENT | CONT | STEP | STEP_FAILED),
            F::Reset => rule("fmi3Reset", C, ANY),
            F::GetFloat64 => rule("fmi3GetFloat64", C, GET3),
            F::GetInt32 => rule("fmi3GetInt32", C, GET3),
            F::GetOther(name) => rule(name, C, GET3),
            F::SetFloat64 => rule("fmi3SetFloat64", C, SET3_FLOAT),
            F::SetInt32 => rule("fmi3SetInt32", C, SET3_OTHER),
            F::SetOther(name) => rule(name, C, SET3_OTHER),
            F::GetNumberOfVariableDependencies => {
                rule("fmi3GetNumberOfVariableDependencies", C, ANY)
            }
            F::GetVariableDependencies => rule("fmi3GetVariableDependencies", C, ANY),
            F::GetFmuState => rule("fmi3GetFMUState", C, ANY),
            F::SetFmuState => rule("fmi3SetFMUState", C, ANY),
            F::FreeFmuState => rule("fmi3FreeFMUState", C, ANY),
            F::SerializedFmuStateSize => rule("fmi3SerializedFMUStateSize", C, ANY),
            F::SerializeFmuState => rule("fmi3SerializeFMUState", C, ANY),
            F::DeserializeFmuState => rule("fmi3DeserializeFMUState", C, ANY),
            F::GetDirectionalDerivative => rule(
                "fmi3GetDirectionalDerivative",
                C,
                INIT | EVENT | CONT | STEP | TERMINATED | ERROR,
            ),
            F::GetAdjointDerivative => rule(
                "fmi3GetAdjointDerivative",
                C,
                INIT | EVENT | CONT | STEP | TERMINATED | ERROR,
            ),
            F::EnterConfigurationMode => rule("fmi3EnterConfigurationMode", C, INSTANTIATED | STEP),
            F::ExitConfigurationMode => rule("fmi3ExitConfigurationMode", C, ANY),
            F::Clock(name) => rule(name, C, ANY),
            F::EvaluateDiscreteStates => rule("fmi3EvaluateDiscreteStates", C, EVENT),
            F::UpdateDiscreteStates => rule("fmi3UpdateDiscreteStates", C, EVENT),
            F::EnterContinuousTimeMode => rule("fmi3EnterContinuousTimeMode", Me, EVENT),
            F::CompletedIntegratorStep => rule("fmi3CompletedIntegratorStep", Me, CONT),
            F::SetTime => rule("fmi3SetTime", Me, EVENT | CONT),
            F::SetContinuousStates => rule("fmi3SetContinuousStates", Me, EVENT | CONT),
            F::GetContinuousStateDerivatives => rule(
                "fmi3GetContinuousStateDerivatives",
                Me,
                INIT | EVENT | CONT | TERMINATED | ERROR,
            ),
            F::GetEventIndicators => rule(
                "fmi3GetEventIndicators",
                Me,
                INIT | EVENT | CONT | TERMINATED | ERROR,
            ),
            F::GetContinuousStates => rule(
                "fmi3GetContinuousStates",
                Me,
                INIT | EVENT | CONT | TERMINATED | ERROR,
            ),
            F::GetNominalsOfContinuousStates => rule(
                "fmi3GetNominalsOfContinuousStates",
                Me,
                INSTANTIATED | INIT | EVENT | CONT | TERMINATED | ERROR,
            ),
            F::GetNumberOfEventIndicators => rule("fmi3GetNumberOfEventIndicators", C, ANY),
            F::GetNumberOfContinuousStates => rule("fmi3GetNumberOfContinuousStates", C, ANY),
            F::EnterStepMode => rule("fmi3EnterStepMode", Cs, INIT | EVENT),
            F::GetOutputDerivatives => rule(
                "fmi3GetOutputDerivatives",
                Cs,
                STEP | STEP_FAILED | TERMINATED | ERROR,
            ),
            F::DoStep => rule("fmi3DoStep", Cs, STEP),
            F::ActivateModelPartition => rule("fmi3ActivateModelPartition", C, ANY),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_follows_the_standard_at_a_few_points() {
        assert!(Function::DoStep.allowed_in(S::StepComplete));
        assert!(!Function::DoStep.allowed_in(S::Instantiated));
        assert!(!Function::GetReal.allowed_in(S::Instantiated));
        assert!(!Function::SetupExperiment.allowed_in(S::InitializationMode));
        assert!(Function::FreeInstance.allowed_in(S::Fatal));
        assert!(!Function::Reset.allowed_in(S::Fatal));
        assert!(Function::Reset.allowed_in(S::Error));
    }

    #[test]
    fn the_fmi3_table_follows_the_standard_at_a_few_points() {
        assert!(Function3::DoStep.allowed_in(S::StepComplete));
        assert!(!Function3::DoStep.allowed_in(S::EventMode));
        assert!(Function3::EnterStepMode.allowed_in(S::EventMode));
        assert!(Function3::EnterEventMode.allowed_in(S::StepComplete));
        assert!(!Function3::UpdateDiscreteStates.allowed_in(S::StepComplete));
        assert!(!Function3::GetFloat64.allowed_in(S::Instantiated));
        assert!(!Function3::Reset.allowed_in(S::Fatal));
    }
}
