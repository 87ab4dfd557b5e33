//! One FMU instance: the safe implementation of every FMI function for a model `M`, for both
//! standards. The C boundaries hand in checked slices and strings.

use std::cell::OnceCell;
use std::collections::HashMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::{
    Accessor, Causality, EventUpdate, Fault, FmiResult, InstanceState, Logger, Model, ModelExchange, Status, Variable,
    serialization,
};

/// Tolerance for matching `currentCommunicationPoint` with the instance's time: importers
/// accumulate `t += h`, which drifts by a few ulps per step.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Everything an FMU state holds: the model and the instance's place in the calling sequence.
/// Nothing of the instance's identity (name, logger, callbacks).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub(crate) struct Core<M: Model> {
    model: M,
    state: InstanceState,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
}

impl<M: Model> Core<M> {
    fn new(model: M) -> Self {
        Self { model, state: InstanceState::Instantiated, time: 0.0, start_time: 0.0, stop_time: None }
    }
}

/// Getter of a Real variable.
type RealGetter<M> = fn(&M) -> f64;

/// What `fmi2SetReal` needs of a Real input without a tunable guard, packed for the fast path.
struct RealInput<M> {
    set: fn(&mut M, f64),
    /// Declared range, within the finite doubles (`-f64::MAX ..= f64::MAX` when not declared):
    /// `min <= x && x <= max` also rejects NaN and the infinities.
    min: f64,
    max: f64,
}

impl<M> RealInput<M> {
    /// The entry of a value reference the fast path does not take (not a Real input, or one
    /// with a tunable guard): its empty range refuses every value.
    const REFUSED: Self = Self { set: |_, _| {}, min: f64::INFINITY, max: f64::NEG_INFINITY };

    #[inline]
    fn accepts(&self, x: f64) -> bool {
        self.min <= x && x <= self.max
    }
}

/// The interface an instance was instantiated for (FMI 2.0 `fmuType`, FMI 3.0 the
/// instantiate function).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

/// An FMU instance of model `M`.
pub struct Instance<M: Model> {
    guid: String,
    interface: Interface,
    /// The model's Model Exchange functions, in a Model Exchange instance only.
    model_exchange: Option<ModelExchange<M>>,
    /// Model Exchange: time, states or inputs changed since the outputs were last computed.
    outputs_stale: bool,
    logger: Logger,
    #[allow(dead_code)]
    resource_directory: Option<PathBuf>,
    variables: Vec<Variable<M>>,
    /// `(index into variables, getter)` of every Real output, for [`Self::check_finite`].
    real_outputs: Vec<(usize, RealGetter<M>)>,
    /// Per value reference: the getter of a Real variable (fast path of `fmi2GetReal`).
    real_getters: Vec<Option<RealGetter<M>>>,
    /// Per value reference: a Real input without tunable guard (fast path of `fmi2SetReal`;
    /// inputs may be set in every state that allows `fmi2SetReal`), else
    /// [`RealInput::REFUSED`].
    real_inputs: Vec<RealInput<M>>,
    core: Core<M>,
    /// In InitializationMode: the model as fmi2ExitInitializationMode would leave it from the
    /// values set so far (or why it cannot be computed), built on the first read after a
    /// change. Getters read it, so every output read in InitializationMode is the value the
    /// model computes from the current parameters, inputs and initial state (FMI 2.0,
    /// 4.2.4: a master may read calculated outputs there), never a placeholder.
    initialization_preview: OnceCell<Result<M, String>>,
    /// FMU states handed out to the importer, keyed by the address the importer holds. The
    /// importer's pointer is only ever used as a key, never dereferenced.
    fmu_states: HashMap<usize, Box<Core<M>>>,
}

impl<M: Model> std::fmt::Debug for Instance<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance").field("name", &self.logger.instance_name()).field("guid", &self.guid).finish()
    }
}

/// A handle to an FMU state: the address the importer sees as `fmi2FMUstate`.
pub type StateHandle = usize;

/// The FMI functions of an instance, independent of its model type, so one library can
/// export several models.
pub trait AnyInstance: Send {
    fn logger(&self) -> &Logger;
    fn state(&self) -> InstanceState;
    /// Records the outcome of a failed call to the function named `c_name`: logs it and moves
    /// to the state the standard prescribes (Error, StepDiscarded after a discarded step, Fatal).
    fn record_fault(&mut self, c_name: &str, is_do_step: bool, fault: &Fault);
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult;
    fn set_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> FmiResult;
    fn enter_initialization_mode(&mut self) -> FmiResult;
    fn exit_initialization_mode(&mut self) -> FmiResult;
    fn terminate(&mut self) -> FmiResult;
    fn reset(&mut self) -> FmiResult;
    fn get_float64(&mut self, vr: &[u32], values: &mut [f64]) -> FmiResult;
    fn get_int32(&mut self, vr: &[u32], values: &mut [i32]) -> FmiResult;
    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> FmiResult;
    fn set_float64(&mut self, vr: &[u32], values: &[f64]) -> FmiResult;
    fn set_int32(&mut self, vr: &[u32], values: &[i32]) -> FmiResult;
    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> FmiResult;
    /// Copies the current state into `reuse` (a handle previously returned) or a new state.
    fn get_fmu_state(&mut self, reuse: Option<StateHandle>) -> FmiResult<StateHandle>;
    fn set_fmu_state(&mut self, handle: StateHandle) -> FmiResult;
    fn free_fmu_state(&mut self, handle: StateHandle) -> FmiResult;
    fn serialize_fmu_state(&self, handle: StateHandle) -> FmiResult<Vec<u8>>;
    fn deserialize_fmu_state(&mut self, bytes: &[u8], reuse: Option<StateHandle>) -> FmiResult<StateHandle>;
    fn do_step(&mut self, current_communication_point: f64, communication_step_size: f64) -> FmiResult;
    fn last_successful_time(&self) -> f64;

    // ---- Model Exchange (an error in a Co-Simulation instance) ----
    /// The interface this instance was instantiated for.
    fn interface(&self) -> Interface;
    /// Number of continuous states (0 in a Co-Simulation instance).
    fn number_of_continuous_states(&self) -> usize;
    fn enter_event_mode(&mut self) -> FmiResult;
    /// One event iteration (FMI 2.0 `fmi2NewDiscreteStates`, FMI 3.0 `fmi3UpdateDiscreteStates`).
    fn new_discrete_states(&mut self) -> FmiResult<EventUpdate>;
    fn enter_continuous_time_mode(&mut self) -> FmiResult;
    /// Returns whether the importer must enter Event Mode now (a time event was passed).
    fn completed_integrator_step(&mut self) -> FmiResult<bool>;
    fn set_time(&mut self, time: f64) -> FmiResult;
    fn get_continuous_states(&self, x: &mut [f64]) -> FmiResult;
    fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult;
    fn get_derivatives(&mut self, dx: &mut [f64]) -> FmiResult;
    fn get_nominals_of_continuous_states(&self, nominals: &mut [f64]) -> FmiResult;
    /// The model has no event indicators: only `ni = 0` is accepted.
    fn get_event_indicators(&self, indicators: &mut [f64]) -> FmiResult;
}

/// Refuses `value` of the variable `name` outside its declared range (`(min, max)`; an absent
/// bound is shown as `unbounded`'s).
fn within_range<T: PartialOrd + Copy + std::fmt::Display>(
    name: &str,
    value: T,
    (min, max): (Option<T>, Option<T>),
    unbounded: (T, T),
) -> FmiResult {
    if min.is_some_and(|lo| value < lo) || max.is_some_and(|hi| value > hi) {
        return Err(Fault::error(format!(
            "value {value} of '{name}' is outside its range [{}, {}]",
            min.unwrap_or(unbounded.0),
            max.unwrap_or(unbounded.1)
        )));
    }
    Ok(())
}

impl<M: Model> Instance<M> {
    /// A Model Exchange instance, if `M` offers the interface.
    pub(crate) fn new_model_exchange(
        guid: String,
        logger: Logger,
        resource_directory: Option<PathBuf>,
    ) -> Option<Self> {
        let model_exchange = M::model_exchange()?;
        let mut instance = Self::new(guid, logger, resource_directory);
        instance.interface = Interface::ModelExchange;
        instance.model_exchange = Some(model_exchange);
        Some(instance)
    }

    pub(crate) fn new(guid: String, logger: Logger, resource_directory: Option<PathBuf>) -> Self {
        let variables = M::variables();
        let real_outputs = variables
            .iter()
            .enumerate()
            .filter_map(|(index, v)| match v.accessor {
                Accessor::Float64 { get, .. } if v.causality == Causality::Output => Some((index, get)),
                _ => None,
            })
            .collect();
        let real_getters = variables
            .iter()
            .map(|v| match v.accessor {
                Accessor::Float64 { get, .. } => Some(get),
                _ => None,
            })
            .collect();
        let real_inputs = variables
            .iter()
            .map(|v| match v.accessor {
                Accessor::Float64 { min, max, set: Some(set), .. }
                    if v.causality == Causality::Input && v.tunable_guard.is_none() =>
                {
                    RealInput {
                        set,
                        min: min.unwrap_or(f64::NEG_INFINITY).max(-f64::MAX),
                        max: max.unwrap_or(f64::INFINITY).min(f64::MAX),
                    }
                }
                _ => RealInput::REFUSED,
            })
            .collect();
        Self {
            guid,
            interface: Interface::CoSimulation,
            model_exchange: None,
            outputs_stale: true,
            logger,
            resource_directory,
            variables,
            real_outputs,
            real_getters,
            real_inputs,
            core: Core::new(M::default()),
            initialization_preview: OnceCell::new(),
            fmu_states: HashMap::new(),
        }
    }

    /// The model the getters read: in InitializationMode its initialization preview, else
    /// the model itself.
    fn readable_model(&self) -> FmiResult<&M> {
        if self.core.state != InstanceState::InitializationMode {
            return Ok(&self.core.model);
        }
        let preview = self.initialization_preview.get_or_init(|| {
            let mut preview = self.core.model.clone();
            preview
                .exit_initialization_mode(self.core.start_time, &Logger::silent())
                .map(|()| preview)
                .map_err(|e| e.to_string())
        });
        preview.as_ref().map_err(|reason| {
            Fault::error(format!("the outputs cannot be computed from the values set in InitializationMode: {reason}"))
        })
    }

    /// Called after anything that changes the model: the next read in InitializationMode
    /// computes a new preview.
    fn invalidate_preview(&mut self) {
        // `take` on an empty cell would still move the whole (model-sized) cell: test first.
        if self.initialization_preview.get().is_some() {
            self.initialization_preview.take();
        }
    }

    fn variable(&self, vr: u32) -> FmiResult<&Variable<M>> {
        self.variables.get(vr as usize).ok_or_else(|| {
            Fault::error(format!("unknown value reference {vr} (this FMU has {} variables)", self.variables.len()))
        })
    }

    /// Checks that every variable in `vr` may be set now, before anything is written.
    fn check_settable(&self, vr: &[u32], n_values: usize) -> FmiResult {
        if vr.len() != n_values {
            return Err(Fault::error(format!("{} value references but {n_values} values", vr.len())));
        }
        for &r in vr {
            let v = self.variable(r)?;
            if !v.is_settable() {
                return Err(Fault::error(format!(
                    "variable '{}' (vr {r}) is a {} and cannot be set",
                    v.name,
                    v.causality.xml()
                )));
            }
            let simulating = matches!(
                self.core.state,
                InstanceState::StepMode | InstanceState::EventMode | InstanceState::ContinuousTimeMode
            );
            if self.core.state == InstanceState::ContinuousTimeMode && v.causality != Causality::Input {
                return Err(Fault::error(format!(
                    "variable '{}' (vr {r}) is a {} and cannot be set in Continuous-Time Mode (only inputs can)",
                    v.name,
                    v.causality.xml()
                )));
            }
            if simulating && let Some(reason) = v.tunable_guard.and_then(|guard| guard(&self.core.model)) {
                return Err(Fault::error(format!("variable '{}' (vr {r}) cannot be set now: {reason}", v.name)));
            }
            if simulating && !v.settable_during_simulation() {
                return Err(Fault::error(format!(
                    "variable '{}' (vr {r}) is a {} {} and can only be set before fmi2ExitInitializationMode",
                    v.name,
                    v.variability.xml(),
                    v.causality.xml()
                )));
            }
        }
        Ok(())
    }

    /// Every Real output must be finite after initialization and after each step (outputs
    /// carry the model's state; locals are diagnostics and may be costly to compute).
    fn check_finite(&self) -> FmiResult {
        let model = &self.core.model;
        if model.outputs_finite() == Some(true) {
            return Ok(());
        }
        match self.real_outputs.iter().find(|(_, get)| !get(model).is_finite()) {
            None => Ok(()),
            Some(&(index, get)) => Err(Fault::error(format!(
                "model state is not finite at t = {}: {} = {}",
                self.core.time,
                self.variables[index].name,
                get(model)
            ))),
        }
    }

    /// A restored state must hold what the setters would have accepted: every parameter and
    /// input within its declared range (and Reals finite), so no edited blob can smuggle in,
    /// say, a negative sample period.
    fn check_declared_ranges(&self, model: &M) -> FmiResult {
        for v in self.variables.iter().filter(|v| v.is_settable()) {
            let bad = match v.accessor {
                Accessor::Float64 { min, max, get, .. } => {
                    let x = get(model);
                    (!x.is_finite() || min.is_some_and(|lo| x < lo) || max.is_some_and(|hi| x > hi))
                        .then(|| x.to_string())
                }
                Accessor::Int32 { min, max, get, .. } => {
                    let x = get(model);
                    (min.is_some_and(|lo| x < lo) || max.is_some_and(|hi| x > hi)).then(|| x.to_string())
                }
                Accessor::Boolean { .. } => None,
            };
            if let Some(value) = bad {
                return Err(Fault::error(format!(
                    "serialized FMU state rejected: '{}' = {value} is not finite or outside its declared range",
                    v.name
                )));
            }
        }
        Ok(())
    }

    fn type_mismatch(v: &Variable<M>, vr: u32, expected: &str) -> Fault {
        Fault::error(format!("value reference {vr} is {} variable '{}', not {expected}", v.base_type().xml(), v.name))
    }

    /// `fmi2SetReal` off its fast path: every check, with its message, before anything is
    /// written. Out of line: the fast path stays small.
    #[cold]
    #[inline(never)]
    fn set_float64_checked(&mut self, vr: &[u32], values: &[f64]) -> FmiResult {
        self.check_settable(vr, values.len())?;
        for (&r, &value) in vr.iter().zip(values) {
            let v = &self.variables[r as usize];
            let Accessor::Float64 { min, max, .. } = v.accessor else { return Err(Self::type_mismatch(v, r, "Real")) };
            if !value.is_finite() {
                return Err(Fault::error(format!("value of '{}' must be finite, got {value}", v.name)));
            }
            within_range(v.name, value, (min, max), (f64::NEG_INFINITY, f64::INFINITY))?;
        }
        self.invalidate_preview();
        for (&r, &value) in vr.iter().zip(values) {
            if let Accessor::Float64 { set: Some(set), .. } = self.variables[r as usize].accessor {
                set(&mut self.core.model, value);
            }
        }
        Ok(())
    }

    /// The fault of an `fmi2GetReal` whose `vr` holds a reference that is unknown or not Real
    /// (the first one). Out of line: the fast path stays small.
    #[cold]
    #[inline(never)]
    fn get_float64_fault(&self, vr: &[u32]) -> FmiResult {
        for &r in vr {
            let v = self.variable(r)?;
            if !matches!(v.accessor, Accessor::Float64 { .. }) {
                return Err(Self::type_mismatch(v, r, "Real"));
            }
        }
        Err(Fault::error("internal error: the Real getter table disagrees with the variable table"))
    }

    /// Model Exchange: recomputes the outputs from the current time, states and inputs if any
    /// changed since (the getters read the model's output fields).
    fn refresh_outputs(&mut self) -> FmiResult {
        if self.outputs_stale
            && let Some(me) = &self.model_exchange
            && matches!(
                self.core.state,
                InstanceState::EventMode | InstanceState::ContinuousTimeMode | InstanceState::Terminated
            )
        {
            (me.update_outputs)(&mut self.core.model)?;
            self.outputs_stale = false;
        }
        Ok(())
    }

    /// The Model Exchange functions, or the error of a Co-Simulation instance.
    fn model_exchange(&self) -> FmiResult<ModelExchange<M>> {
        self.model_exchange.ok_or_else(|| {
            Fault::error("this is a Model Exchange function, but the instance was instantiated for Co-Simulation")
        })
    }

    /// The model's states, in an array of `n` elements (the number the importer gives).
    fn check_state_count(&self, me: &ModelExchange<M>, n: usize, name: &str) -> FmiResult {
        let expected = me.number_of_states();
        if n != expected {
            return Err(Fault::error(format!(
                "expected {name} = {expected} (the number of continuous states) but got {n}"
            )));
        }
        Ok(())
    }

    fn state_entry(&mut self, handle: StateHandle) -> FmiResult<&mut Box<Core<M>>> {
        self.fmu_states
            .get_mut(&handle)
            .ok_or_else(|| Fault::error(format!("FMU state {handle:#x} was not created by this instance or was freed")))
    }

    fn store_state(&mut self, core: Core<M>, reuse: Option<StateHandle>) -> FmiResult<StateHandle> {
        match reuse {
            Some(handle) => {
                **self.state_entry(handle)? = core;
                Ok(handle)
            }
            None => {
                let boxed = Box::new(core);
                let handle = &*boxed as *const Core<M> as usize;
                self.fmu_states.insert(handle, boxed);
                Ok(handle)
            }
        }
    }
}

impl<M: Model> AnyInstance for Instance<M> {
    fn logger(&self) -> &Logger {
        &self.logger
    }

    fn state(&self) -> InstanceState {
        self.core.state
    }

    fn record_fault(&mut self, c_name: &str, is_do_step: bool, fault: &Fault) {
        self.logger.log(fault.status, fault.status.log_category(), &format!("{c_name}: {}", fault.message));
        match fault.status {
            Status::Error => self.core.state = InstanceState::Error,
            Status::Fatal => self.core.state = InstanceState::Fatal,
            Status::Discard if is_do_step => self.core.state = InstanceState::StepDiscarded,
            _ => {}
        }
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> FmiResult {
        self.logger.set_debug_logging(on, categories).map_err(Fault::error)
    }

    fn set_experiment(&mut self, _tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> FmiResult {
        if !start_time.is_finite() {
            return Err(Fault::error(format!("startTime must be finite, got {start_time}")));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return Err(Fault::error(format!("stopTime {stop} must be finite and >= startTime {start_time}")));
        }
        self.core.start_time = start_time;
        self.core.time = start_time;
        self.core.stop_time = stop_time;
        self.invalidate_preview();
        Ok(())
    }

    fn enter_initialization_mode(&mut self) -> FmiResult {
        self.core.state = InstanceState::InitializationMode;
        self.invalidate_preview();
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> FmiResult {
        let start_time = self.core.start_time;
        self.core.model.exit_initialization_mode(start_time, &self.logger)?;
        self.core.time = start_time;
        self.core.state = match &self.model_exchange {
            Some(me) => {
                (me.enter_model_exchange)(&mut self.core.model, start_time)?;
                self.outputs_stale = true;
                InstanceState::EventMode
            }
            None => InstanceState::StepMode,
        };
        self.invalidate_preview();
        self.check_finite()
    }

    fn terminate(&mut self) -> FmiResult {
        self.core.state = InstanceState::Terminated;
        Ok(())
    }

    fn reset(&mut self) -> FmiResult {
        self.core = Core::new(M::default());
        self.outputs_stale = true;
        self.invalidate_preview();
        Ok(())
    }

    fn get_float64(&mut self, vr: &[u32], values: &mut [f64]) -> FmiResult {
        self.refresh_outputs()?;
        let model = self.readable_model()?;
        // Fast path, one pass: every reference is a Real variable. At the first that is not,
        // the call fails (values already written are undefined, as the standard allows).
        for (&r, out) in vr.iter().zip(values.iter_mut()) {
            let Some(Some(get)) = self.real_getters.get(r as usize) else {
                return self.get_float64_fault(vr);
            };
            *out = get(model);
        }
        Ok(())
    }

    fn get_int32(&mut self, vr: &[u32], values: &mut [i32]) -> FmiResult {
        self.refresh_outputs()?;
        let model = self.readable_model()?;
        for &r in vr {
            let v = self.variable(r)?;
            if !matches!(v.accessor, Accessor::Int32 { .. }) {
                return Err(Self::type_mismatch(v, r, "Integer"));
            }
        }
        for (&r, out) in vr.iter().zip(values.iter_mut()) {
            if let Accessor::Int32 { get, .. } = self.variables[r as usize].accessor {
                *out = get(model);
            }
        }
        Ok(())
    }

    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> FmiResult {
        self.refresh_outputs()?;
        let model = self.readable_model()?;
        for &r in vr {
            let v = self.variable(r)?;
            if !matches!(v.accessor, Accessor::Boolean { .. }) {
                return Err(Self::type_mismatch(v, r, "Boolean"));
            }
        }
        for (&r, out) in vr.iter().zip(values.iter_mut()) {
            if let Accessor::Boolean { get, .. } = self.variables[r as usize].accessor {
                *out = get(model);
            }
        }
        Ok(())
    }

    fn set_float64(&mut self, vr: &[u32], values: &[f64]) -> FmiResult {
        // Fast path: only Real inputs without guard, finite values within their ranges (what
        // a master sets every step). Anything else takes the checked path, with its messages.
        let inputs = &self.real_inputs[..];
        let fast = vr.len() == values.len()
            && vr.iter().zip(values).all(|(&r, &x)| inputs.get(r as usize).is_some_and(|i| i.accepts(x)));
        if fast {
            self.invalidate_preview();
            let (inputs, model) = (&self.real_inputs[..], &mut self.core.model);
            for (&r, &x) in vr.iter().zip(values) {
                (inputs[r as usize].set)(model, x);
            }
            return Ok(());
        }
        self.set_float64_checked(vr, values)
    }

    fn set_int32(&mut self, vr: &[u32], values: &[i32]) -> FmiResult {
        self.check_settable(vr, values.len())?;
        for (&r, &value) in vr.iter().zip(values) {
            let v = &self.variables[r as usize];
            let Accessor::Int32 { min, max, .. } = v.accessor else {
                return Err(Self::type_mismatch(v, r, "Integer"));
            };
            within_range(v.name, value, (min, max), (i32::MIN, i32::MAX))?;
        }
        self.invalidate_preview();
        for (&r, &value) in vr.iter().zip(values) {
            if let Accessor::Int32 { set: Some(set), .. } = self.variables[r as usize].accessor {
                set(&mut self.core.model, value);
            }
        }
        Ok(())
    }

    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> FmiResult {
        self.check_settable(vr, values.len())?;
        for &r in vr {
            let v = &self.variables[r as usize];
            if !matches!(v.accessor, Accessor::Boolean { .. }) {
                return Err(Self::type_mismatch(v, r, "Boolean"));
            }
        }
        self.invalidate_preview();
        for (&r, &value) in vr.iter().zip(values) {
            if let Accessor::Boolean { set: Some(set), .. } = self.variables[r as usize].accessor {
                set(&mut self.core.model, value);
            }
        }
        Ok(())
    }

    fn get_fmu_state(&mut self, reuse: Option<StateHandle>) -> FmiResult<StateHandle> {
        let core = self.core.clone();
        self.store_state(core, reuse)
    }

    fn set_fmu_state(&mut self, handle: StateHandle) -> FmiResult {
        let core = (**self.state_entry(handle)?).clone();
        self.core = core;
        self.outputs_stale = true;
        self.invalidate_preview();
        Ok(())
    }

    fn free_fmu_state(&mut self, handle: StateHandle) -> FmiResult {
        self.fmu_states.remove(&handle).map(drop).ok_or_else(|| {
            Fault::error(format!("FMU state {handle:#x} was not created by this instance or was already freed"))
        })
    }

    fn serialize_fmu_state(&self, handle: StateHandle) -> FmiResult<Vec<u8>> {
        let core = self.fmu_states.get(&handle).ok_or_else(|| {
            Fault::error(format!("FMU state {handle:#x} was not created by this instance or was freed"))
        })?;
        serialization::encode(&self.guid, &**core).map_err(Fault::error)
    }

    fn deserialize_fmu_state(&mut self, bytes: &[u8], reuse: Option<StateHandle>) -> FmiResult<StateHandle> {
        // `*FMUstate` is an output here: reuse it only if it is one of ours, else allocate.
        let reuse = reuse.filter(|handle| self.fmu_states.contains_key(handle));
        let core: Core<M> = serialization::decode(&self.guid, bytes).map_err(Fault::error)?;
        let stop_time_ok = core.stop_time.is_none_or(|stop| stop.is_finite() && stop >= core.start_time);
        if !core.time.is_finite()
            || !core.start_time.is_finite()
            || !stop_time_ok
            || matches!(core.state, InstanceState::Fatal | InstanceState::StepCanceled)
        {
            return Err(Fault::error("serialized FMU state rejected: invalid time, stop time or state"));
        }
        let other_interface = match self.interface {
            Interface::CoSimulation => core.state.is_model_exchange(),
            Interface::ModelExchange => core.state.is_co_simulation(),
        };
        if other_interface {
            return Err(Fault::error(format!(
                "serialized FMU state rejected: its state {:?} belongs to the other interface (this instance is {:?})",
                core.state, self.interface
            )));
        }
        self.check_declared_ranges(&core.model)?;
        core.model
            .validate_restored_state()
            .map_err(|e| Fault::error(format!("serialized FMU state rejected: {e}")))?;
        self.store_state(core, reuse)
    }

    fn do_step(&mut self, current_communication_point: f64, communication_step_size: f64) -> FmiResult {
        let (t, h) = (current_communication_point, communication_step_size);
        if !(h.is_finite() && h > 0.0) {
            return Err(Fault::error(format!("communicationStepSize must be finite and > 0, got {h}")));
        }
        if !t.is_finite() || (t - self.core.time).abs() > time_tolerance(self.core.time) {
            return Err(Fault::error(format!("expected currentCommunicationPoint {} but got {t}", self.core.time)));
        }
        if let Some(stop) = self.core.stop_time
            && t + h > stop + time_tolerance(stop)
        {
            return Err(Fault::error(format!("step to {} would pass stopTime {stop}", t + h)));
        }
        // The model steps from the instance's own time (checked above to match the master's
        // currentCommunicationPoint within round-off), as the Reference FMUs do: results do not
        // depend on how a master computes its time points (t = k h, t += h, nanoseconds).
        let own_time = self.core.time;
        self.core.model.do_step(own_time, h, &self.logger)?;
        self.core.time = own_time + h;
        self.check_finite()
    }

    fn last_successful_time(&self) -> f64 {
        self.core.time
    }

    fn interface(&self) -> Interface {
        self.interface
    }

    fn number_of_continuous_states(&self) -> usize {
        self.model_exchange.map_or(0, |me| me.number_of_states())
    }

    fn enter_event_mode(&mut self) -> FmiResult {
        self.model_exchange()?;
        self.core.state = InstanceState::EventMode;
        Ok(())
    }

    fn new_discrete_states(&mut self) -> FmiResult<EventUpdate> {
        let me = self.model_exchange()?;
        let update = (me.time_event)(&mut self.core.model, self.core.time)?;
        self.outputs_stale = true;
        Ok(update)
    }

    fn enter_continuous_time_mode(&mut self) -> FmiResult {
        self.model_exchange()?;
        self.core.state = InstanceState::ContinuousTimeMode;
        Ok(())
    }

    fn completed_integrator_step(&mut self) -> FmiResult<bool> {
        let me = self.model_exchange()?;
        // A time event the solver stepped over (or onto) is due now.
        Ok((me.next_time_event)(&self.core.model).is_some_and(|t_event| t_event <= self.core.time))
    }

    fn set_time(&mut self, time: f64) -> FmiResult {
        let me = self.model_exchange()?;
        if !time.is_finite() {
            return Err(Fault::error(format!("time must be finite, got {time}")));
        }
        (me.set_time)(&mut self.core.model, time)?;
        self.core.time = time;
        self.outputs_stale = true;
        Ok(())
    }

    fn get_continuous_states(&self, x: &mut [f64]) -> FmiResult {
        let me = self.model_exchange()?;
        self.check_state_count(&me, x.len(), "nx")?;
        if self.core.state == InstanceState::InitializationMode {
            // The initial states that leaving Initialization Mode would give.
            let mut preview = self.readable_model()?.clone();
            (me.enter_model_exchange)(&mut preview, self.core.start_time)?;
            (me.continuous_states)(&preview, x);
            return Ok(());
        }
        (me.continuous_states)(&self.core.model, x);
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult {
        let me = self.model_exchange()?;
        self.check_state_count(&me, x.len(), "nx")?;
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Fault::error(format!(
                "continuous state {i} ('{}') must be finite, got {v}",
                me.state_variables[i].0
            )));
        }
        (me.set_continuous_states)(&mut self.core.model, x)?;
        self.outputs_stale = true;
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> FmiResult {
        let me = self.model_exchange()?;
        self.check_state_count(&me, dx.len(), "nx")?;
        (me.derivatives)(&mut self.core.model, dx)?;
        self.outputs_stale = false;
        match dx.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) => Err(Fault::error(format!(
                "derivative '{}' is not finite at t = {}: {}",
                me.state_variables[i].1, self.core.time, dx[i]
            ))),
        }
    }

    fn get_nominals_of_continuous_states(&self, nominals: &mut [f64]) -> FmiResult {
        let me = self.model_exchange()?;
        self.check_state_count(&me, nominals.len(), "nx")?;
        (me.nominals)(&self.core.model, nominals);
        Ok(())
    }

    fn get_event_indicators(&self, indicators: &mut [f64]) -> FmiResult {
        self.model_exchange()?;
        if !indicators.is_empty() {
            return Err(Fault::error(format!(
                "expected ni = 0 (this model has no event indicators: its events are time events) but got {}",
                indicators.len()
            )));
        }
        Ok(())
    }
}
