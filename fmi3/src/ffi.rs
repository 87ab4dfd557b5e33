//! The FMI 3.0 C boundary: with the bodies of `functions.rs`, the only `unsafe` of this
//! crate. Every entry point has the three parts of the FMI 2.0 boundary (panic/NULL boundary,
//! checked arguments, one safe call into the shared core); status becomes `fmi3Status` in
//! [`status`](crate::types::status) only. The argument and FMU-state helpers are `fmi_abi`'s, shared with FMI 2.0.
#![allow(unsafe_code)]

use std::ffi::CStr;
use std::path::PathBuf;

use fmi_abi::{Call, Handle, c_str, fmu_state, guard, slice, slice_mut};
use fmi_core::{
    AnyInstance, Fault, FmiResult, InstanceState, Interface, LogCategory, LogSink, Logger, ModelEntry, Status,
};

use crate::types::*;
use crate::{Function, State, time_value_reference};

/// The importer's `fmi3LogMessageCallback` with its instanceEnvironment.
#[derive(Debug)]
struct Fmi3Sink {
    callback: unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String),
    environment: fmi3InstanceEnvironment,
}

// SAFETY: the environment is an opaque token handed back to the importer's callback, never
// dereferenced here; FMI lets one thread at a time use an instance.
unsafe impl Send for Fmi3Sink {}

impl LogSink for Fmi3Sink {
    fn send(&self, _instance_name: &CStr, s: Status, category: &CStr, message: &CStr) {
        // SAFETY: the importer's callback, with NUL-terminated strings that outlive the call;
        // not variadic, so a '%' in the message is just a character.
        unsafe { (self.callback)(self.environment, status(s), category.as_ptr(), message.as_ptr()) }
    }
}

fn logger(callback: fmi3LogMessageCallback, environment: fmi3InstanceEnvironment, name: &str, on: bool) -> Logger {
    let sink = callback.map(|callback| Box::new(Fmi3Sink { callback, environment }) as Box<dyn LogSink>);
    Logger::with_sink(sink, name, on)
}

/// What `fmi3Instance` points to, behind the tag of [`Handle`].
struct Component {
    instance: Box<dyn AnyInstance>,
    /// In Configuration Mode (over Instantiated) or Reconfiguration Mode (over Step Mode).
    configuring: bool,
    time_value_reference: u32,
}

const COMPONENT_TAG: u64 = 0x464d_4933_494e_5354; // "FMI3INST"

impl fmi_abi::Instance for Component {
    fn core(&mut self) -> &mut dyn AnyInstance {
        &mut *self.instance
    }

    /// A failed call ends (Re)configuration Mode: the instance is in Error (or Fatal) now.
    fn on_fault(&mut self, fault: &Fault) {
        self.configuring &= fault.status < Status::Error;
    }
}

impl Component {
    /// The FMI 3.0 state: the core's state, with the configuration flag over it.
    fn state(&self) -> State {
        match (self.instance.state(), self.configuring) {
            (InstanceState::Instantiated, false) => State::Instantiated,
            (InstanceState::Instantiated, true) => State::ConfigurationMode,
            (InstanceState::InitializationMode, _) => State::InitializationMode,
            (InstanceState::StepMode, false) => State::StepMode,
            (InstanceState::StepMode, true) => State::ReconfigurationMode,
            (InstanceState::StepDiscarded, _) => State::StepDiscarded,
            (InstanceState::Terminated, _) => State::Terminated,
            (InstanceState::StepCanceled | InstanceState::Error, _) => State::Error,
            (InstanceState::Fatal, _) => State::Fatal,
            (InstanceState::EventMode, _) => State::EventMode,
            (InstanceState::ContinuousTimeMode, _) => State::ContinuousTimeMode,
        }
    }

    fn enter_initialization_mode(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> FmiResult {
        self.instance.set_experiment(tolerance, start, stop)?;
        self.instance.enter_initialization_mode()
    }

    fn reset(&mut self) -> FmiResult {
        self.configuring = false;
        self.instance.reset()
    }

    fn set_configuring(&mut self, on: bool) -> FmiResult {
        self.configuring = on;
        Ok(())
    }

    /// Scalars only: nValues must equal nValueReferences.
    fn check_n_values(n_value_references: usize, n_values: usize) -> FmiResult {
        if n_values != n_value_references {
            return Err(Fault::error(format!(
                "nValues = {n_values} but nValueReferences = {n_value_references} (every variable of this FMU is a scalar)"
            )));
        }
        Ok(())
    }

    /// In (Re)configuration Mode only structural parameters may be set; this FMU has none.
    fn check_not_configuring(&self, vr: &[u32]) -> FmiResult {
        match vr.first() {
            Some(r) if self.configuring => Err(Fault::error(format!(
                "value reference {r} cannot be set in {:?}: only structural parameters can, and this FMU has none",
                self.state()
            ))),
            _ => Ok(()),
        }
    }

    fn get_float64(&mut self, vr: &[u32], values: &mut [f64]) -> FmiResult {
        if !vr.contains(&self.time_value_reference) {
            return self.instance.get_float64(vr, values);
        }
        for (r, out) in vr.iter().zip(values.iter_mut()) {
            if *r == self.time_value_reference {
                *out = self.instance.last_successful_time();
            } else {
                self.instance.get_float64(std::slice::from_ref(r), std::slice::from_mut(out))?;
            }
        }
        Ok(())
    }

    fn set_float64(&mut self, vr: &[u32], values: &[f64]) -> FmiResult {
        self.check_not_configuring(vr)?;
        if vr.contains(&self.time_value_reference) {
            return Err(Fault::error(format!(
                "value reference {} is the independent variable 'time', which cannot be set",
                self.time_value_reference
            )));
        }
        self.instance.set_float64(vr, values)
    }

    fn do_step(&mut self, t: f64, h: f64) -> FmiResult<f64> {
        self.instance.do_step(t, h)?;
        Ok(self.instance.last_successful_time())
    }
}

/// The boundary around every instance function: NULL and tag check, then the shared
/// [`fmi_abi::call`] with this standard's calling-sequence table; the status becomes `fmi3Status`.
///
/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate_co_simulation`] and not yet freed.
unsafe fn boundary(c: fmi3Instance, function: Function, body: impl FnOnce(&mut Component) -> FmiResult) -> fmi3Status {
    // SAFETY: the caller's contract.
    let Some(component) = (unsafe { Handle::<Component>::from_raw(c, COMPONENT_TAG) }) else {
        return fmi3Error;
    };
    let state = component.state();
    let interface = component.instance.interface();
    let other_interface = function.interface().is_some_and(|i| i != interface);
    let call = Call {
        c_name: function.c_name(),
        is_do_step: function == Function::DoStep,
        allowed: function.allowed_states().contains(state) && !other_interface,
        fatal: state == State::Fatal,
        recovery: "fmi3Reset or fmi3SetFMUState",
    };
    let illegal = || {
        if other_interface {
            format!(
                "Illegal call sequence: {} belongs to the other interface (this instance is {interface:?})",
                function.c_name()
            )
        } else {
            format!("Illegal call sequence: {} is not allowed in {state:?}", function.c_name())
        }
    };
    status(fmi_abi::call(component, call, illegal, body))
}

/// `fmi3InstantiateCoSimulation`: validates the arguments, picks the model by token (the
/// FMI 2.0 GUID), refuses Event Mode and intermediate variables, which this FMU does not
/// provide. Early return is allowed or not: this FMU never returns early either way.
///
/// # Safety
/// Every pointer is NULL or valid as the FMI 3.0 standard describes.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation(
    models: &[ModelEntry],
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    guard(std::ptr::null_mut(), || {
        // SAFETY: NULL or NUL-terminated strings per the standard.
        let name = unsafe { c_str(instance_name) }.map(|s| s.into_owned()).unwrap_or_default();
        let log = logger(log_message, instance_environment, if name.is_empty() { "?" } else { &name }, logging_on);
        let fail = |message: String| {
            log.log(Status::Error, LogCategory::StatusError, &format!("fmi3InstantiateCoSimulation: {message}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        if event_mode_used {
            return fail(
                "eventModeUsed = true is not supported: this FMU has no Event Mode (hasEventMode=false)".into(),
            );
        }
        if n_required_intermediate_variables > 0 {
            return fail(format!(
                "{n_required_intermediate_variables} requiredIntermediateVariables: this FMU provides no intermediate update"
            ));
        }
        let log_for_instance = logger(log_message, instance_environment, &name, logging_on);
        // SAFETY: as above.
        unsafe { create(models, Interface::CoSimulation, instantiation_token, resource_path, log_for_instance, fail) }
    })
}

/// The model whose token matches, instantiated for `interface`.
///
/// # Safety
/// As [`instantiate_co_simulation`].
unsafe fn create(
    models: &[ModelEntry],
    interface: Interface,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    log: Logger,
    fail: impl Fn(String) -> fmi3Instance,
) -> fmi3Instance {
    // SAFETY: NULL or a NUL-terminated string.
    let Some(token) = (unsafe { c_str(instantiation_token) }) else {
        return fail("instantiationToken is NULL".into());
    };
    let mut known = Vec::new();
    for entry in models {
        match entry.description() {
            Ok(description) if description.guid == token => {
                // SAFETY: as above. FMI 3.0 passes a native path, not a URI.
                let resources = unsafe { c_str(resource_path) }.map(|p| PathBuf::from(p.into_owned()));
                let time_value_reference = time_value_reference(description);
                let guid = description.guid.clone();
                let instance = match interface {
                    Interface::CoSimulation => entry.create(guid, log, resources),
                    Interface::ModelExchange => {
                        if !entry.provides_model_exchange() {
                            return fail(format!(
                                "model {} is Co-Simulation only (use fmi3InstantiateCoSimulation)",
                                description.info.model_identifier
                            ));
                        }
                        match entry.create_model_exchange(guid, log, resources) {
                            Some(instance) => instance,
                            None => return std::ptr::null_mut(),
                        }
                    }
                };
                let component = Component { instance, configuring: false, time_value_reference };
                return Handle::into_raw(COMPONENT_TAG, component);
            }
            Ok(description) => known.push(description.guid.as_str()),
            Err(e) => return fail(format!("model description is inconsistent: {e}")),
        }
    }
    fail(format!("instantiationToken {token} does not match this FMU (expected {})", known.join(" or ")))
}

/// `fmi3InstantiateModelExchange`: for a model with Model Exchange; refused (NULL, logged)
/// for a Co-Simulation-only one.
///
/// # Safety
/// As [`instantiate_co_simulation`].
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_model_exchange(
    models: &[ModelEntry],
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    guard(std::ptr::null_mut(), || {
        // SAFETY: NULL or NUL-terminated strings per the standard.
        let name = unsafe { c_str(instance_name) }.map(|s| s.into_owned()).unwrap_or_default();
        let log = logger(log_message, instance_environment, if name.is_empty() { "?" } else { &name }, logging_on);
        let fail = |message: String| {
            log.log(Status::Error, LogCategory::StatusError, &format!("fmi3InstantiateModelExchange: {message}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        let log_for_instance = logger(log_message, instance_environment, &name, logging_on);
        // SAFETY: as above.
        unsafe { create(models, Interface::ModelExchange, instantiation_token, resource_path, log_for_instance, fail) }
    })
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: interface types
/// this FMU does not have. Logs why and returns NULL.
///
/// # Safety
/// As [`instantiate_co_simulation`].
pub unsafe fn instantiate_unsupported(
    function: &str,
    instance_name: fmi3String,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    guard((), || {
        // SAFETY: NULL or a NUL-terminated string.
        let name = unsafe { c_str(instance_name) }.map(|s| s.into_owned()).unwrap_or_default();
        let message = format!("{function}: not supported: this FMU implements only Co-Simulation");
        logger(log_message, instance_environment, &name, false).log(Status::Error, LogCategory::StatusError, &message);
    });
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`: NULL-safe, always allowed; frees the instance and its FMU states.
///
/// # Safety
/// `c` is NULL or a live pointer returned by [`instantiate_co_simulation`].
pub unsafe fn free_instance(c: fmi3Instance) {
    // SAFETY: the caller's contract.
    unsafe { Handle::<Component>::free(c, COMPONENT_TAG) }
}

/// # Safety
/// As [`boundary`]; `categories` points to `n` C strings when `n > 0`.
pub unsafe fn set_debug_logging(
    c: fmi3Instance,
    on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::SetDebugLogging, |i| {
            let mut names = Vec::with_capacity(n);
            for &p in slice(categories, n, "categories")? {
                names.push(c_str(p).ok_or_else(|| Fault::error("a log category is NULL"))?.into_owned());
            }
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            i.instance.set_debug_logging(on, &names)
        })
    }
}

/// `fmi3EnterInitializationMode`: FMI 3.0 passes the experiment here (no setupExperiment).
///
/// # Safety
/// As [`boundary`].
pub unsafe fn enter_initialization_mode(
    c: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::EnterInitializationMode, |i| {
            i.enter_initialization_mode(
                tolerance_defined.then_some(tolerance),
                start_time,
                stop_time_defined.then_some(stop_time),
            )
        })
    }
}

/// The functions without arguments besides the instance.
///
/// # Safety
/// As [`boundary`].
pub unsafe fn simple(c: fmi3Instance, function: Function) -> fmi3Status {
    unsafe {
        boundary(c, function, |i| match function {
            Function::ExitInitializationMode => i.instance.exit_initialization_mode(),
            Function::Terminate => i.instance.terminate(),
            Function::Reset => i.reset(),
            Function::EnterConfigurationMode => i.set_configuring(true),
            Function::ExitConfigurationMode => i.set_configuring(false),
            Function::EnterEventMode => i.instance.enter_event_mode(),
            Function::EnterContinuousTimeMode => i.instance.enter_continuous_time_mode(),
            _ => Err(Fault::error("internal error: not a simple function")),
        })
    }
}

/// # Safety
/// As [`boundary`]; `vr` has `nvr` elements and `values` has `n_values`.
pub unsafe fn get_float64(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::GetFloat64, |i| {
            Component::check_n_values(nvr, n_values)?;
            i.get_float64(slice(vr, nvr, "valueReferences")?, slice_mut(values, n_values, "values")?)
        })
    }
}

/// # Safety
/// As [`get_float64`].
pub unsafe fn set_float64(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::SetFloat64, |i| {
            Component::check_n_values(nvr, n_values)?;
            i.set_float64(slice(vr, nvr, "valueReferences")?, slice(values, n_values, "values")?)
        })
    }
}

/// # Safety
/// As [`get_float64`].
pub unsafe fn get_int32(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::GetInt32, |i| {
            Component::check_n_values(nvr, n_values)?;
            i.instance.get_int32(slice(vr, nvr, "valueReferences")?, slice_mut(values, n_values, "values")?)
        })
    }
}

/// # Safety
/// As [`get_float64`].
pub unsafe fn set_int32(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::SetInt32, |i| {
            Component::check_n_values(nvr, n_values)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            i.check_not_configuring(vr)?;
            i.instance.set_int32(vr, slice(values, n_values, "values")?)
        })
    }
}

/// `fmi3Boolean` is a C `bool`; the bytes are read as `u8` so that a byte other than 0 or 1
/// from a careless importer is "true", never undefined behaviour.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn get_boolean(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::GetBoolean, |i| {
            Component::check_n_values(nvr, n_values)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            let out = slice_mut(values as *mut u8, n_values, "values")?;
            let mut read = vec![false; nvr];
            i.instance.get_boolean(vr, &mut read)?;
            for (o, v) in out.iter_mut().zip(read) {
                *o = u8::from(v);
            }
            Ok(())
        })
    }
}

/// # Safety
/// As [`get_boolean`].
pub unsafe fn set_boolean(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::SetBoolean, |i| {
            Component::check_n_values(nvr, n_values)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            let values: Vec<bool> = slice(values as *const u8, n_values, "values")?.iter().map(|&b| b != 0).collect();
            i.check_not_configuring(vr)?;
            i.instance.set_boolean(vr, &values)
        })
    }
}

/// Get and set of a type this FMU has no variable of (Float32, Int8, ..., String, Binary):
/// the arguments are checked as for any type, then any value reference is unknown.
///
/// # Safety
/// As [`boundary`]; `vr` has `nvr` elements.
pub unsafe fn no_variables_of_type(
    c: fmi3Instance,
    function: Function,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values_present: bool,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        boundary(c, function, |_| {
            Component::check_n_values(nvr, n_values)?;
            let vr = slice(vr, nvr, "valueReferences")?;
            if !values_present && n_values > 0 {
                return Err(Fault::error(format!("argument values is NULL but nValues is {n_values}")));
            }
            match vr.first() {
                Some(r) => Err(Fault::error(format!(
                    "value reference {r}: this FMU has no variables of the type of {}",
                    function.c_name()
                ))),
                None => Ok(()),
            }
        })
    }
}

/// `fmi3GetFMUState`: reuses `*state` when it is non-NULL.
///
/// # Safety
/// As [`boundary`]; `state` is NULL or points to a writable `fmi3FMUState`.
pub unsafe fn get_fmu_state(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    unsafe { boundary(c, Function::GetFMUState, |i| fmu_state::get(&mut *i.instance, state, "FMUState")) }
}

/// Restoring a state ends (Re)configuration Mode: the state is the core's.
///
/// # Safety
/// As [`boundary`]. `state` is only used as a key, never dereferenced.
pub unsafe fn set_fmu_state(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    unsafe {
        boundary(c, Function::SetFMUState, |i| {
            fmu_state::set(&mut *i.instance, state, "FMUState")?;
            i.configuring = false;
            Ok(())
        })
    }
}

/// `fmi3FreeFMUState`: a NULL `*state` is a no-op; `*state` is set to NULL.
///
/// # Safety
/// As [`get_fmu_state`].
pub unsafe fn free_fmu_state(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    unsafe { boundary(c, Function::FreeFMUState, |i| fmu_state::free(&mut *i.instance, state)) }
}

/// # Safety
/// As [`boundary`]; `size` is NULL or writable.
pub unsafe fn serialized_fmu_state_size(c: fmi3Instance, state: fmi3FMUState, size: *mut usize) -> fmi3Status {
    unsafe { boundary(c, Function::SerializedFMUStateSize, |i| fmu_state::serialized_size(&*i.instance, state, size)) }
}

/// # Safety
/// As [`boundary`]; `bytes` points to `size` writable bytes.
pub unsafe fn serialize_fmu_state(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    unsafe { boundary(c, Function::SerializeFMUState, |i| fmu_state::serialize(&*i.instance, state, bytes, size)) }
}

/// # Safety
/// As [`boundary`]; `bytes` points to `size` readable bytes; `state` is writable.
pub unsafe fn deserialize_fmu_state(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::DeserializeFMUState, |i| {
            fmu_state::deserialize(&mut *i.instance, bytes, size, state, "FMUState")
        })
    }
}

/// `fmi3DoStep`: a synchronous step to exactly `t + h`. The out-arguments are required (NULL
/// is an error) and written only on success: no event handling needed, no request to
/// terminate, no early return, lastSuccessfulTime = the new time.
///
/// # Safety
/// As [`boundary`]; the four out-arguments are NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::DoStep, |i| {
            let null = |name: &str| Fault::error(format!("argument {name} is NULL"));
            let event_handling_needed = event_handling_needed.as_mut().ok_or_else(|| null("eventHandlingNeeded"))?;
            let terminate_simulation = terminate_simulation.as_mut().ok_or_else(|| null("terminateSimulation"))?;
            let early_return = early_return.as_mut().ok_or_else(|| null("earlyReturn"))?;
            let last_successful_time = last_successful_time.as_mut().ok_or_else(|| null("lastSuccessfulTime"))?;
            let reached = i.do_step(current_communication_point, communication_step_size)?;
            *event_handling_needed = false;
            *terminate_simulation = false;
            *early_return = false;
            *last_successful_time = reached;
            Ok(())
        })
    }
}

/// `fmi3UpdateDiscreteStates`: one event iteration; the model never needs a second one (its
/// discrete state changes only at time events) and never terminates the simulation.
///
/// # Safety
/// As [`boundary`]; every pointer is NULL or writable.
pub unsafe fn update_discrete_states(
    c: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::UpdateDiscreteStates, |i| {
            let null = |name: &str| Fault::error(format!("argument {name} is NULL"));
            let need_update = discrete_states_need_update.as_mut().ok_or_else(|| null("discreteStatesNeedUpdate"))?;
            let terminate = terminate_simulation.as_mut().ok_or_else(|| null("terminateSimulation"))?;
            let nominals = nominals_changed.as_mut().ok_or_else(|| null("nominalsOfContinuousStatesChanged"))?;
            let values = values_changed.as_mut().ok_or_else(|| null("valuesOfContinuousStatesChanged"))?;
            let defined = next_event_time_defined.as_mut().ok_or_else(|| null("nextEventTimeDefined"))?;
            let time = next_event_time.as_mut().ok_or_else(|| null("nextEventTime"))?;
            let update = i.instance.new_discrete_states()?;
            (*need_update, *terminate, *nominals) = (false, false, false);
            *values = update.continuous_states_changed;
            *defined = update.next_event_time.is_some();
            *time = update.next_event_time.unwrap_or(0.0);
            Ok(())
        })
    }
}

/// # Safety
/// As [`boundary`]; `enter_event_mode` and `terminate_simulation` are NULL or writable.
pub unsafe fn completed_integrator_step(
    c: fmi3Instance,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    unsafe {
        boundary(c, Function::CompletedIntegratorStep, |i| {
            let enter = enter_event_mode.as_mut().ok_or_else(|| Fault::error("argument enterEventMode is NULL"))?;
            let terminate =
                terminate_simulation.as_mut().ok_or_else(|| Fault::error("argument terminateSimulation is NULL"))?;
            *enter = i.instance.completed_integrator_step()?;
            *terminate = false;
            Ok(())
        })
    }
}

/// # Safety
/// As [`boundary`].
pub unsafe fn set_time(c: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    unsafe { boundary(c, Function::SetTime, |i| i.instance.set_time(time)) }
}

/// # Safety
/// As [`boundary`]; `x` points to `n` elements when `n > 0`.
pub unsafe fn set_continuous_states(c: fmi3Instance, x: *const fmi3Float64, n: usize) -> fmi3Status {
    unsafe {
        boundary(c, Function::SetContinuousStates, |i| {
            i.instance.set_continuous_states(slice(x, n, "continuousStates")?)
        })
    }
}

/// The Model Exchange functions that fill an array of `n` Float64: derivatives, event
/// indicators, states, nominals.
///
/// # Safety
/// As [`boundary`]; `values` points to `n` writable elements when `n > 0`.
pub unsafe fn get_state_vector(c: fmi3Instance, function: Function, values: *mut fmi3Float64, n: usize) -> fmi3Status {
    unsafe {
        boundary(c, function, |i| match function {
            Function::GetContinuousStateDerivatives => i.instance.get_derivatives(slice_mut(values, n, "derivatives")?),
            Function::GetEventIndicators => i.instance.get_event_indicators(slice_mut(values, n, "eventIndicators")?),
            Function::GetContinuousStates => {
                i.instance.get_continuous_states(slice_mut(values, n, "continuousStates")?)
            }
            Function::GetNominalsOfContinuousStates => {
                i.instance.get_nominals_of_continuous_states(slice_mut(values, n, "nominals")?)
            }
            _ => Err(Fault::error("internal error: not a state-vector function")),
        })
    }
}

/// `fmi3GetNumberOfContinuousStates` and `fmi3GetNumberOfEventIndicators` (always 0: time
/// events only).
///
/// # Safety
/// As [`boundary`]; `n` is NULL or writable.
pub unsafe fn get_number(c: fmi3Instance, function: Function, n: *mut usize) -> fmi3Status {
    unsafe {
        boundary(c, function, |i| {
            let out = n.as_mut().ok_or_else(|| Fault::error("the output argument is NULL"))?;
            *out = match function {
                Function::GetNumberOfContinuousStates => i.instance.number_of_continuous_states(),
                _ => 0,
            };
            Ok(())
        })
    }
}

/// Functions of interface types or capabilities this FMU does not have: calling-sequence
/// check, then a logged `fmi3Error` naming what is missing.
///
/// # Safety
/// As [`boundary`].
pub unsafe fn unsupported(c: fmi3Instance, function: Function, capability: &str) -> fmi3Status {
    unsafe { boundary(c, function, |_| Err(Fault::error(format!("not supported: {capability}")))) }
}

/// What the functions of a capability this FMU lacks name as missing.
pub mod missing {
    pub const EVENT_MODE: &str = "Event Mode (hasEventMode=false)";
    pub const CLOCKS: &str = "clocks (this FMU has no Clock variables)";
    pub const DEPENDENCIES: &str = "variable dependencies (no providesPerElementDependencies)";
    pub const DERIVATIVES: &str = "derivatives (providesDirectionalDerivatives=false, providesAdjointDerivatives=false, maxOutputDerivativeOrder=0)";
    pub const MODEL_EXCHANGE: &str = "Model Exchange (this FMU implements only Co-Simulation)";
    pub const SCHEDULED_EXECUTION: &str = "Scheduled Execution (this FMU implements only Co-Simulation)";
}

pub fn get_version() -> fmi3String {
    c"3.0".as_ptr()
}
