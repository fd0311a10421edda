//! What both C adapters share: the type-erased instance behind an instance pointer
//! ([`Handle`]), the panic-catching entry wrapper, and checked conversions of C pointers and
//! arrays. One shared library serves every FMU of the registry in both versions: the FMI 2.0 and
//! FMI 3.0 symbols do not clash (`fmi2*` vs `fmi3*`), and each adapter creates its own instances.

use std::ffi::{CStr, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::component::{Component, Handle};
use super::instance::{Fault, Outcome, Status};
use super::state_machine::Entry;

pub(super) fn status(s: Status) -> c_int {
    s as c_int
}

/// The C pointer of a new instance.
pub(super) fn into_pointer(handle: Handle) -> *mut c_void {
    Box::into_raw(Box::new(handle)) as *mut c_void
}

/// Frees an instance made by [`into_pointer`].
pub(super) fn free(c: *mut c_void) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: a pointer from `into_pointer`, freed once (the standard's contract).
        drop(unsafe { Box::from_raw(c as *mut Handle) });
    });
}

/// Runs `body` on the instance behind `c` as function `f` (its state table checked first, a
/// fault logged after), catching panics.
pub(super) fn run<F: Entry>(
    c: *mut c_void,
    f: F,
    body: impl FnOnce(&mut dyn Component) -> Outcome<Status>,
) -> c_int {
    if c.is_null() {
        return status(Status::Error);
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a non-null instance pointer is one that Instantiate returned and the importer
        // has not freed (the standard's contract); calls on one instance are not concurrent.
        let comp: &mut dyn Component = unsafe { &mut **(c as *mut Handle) };
        let rule = f.rule();
        if let Err(s) = comp.enter(&rule) {
            return s;
        }
        let outcome = body(comp);
        comp.leave(&rule, outcome)
    }));
    match result {
        Ok(s) => status(s),
        Err(_) => {
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: as above.
                let comp: &mut dyn Component = unsafe { &mut **(c as *mut Handle) };
                comp.fatal(f.rule().name);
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
