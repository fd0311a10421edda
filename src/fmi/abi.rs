//! What both C adapters share: the component behind an instance pointer (the instance and the
//! FMU states it handed out), the panic-catching entry wrapper, and checked conversions of C
//! pointers and arrays. One shared library serves both FMUs: the FMI 2.0 and FMI 3.0 symbols do
//! not clash (`fmi2*` vs `fmi3*`), and each adapter creates its own instances.

use std::collections::HashSet;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::instance::{Fault, Instance, Outcome, Snapshot, Status};
use super::state_machine::Entry;
use super::valve::ValveFmu;

pub type Model = ValveFmu;

/// What an `fmi2Component` points to: the instance and the FMU states it handed out.
pub struct Component {
    pub instance: Instance<Model>,
    pub fmu_states: HashSet<usize>,
}

impl Drop for Component {
    fn drop(&mut self) {
        for &p in &self.fmu_states {
            // SAFETY: every pointer in the set came from Box::into_raw in fmi2GetFMUstate or
            // fmi2DeSerializeFMUstate and is removed from the set when freed.
            drop(unsafe { Box::from_raw(p as *mut Snapshot<Model>) });
        }
    }
}

pub(super) fn status(s: Status) -> c_int {
    s as c_int
}

/// Runs `body` on the component behind `c` as function `f`, catching panics.
pub(super) fn run<F: Entry>(
    c: *mut c_void,
    f: F,
    body: impl FnOnce(&mut Instance<Model>, &mut HashSet<usize>) -> Outcome<Status>,
) -> c_int {
    if c.is_null() {
        return status(Status::Error);
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a non-null component is one that fmi2Instantiate returned and the importer
        // has not freed (the standard's contract); calls on one instance are not concurrent.
        let comp = unsafe { &mut *(c as *mut Component) };
        let Component {
            instance,
            fmu_states,
        } = comp;
        instance.call(f, |inst| body(inst, fmu_states))
    }));
    match result {
        Ok(s) => status(s),
        Err(_) => {
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: as above.
                let comp = unsafe { &mut *(c as *mut Component) };
                comp.instance.fatal(f.rule().name);
            }));
            status(Status::Fatal)
        }
    }
}

/// A slice from a C array; `n > 0` with a null pointer is refused.
pub(super) fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Outcome<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Fault::refuse(format!(
            "{what} is a null pointer with {n} elements"
        )));
    }
    // SAFETY: the importer passes an array of n elements (the standard's contract).
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

pub(super) fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Outcome<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Fault::refuse(format!(
            "{what} is a null pointer with {n} elements"
        )));
    }
    // SAFETY: as in `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

pub(super) fn out<'a, T>(p: *mut T, what: &str) -> Outcome<&'a mut T> {
    if p.is_null() {
        return Err(Fault::refuse(format!("{what} is a null pointer")));
    }
    // SAFETY: a non-null output argument points to a T (the standard's contract).
    Ok(unsafe { &mut *p })
}

pub(super) fn string<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: a non-null fmi2String is a NUL-terminated string.
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

pub(super) fn unsupported(what: &str) -> Outcome<Status> {
    Err(Fault::refuse(what.to_string()))
}

pub(super) fn known_state(
    states: &HashSet<usize>,
    s: *mut c_void,
) -> Outcome<&'static mut Snapshot<Model>> {
    if s.is_null() {
        return Err(Fault::refuse("the FMU state is a null pointer"));
    }
    if !states.contains(&(s as usize)) {
        return Err(Fault::refuse(
            "FMUstate was not created by this instance, or was already freed",
        ));
    }
    // SAFETY: the pointer is live and owned by this instance (it is in the set).
    Ok(unsafe { &mut *(s as *mut Snapshot<Model>) })
}

pub(super) fn hand_out(states: &mut HashSet<usize>, snapshot: Snapshot<Model>) -> *mut c_void {
    let p = Box::into_raw(Box::new(snapshot)) as *mut c_void;
    states.insert(p as usize);
    p
}

// The bodies of the FMU-state functions, the same in FMI 2.0 and FMI 3.0; `api` is the name the
// importer called (for messages).

/// `GetFMUstate`: a new snapshot, or the given one overwritten.
pub(super) fn get_state(
    inst: &mut Instance<Model>,
    states: &mut HashSet<usize>,
    slot: *mut *mut c_void,
) -> Outcome<Status> {
    let slot = out(slot, "FMU state")?;
    let snapshot = inst.snapshot();
    store(states, slot, snapshot)
}

/// `SetFMUstate`.
pub(super) fn set_state(
    inst: &mut Instance<Model>,
    states: &mut HashSet<usize>,
    state: *mut c_void,
) -> Outcome<Status> {
    let snapshot = known_state(states, state)?;
    inst.restore(snapshot)
}

/// `FreeFMUstate`: a null state is nothing to free.
pub(super) fn free_state(states: &mut HashSet<usize>, slot: *mut *mut c_void) -> Outcome<Status> {
    let slot = out(slot, "FMU state")?;
    if slot.is_null() {
        return Ok(Status::Ok);
    }
    known_state(states, *slot)?;
    states.remove(&(*slot as usize));
    // SAFETY: the pointer was live and owned by this instance; it is now out of the set.
    drop(unsafe { Box::from_raw(*slot as *mut Snapshot<Model>) });
    *slot = std::ptr::null_mut();
    Ok(Status::Ok)
}

/// `SerializedFMUstateSize`.
pub(super) fn serialized_size(
    inst: &Instance<Model>,
    states: &HashSet<usize>,
    state: *mut c_void,
    size: *mut usize,
) -> Outcome<Status> {
    let size = out(size, "size")?;
    *size = inst.serialize(known_state(states, state)?)?.len();
    Ok(Status::Ok)
}

/// `SerializeFMUstate`: `size` must be what the size function said (`size_api`).
pub(super) fn serialize_state(
    inst: &Instance<Model>,
    states: &HashSet<usize>,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
    size_api: &str,
) -> Outcome<Status> {
    let blob = inst.serialize(known_state(states, state)?)?;
    if size != blob.len() {
        return Err(Fault::refuse(format!(
            "size {size} differs from {size_api} ({})",
            blob.len()
        )));
    }
    slice_mut(bytes, size, "serializedState")?.copy_from_slice(&blob);
    Ok(Status::Ok)
}

/// `DeSerializeFMUstate`: a checked blob into a new snapshot, or the given one.
pub(super) fn deserialize_state(
    inst: &Instance<Model>,
    states: &mut HashSet<usize>,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
) -> Outcome<Status> {
    let slot = out(slot, "FMU state")?;
    let snapshot = inst.deserialize(slice(bytes, size, "serializedState")?)?;
    store(states, slot, snapshot)
}

fn store(
    states: &mut HashSet<usize>,
    slot: &mut *mut c_void,
    snapshot: Snapshot<Model>,
) -> Outcome<Status> {
    if slot.is_null() {
        *slot = hand_out(states, snapshot);
    } else {
        *known_state(states, *slot)? = snapshot;
    }
    Ok(Status::Ok)
}
