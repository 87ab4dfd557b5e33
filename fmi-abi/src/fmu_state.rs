//! The six FMU-state functions of both standards (`fmi2GetFMUstate`, `fmi3GetFMUState`, ...)
//! over the core's state store, inside the standard's boundary. The handles are keys of the
//! store, never dereferenced. `name` is the standard's spelling of the argument (`FMUstate`,
//! `FMUState`), for messages.

use std::ffi::c_void;

use fmi_core::{AnyInstance, Fault, FmiResult, StateHandle};

use crate::{slice, slice_mut};

/// Get: stores the instance's state under a new handle, or under `*slot` when it is non-NULL.
///
/// # Safety
/// `slot` is NULL or points to a writable handle.
pub unsafe fn get(instance: &mut dyn AnyInstance, slot: *mut *mut c_void, name: &str) -> FmiResult {
    // SAFETY: the caller's contract.
    let slot = unsafe { slot.as_mut() }.ok_or_else(|| Fault::error(format!("argument {name} is NULL")))?;
    let reuse = (!slot.is_null()).then_some(*slot as StateHandle);
    *slot = instance.get_fmu_state(reuse)? as *mut c_void;
    Ok(())
}

/// Set: restores the state stored under `state`.
pub fn set(instance: &mut dyn AnyInstance, state: *mut c_void, name: &str) -> FmiResult {
    if state.is_null() {
        return Err(Fault::error(format!("argument {name} is NULL")));
    }
    instance.set_fmu_state(state as StateHandle)
}

/// Free: a NULL `slot` or `*slot` is a no-op; `*slot` is set to NULL.
///
/// # Safety
/// As [`get`].
pub unsafe fn free(instance: &mut dyn AnyInstance, slot: *mut *mut c_void) -> FmiResult {
    // SAFETY: the caller's contract.
    let Some(slot) = (unsafe { slot.as_mut() }).filter(|slot| !slot.is_null()) else { return Ok(()) };
    instance.free_fmu_state(*slot as StateHandle)?;
    *slot = std::ptr::null_mut();
    Ok(())
}

/// SerializedFMUStateSize: the length of the serialized state into `*size`.
///
/// # Safety
/// `size` is NULL or writable.
pub unsafe fn serialized_size(instance: &dyn AnyInstance, state: *mut c_void, size: *mut usize) -> FmiResult {
    // SAFETY: the caller's contract.
    let size = unsafe { size.as_mut() }.ok_or_else(|| Fault::error("argument size is NULL"))?;
    *size = instance.serialize_fmu_state(state as StateHandle)?.len();
    Ok(())
}

/// Serialize: the state stored under `state` into the `size` bytes at `bytes`.
///
/// # Safety
/// `bytes` is NULL or points to `size` writable bytes.
pub unsafe fn serialize(instance: &dyn AnyInstance, state: *mut c_void, bytes: *mut u8, size: usize) -> FmiResult {
    let serialized = instance.serialize_fmu_state(state as StateHandle)?;
    if size < serialized.len() {
        return Err(Fault::error(format!(
            "buffer of {size} bytes is smaller than the {} bytes needed",
            serialized.len()
        )));
    }
    // SAFETY: the caller's contract, and serialized.len() <= size.
    unsafe { slice_mut(bytes, serialized.len(), "serializedState") }?.copy_from_slice(&serialized);
    Ok(())
}

/// Deserialize: the `size` bytes at `bytes` into a new state, or into `*slot` when non-NULL.
///
/// # Safety
/// `bytes` is NULL or points to `size` readable bytes; `slot` as in [`get`].
pub unsafe fn deserialize(
    instance: &mut dyn AnyInstance,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
    name: &str,
) -> FmiResult {
    // SAFETY: the caller's contract.
    let slot = unsafe { slot.as_mut() }.ok_or_else(|| Fault::error(format!("argument {name} is NULL")))?;
    // SAFETY: the caller's contract.
    let bytes = unsafe { slice(bytes, size, "serializedState") }?;
    let reuse = (!slot.is_null()).then_some(*slot as StateHandle);
    *slot = instance.deserialize_fmu_state(bytes, reuse)? as *mut c_void;
    Ok(())
}
