//! The fmi3 layer's standard tests: they drive any FMU library built with
//! `fmi3::export_fmus!` through its C functions, in-process, as an importer would (including
//! the misuse an importer must not commit). Each FMU crate runs them with one line:
//!
//! ```ignore
//! fmi3_conformance::standard_tests!(fmu_example);
//! ```
//!
//! The function table [`Api`] is `fmi3`'s, generated from its one function list;
//! [`check_signatures_against_official_headers`] compares each of the 75 signatures with the
//! official header typedef of fmi-sys (`fmi3DoStepTYPE`, ...) at compile time.
#![allow(unsafe_code)]
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

use fmi_core::{BaseType, Causality, ModelDescription};
use fmi_sys::fmi3 as h;
use fmi3::types::*;

pub mod bench;
pub mod checks;
pub mod model_exchange;

pub use fmi3::Api;

/// `let _: h::fmi3XTYPE = Some(api.x);` for every instance function of the list.
macro_rules! check_against_header {
    (($api:ident) $($c_name:ident $field:ident;)*) => {
        paste::paste! { $(let _: h::[<$c_name TYPE>] = Some($api.$field);)* }
    };
}

/// Compile-time check that every exported signature equals the official FMI 3.0 header's
/// typedef (`fmi3DoStepTYPE`, ...): this function does not compile otherwise.
pub fn check_signatures_against_official_headers(api: &Api) {
    let _: h::fmi3GetVersionTYPE = Some(api.get_version);
    let _: h::fmi3InstantiateModelExchangeTYPE = Some(api.instantiate_model_exchange);
    let _: h::fmi3InstantiateCoSimulationTYPE = Some(api.instantiate_co_simulation);
    let _: h::fmi3InstantiateScheduledExecutionTYPE = Some(api.instantiate_scheduled_execution);
    fmi3::__fmi3_functions!(callback check_against_header (api));
}

/// One logged message.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    pub status: fmi3Status,
    pub category: String,
    pub message: String,
}

/// Where the logger of one instance writes (the instanceEnvironment).
#[derive(Debug, Default)]
pub struct LogSink(Mutex<Vec<LogEntry>>);

/// The fmi3LogMessageCallback: not variadic, so plain Rust.
unsafe extern "C" fn record(env: *mut c_void, status: fmi3Status, category: *const c_char, message: *const c_char) {
    if env.is_null() || category.is_null() || message.is_null() {
        return;
    }
    // SAFETY: env is the Box<LogSink> we passed; the strings are valid for this call.
    let (sink, category, message) =
        unsafe { (&*(env as *const LogSink), CStr::from_ptr(category), CStr::from_ptr(message)) };
    sink.0.lock().unwrap().push(LogEntry {
        status,
        category: category.to_string_lossy().into_owned(),
        message: message.to_string_lossy().into_owned(),
    });
}

/// An FMU library under test: its FMI 3.0 functions, its FMI 2.0 functions (for the
/// same-numbers check) and one of its model descriptions.
#[derive(Debug, Clone)]
pub struct Fmu {
    pub api: Api,
    pub fmi2: fmi2::Api,
    pub description: ModelDescription,
}

/// How to instantiate, for the misuse checks.
#[derive(Debug, Clone)]
pub struct Instantiation {
    pub name: String,
    pub token: String,
    pub event_mode_used: bool,
    pub n_required_intermediate_variables: usize,
}

/// A live instance with its own logger; freed on drop.
pub struct Instance<'a> {
    pub fmu: &'a Fmu,
    pub c: fmi3Instance,
    pub log: Box<LogSink>,
}

// SAFETY: FMI allows an instance to move between threads between calls; the sink is a Mutex.
unsafe impl Send for Instance<'_> {}

impl std::fmt::Debug for Instance<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance").field("c", &self.c).finish()
    }
}

pub const OK: fmi3Status = fmi3OK;
pub const ERROR: fmi3Status = fmi3Error;

impl Fmu {
    /// The same library's FMI 2.0 Co-Simulation instance, set up at t = 0 and initialized
    /// (no logger); the caller frees it with `(self.fmi2.free_instance)(c)`.
    pub fn fmi2_initialized(&self, name: &CStr) -> fmi2::types::fmi2Component {
        let token = CString::new(self.description.guid.clone()).unwrap();
        let callbacks = fmi2::types::fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let api = &self.fmi2;
        // SAFETY: valid strings and callbacks that outlive the call (the FMU copies them).
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                fmi2::types::fmi2CoSimulation,
                token.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate returned NULL");
        // SAFETY: a live instance.
        unsafe {
            assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!((api.enter_initialization_mode)(c), OK);
            assert_eq!((api.exit_initialization_mode)(c), OK);
        }
        c
    }

    pub fn instantiation(&self, name: &str) -> Instantiation {
        Instantiation {
            name: name.into(),
            token: self.description.guid.clone(),
            event_mode_used: false,
            n_required_intermediate_variables: 0,
        }
    }

    /// `None` when fmi3InstantiateCoSimulation returns NULL, with what was logged.
    pub fn try_instantiate(&self, how: &Instantiation) -> Result<Instance<'_>, Vec<LogEntry>> {
        let log = Box::new(LogSink::default());
        let name = CString::new(how.name.clone()).unwrap();
        let token = CString::new(how.token.clone()).unwrap();
        let required = [0u32; 4];
        let api = &self.api;
        // SAFETY: valid C strings and a logger whose environment outlives the instance.
        let c = unsafe {
            (api.instantiate_co_simulation)(
                name.as_ptr(),
                token.as_ptr(),
                c"/tmp/fmu resources/".as_ptr(),
                false,
                false,
                how.event_mode_used,
                false,
                required.as_ptr(),
                how.n_required_intermediate_variables,
                &*log as *const LogSink as *mut c_void,
                Some(record),
                None,
            )
        };
        if c.is_null() {
            return Err(log.0.lock().unwrap().clone());
        }
        Ok(Instance { fmu: self, c, log })
    }

    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        self.try_instantiate(&self.instantiation(name)).unwrap_or_else(|log| panic!("instantiation failed: {log:?}"))
    }

    /// Value references of the variables of one base type, optionally filtered by causality.
    pub fn value_references(&self, base_type: BaseType, causality: Option<Causality>) -> Vec<u32> {
        let d = &self.description.variables;
        d.iter()
            .filter(|v| v.base_type == base_type && causality.is_none_or(|c| v.causality == c))
            .map(|v| v.value_reference)
            .collect()
    }

    pub fn step_size(&self) -> f64 {
        self.description.info.default_experiment.step_size
    }

    pub fn time_value_reference(&self) -> u32 {
        fmi3::time_value_reference(&self.description)
    }
}

/// What fmi3DoStep wrote into its out-arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepResult {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

impl Instance<'_> {
    fn api(&self) -> &Api {
        &self.fmu.api
    }

    pub fn log_entries(&self) -> Vec<LogEntry> {
        self.log.0.lock().unwrap().clone()
    }

    pub fn logged(&self, needle: &str) -> bool {
        self.log_entries().iter().any(|e| e.message.contains(needle))
    }

    pub fn enter_initialization(&self, start: f64, stop: Option<f64>) -> fmi3Status {
        let api = self.api();
        // SAFETY: live instance.
        unsafe { (api.enter_initialization_mode)(self.c, false, 0.0, start, stop.is_some(), stop.unwrap_or(0.0)) }
    }

    pub fn exit_initialization(&self) -> fmi3Status {
        let api = self.api();
        // SAFETY: live instance.
        unsafe { (api.exit_initialization_mode)(self.c) }
    }

    /// Enter (t = 0, no stop time) + exit, asserting each returns fmi3OK.
    pub fn initialize(&self) {
        assert_eq!(self.enter_initialization(0.0, None), OK, "{:?}", self.log_entries());
        assert_eq!(self.exit_initialization(), OK, "{:?}", self.log_entries());
    }

    /// fmi3DoStep; the out-arguments are pre-filled with sentinels, so a failed call that
    /// wrote them is visible.
    pub fn do_step(&self, t: f64, h: f64) -> (fmi3Status, StepResult) {
        let api = self.api();
        let mut r = StepResult {
            event_handling_needed: true,
            terminate_simulation: true,
            early_return: true,
            last_successful_time: f64::NAN,
        };
        // SAFETY: live instance, four writable out-arguments.
        let status = unsafe {
            (api.do_step)(
                self.c,
                t,
                h,
                false,
                &mut r.event_handling_needed,
                &mut r.terminate_simulation,
                &mut r.early_return,
                &mut r.last_successful_time,
            )
        };
        (status, r)
    }

    pub fn get_float64(&self, vr: &[u32]) -> Result<Vec<f64>, fmi3Status> {
        let mut values = vec![f64::NAN; vr.len()];
        let api = self.api();
        // SAFETY: arrays of vr.len() elements.
        let status = unsafe { (api.get_float64)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr(), vr.len()) };
        if status == OK { Ok(values) } else { Err(status) }
    }

    pub fn set_float64(&self, vr: &[u32], values: &[f64]) -> fmi3Status {
        let api = self.api();
        // SAFETY: arrays of the given lengths.
        unsafe { (api.set_float64)(self.c, vr.as_ptr(), vr.len(), values.as_ptr(), values.len()) }
    }

    pub fn get_state(&self) -> Result<fmi3FMUState, fmi3Status> {
        let mut state: fmi3FMUState = std::ptr::null_mut();
        let api = self.api();
        // SAFETY: a writable slot.
        let status = unsafe { (api.get_fmu_state)(self.c, &mut state) };
        if status == OK { Ok(state) } else { Err(status) }
    }

    pub fn set_state(&self, state: fmi3FMUState) -> fmi3Status {
        let api = self.api();
        // SAFETY: the layer only uses the pointer as a key.
        unsafe { (api.set_fmu_state)(self.c, state) }
    }

    pub fn free_state(&self, mut state: fmi3FMUState) -> fmi3Status {
        let api = self.api();
        // SAFETY: a writable slot.
        unsafe { (api.free_fmu_state)(self.c, &mut state) }
    }

    pub fn serialize(&self, state: fmi3FMUState) -> Result<Vec<u8>, fmi3Status> {
        let api = self.api();
        let mut size = 0usize;
        // SAFETY: size is writable; bytes has `size` bytes.
        unsafe {
            let status = (api.serialized_fmu_state_size)(self.c, state, &mut size);
            if status != OK {
                return Err(status);
            }
            let mut bytes = vec![0u8; size];
            let status = (api.serialize_fmu_state)(self.c, state, bytes.as_mut_ptr(), size);
            if status == OK { Ok(bytes) } else { Err(status) }
        }
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi3FMUState, fmi3Status> {
        let api = self.api();
        let mut state: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: bytes readable; state writable.
        let status = unsafe { (api.deserialize_fmu_state)(self.c, bytes.as_ptr(), bytes.len(), &mut state) };
        if status == OK { Ok(state) } else { Err(status) }
    }

    /// Steps from `t0` `n` times by `h`, returning every Float64 output after each step.
    pub fn run(&self, t0: f64, h: f64, n: usize) -> Vec<Vec<f64>> {
        let outputs = self.fmu.value_references(BaseType::Float64, Some(Causality::Output));
        let mut t = t0;
        (0..n)
            .map(|_| {
                let (status, r) = self.do_step(t, h);
                assert_eq!(status, OK, "doStep at t = {t}: {:?}", self.log_entries());
                t += h;
                assert_eq!(r.last_successful_time.to_bits(), t.to_bits(), "lastSuccessfulTime after the step to {t}");
                self.get_float64(&outputs).expect("fmi3GetFloat64 of the outputs")
            })
            .collect()
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        let api = self.api();
        // SAFETY: live instance, freed exactly once.
        unsafe { (api.free_instance)(self.c) }
    }
}

/// Bit patterns, for bit-identical comparisons (NaN-safe, -0.0 distinct).
pub fn bits(trace: &[Vec<f64>]) -> Vec<Vec<u64>> {
    trace.iter().map(|row| row.iter().map(|v| v.to_bits()).collect()).collect()
}

/// `fmus!(fmu_example)`: a [`Fmu`] for every model an FMU library crate exports (its typed
/// FMI 3.0 function table, its FMI 2.0 one and each model description), for the standard
/// tests and the benchmark examples (`fmi3_conformance::bench`).
#[macro_export]
macro_rules! fmus {
    ($lib:ident) => {{
        let api = $lib::fmi3_abi::fmi3_api();
        $lib::fmi3_descriptions()
            .into_iter()
            .map(|d| $crate::Fmu { api, fmi2: $lib::fmi2_api(), description: d.expect("model description") })
            .collect::<Vec<$crate::Fmu>>()
    }};
}

/// Generates the standard `#[test]`s for an FMU library crate (one set for every model it
/// exports). `$lib` is the library crate's name, e.g. `fmu_example`.
#[macro_export]
macro_rules! standard_tests {
    ($lib:ident) => {
        fn fmi3_fmus() -> Vec<$crate::Fmu> {
            $crate::fmus!($lib)
        }
        #[test]
        fn fmi3_signatures_match_the_official_headers() {
            $crate::check_signatures_against_official_headers(&$lib::fmi3_abi::fmi3_api());
        }
        $crate::__standard_test!(fmi3_full_lifecycle_and_reset, lifecycle);
        $crate::__standard_test!(fmi3_every_function_in_every_state, calling_sequence);
        $crate::__standard_test!(fmi3_unsupported_functions_log_and_return_error, unsupported_functions);
        $crate::__standard_test!(fmi3_null_instance_and_null_arguments, null_arguments);
        $crate::__standard_test!(fmi3_instantiation_refusals, instantiation);
        $crate::__standard_test!(fmi3_do_step_out_arguments_and_time_checks, do_step_out_arguments);
        $crate::__standard_test!(fmi3_n_values_checks, n_values);
        $crate::__standard_test!(fmi3_non_finite_inputs_refused, non_finite_inputs);
        $crate::__standard_test!(fmi3_configuration_and_reconfiguration_mode, configuration_mode);
        $crate::__standard_test!(fmi3_fmu_state_get_set_round_trip, state_rollback);
        $crate::__standard_test!(fmi3_serialized_state_continues_bit_identically, serialized_state);
        $crate::__standard_test!(fmi3_truncated_and_bit_flipped_states_rejected, corrupted_states);
        $crate::__standard_test!(fmi3_two_threads_match_sequential_runs, threads);
        $crate::__standard_test!(fmi3_same_numbers_as_fmi2, same_numbers_as_fmi2);
        $crate::__standard_test!(fmi3_huge_and_non_finite_steps_return_promptly, huge_and_non_finite_steps);
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __standard_test {
    ($name:ident, $check:ident) => {
        #[test]
        fn $name() {
            for fmu in fmi3_fmus() {
                $crate::checks::$check(&fmu);
            }
        }
    };
}
