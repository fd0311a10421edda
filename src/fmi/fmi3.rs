//! The 75 functions of `fmi3Functions.h`, as thin `extern "C"` adapters over the same generic
//! [`Instance`](super::instance::Instance) as FMI 2.0: each checks its pointers, runs inside
//! `catch_unwind` and through the FMI 3.0 state table
//! ([`Function3`](super::state_machine::Function3)). No model logic lives here.
//!
//! `fmi3Boolean` is C's `bool`; it is read as a byte (any non-zero value is true) so that an
//! importer passing another byte cannot cause undefined behaviour. Functions for capabilities
//! this FMU does not have (clocks, scheduled execution, configuration mode, adjoint
//! derivatives, binary and the other integer types) are exported, log and return `fmi3Error`.

// The entry points are `extern "C"` functions whose pointer arguments follow the contract of the
// FMI standard; each is checked for null before use, which is all a C ABI can check.
#![allow(clippy::not_unsafe_ptr_arg_deref)]
// The signatures are those of the standard's header.
#![allow(clippy::too_many_arguments)]

use std::ffi::{c_char, c_int, c_void};
use std::panic::catch_unwind;

use super::abi::{self, out, run, slice, slice_mut, string, unsupported};
use super::instance::{Fault, Status};
use super::logging::{Callback, Category, Logger, Logger3Fn};
use super::model_interface::{Kind, Version};
use super::registry;
use super::state_machine::Function3 as F;

pub type Fmi3Instance = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
/// C `bool`, read as a byte.
pub type Fmi3Boolean = u8;
pub type Fmi3String = *const c_char;
pub type Fmi3Status = c_int;
pub type Fmi3Byte = u8;
pub type Fmi3Binary = *const u8;
pub type Fmi3Clock = u8;

const TRUE: Fmi3Boolean = 1;
const FALSE: Fmi3Boolean = 0;

fn b(x: bool) -> Fmi3Boolean {
    if x { TRUE } else { FALSE }
}

/// `fmi3IntermediateUpdateCallback` (not used: no intermediate update).
pub type IntermediateUpdateFn = unsafe extern "C" fn(
    *mut c_void,
    f64,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut f64,
);

/// Values of a type this FMU has none of: any reference is invalid, the lengths must agree.
fn none_of(ty: &str, vrs: &[u32], n_values: usize) -> Result<Status, Fault> {
    if vrs.is_empty() && n_values == 0 {
        return Ok(Status::Ok);
    }
    match vrs.first() {
        Some(vr) => Err(Fault::refuse(format!(
            "no {ty} variable has value reference {vr}"
        ))),
        None => Err(Fault::refuse(format!(
            "{n_values} values for 0 value references"
        ))),
    }
}

/// Scalars only: one value per reference.
fn same_count(nvr: usize, n_values: usize) -> Result<(), Fault> {
    if nvr == n_values {
        Ok(())
    } else {
        Err(Fault::refuse(format!(
            "nValues = {n_values} differs from nValueReferences = {nvr} (all variables are scalars)"
        )))
    }
}

// Inquire version numbers and set debug logging.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetDebugLogging(
    instance: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n_categories: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    run(instance, F::SetDebugLogging, |inst| {
        let ptrs = slice(categories, n_categories, "categories")?;
        let mut names = Vec::with_capacity(ptrs.len());
        for &p in ptrs {
            names.push(
                string(p).ok_or_else(|| {
                    Fault::refuse("a category name is a null pointer or not UTF-8")
                })?,
            );
        }
        inst.set_debug_logging(logging_on != FALSE, &names)
    })
}

// Creation and destruction of FMU instances.

fn instantiate(
    function: &str,
    kind: Kind,
    instance_name: Fmi3String,
    token: Fmi3String,
    logging_on: Fmi3Boolean,
    environment: *mut c_void,
    log_message: Option<Logger3Fn>,
    options: (bool, bool),
) -> Fmi3Instance {
    let result = catch_unwind(|| {
        let name = string(instance_name);
        let logger = Logger::new(
            log_message.map(Callback::Fmi3),
            environment,
            name.unwrap_or("?"),
            logging_on != FALSE,
        );
        let refuse = |message: &str| {
            logger.log(
                Status::Error as c_int,
                Category::StatusError,
                &format!("{function}: {message}"),
            );
            std::ptr::null_mut()
        };
        if name.is_none() {
            return refuse("instanceName is a null pointer or not UTF-8");
        }
        let Some(token) = string(token) else {
            return refuse("instantiationToken is a null pointer or not UTF-8");
        };
        let adapters = crate::components::ADAPTERS;
        match registry::instantiate(adapters, Version::Fmi3, kind, token, logger, function) {
            Some(mut handle) => {
                handle.set_cosimulation_options(options.0, options.1);
                abi::into_pointer(handle)
            }
            None => std::ptr::null_mut(),
        }
    });
    result.unwrap_or(std::ptr::null_mut())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    instance_environment: *mut c_void,
    log_message: Option<Logger3Fn>,
) -> Fmi3Instance {
    instantiate(
        "fmi3InstantiateModelExchange",
        Kind::ModelExchange,
        instance_name,
        instantiation_token,
        logging_on,
        instance_environment,
        log_message,
        (false, false),
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: Option<Logger3Fn>,
    _intermediate_update: Option<IntermediateUpdateFn>,
) -> Fmi3Instance {
    // Intermediate variables are not provided (providesIntermediateUpdate is false): a request
    // for them is ignored, as the standard allows when the callback is never called.
    instantiate(
        "fmi3InstantiateCoSimulation",
        Kind::CoSimulation,
        instance_name,
        instantiation_token,
        logging_on,
        instance_environment,
        log_message,
        (event_mode_used != FALSE, early_return_allowed != FALSE),
    )
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    _logging_on: Fmi3Boolean,
    instance_environment: *mut c_void,
    log_message: Option<Logger3Fn>,
    _clock_update: *const c_void,
    _lock_preemption: *const c_void,
    _unlock_preemption: *const c_void,
) -> Fmi3Instance {
    let _ = catch_unwind(|| {
        let logger = Logger::new(
            log_message.map(Callback::Fmi3),
            instance_environment,
            string(instance_name).unwrap_or("?"),
            false,
        );
        logger.log(
            Status::Error as c_int,
            Category::StatusError,
            "fmi3InstantiateScheduledExecution: this FMU does not support Scheduled Execution",
        );
    });
    std::ptr::null_mut()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3FreeInstance(instance: Fmi3Instance) {
    abi::free(instance);
}

// Enter and exit initialization mode, enter event mode, terminate and reset.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: Fmi3Instance,
    tolerance_defined: Fmi3Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi3Boolean,
    stop_time: f64,
) -> Fmi3Status {
    run(instance, F::EnterInitializationMode, |inst| {
        let tol = (tolerance_defined != FALSE).then_some(tolerance);
        let stop = (stop_time_defined != FALSE).then_some(stop_time);
        inst.setup_experiment(tol, start_time, stop)?;
        inst.enter_initialization_mode()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::ExitInitializationMode, |inst| {
        inst.exit_initialization_mode()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterEventMode(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::EnterEventMode, |inst| inst.enter_event_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::Terminate, |inst| inst.terminate())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::Reset, |inst| inst.reset())
}

// Getting and setting variable values.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetFloat64(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    run(instance, F::GetFloat64, |inst| {
        same_count(n_value_references, n_values)?;
        inst.get_real(
            slice(value_references, n_value_references, "valueReferences")?,
            slice_mut(values, n_values, "values")?,
        )
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetInt32(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut i32,
    n_values: usize,
) -> Fmi3Status {
    run(instance, F::GetInt32, |inst| {
        same_count(n_value_references, n_values)?;
        inst.get_integer(
            slice(value_references, n_value_references, "valueReferences")?,
            slice_mut(values, n_values, "values")?,
        )
    })
}

/// Int64 serves the enumerations (FMI 3.0 accesses them as Int64).
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetInt64(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *mut i64,
    n_values: usize,
) -> Fmi3Status {
    run(instance, F::GetOther("fmi3GetInt64"), |inst| {
        same_count(n_value_references, n_values)?;
        inst.get_enumeration(
            slice(value_references, n_value_references, "valueReferences")?,
            slice_mut(values, n_values, "values")?,
        )
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetInt64(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const i64,
    n_values: usize,
) -> Fmi3Status {
    run(instance, F::SetOther("fmi3SetInt64"), |inst| {
        same_count(n_value_references, n_values)?;
        inst.set_enumeration(
            slice(value_references, n_value_references, "valueReferences")?,
            slice(values, n_values, "values")?,
        )
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetFloat64(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const f64,
    n_values: usize,
) -> Fmi3Status {
    run(instance, F::SetFloat64, |inst| {
        same_count(n_value_references, n_values)?;
        inst.set_real(
            slice(value_references, n_value_references, "valueReferences")?,
            slice(values, n_values, "values")?,
        )
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetInt32(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    values: *const i32,
    n_values: usize,
) -> Fmi3Status {
    run(instance, F::SetInt32, |inst| {
        same_count(n_value_references, n_values)?;
        inst.set_integer(
            slice(value_references, n_value_references, "valueReferences")?,
            slice(values, n_values, "values")?,
        )
    })
}

/// Getters and setters of the types this FMU has no variables of.
macro_rules! no_variables {
    ($get:ident, $set:ident, $t:ty, $ty_name:literal) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $get(
            instance: Fmi3Instance,
            value_references: *const Fmi3ValueReference,
            n_value_references: usize,
            values: *mut $t,
            n_values: usize,
        ) -> Fmi3Status {
            run(instance, F::GetOther(stringify!($get)), |_| {
                let vrs = slice(value_references, n_value_references, "valueReferences")?;
                slice_mut(values, n_values, "values")?;
                none_of($ty_name, vrs, n_values)
            })
        }

        #[unsafe(no_mangle)]
        pub extern "C" fn $set(
            instance: Fmi3Instance,
            value_references: *const Fmi3ValueReference,
            n_value_references: usize,
            values: *const $t,
            n_values: usize,
        ) -> Fmi3Status {
            run(instance, F::SetOther(stringify!($set)), |_| {
                let vrs = slice(value_references, n_value_references, "valueReferences")?;
                slice(values, n_values, "values")?;
                none_of($ty_name, vrs, n_values)
            })
        }
    };
}

no_variables!(fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
no_variables!(fmi3GetInt8, fmi3SetInt8, i8, "Int8");
no_variables!(fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
no_variables!(fmi3GetInt16, fmi3SetInt16, i16, "Int16");
no_variables!(fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
no_variables!(fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
no_variables!(fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64");
no_variables!(fmi3GetBoolean, fmi3SetBoolean, Fmi3Boolean, "Boolean");
no_variables!(fmi3GetString, fmi3SetString, Fmi3String, "String");

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetBinary(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    value_sizes: *mut usize,
    values: *mut Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    run(instance, F::GetOther("fmi3GetBinary"), |_| {
        let vrs = slice(value_references, n_value_references, "valueReferences")?;
        slice_mut(value_sizes, n_values, "valueSizes")?;
        slice_mut(values, n_values, "values")?;
        none_of("Binary", vrs, n_values)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetBinary(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    value_sizes: *const usize,
    values: *const Fmi3Binary,
    n_values: usize,
) -> Fmi3Status {
    run(instance, F::SetOther("fmi3SetBinary"), |_| {
        let vrs = slice(value_references, n_value_references, "valueReferences")?;
        slice(value_sizes, n_values, "valueSizes")?;
        slice(values, n_values, "values")?;
        none_of("Binary", vrs, n_values)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetClock(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _values: *mut Fmi3Clock,
) -> Fmi3Status {
    run(instance, F::Clock("fmi3GetClock"), |_| {
        unsupported("this FMU has no clocks")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetClock(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _values: *const Fmi3Clock,
) -> Fmi3Status {
    run(instance, F::Clock("fmi3SetClock"), |_| {
        unsupported("this FMU has no clocks")
    })
}

// Getting variable dependency information.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: Fmi3Instance,
    value_reference: Fmi3ValueReference,
    n_dependencies: *mut usize,
) -> Fmi3Status {
    run(instance, F::GetNumberOfVariableDependencies, |inst| {
        let n = out(n_dependencies, "nDependencies")?;
        *n = inst.dependencies(value_reference)?.len();
        Ok(Status::Ok)
    })
}

/// `fmi3DependencyKind::fmi3Dependent`: the general case (no finer kind is claimed).
const FMI3_DEPENDENT: c_int = 5;

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVariableDependencies(
    instance: Fmi3Instance,
    dependent: Fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut Fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut c_int,
    n_dependencies: usize,
) -> Fmi3Status {
    run(instance, F::GetVariableDependencies, |inst| {
        let deps = inst.dependencies(dependent)?;
        if n_dependencies != deps.len() {
            return Err(Fault::refuse(format!(
                "nDependencies = {n_dependencies}, but the variable has {} (see fmi3GetNumberOfVariableDependencies)",
                deps.len()
            )));
        }
        let n = deps.len();
        let e_dep = slice_mut(element_indices_of_dependent, n, "elementIndicesOfDependent")?;
        let ind = slice_mut(independents, n, "independents")?;
        let e_ind = slice_mut(
            element_indices_of_independents,
            n,
            "elementIndicesOfIndependents",
        )?;
        let kinds = slice_mut(dependency_kinds, n, "dependencyKinds")?;
        for (i, vr) in deps.iter().enumerate() {
            e_dep[i] = 0;
            ind[i] = *vr;
            e_ind[i] = 0;
            kinds[i] = FMI3_DEPENDENT;
        }
        Ok(Status::Ok)
    })
}

// Getting and setting the internal FMU state.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetFMUState(
    instance: Fmi3Instance,
    fmu_state: *mut Fmi3FmuState,
) -> Fmi3Status {
    run(instance, F::GetFmuState, |inst| inst.get_state(fmu_state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetFMUState(instance: Fmi3Instance, fmu_state: Fmi3FmuState) -> Fmi3Status {
    run(instance, F::SetFmuState, |inst| inst.set_state(fmu_state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3FreeFMUState(
    instance: Fmi3Instance,
    fmu_state: *mut Fmi3FmuState,
) -> Fmi3Status {
    run(instance, F::FreeFmuState, |inst| inst.free_state(fmu_state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SerializedFMUStateSize(
    instance: Fmi3Instance,
    fmu_state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    run(instance, F::SerializedFmuStateSize, |inst| {
        inst.serialized_size(fmu_state, size)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SerializeFMUState(
    instance: Fmi3Instance,
    fmu_state: Fmi3FmuState,
    serialized_state: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    run(instance, F::SerializeFmuState, |inst| {
        let api = "fmi3SerializedFMUStateSize";
        inst.serialize_state(fmu_state, serialized_state, size, api)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3DeserializeFMUState(
    instance: Fmi3Instance,
    serialized_state: *const Fmi3Byte,
    size: usize,
    fmu_state: *mut Fmi3FmuState,
) -> Fmi3Status {
    run(instance, F::DeserializeFmuState, |inst| {
        inst.deserialize_state(serialized_state, size, fmu_state)
    })
}

// Getting partial derivatives.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetDirectionalDerivative(
    instance: Fmi3Instance,
    unknowns: *const Fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi3ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Fmi3Status {
    run(instance, F::GetDirectionalDerivative, |inst| {
        if n_seed != n_knowns || n_sensitivity != n_unknowns {
            return Err(Fault::refuse(format!(
                "nSeed = {n_seed} and nSensitivity = {n_sensitivity} must equal nKnowns = {n_knowns} and nUnknowns = {n_unknowns} (all variables are scalars)"
            )));
        }
        inst.directional_derivative(
            slice(unknowns, n_unknowns, "unknowns")?,
            slice(knowns, n_knowns, "knowns")?,
            slice(seed, n_seed, "seed")?,
            slice_mut(sensitivity, n_sensitivity, "sensitivity")?,
        )
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetAdjointDerivative(
    instance: Fmi3Instance,
    _unknowns: *const Fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const Fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const f64,
    _n_seed: usize,
    _sensitivity: *mut f64,
    _n_sensitivity: usize,
) -> Fmi3Status {
    run(instance, F::GetAdjointDerivative, |_| {
        unsupported("adjoint derivatives are not provided (providesAdjointDerivatives is false)")
    })
}

// Entering and exiting the Configuration or Reconfiguration Mode.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterConfigurationMode(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::EnterConfigurationMode, |_| {
        unsupported("this FMU has no structural parameters: there is no Configuration Mode")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitConfigurationMode(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::ExitConfigurationMode, |_| {
        unsupported("this FMU has no structural parameters: there is no Configuration Mode")
    })
}

// Clock related functions.

macro_rules! no_clocks {
    ($name:ident ( $($arg:ident : $t:ty),* )) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(instance: Fmi3Instance, $($arg: $t),*) -> Fmi3Status {
            $(let _ = $arg;)*
            run(instance, F::Clock(stringify!($name)), |_| {
                unsupported("this FMU has no clocks")
            })
        }
    };
}

no_clocks!(fmi3GetIntervalDecimal(
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    intervals: *mut f64,
    qualifiers: *mut c_int
));
no_clocks!(fmi3GetIntervalFraction(
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    counters: *mut u64,
    resolutions: *mut u64,
    qualifiers: *mut c_int
));
no_clocks!(fmi3GetShiftDecimal(
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    shifts: *mut f64
));
no_clocks!(fmi3GetShiftFraction(
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    counters: *mut u64,
    resolutions: *mut u64
));
no_clocks!(fmi3SetIntervalDecimal(
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    intervals: *const f64
));
no_clocks!(fmi3SetIntervalFraction(
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    counters: *const u64,
    resolutions: *const u64
));
no_clocks!(fmi3SetShiftDecimal(
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    shifts: *const f64
));
no_clocks!(fmi3SetShiftFraction(
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    counters: *const u64,
    resolutions: *const u64
));

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EvaluateDiscreteStates(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::EvaluateDiscreteStates, |_| {
        // No clocked partitions: there is nothing to evaluate outside an event update.
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3UpdateDiscreteStates(
    instance: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_of_continuous_states_changed: *mut Fmi3Boolean,
    values_of_continuous_states_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut f64,
) -> Fmi3Status {
    run(instance, F::UpdateDiscreteStates, |inst| {
        let need = out(discrete_states_need_update, "discreteStatesNeedUpdate")?;
        let terminate = out(terminate_simulation, "terminateSimulation")?;
        let nominals = out(
            nominals_of_continuous_states_changed,
            "nominalsOfContinuousStatesChanged",
        )?;
        let values = out(
            values_of_continuous_states_changed,
            "valuesOfContinuousStatesChanged",
        )?;
        let defined = out(next_event_time_defined, "nextEventTimeDefined")?;
        let next = out(next_event_time, "nextEventTime")?;
        let e = inst.new_discrete_states()?;
        *need = b(e.new_discrete_states_needed);
        *terminate = b(e.terminate_simulation);
        *nominals = b(e.nominals_changed);
        *values = b(e.values_changed);
        *defined = FALSE;
        *next = 0.0;
        Ok(Status::Ok)
    })
}

// Functions for Model Exchange.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterContinuousTimeMode(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::EnterContinuousTimeMode, |inst| {
        inst.enter_continuous_time_mode()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3CompletedIntegratorStep(
    instance: Fmi3Instance,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    run(instance, F::CompletedIntegratorStep, |_| {
        let enter = out(enter_event_mode, "enterEventMode")?;
        let terminate = out(terminate_simulation, "terminateSimulation")?;
        *enter = FALSE;
        *terminate = FALSE;
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetTime(instance: Fmi3Instance, time: f64) -> Fmi3Status {
    run(instance, F::SetTime, |inst| inst.set_time(time))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetContinuousStates(
    instance: Fmi3Instance,
    continuous_states: *const f64,
    n_continuous_states: usize,
) -> Fmi3Status {
    run(instance, F::SetContinuousStates, |inst| {
        inst.set_continuous_states(slice(
            continuous_states,
            n_continuous_states,
            "continuousStates",
        )?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: Fmi3Instance,
    derivatives: *mut f64,
    n_continuous_states: usize,
) -> Fmi3Status {
    run(instance, F::GetContinuousStateDerivatives, |inst| {
        inst.derivatives(slice_mut(derivatives, n_continuous_states, "derivatives")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetEventIndicators(
    instance: Fmi3Instance,
    event_indicators: *mut f64,
    n_event_indicators: usize,
) -> Fmi3Status {
    run(instance, F::GetEventIndicators, |inst| {
        inst.event_indicators(slice_mut(
            event_indicators,
            n_event_indicators,
            "eventIndicators",
        )?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetContinuousStates(
    instance: Fmi3Instance,
    continuous_states: *mut f64,
    n_continuous_states: usize,
) -> Fmi3Status {
    run(instance, F::GetContinuousStates, |inst| {
        inst.continuous_states(slice_mut(
            continuous_states,
            n_continuous_states,
            "continuousStates",
        )?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: Fmi3Instance,
    nominals: *mut f64,
    n_continuous_states: usize,
) -> Fmi3Status {
    run(instance, F::GetNominalsOfContinuousStates, |inst| {
        inst.nominals(slice_mut(nominals, n_continuous_states, "nominals")?)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: Fmi3Instance,
    n_event_indicators: *mut usize,
) -> Fmi3Status {
    run(instance, F::GetNumberOfEventIndicators, |inst| {
        *out(n_event_indicators, "nEventIndicators")? = inst.number_of_event_indicators();
        Ok(Status::Ok)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: Fmi3Instance,
    n_continuous_states: *mut usize,
) -> Fmi3Status {
    run(instance, F::GetNumberOfContinuousStates, |inst| {
        *out(n_continuous_states, "nContinuousStates")? = inst.number_of_states();
        Ok(Status::Ok)
    })
}

// Functions for Co-Simulation.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterStepMode(instance: Fmi3Instance) -> Fmi3Status {
    run(instance, F::EnterStepMode, |inst| inst.enter_step_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetOutputDerivatives(
    instance: Fmi3Instance,
    _value_references: *const Fmi3ValueReference,
    _n_value_references: usize,
    _orders: *const i32,
    _values: *mut f64,
    _n_values: usize,
) -> Fmi3Status {
    run(instance, F::GetOutputDerivatives, |_| {
        unsupported("output derivatives are not provided (maxOutputDerivativeOrder is 0)")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3DoStep(
    instance: Fmi3Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    run(instance, F::DoStep, |inst| {
        let event = out(event_handling_needed, "eventHandlingNeeded")?;
        let terminate = out(terminate_simulation, "terminateSimulation")?;
        let early = out(early_return, "earlyReturn")?;
        let last = out(last_successful_time, "lastSuccessfulTime")?;
        let info = inst.do_step3(current_communication_point, communication_step_size)?;
        *event = b(info.event_handling_needed);
        *terminate = b(info.terminate_simulation);
        *early = b(info.early_return);
        *last = info.last_successful_time;
        Ok(Status::Ok)
    })
}

// Functions for Scheduled Execution.

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ActivateModelPartition(
    instance: Fmi3Instance,
    _clock_reference: Fmi3ValueReference,
    _activation_time: f64,
) -> Fmi3Status {
    run(instance, F::ActivateModelPartition, |_| {
        unsupported("Scheduled Execution is not supported")
    })
}

/// The names of the exported functions (for tests: 75).
pub const FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
