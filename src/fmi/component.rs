//! The type-erased FMU instance behind a C instance pointer: [`Component`] is the object-safe
//! face of [`Instance<M>`] for every model `M`, so that one shared library serves every
//! registered model and the C adapters (`fmi2.rs`, `fmi3.rs`) stay model-free. [`Fmu<M>`] holds
//! the instance and the FMU states it handed out (per instance: a state of one instance is
//! refused by another).

use std::collections::HashSet;
use std::ffi::c_void;

use super::instance::{EventInfo, Fault, Instance, Outcome, Snapshot, Status, StepInfo};
use super::model_interface::FmiModel;
use super::state_machine::Rule;

/// What the C adapters can do with an instance, whatever its model. The methods are those of
/// [`Instance`] (see there), plus the FMU-state functions on C pointers.
pub trait Component {
    fn enter(&self, rule: &Rule) -> Result<(), Status>;
    fn leave(&mut self, rule: &Rule, result: Outcome<Status>) -> Status;
    fn fatal(&mut self, what: &str);
    fn time(&self) -> f64;
    fn set_cosimulation_options(&mut self, event_mode_used: bool, early_return_allowed: bool);
    fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Outcome<Status>;
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome<Status>;
    fn enter_initialization_mode(&mut self) -> Outcome<Status>;
    fn exit_initialization_mode(&mut self) -> Outcome<Status>;
    fn enter_step_mode(&mut self) -> Outcome<Status>;
    fn terminate(&mut self) -> Outcome<Status>;
    fn reset(&mut self) -> Outcome<Status>;
    fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Outcome<Status>;
    fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> Outcome<Status>;
    fn get_enumeration(&self, vrs: &[u32], out: &mut [i64]) -> Outcome<Status>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome<Status>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome<Status>;
    fn set_enumeration(&mut self, vrs: &[u32], values: &[i64]) -> Outcome<Status>;
    fn no_variables_of(&self, ty: &str, vrs: &[u32]) -> Outcome<Status>;
    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome<Status>;
    fn dependencies(&self, vr: u32) -> Outcome<Vec<u32>>;
    fn set_time(&mut self, time: f64) -> Outcome<Status>;
    fn enter_event_mode(&mut self) -> Outcome<Status>;
    fn enter_continuous_time_mode(&mut self) -> Outcome<Status>;
    fn new_discrete_states(&mut self) -> Outcome<EventInfo>;
    fn continuous_states(&self, x: &mut [f64]) -> Outcome<Status>;
    fn set_continuous_states(&mut self, x: &[f64]) -> Outcome<Status>;
    fn nominals(&self, x: &mut [f64]) -> Outcome<Status>;
    fn derivatives(&self, dx: &mut [f64]) -> Outcome<Status>;
    fn event_indicators(&self, z: &mut [f64]) -> Outcome<Status>;
    fn do_step(&mut self, current: f64, h: f64) -> Outcome<Status>;
    fn do_step3(&mut self, current: f64, h: f64) -> Outcome<StepInfo>;

    /// The number of continuous states and of event indicators of the model.
    fn number_of_states(&self) -> usize;
    fn number_of_event_indicators(&self) -> usize;

    /// `GetFMUstate`: a new snapshot into `*slot`, or the one at `*slot` overwritten.
    fn get_state(&mut self, slot: *mut *mut c_void) -> Outcome<Status>;
    /// `SetFMUstate`.
    fn set_state(&mut self, state: *mut c_void) -> Outcome<Status>;
    /// `FreeFMUstate`: a null state is nothing to free.
    fn free_state(&mut self, slot: *mut *mut c_void) -> Outcome<Status>;
    /// `SerializedFMUstateSize`.
    fn serialized_size(&self, state: *mut c_void, size: *mut usize) -> Outcome<Status>;
    /// `SerializeFMUstate`: `size` must be what the size function (`size_api`) said.
    fn serialize_state(
        &self,
        state: *mut c_void,
        bytes: *mut u8,
        size: usize,
        size_api: &str,
    ) -> Outcome<Status>;
    /// `DeSerializeFMUstate`: a checked blob into a new snapshot, or the one at `*slot`.
    fn deserialize_state(
        &mut self,
        bytes: *const u8,
        size: usize,
        slot: *mut *mut c_void,
    ) -> Outcome<Status>;
}

/// What a C instance pointer points to (boxed once more, so the pointer is thin).
pub type Handle = Box<dyn Component>;

/// An instance of model `M` and the FMU states it handed out.
pub struct Fmu<M: FmiModel> {
    instance: Instance<M>,
    fmu_states: HashSet<usize>,
}

impl<M: FmiModel> Fmu<M> {
    pub fn new(instance: Instance<M>) -> Self {
        Self {
            instance,
            fmu_states: HashSet::new(),
        }
    }

    /// The snapshot behind a pointer this instance handed out.
    fn known_state(&self, s: *mut c_void) -> Outcome<&'static mut Snapshot<M>> {
        if s.is_null() {
            return Err(Fault::refuse("the FMU state is a null pointer"));
        }
        if !self.fmu_states.contains(&(s as usize)) {
            return Err(Fault::refuse(
                "FMUstate was not created by this instance, or was already freed",
            ));
        }
        // SAFETY: the pointer is live and owned by this instance (it is in the set).
        Ok(unsafe { &mut *(s as *mut Snapshot<M>) })
    }

    fn store(&mut self, slot: &mut *mut c_void, snapshot: Snapshot<M>) -> Outcome<Status> {
        if slot.is_null() {
            let p = Box::into_raw(Box::new(snapshot)) as *mut c_void;
            self.fmu_states.insert(p as usize);
            *slot = p;
        } else {
            *self.known_state(*slot)? = snapshot;
        }
        Ok(Status::Ok)
    }
}

impl<M: FmiModel> Drop for Fmu<M> {
    fn drop(&mut self) {
        for &p in &self.fmu_states {
            // SAFETY: every pointer in the set came from Box::into_raw in `store` and is
            // removed from the set when freed.
            drop(unsafe { Box::from_raw(p as *mut Snapshot<M>) });
        }
    }
}

impl<M: FmiModel> Component for Fmu<M> {
    fn enter(&self, rule: &Rule) -> Result<(), Status> {
        self.instance.enter(rule)
    }

    fn leave(&mut self, rule: &Rule, result: Outcome<Status>) -> Status {
        self.instance.leave(rule, result)
    }

    fn fatal(&mut self, what: &str) {
        self.instance.fatal(what)
    }

    fn time(&self) -> f64 {
        self.instance.time()
    }

    fn set_cosimulation_options(&mut self, event_mode_used: bool, early_return_allowed: bool) {
        self.instance
            .set_cosimulation_options(event_mode_used, early_return_allowed)
    }

    fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Outcome<Status> {
        self.instance.set_debug_logging(on, names)
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome<Status> {
        self.instance.setup_experiment(tolerance, start, stop)
    }

    fn enter_initialization_mode(&mut self) -> Outcome<Status> {
        self.instance.enter_initialization_mode()
    }

    fn exit_initialization_mode(&mut self) -> Outcome<Status> {
        self.instance.exit_initialization_mode()
    }

    fn enter_step_mode(&mut self) -> Outcome<Status> {
        self.instance.enter_step_mode()
    }

    fn terminate(&mut self) -> Outcome<Status> {
        self.instance.terminate()
    }

    fn reset(&mut self) -> Outcome<Status> {
        self.instance.reset()
    }

    fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> Outcome<Status> {
        self.instance.get_real(vrs, out)
    }

    fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> Outcome<Status> {
        self.instance.get_integer(vrs, out)
    }

    fn get_enumeration(&self, vrs: &[u32], out: &mut [i64]) -> Outcome<Status> {
        self.instance.get_enumeration(vrs, out)
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome<Status> {
        self.instance.set_real(vrs, values)
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome<Status> {
        self.instance.set_integer(vrs, values)
    }

    fn set_enumeration(&mut self, vrs: &[u32], values: &[i64]) -> Outcome<Status> {
        self.instance.set_enumeration(vrs, values)
    }

    fn no_variables_of(&self, ty: &str, vrs: &[u32]) -> Outcome<Status> {
        self.instance.no_variables_of(ty, vrs)
    }

    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome<Status> {
        self.instance
            .directional_derivative(unknowns, knowns, seed, out)
    }

    fn dependencies(&self, vr: u32) -> Outcome<Vec<u32>> {
        self.instance.dependencies(vr)
    }

    fn set_time(&mut self, time: f64) -> Outcome<Status> {
        self.instance.set_time(time)
    }

    fn enter_event_mode(&mut self) -> Outcome<Status> {
        self.instance.enter_event_mode()
    }

    fn enter_continuous_time_mode(&mut self) -> Outcome<Status> {
        self.instance.enter_continuous_time_mode()
    }

    fn new_discrete_states(&mut self) -> Outcome<EventInfo> {
        self.instance.new_discrete_states()
    }

    fn continuous_states(&self, x: &mut [f64]) -> Outcome<Status> {
        self.instance.continuous_states(x)
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Outcome<Status> {
        self.instance.set_continuous_states(x)
    }

    fn nominals(&self, x: &mut [f64]) -> Outcome<Status> {
        self.instance.nominals(x)
    }

    fn derivatives(&self, dx: &mut [f64]) -> Outcome<Status> {
        self.instance.derivatives(dx)
    }

    fn event_indicators(&self, z: &mut [f64]) -> Outcome<Status> {
        self.instance.event_indicators(z)
    }

    fn do_step(&mut self, current: f64, h: f64) -> Outcome<Status> {
        self.instance.do_step(current, h)
    }

    fn do_step3(&mut self, current: f64, h: f64) -> Outcome<StepInfo> {
        self.instance.do_step3(current, h)
    }

    fn number_of_states(&self) -> usize {
        M::NUMBER_OF_STATES
    }

    fn number_of_event_indicators(&self) -> usize {
        M::NUMBER_OF_EVENT_INDICATORS
    }

    fn get_state(&mut self, slot: *mut *mut c_void) -> Outcome<Status> {
        let slot = super::abi::out(slot, "FMU state")?;
        let snapshot = self.instance.snapshot();
        self.store(slot, snapshot)
    }

    fn set_state(&mut self, state: *mut c_void) -> Outcome<Status> {
        let snapshot = self.known_state(state)?;
        self.instance.restore(snapshot)
    }

    fn free_state(&mut self, slot: *mut *mut c_void) -> Outcome<Status> {
        let slot = super::abi::out(slot, "FMU state")?;
        if slot.is_null() {
            return Ok(Status::Ok);
        }
        self.known_state(*slot)?;
        self.fmu_states.remove(&(*slot as usize));
        // SAFETY: the pointer was live and owned by this instance; it is now out of the set.
        drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M>) });
        *slot = std::ptr::null_mut();
        Ok(Status::Ok)
    }

    fn serialized_size(&self, state: *mut c_void, size: *mut usize) -> Outcome<Status> {
        let size = super::abi::out(size, "size")?;
        *size = self.instance.serialize(self.known_state(state)?)?.len();
        Ok(Status::Ok)
    }

    fn serialize_state(
        &self,
        state: *mut c_void,
        bytes: *mut u8,
        size: usize,
        size_api: &str,
    ) -> Outcome<Status> {
        let blob = self.instance.serialize(self.known_state(state)?)?;
        if size != blob.len() {
            return Err(Fault::refuse(format!(
                "size {size} differs from {size_api} ({})",
                blob.len()
            )));
        }
        super::abi::slice_mut(bytes, size, "serializedState")?.copy_from_slice(&blob);
        Ok(Status::Ok)
    }

    fn deserialize_state(
        &mut self,
        bytes: *const u8,
        size: usize,
        slot: *mut *mut c_void,
    ) -> Outcome<Status> {
        let slot = super::abi::out(slot, "FMU state")?;
        let snapshot =
            self.instance
                .deserialize(super::abi::slice(bytes, size, "serializedState")?)?;
        self.store(slot, snapshot)
    }
}
