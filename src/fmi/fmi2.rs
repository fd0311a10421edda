//! The 44 functions of `fmi2Functions.h`, as thin `extern "C"` adapters: each checks its
//! pointers, runs inside `catch_unwind` (no panic crosses into the importer), and calls the
//! generic [`Instance`](super::instance::Instance) through its state table. No model logic
//! lives here.

// The entry points are `extern "C"` functions whose pointer arguments follow the contract of the
// FMI standard; each is checked for null before use, which is all a C ABI can check.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::panic::catch_unwind;

use super::abi::{self, out, run, slice, slice_mut, string, unsupported};
use super::instance::{Fault, Status};
use super::logging::{Callback, Category, Logger, LoggerFn};
use super::model_interface::{Kind, Version};
use super::registry;
use super::state_machine::Function;

pub type Fmi2Component = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Boolean = c_int;
pub type Fmi2String = *const c_char;
pub type Fmi2Status = c_int;

const FMI2_TRUE: Fmi2Boolean = 1;
const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<LoggerFn>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    pub component_environment: *mut c_void,
}

/// `fmi2EventInfo`.
#[repr(C)]
pub struct EventInfo {
    pub new_discrete_states_needed: Fmi2Boolean,
    pub terminate_simulation: Fmi2Boolean,
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    pub values_of_continuous_states_changed: Fmi2Boolean,
    pub next_event_time_defined: Fmi2Boolean,
    pub next_event_time: f64,
}

// Inquire version numbers and set debug logging.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    run(c, Function::SetDebugLogging, |inst| {
        let ptrs = slice(categories, n_categories, "categories")?;
        let mut names = Vec::with_capacity(ptrs.len());
        for &p in ptrs {
            names.push(
                string(p).ok_or_else(|| {
                    Fault::refuse("a category name is a null pointer or not UTF-8")
                })?,
            );
        }
        inst.set_debug_logging(logging_on != FMI2_FALSE, &names)
    })
}

// Creation and destruction of FMU instances.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    _fmu_resource_location: Fmi2String,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null, points to the importer's callback structure.
        let callbacks = unsafe { &*functions };
        let name = string(instance_name);
        let logger = Logger::new(
            callbacks.logger.map(Callback::Fmi2),
            callbacks.component_environment,
            name.unwrap_or("?"),
            logging_on != FMI2_FALSE,
        );
        let refuse = |message: &str| {
            logger.log(
                Status::Error as c_int,
                Category::StatusError,
                &format!("fmi2Instantiate: {message}"),
            );
            std::ptr::null_mut()
        };
        if name.is_none() {
            return refuse("instanceName is a null pointer or not UTF-8");
        }
        let kind = match fmu_type {
            0 => Kind::ModelExchange,
            1 => Kind::CoSimulation,
            other => return refuse(&format!("unknown fmuType {other}")),
        };
        let Some(guid) = string(fmu_guid) else {
            return refuse("fmuGUID is a null pointer or not UTF-8");
        };
        let adapters = crate::components::ADAPTERS;
        match registry::instantiate(
            adapters,
            Version::Fmi2,
            kind,
            guid,
            logger,
            "fmi2Instantiate",
        ) {
            Some(handle) => abi::into_pointer(handle),
            None => std::ptr::null_mut(),
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    abi::free(c);
}

// Enter and exit initialization mode, terminate and reset.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    run(c, Function::SetupExperiment, |inst| {
        let tol = (tolerance_defined != FMI2_FALSE).then_some(tolerance);
        let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
        inst.setup_experiment(tol, start_time, stop)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    run(c, Function::EnterInitializationMode, |inst| {
        inst.enter_initialization_mode()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    run(c, Function::ExitInitializationMode, |inst| {
        inst.exit_initialization_mode()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    run(c, Function::Terminate, |inst| inst.terminate())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    run(c, Function::Reset, |inst| inst.reset())
}

// Getting and setting variable values.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    run(c, Function::GetReal, |inst| {
        inst.get_real(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut c_int,
) -> Fmi2Status {
    run(c, Function::GetInteger, |inst| {
        inst.get_integer(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    run(c, Function::GetBoolean, |inst| {
        slice_mut(value, nvr, "value")?;
        inst.no_variables_of("Boolean", slice(vr, nvr, "vr")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    run(c, Function::GetString, |inst| {
        slice_mut(value, nvr, "value")?;
        inst.no_variables_of("String", slice(vr, nvr, "vr")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    run(c, Function::SetReal, |inst| {
        inst.set_real(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const c_int,
) -> Fmi2Status {
    run(c, Function::SetInteger, |inst| {
        inst.set_integer(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    run(c, Function::SetBoolean, |inst| {
        slice(value, nvr, "value")?;
        inst.no_variables_of("Boolean", slice(vr, nvr, "vr")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    run(c, Function::SetString, |inst| {
        slice(value, nvr, "value")?;
        inst.no_variables_of("String", slice(vr, nvr, "vr")?)
    })
}

// Getting and setting the internal FMU state.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    run(c, Function::GetFmuState, |inst| inst.get_state(state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    run(c, Function::SetFmuState, |inst| inst.set_state(state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    run(c, Function::FreeFmuState, |inst| inst.free_state(state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    run(c, Function::SerializedFmuStateSize, |inst| {
        inst.serialized_size(state, size)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    run(c, Function::SerializeFmuState, |inst| {
        let api = "fmi2SerializedFMUstateSize";
        inst.serialize_state(state, bytes as *mut u8, size, api)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    run(c, Function::DeSerializeFmuState, |inst| {
        inst.deserialize_state(bytes as *const u8, size, state)
    })
}

// Getting partial derivatives.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    v_unknown_ref: *const Fmi2ValueReference,
    n_unknown: usize,
    v_known_ref: *const Fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Fmi2Status {
    run(c, Function::GetDirectionalDerivative, |inst| {
        inst.directional_derivative(
            slice(v_unknown_ref, n_unknown, "vUnknown_ref")?,
            slice(v_known_ref, n_known, "vKnown_ref")?,
            slice(dv_known, n_known, "dvKnown")?,
            slice_mut(dv_unknown, n_unknown, "dvUnknown")?,
        )
    })
}

// Model Exchange.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
    run(c, Function::EnterEventMode, |inst| inst.enter_event_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2NewDiscreteStates(
    c: Fmi2Component,
    event_info: *mut EventInfo,
) -> Fmi2Status {
    run(c, Function::NewDiscreteStates, |inst| {
        let info = out(event_info, "fmi2EventInfo")?;
        let e = inst.new_discrete_states()?;
        let b = |x: bool| if x { FMI2_TRUE } else { FMI2_FALSE };
        *info = EventInfo {
            new_discrete_states_needed: b(e.new_discrete_states_needed),
            terminate_simulation: b(e.terminate_simulation),
            nominals_of_continuous_states_changed: b(e.nominals_changed),
            values_of_continuous_states_changed: b(e.values_changed),
            next_event_time_defined: FMI2_FALSE,
            next_event_time: 0.0,
        };
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
    run(c, Function::EnterContinuousTimeMode, |inst| {
        inst.enter_continuous_time_mode()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CompletedIntegratorStep(
    c: Fmi2Component,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    run(c, Function::CompletedIntegratorStep, |_| {
        let enter = out(enter_event_mode, "enterEventMode")?;
        let terminate = out(terminate_simulation, "terminateSimulation")?;
        *enter = FMI2_FALSE;
        *terminate = FMI2_FALSE;
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetTime(c: Fmi2Component, time: f64) -> Fmi2Status {
    run(c, Function::SetTime, |inst| inst.set_time(time))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetContinuousStates(
    c: Fmi2Component,
    x: *const f64,
    nx: usize,
) -> Fmi2Status {
    run(c, Function::SetContinuousStates, |inst| {
        inst.set_continuous_states(slice(x, nx, "x")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDerivatives(
    c: Fmi2Component,
    derivatives: *mut f64,
    nx: usize,
) -> Fmi2Status {
    run(c, Function::GetDerivatives, |inst| {
        inst.derivatives(slice_mut(derivatives, nx, "derivatives")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetEventIndicators(
    c: Fmi2Component,
    indicators: *mut f64,
    ni: usize,
) -> Fmi2Status {
    run(c, Function::GetEventIndicators, |inst| {
        inst.event_indicators(slice_mut(indicators, ni, "eventIndicators")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetContinuousStates(c: Fmi2Component, x: *mut f64, nx: usize) -> Fmi2Status {
    run(c, Function::GetContinuousStates, |inst| {
        inst.continuous_states(slice_mut(x, nx, "x")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: Fmi2Component,
    x_nominal: *mut f64,
    nx: usize,
) -> Fmi2Status {
    run(c, Function::GetNominalsOfContinuousStates, |inst| {
        inst.nominals(slice_mut(x_nominal, nx, "x_nominal")?)
    })
}

// Co-Simulation.

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Fmi2Status {
    run(c, Function::SetRealInputDerivatives, |_| {
        unsupported("input derivatives are not supported (canInterpolateInputs is false)")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    run(c, Function::GetRealOutputDerivatives, |_| {
        unsupported("output derivatives are not provided (maxOutputDerivativeOrder is 0)")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: Fmi2Boolean,
) -> Fmi2Status {
    run(c, Function::DoStep, |inst| {
        inst.do_step(current_communication_point, communication_step_size)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    run(c, Function::CancelStep, |_| {
        unsupported("steps are synchronous: there is nothing to cancel")
    })
}

const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
const FMI2_TERMINATED: c_int = 3;

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    _kind: c_int,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    run(c, Function::GetStatus, |_| {
        out(value, "value")?;
        unsupported("fmi2GetStatus: steps are synchronous, there is no pending status")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealStatus(c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status {
    run(c, Function::GetRealStatus, |inst| {
        let value = out(value, "value")?;
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return unsupported("fmi2GetRealStatus: only fmi2LastSuccessfulTime is available");
        }
        *value = inst.time();
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    _kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    run(c, Function::GetIntegerStatus, |_| {
        out(value, "value")?;
        unsupported("fmi2GetIntegerStatus: no integer status is defined")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    run(c, Function::GetBooleanStatus, |_| {
        let value = out(value, "value")?;
        if kind != FMI2_TERMINATED {
            return unsupported("fmi2GetBooleanStatus: only fmi2Terminated is available");
        }
        *value = FMI2_FALSE;
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    _kind: c_int,
    value: *mut Fmi2String,
) -> Fmi2Status {
    run(c, Function::GetStringStatus, |_| {
        out(value, "value")?;
        unsupported("fmi2GetStringStatus: steps are synchronous, there is no pending status")
    })
}

/// The names of the exported functions (for tests: 44).
pub const FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
