//! The fmi2 layer's standard tests: they drive any FMU library built with `fmi2::export_fmus!`
//! through its C functions, in-process, as an importer would (including the misuse an
//! importer must not commit). Each FMU crate runs them with one line:
//!
//! ```ignore
//! fmi2_conformance::standard_tests!(fmu_example);
//! ```
//!
//! This is a test harness: it needs `unsafe` to call the C ABI, like any importer.
#![allow(unsafe_code)]
// FMU state pointers are opaque keys to the layer, never dereferenced by it.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::Mutex;

use fmi_core::{BaseType, Causality, ModelDescription};
use fmi2::types::*;
use fmi2::{Api, Function};

pub const OK: fmi2Status = 0;
pub const DISCARD: fmi2Status = 2;
pub const ERROR: fmi2Status = 3;

unsafe extern "C" {
    /// The C-variadic logger of `logger.c`.
    fn fmi2_conformance_logger(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

/// One logged message.
#[derive(Debug, Clone, PartialEq)]
pub struct LogEntry {
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// Where the logger of one instance writes.
#[derive(Debug, Default)]
pub struct LogSink(Mutex<Vec<LogEntry>>);

/// Called by `logger.c` with the formatted message.
#[unsafe(no_mangle)]
extern "C" fn fmi2_conformance_record(
    sink: *mut c_void,
    status: fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    if sink.is_null() {
        return;
    }
    // SAFETY: `sink` is the componentEnvironment we passed: a live Box<LogSink>; the strings
    // are NUL-terminated C strings valid for this call.
    let (sink, category, message) = unsafe {
        (
            &*(sink as *const LogSink),
            CStr::from_ptr(category).to_string_lossy(),
            CStr::from_ptr(message).to_string_lossy(),
        )
    };
    sink.0.lock().unwrap().push(LogEntry { status, category: category.into_owned(), message: message.into_owned() });
}

/// `let _: h::fmi2XTYPE = Some(api.x);` for every instance function of the list.
macro_rules! check_against_header {
    (($api:ident) $($c_name:ident $field:ident;)*) => {
        $(check_one_against_header!($api $c_name $field);)*
    };
}

/// One function; `fmi2NewDiscreteStates` takes the layer's own `#[repr(C)]` fmi2EventInfo,
/// whose layout is checked against the header's in
/// [`check_signatures_against_official_headers`].
macro_rules! check_one_against_header {
    ($api:ident fmi2NewDiscreteStates $field:ident) => {
        let _: unsafe extern "C" fn(h::fmi2Component, *mut fmi2EventInfo) -> h::fmi2Status = $api.$field;
    };
    ($api:ident $c_name:ident $field:ident) => {
        paste::paste! { let _: h::[<$c_name TYPE>] = Some($api.$field); }
    };
}

/// Compile-time check that every exported signature equals the official FMI 2.0 header's
/// typedef (`fmi2DoStepTYPE`, ...): this function does not compile otherwise.
pub fn check_signatures_against_official_headers(api: &Api) {
    use fmi_sys::fmi2 as h;
    let _: h::fmi2GetTypesPlatformTYPE = Some(api.get_types_platform);
    let _: h::fmi2GetVersionTYPE = Some(api.get_version);
    fmi2::__fmi2_functions!(callback check_against_header (api));
    // fmi2Instantiate: the header passes the callbacks as `const fmi2CallbackFunctions*`.
    let _: unsafe extern "C" fn(
        h::fmi2String,
        h::fmi2Type,
        h::fmi2String,
        h::fmi2String,
        *const fmi2CallbackFunctions,
        h::fmi2Boolean,
        h::fmi2Boolean,
    ) -> h::fmi2Component = api.instantiate;
    assert_eq!(std::mem::size_of::<fmi2CallbackFunctions>(), std::mem::size_of::<h::fmi2CallbackFunctions>());
    assert_eq!(std::mem::size_of::<fmi2EventInfo>(), std::mem::size_of::<h::fmi2EventInfo>());
    assert_eq!(
        std::mem::offset_of!(fmi2EventInfo, nextEventTime),
        std::mem::offset_of!(h::fmi2EventInfo, nextEventTime)
    );
    assert_eq!(
        std::mem::offset_of!(fmi2EventInfo, nextEventTimeDefined),
        std::mem::offset_of!(h::fmi2EventInfo, nextEventTimeDefined)
    );
    let _: h::fmi2Boolean = fmi2EventInfo::default().valuesOfContinuousStatesChanged;
}

/// An FMU library under test: its functions and one of its model descriptions.
#[derive(Debug, Clone)]
pub struct Fmu {
    pub api: Api,
    pub description: ModelDescription,
}

/// A live instance with its own logger; freed on drop.
pub struct Instance<'a> {
    pub fmu: &'a Fmu,
    pub c: fmi2Component,
    pub log: Box<LogSink>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: FMI allows an instance to move between threads between calls; the sink is a Mutex.
unsafe impl Send for Instance<'_> {}

impl std::fmt::Debug for Instance<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance").field("c", &self.c).finish()
    }
}

impl Fmu {
    pub fn new(api: Api, description: ModelDescription) -> Self {
        Self { api, description }
    }

    pub fn guid(&self) -> CString {
        CString::new(self.description.guid.clone()).unwrap()
    }

    /// Instantiates with the given GUID, fmuType and name; `None` when fmi2Instantiate returns NULL.
    pub fn try_instantiate(&self, name: &str, guid: &str, fmu_type: fmi2Type) -> (Option<Instance<'_>>, Vec<LogEntry>) {
        let log = Box::new(LogSink::default());
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(fmi2_conformance_logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const LogSink as *mut c_void,
        });
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let resources = c"file:///tmp/fmu%20resources/";
        // SAFETY: valid C strings and callbacks that outlive the instance (owned by it).
        let c = unsafe {
            (self.api.instantiate)(name.as_ptr(), fmu_type, guid.as_ptr(), resources.as_ptr(), &*callbacks, 0, 0)
        };
        if c.is_null() {
            let entries = log.0.lock().unwrap().clone();
            return (None, entries);
        }
        (Some(Instance { fmu: self, c, log, _callbacks: callbacks }), Vec::new())
    }

    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        let (instance, log) = self.try_instantiate(name, &self.description.guid, fmi2CoSimulation);
        instance.unwrap_or_else(|| panic!("fmi2Instantiate failed: {log:?}"))
    }

    /// Value references of the variables of one base type, optionally filtered by causality.
    pub fn value_references(&self, base_type: BaseType, causality: Option<Causality>) -> Vec<u32> {
        self.description
            .variables
            .iter()
            .filter(|v| v.base_type == base_type && causality.is_none_or(|c| v.causality == c))
            .map(|v| v.value_reference)
            .collect()
    }

    /// The value reference of variable `name` (panics with the name when there is none).
    pub fn vr(&self, name: &str) -> u32 {
        self.description
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable '{name}'", self.description.info.model_identifier))
            .value_reference
    }

    /// The value references of `names`.
    pub fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    pub fn step_size(&self) -> f64 {
        self.description.info.default_experiment.step_size
    }
}

impl Instance<'_> {
    fn api(&self) -> &Api {
        &self.fmu.api
    }

    pub fn log_entries(&self) -> Vec<LogEntry> {
        self.log.0.lock().unwrap().clone()
    }

    pub fn clear_log(&self) {
        self.log.0.lock().unwrap().clear();
    }

    pub fn logged(&self, needle: &str) -> bool {
        self.log_entries().iter().any(|e| e.message.contains(needle))
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api().setup_experiment)(self.c, 0, 0.0, start, stop.is_some() as c_int, stop.unwrap_or(0.0)) }
    }
    pub fn enter_initialization(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api().enter_initialization_mode)(self.c) }
    }
    pub fn exit_initialization(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api().exit_initialization_mode)(self.c) }
    }
    /// setup (t = 0, no stop time) + enter + exit, asserting each returns fmi2OK.
    pub fn initialize(&self) {
        assert_eq!(self.setup(0.0, None), OK, "{:?}", self.log_entries());
        assert_eq!(self.enter_initialization(), OK, "{:?}", self.log_entries());
        assert_eq!(self.exit_initialization(), OK, "{:?}", self.log_entries());
    }
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api().do_step)(self.c, t, h, 1) }
    }
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api().terminate)(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.api().reset)(self.c) }
    }
    pub fn get_real(&self, vr: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut values = vec![f64::NAN; vr.len()];
        // SAFETY: arrays of vr.len() elements.
        let status = unsafe { (self.api().get_real)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        if status == OK { Ok(values) } else { Err(status) }
    }
    pub fn set_real(&self, vr: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: arrays of vr.len() elements.
        unsafe { (self.api().set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }
    pub fn get_integer(&self, vr: &[u32]) -> Result<Vec<i32>, fmi2Status> {
        let mut values = vec![0; vr.len()];
        // SAFETY: arrays of vr.len() elements.
        let status = unsafe { (self.api().get_integer)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        if status == OK { Ok(values) } else { Err(status) }
    }
    pub fn set_integer(&self, vr: &[u32], values: &[i32]) -> fmi2Status {
        // SAFETY: arrays of vr.len() elements.
        unsafe { (self.api().set_integer)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }
    pub fn get_boolean(&self, vr: &[u32]) -> Result<Vec<fmi2Boolean>, fmi2Status> {
        let mut values = vec![0; vr.len()];
        // SAFETY: arrays of vr.len() elements.
        let status = unsafe { (self.api().get_boolean)(self.c, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        if status == OK { Ok(values) } else { Err(status) }
    }
    pub fn get_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: state is a writable slot.
        unsafe { (self.api().get_fmu_state)(self.c, state) }
    }
    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        // SAFETY: the layer only uses the pointer as a key.
        unsafe { (self.api().set_fmu_state)(self.c, state) }
    }
    pub fn free_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: state is a writable slot.
        unsafe { (self.api().free_fmu_state)(self.c, state) }
    }
    pub fn serialize(&self, state: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut size = 0usize;
        // SAFETY: size is writable; bytes has `size` bytes.
        unsafe {
            let status = (self.api().serialized_fmu_state_size)(self.c, state, &mut size);
            if status != OK {
                return Err(status);
            }
            let mut bytes = vec![0u8; size];
            let status = (self.api().serialize_fmu_state)(self.c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size);
            if status == OK { Ok(bytes) } else { Err(status) }
        }
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi2FMUstate, fmi2Status> {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: bytes readable; state writable.
        let status = unsafe {
            (self.api().deserialize_fmu_state)(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut state)
        };
        if status == OK { Ok(state) } else { Err(status) }
    }

    /// Steps from `t0` `n` times by `h`, returning all Real outputs after each step.
    pub fn run(&self, t0: f64, h: f64, n: usize) -> Vec<Vec<f64>> {
        let outputs = self.fmu.value_references(BaseType::Float64, Some(Causality::Output));
        let mut t = t0;
        let mut trace = Vec::with_capacity(n);
        for _ in 0..n {
            assert_eq!(self.do_step(t, h), OK, "doStep at t = {t}: {:?}", self.log_entries());
            t += h;
            trace.push(self.get_real(&outputs).expect("getReal outputs"));
        }
        trace
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: live instance, freed exactly once.
        unsafe { (self.fmu.api.free_instance)(self.c) }
    }
}

/// Steps `instance` from `t0` for `n` steps of `h` through the raw C functions, setting the
/// Real inputs `inputs` to `values(t)` and reading `outputs` each step into fixed buffers, and
/// returns the number of heap allocations made meanwhile (see [`alloc_counter`]).
pub fn allocations_in_steps(
    instance: &Instance<'_>,
    inputs: &[u32],
    outputs: &[u32],
    t0: f64,
    h: f64,
    n: usize,
    values: impl Fn(f64, &mut [f64]),
) -> u64 {
    let probe = alloc_counter::count_allocations(|| drop(std::hint::black_box(Box::new(1u8))));
    assert_eq!(probe, 1, "alloc_counter::CountingAllocator is not the global allocator of this test binary");
    let api = instance.api();
    let mut input_values = vec![0.0; inputs.len()];
    let mut output_values = vec![0.0; outputs.len()];
    let mut t = t0;
    alloc_counter::count_allocations(|| {
        for _ in 0..n {
            values(t, &mut input_values);
            // SAFETY: arrays of the stated lengths, live instance.
            unsafe {
                assert_eq!((api.set_real)(instance.c, inputs.as_ptr(), inputs.len(), input_values.as_ptr()), OK);
                assert_eq!((api.do_step)(instance.c, t, h, 1), OK);
                assert_eq!((api.get_real)(instance.c, outputs.as_ptr(), outputs.len(), output_values.as_mut_ptr()), OK);
            }
            t += h;
        }
    })
}

/// CRC-32 (IEEE), bitwise: the checksum of the serialized-state format, written out here
/// independently of the layer (to craft states that get past it).
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// Bit patterns, for bit-identical comparisons (NaN-safe, -0.0 distinct).
pub fn bits(trace: &[Vec<f64>]) -> Vec<Vec<u64>> {
    trace.iter().map(|row| row.iter().map(|v| v.to_bits()).collect()).collect()
}

/// Calls `function` with benign, valid arguments (empty arrays, valid pointers).
pub fn call(instance: &Instance<'_>, function: Function) -> fmi2Status {
    let api = instance.api();
    let c = instance.c;
    let h = instance.fmu.step_size();
    let mut real = 0.0;
    let mut int = 0;
    let mut string: fmi2String = std::ptr::null();
    let mut status_value: fmi2Status = 0;
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let mut event_info = fmi2EventInfo::default();
    let (mut enter_event_mode, mut terminate) = (0, 0);
    let no_vr: *const u32 = std::ptr::null();
    let no_reals: *mut f64 = std::ptr::null_mut();
    let nx = instance.fmu.description.model_exchange.as_ref().map_or(0, |me| me.states.len());
    let mut x = vec![0.0; nx];
    // SAFETY: every pointer is NULL with a zero length, or points to a live local.
    unsafe {
        match function {
            Function::SetDebugLogging => (api.set_debug_logging)(c, 0, 0, std::ptr::null()),
            Function::FreeInstance => OK, // not called here: it would end the instance
            Function::SetupExperiment => (api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            Function::EnterInitializationMode => (api.enter_initialization_mode)(c),
            Function::ExitInitializationMode => (api.exit_initialization_mode)(c),
            Function::Terminate => (api.terminate)(c),
            Function::Reset => (api.reset)(c),
            Function::GetReal => (api.get_real)(c, no_vr, 0, &mut real),
            Function::GetInteger => (api.get_integer)(c, no_vr, 0, &mut int),
            Function::GetBoolean => (api.get_boolean)(c, no_vr, 0, &mut int),
            Function::GetString => (api.get_string)(c, no_vr, 0, &mut string),
            Function::SetReal => (api.set_real)(c, no_vr, 0, &real),
            Function::SetInteger => (api.set_integer)(c, no_vr, 0, &int),
            Function::SetBoolean => (api.set_boolean)(c, no_vr, 0, &int),
            Function::SetString => (api.set_string)(c, no_vr, 0, &string),
            Function::GetFMUstate => {
                let s = (api.get_fmu_state)(c, &mut state);
                if s == OK {
                    (api.free_fmu_state)(c, &mut state);
                }
                s
            }
            Function::SetFMUstate => (api.set_fmu_state)(c, std::ptr::dangling_mut::<u8>() as fmi2FMUstate),
            Function::FreeFMUstate => (api.free_fmu_state)(c, &mut state),
            Function::SerializedFMUstateSize => (api.serialized_fmu_state_size)(c, std::ptr::null_mut(), &mut size),
            Function::SerializeFMUstate => (api.serialize_fmu_state)(c, std::ptr::null_mut(), std::ptr::null_mut(), 0),
            Function::DeSerializeFMUstate => (api.deserialize_fmu_state)(c, std::ptr::null(), 0, &mut state),
            Function::GetDirectionalDerivative => {
                (api.get_directional_derivative)(c, no_vr, 0, no_vr, 0, std::ptr::null(), std::ptr::null_mut())
            }
            Function::SetRealInputDerivatives => {
                (api.set_real_input_derivatives)(c, no_vr, 0, std::ptr::null(), std::ptr::null())
            }
            Function::GetRealOutputDerivatives => {
                (api.get_real_output_derivatives)(c, no_vr, 0, std::ptr::null(), std::ptr::null_mut())
            }
            Function::DoStep => (api.do_step)(c, 0.0, h, 1),
            Function::CancelStep => (api.cancel_step)(c),
            Function::GetStatus => (api.get_status)(c, fmi2DoStepStatus, &mut status_value),
            Function::GetRealStatus => (api.get_real_status)(c, fmi2LastSuccessfulTime, &mut real),
            Function::GetIntegerStatus => (api.get_integer_status)(c, fmi2DoStepStatus, &mut int),
            Function::GetBooleanStatus => (api.get_boolean_status)(c, fmi2Terminated, &mut int),
            Function::GetStringStatus => (api.get_string_status)(c, fmi2DoStepStatus, &mut string),
            Function::EnterEventMode => (api.enter_event_mode)(c),
            Function::NewDiscreteStates => (api.new_discrete_states)(c, &mut event_info),
            Function::EnterContinuousTimeMode => (api.enter_continuous_time_mode)(c),
            Function::CompletedIntegratorStep => {
                (api.completed_integrator_step)(c, 1, &mut enter_event_mode, &mut terminate)
            }
            Function::SetTime => (api.set_time)(c, 0.0),
            Function::SetContinuousStates => {
                // The states the instance has (a valid vector: its own).
                let s = (api.get_continuous_states)(c, x.as_mut_ptr(), nx);
                instance.clear_log();
                if s != OK {
                    x.iter_mut().for_each(|v| *v = 1.0);
                }
                (api.set_continuous_states)(c, x.as_ptr(), nx)
            }
            Function::GetDerivatives => (api.get_derivatives)(c, x.as_mut_ptr(), nx),
            Function::GetEventIndicators => (api.get_event_indicators)(c, no_reals, 0),
            Function::GetContinuousStates => (api.get_continuous_states)(c, x.as_mut_ptr(), nx),
            Function::GetNominalsOfContinuousStates => (api.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), nx),
        }
    }
}

pub mod alloc_counter;
pub mod bench;
pub mod checks;
pub mod model_exchange;

/// Generates the standard `#[test]`s for an FMU library crate (one set for every model it
/// exports). `$lib` is the library crate's name, e.g. `fmu_example`.
#[macro_export]
macro_rules! standard_tests {
    ($lib:ident) => {
        fn fmus() -> Vec<$crate::Fmu> {
            $lib::fmi2_descriptions()
                .into_iter()
                .map(|d| $crate::Fmu::new($lib::fmi2_api(), d.expect("model description")))
                .collect()
        }
        #[test]
        fn signatures_match_the_official_fmi2_headers() {
            $crate::check_signatures_against_official_headers(&$lib::fmi2_api());
        }
        $crate::__standard_test!(full_lifecycle, lifecycle);
        $crate::__standard_test!(null_component_and_null_arrays, null_arguments);
        $crate::__standard_test!(every_function_in_every_state, calling_sequence);
        $crate::__standard_test!(wrong_guid_type_and_name, wrong_instantiation);
        $crate::__standard_test!(unknown_value_references_and_types, unknown_value_references);
        $crate::__standard_test!(not_settable_and_non_finite_values, bad_set_values);
        $crate::__standard_test!(communication_points_and_variable_steps, communication_points);
        $crate::__standard_test!(debug_logging_categories, debug_logging);
        $crate::__standard_test!(fmu_state_get_set_round_trip, state_rollback);
        $crate::__standard_test!(serialized_state_continues_bit_identically, serialized_state);
        $crate::__standard_test!(truncated_and_bit_flipped_states_rejected, corrupted_states);
        $crate::__standard_test!(two_threads_match_sequential_runs, threads);
        $crate::__standard_test!(tampered_states_never_panic_or_hang, tampered_states);
        $crate::__standard_test!(huge_and_non_finite_steps_return_promptly, huge_and_non_finite_steps);
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __standard_test {
    ($name:ident, $check:ident) => {
        #[test]
        fn $name() {
            for fmu in fmus() {
                $crate::checks::$check(&fmu);
            }
        }
    };
}
