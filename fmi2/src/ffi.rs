//! The FMI 2.0 C boundary. Every entry point has the same three parts: the panic/NULL
//! boundary, checked arguments, one safe call into the core. Status is converted to
//! `fmi2Status` in [`status`](crate::types::status) only. The `export_fmus!` macro forwards
//! the 34 exported `fmi2*` symbols to these functions.
#![allow(unsafe_code)]

use fmi_abi::{Call, Handle, c_str, fmu_state, guard, slice, slice_mut};
use fmi_core::{AnyInstance, Fault, FmiResult, LogCategory, ModelEntry, Status, resource_directory};
use std::ffi::{c_char, c_int};

use crate::logging::logger;
use crate::types::*;
use crate::{Function, State};

/// What `fmi2Component` points to, behind the tag of [`Handle`].
struct Component {
    instance: Box<dyn AnyInstance>,
}

impl fmi_abi::Instance for Component {
    fn core(&mut self) -> &mut dyn AnyInstance {
        &mut *self.instance
    }
}

const COMPONENT_TAG: u64 = 0x464d_4932_4953_4e54; // "FMI2ISNT"

pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

/// The boundary around every instance function: NULL and tag check, then the shared
/// [`fmi_abi::call`] with this standard's calling-sequence table; the status becomes `fmi2Status`.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate`] and not yet freed.
unsafe fn boundary(
    c: fmi2Component,
    function: Function,
    body: impl FnOnce(&mut dyn AnyInstance) -> FmiResult,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    let Some(component) = (unsafe { Handle::<Component>::from_raw(c, COMPONENT_TAG) }) else {
        return status(Status::Error);
    };
    let state = State::of(component.instance.state());
    let interface = component.instance.interface();
    let other_interface = function.interface().is_some_and(|i| i != interface);
    let call = Call {
        c_name: function.c_name(),
        is_do_step: function == Function::DoStep,
        allowed: function.allowed_states().contains(state) && !other_interface,
        fatal: state == State::Fatal,
        recovery: "fmi2Reset or fmi2SetFMUstate",
    };
    let illegal = || {
        if other_interface {
            format!(
                "Illegal call sequence: {} belongs to the other interface (this instance is {interface:?})",
                function.c_name()
            )
        } else {
            format!("Illegal call sequence: {} is not allowed in state {state:?}", function.c_name())
        }
    };
    status(fmi_abi::call(component, call, illegal, |c| body(&mut *c.instance)))
}

/// `fmi2Instantiate`: validates the arguments, picks the model by GUID.
///
/// # Safety
/// Every pointer is NULL or valid as the FMI standard describes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate(
    models: &[ModelEntry],
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: NULL or a valid fmi2CallbackFunctions per the standard; copied, not kept.
    let callbacks = unsafe { functions.as_ref() }.copied();
    guard(std::ptr::null_mut(), || {
        // SAFETY: NULL or NUL-terminated strings per the standard.
        let name = unsafe { c_str(instance_name) }.map(|s| s.into_owned()).unwrap_or_default();
        let logger = logger(callbacks.as_ref(), if name.is_empty() { "?" } else { &name }, logging_on != 0);
        let fail = |message: String| {
            logger.log(Status::Error, LogCategory::StatusError, &format!("fmi2Instantiate: {message}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        if fmu_type != fmi2CoSimulation && fmu_type != fmi2ModelExchange {
            return fail(format!("fmuType {fmu_type} is not fmi2ModelExchange (0) or fmi2CoSimulation (1)"));
        }
        // SAFETY: as above.
        let Some(guid) = (unsafe { c_str(fmu_guid) }) else { return fail("fmuGUID is NULL".into()) };
        let mut known = Vec::new();
        for entry in models {
            match entry.guid() {
                Ok(g) if g == guid => {
                    // SAFETY: as above.
                    let location = unsafe { c_str(fmu_resource_location) };
                    let resources = location.as_deref().and_then(resource_directory);
                    let g = g.to_owned();
                    if fmu_type == fmi2CoSimulation {
                        let instance = entry.create(g, logger, resources);
                        return Handle::into_raw(COMPONENT_TAG, Component { instance });
                    }
                    if !entry.provides_model_exchange() {
                        return fail(format!(
                            "fmuType fmi2ModelExchange (0): model {} is Co-Simulation only (use fmi2CoSimulation, 1)",
                            entry.describe().map(|d| d.info.model_identifier).unwrap_or("?")
                        ));
                    }
                    return match entry.create_model_exchange(g, logger, resources) {
                        Some(instance) => Handle::into_raw(COMPONENT_TAG, Component { instance }),
                        None => std::ptr::null_mut(),
                    };
                }
                Ok(g) => known.push(g),
                Err(e) => return fail(format!("model description is inconsistent: {e}")),
            }
        }
        fail(format!("fmuGUID {guid} does not match this FMU (expected {})", known.join(" or ")))
    })
}

/// `fmi2FreeInstance`: NULL-safe, always allowed; frees the instance and its FMU states.
///
/// # Safety
/// `c` is NULL or a live pointer returned by [`instantiate`]; it is invalid afterwards.
pub unsafe fn free_instance(c: fmi2Component) {
    // SAFETY: the caller's contract.
    unsafe { Handle::<Component>::free(c, COMPONENT_TAG) }
}

/// # Safety
/// As [`boundary`]; `categories` points to `n` C strings when `n > 0`.
pub unsafe fn set_debug_logging(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::SetDebugLogging, |i| {
            let pointers = slice(categories, n, "categories")?;
            let mut names = Vec::with_capacity(n);
            for &p in pointers {
                names.push(c_str(p).ok_or_else(|| Fault::error("a log category is NULL"))?.into_owned());
            }
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            i.set_debug_logging(on != 0, &names)
        })
    }
}

/// # Safety
/// As [`boundary`].
pub unsafe fn setup_experiment(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::SetupExperiment, |i| {
            i.set_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            )
        })
    }
}

/// The functions without arguments besides the instance.
///
/// # Safety
/// As [`boundary`].
pub unsafe fn simple(c: fmi2Component, function: Function) -> fmi2Status {
    unsafe {
        boundary(c, function, |i| match function {
            Function::EnterInitializationMode => i.enter_initialization_mode(),
            Function::ExitInitializationMode => i.exit_initialization_mode(),
            Function::Terminate => i.terminate(),
            Function::Reset => i.reset(),
            Function::EnterEventMode => i.enter_event_mode(),
            Function::EnterContinuousTimeMode => i.enter_continuous_time_mode(),
            _ => Err(Fault::error("internal error: not a simple function")),
        })
    }
}

/// # Safety
/// As [`boundary`]; `vr` and `value` point to `nvr` elements when `nvr > 0`.
pub unsafe fn get_real(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe { boundary(c, Function::GetReal, |i| i.get_float64(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?)) }
}

/// # Safety
/// As [`get_real`].
pub unsafe fn get_integer(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::GetInteger, |i| i.get_int32(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?))
    }
}

/// # Safety
/// As [`get_real`].
pub unsafe fn get_boolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::GetBoolean, |i| {
            let vr = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            let mut values = vec![false; nvr];
            i.get_boolean(vr, &mut values)?;
            for (o, v) in out.iter_mut().zip(values) {
                *o = if v { fmi2True } else { fmi2False };
            }
            Ok(())
        })
    }
}

/// No String variables exist: any value reference is unknown.
///
/// # Safety
/// As [`get_real`].
pub unsafe fn get_string(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::GetString, |_| {
            let vr = slice(vr, nvr, "vr")?;
            slice_mut(value, nvr, "value")?;
            match vr.first() {
                Some(r) => {
                    Err(Fault::error(format!("value reference {r} is not a String variable (this FMU has none)")))
                }
                None => Ok(()),
            }
        })
    }
}

/// # Safety
/// As [`get_real`].
pub unsafe fn set_real(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe { boundary(c, Function::SetReal, |i| i.set_float64(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)) }
}

/// # Safety
/// As [`get_real`].
pub unsafe fn set_integer(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe { boundary(c, Function::SetInteger, |i| i.set_int32(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)) }
}

/// # Safety
/// As [`get_real`].
pub unsafe fn set_boolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::SetBoolean, |i| {
            let values: Vec<bool> = slice(value, nvr, "value")?.iter().map(|&v| v != fmi2False).collect();
            i.set_boolean(slice(vr, nvr, "vr")?, &values)
        })
    }
}

/// # Safety
/// As [`get_real`].
pub unsafe fn set_string(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::SetString, |_| {
            let vr = slice(vr, nvr, "vr")?;
            slice(value, nvr, "value")?;
            match vr.first() {
                Some(r) => {
                    Err(Fault::error(format!("value reference {r} is not a String variable (this FMU has none)")))
                }
                None => Ok(()),
            }
        })
    }
}

/// `fmi2GetFMUstate`: reuses `*state` when it is non-NULL, as the standard says.
///
/// # Safety
/// As [`boundary`]; `state` is NULL or points to a writable `fmi2FMUstate`.
pub unsafe fn get_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { boundary(c, Function::GetFMUstate, |i| fmu_state::get(i, state, "FMUstate")) }
}

/// # Safety
/// As [`boundary`]. `state` is only used as a key, never dereferenced.
pub unsafe fn set_fmu_state(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { boundary(c, Function::SetFMUstate, |i| fmu_state::set(i, state, "FMUstate")) }
}

/// `fmi2FreeFMUstate`: a NULL `*state` is a no-op; `*state` is set to NULL.
///
/// # Safety
/// As [`get_fmu_state`].
pub unsafe fn free_fmu_state(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { boundary(c, Function::FreeFMUstate, |i| fmu_state::free(i, state)) }
}

/// # Safety
/// As [`boundary`]; `size` is NULL or writable.
pub unsafe fn serialized_fmu_state_size(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    unsafe { boundary(c, Function::SerializedFMUstateSize, |i| fmu_state::serialized_size(i, state, size)) }
}

/// # Safety
/// As [`boundary`]; `bytes` points to `size` writable bytes.
pub unsafe fn serialize_fmu_state(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe { boundary(c, Function::SerializeFMUstate, |i| fmu_state::serialize(i, state, bytes as *mut u8, size)) }
}

/// # Safety
/// As [`boundary`]; `bytes` points to `size` readable bytes; `state` is writable.
pub unsafe fn deserialize_fmu_state(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::DeSerializeFMUstate, |i| {
            fmu_state::deserialize(i, bytes as *const u8, size, state, "FMUstate")
        })
    }
}

/// # Safety
/// As [`boundary`].
pub unsafe fn do_step(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
) -> fmi2Status {
    unsafe { boundary(c, Function::DoStep, |i| i.do_step(current_communication_point, communication_step_size)) }
}

/// `fmi2NewDiscreteStates`: one event iteration; the model never needs a second one (its
/// discrete state changes only at time events) and never terminates the simulation.
///
/// # Safety
/// As [`boundary`]; `event_info` is NULL or writable.
pub unsafe fn new_discrete_states(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
    unsafe {
        boundary(c, Function::NewDiscreteStates, |i| {
            let out = event_info.as_mut().ok_or_else(|| Fault::error("argument fmi2eventInfo is NULL"))?;
            let update = i.new_discrete_states()?;
            let boolean = |b: bool| if b { fmi2True } else { fmi2False };
            *out = fmi2EventInfo {
                newDiscreteStatesNeeded: fmi2False,
                terminateSimulation: fmi2False,
                nominalsOfContinuousStatesChanged: fmi2False,
                valuesOfContinuousStatesChanged: boolean(update.continuous_states_changed),
                nextEventTimeDefined: boolean(update.next_event_time.is_some()),
                nextEventTime: update.next_event_time.unwrap_or(0.0),
            };
            Ok(())
        })
    }
}

/// # Safety
/// As [`boundary`]; `enter_event_mode` and `terminate_simulation` are NULL or writable.
pub unsafe fn completed_integrator_step(
    c: fmi2Component,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        boundary(c, Function::CompletedIntegratorStep, |i| {
            let enter = enter_event_mode.as_mut().ok_or_else(|| Fault::error("argument enterEventMode is NULL"))?;
            let terminate =
                terminate_simulation.as_mut().ok_or_else(|| Fault::error("argument terminateSimulation is NULL"))?;
            let event_due = i.completed_integrator_step()?;
            *enter = if event_due { fmi2True } else { fmi2False };
            *terminate = fmi2False;
            Ok(())
        })
    }
}

/// # Safety
/// As [`boundary`].
pub unsafe fn set_time(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    unsafe { boundary(c, Function::SetTime, |i| i.set_time(time)) }
}

/// # Safety
/// As [`boundary`]; `x` points to `nx` elements when `nx > 0`.
pub unsafe fn set_continuous_states(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    unsafe { boundary(c, Function::SetContinuousStates, |i| i.set_continuous_states(slice(x, nx, "x")?)) }
}

/// The Model Exchange functions that fill an array of `n` Reals: derivatives, event
/// indicators, states, nominals.
///
/// # Safety
/// As [`boundary`]; `values` points to `n` writable elements when `n > 0`.
pub unsafe fn get_state_vector(c: fmi2Component, function: Function, values: *mut fmi2Real, n: usize) -> fmi2Status {
    unsafe {
        boundary(c, function, |i| match function {
            Function::GetDerivatives => i.get_derivatives(slice_mut(values, n, "derivatives")?),
            Function::GetEventIndicators => i.get_event_indicators(slice_mut(values, n, "eventIndicators")?),
            Function::GetContinuousStates => i.get_continuous_states(slice_mut(values, n, "x")?),
            Function::GetNominalsOfContinuousStates => {
                i.get_nominals_of_continuous_states(slice_mut(values, n, "x_nominal")?)
            }
            _ => Err(Fault::error("internal error: not a state-vector function")),
        })
    }
}

/// Functions this FMU does not provide (directional derivatives, input/output derivatives,
/// asynchronous steps): allowed-state check, then a logged `fmi2Error`.
///
/// # Safety
/// As [`boundary`].
pub unsafe fn unsupported(c: fmi2Component, function: Function, capability: &str) -> fmi2Status {
    unsafe { boundary(c, function, |_| Err(Fault::error(format!("not supported: {capability}")))) }
}

/// `fmi2GetStatus` and friends for the status kinds this synchronous FMU has.
///
/// # Safety
/// As [`boundary`]; `value` is NULL or writable.
pub unsafe fn get_real_status(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    unsafe {
        boundary(c, Function::GetRealStatus, |i| {
            let out = value.as_mut().ok_or_else(|| Fault::error("argument value is NULL"))?;
            if kind != fmi2LastSuccessfulTime {
                return Err(Fault::discard(format!("status kind {kind} has no Real value")));
            }
            *out = i.last_successful_time();
            Ok(())
        })
    }
}

/// # Safety
/// As [`get_real_status`].
pub unsafe fn get_boolean_status(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    unsafe {
        boundary(c, Function::GetBooleanStatus, |_| {
            let out = value.as_mut().ok_or_else(|| Fault::error("argument value is NULL"))?;
            if kind != fmi2Terminated {
                return Err(Fault::discard(format!("status kind {kind} has no Boolean value")));
            }
            *out = fmi2False; // the model never asks to end the simulation
            Ok(())
        })
    }
}

/// `fmi2GetStatus`, `fmi2GetIntegerStatus`, `fmi2GetStringStatus`: no such status exists for
/// a synchronous FMU; `fmi2Discard` as the standard prescribes.
///
/// # Safety
/// As [`boundary`]; `value` is NULL or writable.
pub unsafe fn get_other_status<T>(
    c: fmi2Component,
    function: Function,
    kind: fmi2StatusKind,
    value: *mut T,
) -> fmi2Status {
    unsafe {
        boundary(c, function, |_| {
            value.as_mut().ok_or_else(|| Fault::error("argument value is NULL"))?;
            Err(Fault::discard(format!("status kind {kind} is not available: doStep is synchronous")))
        })
    }
}

/// Silences unused-import warnings for types used only in the macro.
#[doc(hidden)]
pub type CInt = c_int;
#[doc(hidden)]
pub type CChar = c_char;
