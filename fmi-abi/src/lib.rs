//! What the `fmi2` and `fmi3` C boundaries share: the expansion of a standard's one function
//! list (`functions.rs`), the one cast of an instance handle ([`Handle`]), the one panic
//! boundary of every instance function ([`call`]) and of the functions without an instance
//! ([`guard`]), the FMU-state functions ([`fmu_state`]), and reading C arguments (strings and
//! arrays) into checked Rust values. The version-neutral logic is in `fmi_core`, which has no `unsafe`.
#![allow(unsafe_code)]

use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_core::{AnyInstance, Fault, FmiResult, LogCategory, Status, panic_message};

pub mod fmu_state;
mod functions;

/// What an instance handle (`fmi2Component`, `fmi3Instance`) points to: a standard's instance
/// behind a tag, which catches a pointer that is not one of this standard's instances (an FMU
/// state, a freed object, the other standard's instance) in the common cases.
#[repr(C)]
#[derive(Debug)]
pub struct Handle<T> {
    tag: u64,
    value: T,
}

impl<T> Handle<T> {
    /// Moves `value` to the heap: the pointer the importer holds until it frees it.
    pub fn into_raw(tag: u64, value: T) -> *mut c_void {
        Box::into_raw(Box::new(Handle { tag, value })) as *mut c_void
    }

    /// The instance behind `ptr`, if `ptr` is non-NULL and carries `tag`.
    ///
    /// # Safety
    /// `ptr` is NULL or a pointer from [`Self::into_raw`] with this `T`, not yet freed, and no
    /// other reference to it is alive during `'a` (FMI forbids concurrent calls on one instance).
    pub unsafe fn from_raw<'a>(ptr: *mut c_void, tag: u64) -> Option<&'a mut T> {
        if ptr.is_null() {
            return None;
        }
        let handle = ptr as *mut Handle<T>;
        // SAFETY: a live Handle<T> by the caller's contract; `repr(C)` puts the tag first, so it
        // is read through the raw pointer before any reference to the Handle exists.
        if unsafe { (*handle).tag } != tag {
            return None;
        }
        // SAFETY: as above, and the only reference for `'a`.
        Some(unsafe { &mut (*handle).value })
    }

    /// Frees the instance behind `ptr` (NULL and foreign pointers are ignored); a panic while
    /// dropping it is caught.
    ///
    /// # Safety
    /// As [`Self::from_raw`]; `ptr` is invalid afterwards.
    pub unsafe fn free(ptr: *mut c_void, tag: u64) {
        // SAFETY: the caller's contract.
        if unsafe { Self::from_raw(ptr, tag) }.is_none() {
            return;
        }
        guard((), || {
            // SAFETY: a live Handle<T> from Box::into_raw; ownership returns to Rust exactly once.
            let mut handle = unsafe { Box::from_raw(ptr as *mut Handle<T>) };
            handle.tag = 0;
        });
    }
}

/// Runs `body`, or returns `fallback` if it panics: the boundary of the functions without an
/// instance to log to (instantiate, free).
pub fn guard<R>(fallback: R, body: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// A standard's instance as the shared boundary sees it.
pub trait Instance {
    fn core(&mut self) -> &mut dyn AnyInstance;
    /// Called after any failed call, before the fault is recorded.
    fn on_fault(&mut self, _fault: &Fault) {}
}

/// One call of an instance function, as its standard describes it.
#[derive(Debug, Clone, Copy)]
pub struct Call {
    /// The C name, for messages.
    pub c_name: &'static str,
    pub is_do_step: bool,
    /// Whether the calling-sequence table allows the call in the instance's state.
    pub allowed: bool,
    /// Whether the instance is Fatal (it stays so: a fault is only logged).
    pub fatal: bool,
    /// The functions that make an instance usable after a panic, for the message.
    pub recovery: &'static str,
}

/// The boundary around every instance function of both standards: calling-sequence check,
/// the call logged, unwinding caught, faults logged and recorded (the instance moves to the
/// state the standard prescribes). `illegal` is the message of a call the table refuses.
///
/// Only the path of a successful call is generic and inlined: it runs at every get, set and
/// doStep, and two FMUs stepped in turn share the CPU's instruction cache, so it stays a few
/// cache lines. Refusals, faults and panics go to [`failed`], one copy for all functions.
#[inline]
pub fn call<I: Instance>(
    instance: &mut I,
    call: Call,
    illegal: impl FnOnce() -> String,
    body: impl FnOnce(&mut I) -> FmiResult,
) -> Status {
    if !call.allowed {
        return failed(instance, call, Fault::error(illegal()));
    }
    instance.core().logger().log(Status::Ok, LogCategory::Calls, call.c_name);
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(Ok(())) => Status::Ok,
        Ok(Err(fault)) => failed(instance, call, fault),
        Err(payload) => failed(instance, call, panicked(&*payload, call)),
    }
}

/// The fault of a call whose model code panicked. The instance goes to Error: its model data
/// may be inconsistent, and only a reset or a restored FMU state (which replace all of it)
/// make it usable again.
#[cold]
#[inline(never)]
fn panicked(payload: &(dyn std::any::Any + Send), call: Call) -> Fault {
    Fault::error(format!("panic in model code: {}; the instance needs {}", panic_message(payload), call.recovery))
}

/// A call that failed: the fault logged and recorded, its status returned.
#[cold]
#[inline(never)]
fn failed(instance: &mut dyn Instance, call: Call, fault: Fault) -> Status {
    instance.on_fault(&fault);
    // Logging goes through the importer's C callback: guard it too.
    guard((), || {
        let core = instance.core();
        if call.fatal {
            core.logger().log(Status::Error, LogCategory::StatusError, &format!("{}: {}", call.c_name, fault.message));
        } else {
            core.record_fault(call.c_name, call.is_do_step, &fault);
        }
    });
    fault.status
}

/// Reads a C string argument; `None` for NULL.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string valid for the duration of the call.
pub unsafe fn c_str<'a>(s: *const c_char) -> Option<std::borrow::Cow<'a, str>> {
    // SAFETY: the caller guarantees a NUL-terminated string when non-NULL.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy())
}

/// A slice from a C array argument; `n == 0` accepts NULL.
///
/// # Safety
/// `ptr` is NULL or points to `n` valid elements for the duration of the call.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, name: &str) -> FmiResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(null_array(name, n));
    }
    // SAFETY: non-NULL, and the caller guarantees n elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable slice from a C output array argument; `n == 0` accepts NULL.
///
/// # Safety
/// `ptr` is NULL or points to `n` writable elements, not aliased, for the duration of the call.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, name: &str) -> FmiResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(null_array(name, n));
    }
    // SAFETY: non-NULL, and the caller guarantees n writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The fault of a NULL array argument with a non-zero length (out of line: the array readers
/// are inlined into every get and set).
#[cold]
#[inline(never)]
fn null_array(name: &str, n: usize) -> Fault {
    Fault::error(format!("argument {name} is NULL but its length is {n}"))
}
