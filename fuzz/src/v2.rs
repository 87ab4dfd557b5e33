//! The FMI 2.0 importer of the fuzz targets (see the crate documentation).

use std::ffi::{CStr, CString, c_char};

use fmi_core::{BaseType, Causality, ModelDescription};
use fmi2::Api;
use fmi2::types::*;

use crate::{Input, MAX_CALLS, buffer, check_logged, mutate_state, ptr};

const OK: fmi2Status = 0;

/// The importer's `fmi2CallbackLogger`: reads every string the FMU passes. The FMU's format
/// is "%s" with one string argument; any other format is read as it is.
unsafe extern "C" fn logger(
    _environment: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    mut args: ...
) {
    assert!(status <= 5, "logger called with status {status}");
    // SAFETY: the FMU passes NULL or NUL-terminated strings; AddressSanitizer checks it.
    unsafe {
        check_logged(&[instance_name, category, message]);
        if !message.is_null() && CStr::from_ptr(message) == c"%s" {
            let text: *const c_char = args.arg();
            check_logged(&[text]);
        }
    }
}

/// Runs one input against the library behind `api`, which serves `descriptions`.
pub fn run(api: &Api, descriptions: &[ModelDescription], data: &[u8]) {
    let mut input = Input::new(data);
    let mut session = Session::new(api, descriptions);
    // SAFETY: the session calls the C ABI as an importer may (see `Session`).
    unsafe {
        session.instantiate(&mut input);
        for _ in 0..MAX_CALLS {
            if input.is_empty() {
                break;
            }
            session.call(&mut input);
        }
        session.free();
    }
}

/// One importer with at most one instance: the pointers it passes are NULL or valid for the
/// lengths it passes (an FMU cannot defend against lying lengths), the FMU-state handles are
/// the FMU's, freed ones or any number (they are keys, never dereferenced).
struct Session<'a> {
    api: &'a Api,
    descriptions: &'a [ModelDescription],
    callbacks: Box<fmi2CallbackFunctions>,
    c: fmi2Component,
    model: usize,
    /// Value references by type: Real, Integer, Boolean, String (none).
    vrs: [Vec<u32>; 3],
    /// The inputs among them.
    inputs: [Vec<u32>; 3],
    states: Vec<fmi2FMUstate>,
    time: f64,
}

impl<'a> Session<'a> {
    fn new(api: &'a Api, descriptions: &'a [ModelDescription]) -> Self {
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        Session {
            api,
            descriptions,
            callbacks,
            c: std::ptr::null_mut(),
            model: 0,
            vrs: Default::default(),
            inputs: Default::default(),
            states: Vec::new(),
            time: 0.0,
        }
    }

    fn description(&self) -> &ModelDescription {
        &self.descriptions[self.model]
    }

    /// Checks a status (and prints it with `FUZZ_TRACE`).
    fn checked(&self, status: fmi2Status, function: &str) -> fmi2Status {
        if crate::tracing() {
            eprintln!("{function} -> {status}");
        }
        assert!(status <= 5, "{function} returned status {status}");
        status
    }

    unsafe fn free(&mut self) {
        unsafe { (self.api.free_instance)(self.c) };
        self.c = std::ptr::null_mut();
        self.states.clear();
    }

    /// The first instantiation: valid strings, or the fuzzer's (first byte odd).
    unsafe fn instantiate(&mut self, input: &mut Input) {
        let fuzzed = input.bool();
        unsafe { self.instantiate_with(input, fuzzed) }
    }

    unsafe fn instantiate_with(&mut self, input: &mut Input, fuzzed: bool) {
        unsafe { self.free() };
        self.model = input.u8() as usize % self.descriptions.len();
        let description = &self.descriptions[self.model];
        for (i, base) in [BaseType::Float64, BaseType::Int32, BaseType::Boolean].into_iter().enumerate() {
            self.vrs[i] =
                description.variables.iter().filter(|v| v.base_type == base).map(|v| v.value_reference).collect();
            self.inputs[i] = description
                .variables
                .iter()
                .filter(|v| v.base_type == base && v.causality == Causality::Input)
                .map(|v| v.value_reference)
                .collect();
        }
        let guid = CString::new(description.guid.clone()).expect("GUID without NUL");
        let me = input.bool() && description.model_exchange.is_some();
        let fmu_type = if me { fmi2ModelExchange } else { fmi2CoSimulation };
        let (name, guid, resources, fmu_type, callbacks, logging_on) = if fuzzed {
            let name = match input.u8() % 4 {
                0 => None,
                1 => Some(CString::default()),
                _ => Some(input.c_string()),
            };
            let guid = match input.u8() % 6 {
                0 => None,
                1 => Some(guid),
                2 => {
                    let mut bytes = guid.into_bytes();
                    let i = input.u8() as usize % bytes.len();
                    bytes[i] = input.u8().max(1);
                    Some(CString::new(bytes).expect("no NUL"))
                }
                3 => Some(CString::new([guid.as_bytes(), input.c_string().as_bytes()].concat()).expect("no NUL")),
                4 => Some(input.c_string()),
                _ => {
                    let other = &self.descriptions[input.u8() as usize % self.descriptions.len()];
                    Some(CString::new(other.guid.clone()).expect("no NUL"))
                }
            };
            let fmu_type = match input.u8() % 4 {
                0 | 1 => fmu_type,
                2 => 1 - fmu_type,
                _ => input.u32(),
            };
            let callbacks = input.u8() % 3;
            (name, guid, input.resource_uri(), fmu_type, callbacks, input.u32() as i32)
        } else {
            let resources = CString::new("file:///tmp/fmu-fuzz/resources/").ok();
            (Some(CString::from(c"fuzz")), Some(guid), resources, fmu_type, 2, input.bool() as i32)
        };
        let no_logger = fmi2CallbackFunctions { logger: None, ..*self.callbacks };
        let functions: *const fmi2CallbackFunctions = match callbacks {
            0 => std::ptr::null(),
            1 => &no_logger,
            _ => &*self.callbacks,
        };
        self.c = unsafe {
            (self.api.instantiate)(ptr(&name), fmu_type, ptr(&guid), ptr(&resources), functions, 0, logging_on)
        };
        if crate::tracing() {
            eprintln!("fmi2Instantiate(model {}) -> {:?}", self.model, self.c);
        }
        self.time = 0.0;
    }

    fn vr(&self, input: &mut Input, base: usize) -> u32 {
        let n = self.description().variables.len() as u32;
        match input.u8() % 16 {
            0 => input.u32(),
            1 => n + (input.u8() % 4) as u32,
            2 => u32::MAX,
            3 => input.u8() as u32 % (n + 1),
            b => {
                let inputs = &self.inputs[base.min(2)];
                let of_type = if b < 10 && !inputs.is_empty() { inputs } else { &self.vrs[base.min(2)] };
                if of_type.is_empty() { input.u32() % (n + 2) } else { of_type[input.u8() as usize % of_type.len()] }
            }
        }
    }

    fn vrs(&self, input: &mut Input, base: usize) -> Vec<u32> {
        let n = input.len();
        (0..n).map(|_| self.vr(input, base)).collect()
    }

    /// An array argument: NULL for an empty one with some inputs.
    fn array<T>(v: &[T], null_if_empty: bool) -> *const T {
        if v.is_empty() && null_if_empty { std::ptr::null() } else { v.as_ptr() }
    }

    fn state_handle(&self, input: &mut Input) -> fmi2FMUstate {
        match input.u8() % 8 {
            0 => std::ptr::null_mut(),
            1 => input.u64() as usize as fmi2FMUstate,
            _ if self.states.is_empty() => std::ptr::null_mut(),
            _ => self.states[input.u8() as usize % self.states.len()],
        }
    }

    unsafe fn call(&mut self, input: &mut Input) {
        let api = self.api;
        let c = self.c;
        let op = input.u8() % 32;
        if crate::tracing() {
            eprintln!("op {op}");
        }
        unsafe {
            match op {
                0 => self.instantiate_with(input, true),
                1 => {
                    let (tolerance_defined, tolerance) = (input.u8() as i32 % 3, input.f64());
                    let start = if input.bool() { 0.0 } else { input.f64() };
                    let (stop_defined, stop) = (input.u8() as i32 % 3, input.f64());
                    let s = (api.setup_experiment)(c, tolerance_defined, tolerance, start, stop_defined, stop);
                    if self.checked(s, "fmi2SetupExperiment") == OK {
                        self.time = start;
                    }
                }
                2 => _ = self.checked((api.enter_initialization_mode)(c), "fmi2EnterInitializationMode"),
                3 => _ = self.checked((api.exit_initialization_mode)(c), "fmi2ExitInitializationMode"),
                4 => _ = self.checked((api.terminate)(c), "fmi2Terminate"),
                5 => {
                    if self.checked((api.reset)(c), "fmi2Reset") == OK {
                        self.time = 0.0;
                    }
                }
                6 | 30 => self.get(input),
                7 | 31 => self.set(input),
                8 => {
                    let t = if !input.u8().is_multiple_of(4) { self.time } else { input.f64() };
                    let h = input.step_size();
                    self.do_step(t, h, input.u8() as i32 % 3);
                }
                9 => {
                    let mut slot = match input.u8() % 4 {
                        0 => self.state_handle(input),
                        _ => std::ptr::null_mut(),
                    };
                    let reused = !slot.is_null();
                    let s = (api.get_fmu_state)(c, if input.u8() == 0 { std::ptr::null_mut() } else { &mut slot });
                    if self.checked(s, "fmi2GetFMUstate") == OK && !reused {
                        self.states.push(slot);
                    }
                }
                10 => {
                    let state = self.state_handle(input);
                    _ = self.checked((api.set_fmu_state)(c, state), "fmi2SetFMUstate");
                }
                11 => {
                    let mut slot = self.state_handle(input);
                    let old = slot;
                    if self.checked((api.free_fmu_state)(c, &mut slot), "fmi2FreeFMUstate") == OK {
                        assert!(slot.is_null(), "fmi2FreeFMUstate left the handle set");
                        self.states.retain(|&s| s != old);
                    }
                }
                12 => {
                    let state = self.state_handle(input);
                    let mut size = 0usize;
                    let size_ptr = if input.u8() == 0 { std::ptr::null_mut() } else { &mut size as *mut usize };
                    _ = self.checked((api.serialized_fmu_state_size)(c, state, size_ptr), "fmi2SerializedFMUstateSize");
                    let n = match input.u8() % 4 {
                        0 => size.saturating_sub(1 + input.u8() as usize),
                        1 => size + input.u8() as usize,
                        _ => size,
                    };
                    let mut bytes = buffer::<c_char>(n, 0);
                    let p = if n == 0 && input.bool() { std::ptr::null_mut() } else { bytes.as_mut_ptr() };
                    _ = self.checked((api.serialize_fmu_state)(c, state, p, n), "fmi2SerializeFMUstate");
                }
                13 => {
                    let n = input.u16() as usize % 4096;
                    let bytes = input.bytes(n).to_vec();
                    self.deserialize(input, &bytes);
                }
                14 => {
                    if let Some(valid) = self.snapshot() {
                        let bytes = mutate_state(&valid, input);
                        self.deserialize(input, &bytes);
                    }
                }
                15 => {
                    let kind = match input.u8() % 6 {
                        5 => input.u32(),
                        k => k as u32,
                    };
                    let null = input.u8() == 0;
                    match input.u8() % 5 {
                        0 => {
                            let mut v: fmi2Status = 0;
                            let p = if null { std::ptr::null_mut() } else { &mut v as *mut fmi2Status };
                            _ = self.checked((api.get_status)(c, kind, p), "fmi2GetStatus");
                        }
                        1 => {
                            let mut v = 0.0;
                            let p = if null { std::ptr::null_mut() } else { &mut v as *mut f64 };
                            _ = self.checked((api.get_real_status)(c, kind, p), "fmi2GetRealStatus");
                        }
                        2 => {
                            let mut v = 0;
                            let p = if null { std::ptr::null_mut() } else { &mut v as *mut i32 };
                            _ = self.checked((api.get_integer_status)(c, kind, p), "fmi2GetIntegerStatus");
                        }
                        3 => {
                            let mut v = 0;
                            let p = if null { std::ptr::null_mut() } else { &mut v as *mut i32 };
                            _ = self.checked((api.get_boolean_status)(c, kind, p), "fmi2GetBooleanStatus");
                        }
                        _ => {
                            let mut v: fmi2String = std::ptr::null();
                            let p = if null { std::ptr::null_mut() } else { &mut v as *mut fmi2String };
                            if self.checked((api.get_string_status)(c, kind, p), "fmi2GetStringStatus") == OK {
                                check_logged(&[v]);
                            }
                        }
                    }
                }
                16 => {
                    let categories = self.description().log_categories;
                    let n = input.len();
                    let strings: Vec<Option<CString>> = (0..n)
                        .map(|_| match input.u8() % 4 {
                            0 => None,
                            1 => Some(input.c_string()),
                            _ if categories.is_empty() => Some(input.c_string()),
                            _ => CString::new(categories[input.u8() as usize % categories.len()].0).ok(),
                        })
                        .collect();
                    let pointers: Vec<fmi2String> = strings.iter().map(ptr).collect();
                    let count = if input.u8() == 0 { n + 1 } else { n };
                    let array = if input.u8() == 0 { std::ptr::null() } else { pointers.as_ptr() };
                    let count = if array.is_null() { count } else { count.min(pointers.len()) };
                    let s = (api.set_debug_logging)(c, input.u8() as i32 % 3, count, array);
                    _ = self.checked(s, "fmi2SetDebugLogging");
                }
                17 => {
                    let unknown = self.vrs(input, 0);
                    let known = self.vrs(input, 0);
                    let dv_known: Vec<f64> = known.iter().map(|_| input.f64()).collect();
                    let mut dv_unknown = buffer(unknown.len(), 0.0);
                    let null = input.bool();
                    let s = (api.get_directional_derivative)(
                        c,
                        Self::array(&unknown, null),
                        unknown.len(),
                        Self::array(&known, null),
                        known.len(),
                        Self::array(&dv_known, null),
                        dv_unknown.as_mut_ptr(),
                    );
                    _ = self.checked(s, "fmi2GetDirectionalDerivative");
                }
                18 | 19 => {
                    let vr = self.vrs(input, 0);
                    let order: Vec<i32> = vr.iter().map(|_| (input.u8() as i8) as i32).collect();
                    let null = input.bool();
                    if op == 18 {
                        let values: Vec<f64> = vr.iter().map(|_| input.f64()).collect();
                        let s = (api.set_real_input_derivatives)(
                            c,
                            Self::array(&vr, null),
                            vr.len(),
                            Self::array(&order, null),
                            Self::array(&values, null),
                        );
                        _ = self.checked(s, "fmi2SetRealInputDerivatives");
                    } else {
                        let mut values = buffer(vr.len(), 0.0);
                        let s = (api.get_real_output_derivatives)(
                            c,
                            Self::array(&vr, null),
                            vr.len(),
                            Self::array(&order, null),
                            values.as_mut_ptr(),
                        );
                        _ = self.checked(s, "fmi2GetRealOutputDerivatives");
                    }
                }
                20 => _ = self.checked((api.cancel_step)(c), "fmi2CancelStep"),
                21 => _ = self.checked((api.enter_event_mode)(c), "fmi2EnterEventMode"),
                22 => {
                    let mut info = fmi2EventInfo {
                        newDiscreteStatesNeeded: 0,
                        terminateSimulation: 0,
                        nominalsOfContinuousStatesChanged: 0,
                        valuesOfContinuousStatesChanged: 0,
                        nextEventTimeDefined: 0,
                        nextEventTime: 0.0,
                    };
                    let p = if input.u8() == 0 { std::ptr::null_mut() } else { &mut info as *mut fmi2EventInfo };
                    _ = self.checked((api.new_discrete_states)(c, p), "fmi2NewDiscreteStates");
                }
                23 => _ = self.checked((api.enter_continuous_time_mode)(c), "fmi2EnterContinuousTimeMode"),
                24 => {
                    let (mut enter, mut terminate) = (0, 0);
                    let null = input.u8() == 0;
                    let (e, t) = if null {
                        (std::ptr::null_mut(), std::ptr::null_mut())
                    } else {
                        (&mut enter as *mut i32, &mut terminate as *mut i32)
                    };
                    let s = (api.completed_integrator_step)(c, input.u8() as i32 % 3, e, t);
                    _ = self.checked(s, "fmi2CompletedIntegratorStep");
                }
                25 => {
                    let t = if input.bool() { self.time + input.step_size() } else { input.f64() };
                    if self.checked((api.set_time)(c, t), "fmi2SetTime") == OK {
                        self.time = t;
                    }
                }
                26 => {
                    let n = self.states_length(input);
                    let x: Vec<f64> = (0..n).map(|_| input.f64()).collect();
                    let s = (api.set_continuous_states)(c, Self::array(&x, input.bool()), n);
                    _ = self.checked(s, "fmi2SetContinuousStates");
                }
                27 => {
                    let n = self.states_length(input);
                    let mut out = buffer(n, 0.0);
                    let p = if n == 0 && input.bool() { std::ptr::null_mut() } else { out.as_mut_ptr() };
                    let (s, name) = match input.u8() % 4 {
                        0 => ((api.get_derivatives)(c, p, n), "fmi2GetDerivatives"),
                        1 => ((api.get_event_indicators)(c, p, n), "fmi2GetEventIndicators"),
                        2 => ((api.get_continuous_states)(c, p, n), "fmi2GetContinuousStates"),
                        _ => ((api.get_nominals_of_continuous_states)(c, p, n), "fmi2GetNominalsOfContinuousStates"),
                    };
                    _ = self.checked(s, name);
                }
                28 => self.still_behaves(),
                _ => self.free(),
            }
        }
    }

    /// The model's number of continuous states, or any length.
    fn states_length(&self, input: &mut Input) -> usize {
        let nx = self.description().model_exchange.as_ref().map_or(0, |me| me.states.len());
        if !input.u8().is_multiple_of(4) { nx } else { input.len() }
    }

    unsafe fn do_step(&mut self, t: f64, h: f64, no_set_prior: i32) -> fmi2Status {
        let s = unsafe { (self.api.do_step)(self.c, t, h, no_set_prior) };
        if self.checked(s, "fmi2DoStep") == OK {
            let mut now = f64::NAN;
            let q = unsafe { (self.api.get_real_status)(self.c, fmi2LastSuccessfulTime, &mut now) };
            if self.checked(q, "fmi2GetRealStatus") == OK {
                self.time = now;
            }
        }
        s
    }

    unsafe fn get(&mut self, input: &mut Input) {
        let (api, c) = (self.api, self.c);
        let base = input.u8() % 4;
        let vr = self.vrs(input, base as usize);
        let p = Self::array(&vr, input.bool());
        let null_values = input.u8() == 0;
        unsafe {
            match base {
                0 => {
                    let mut v = buffer(vr.len(), 0.0);
                    let out = if null_values { std::ptr::null_mut() } else { v.as_mut_ptr() };
                    _ = self.checked((api.get_real)(c, p, vr.len(), out), "fmi2GetReal");
                }
                1 => {
                    let mut v = buffer(vr.len(), 0);
                    let out = if null_values { std::ptr::null_mut() } else { v.as_mut_ptr() };
                    _ = self.checked((api.get_integer)(c, p, vr.len(), out), "fmi2GetInteger");
                }
                2 => {
                    let mut v = buffer(vr.len(), 0);
                    let out = if null_values { std::ptr::null_mut() } else { v.as_mut_ptr() };
                    _ = self.checked((api.get_boolean)(c, p, vr.len(), out), "fmi2GetBoolean");
                }
                _ => {
                    let mut v: Vec<fmi2String> = buffer(vr.len(), std::ptr::null());
                    let out = if null_values { std::ptr::null_mut() } else { v.as_mut_ptr() };
                    if self.checked((api.get_string)(c, p, vr.len(), out), "fmi2GetString") == OK {
                        check_logged(&v);
                    }
                }
            }
        }
    }

    unsafe fn set(&mut self, input: &mut Input) {
        let (api, c) = (self.api, self.c);
        let base = input.u8() % 4;
        let vr = self.vrs(input, base as usize);
        let p = Self::array(&vr, input.bool());
        let null_values = input.u8() == 0;
        let n = vr.len();
        let int = |input: &mut Input| match input.u8() % 4 {
            0 => i32::MIN,
            1 => i32::MAX,
            2 => (input.u8() as i8) as i32,
            _ => input.u32() as i32,
        };
        unsafe {
            match base {
                0 => {
                    let v: Vec<f64> = (0..n).map(|_| input.f64()).collect();
                    let values = if null_values { std::ptr::null() } else { v.as_ptr() };
                    _ = self.checked((api.set_real)(c, p, n, values), "fmi2SetReal");
                }
                1 => {
                    let v: Vec<i32> = (0..n).map(|_| int(input)).collect();
                    let values = if null_values { std::ptr::null() } else { v.as_ptr() };
                    _ = self.checked((api.set_integer)(c, p, n, values), "fmi2SetInteger");
                }
                2 => {
                    let v: Vec<i32> = (0..n)
                        .map(|_| if input.u8().is_multiple_of(4) { int(input) } else { input.u8() as i32 % 2 })
                        .collect();
                    let values = if null_values { std::ptr::null() } else { v.as_ptr() };
                    _ = self.checked((api.set_boolean)(c, p, n, values), "fmi2SetBoolean");
                }
                _ => {
                    let strings: Vec<Option<CString>> = (0..n)
                        .map(|_| if input.u8().is_multiple_of(4) { None } else { Some(input.c_string()) })
                        .collect();
                    let v: Vec<fmi2String> = strings.iter().map(ptr).collect();
                    let values = if null_values { std::ptr::null() } else { v.as_ptr() };
                    _ = self.checked((api.set_string)(c, p, n, values), "fmi2SetString");
                }
            }
        }
    }

    /// The serialized current state (through a temporary FMU state), if the instance gives one.
    fn snapshot(&mut self) -> Option<Vec<u8>> {
        let (api, c) = (self.api, self.c);
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: valid pointers of the right lengths.
        unsafe {
            if self.checked((api.get_fmu_state)(c, &mut state), "fmi2GetFMUstate") != OK {
                return None;
            }
            let mut size = 0;
            let mut bytes = Vec::new();
            if self.checked((api.serialized_fmu_state_size)(c, state, &mut size), "fmi2SerializedFMUstateSize") == OK {
                bytes = buffer::<c_char>(size, 0);
                let s = (api.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), size);
                assert_eq!(self.checked(s, "fmi2SerializeFMUstate"), OK, "a state whose size is known serializes");
            }
            assert_eq!(self.checked((api.free_fmu_state)(c, &mut state), "fmi2FreeFMUstate"), OK);
            Some(bytes.into_iter().map(|b| b as u8).collect())
        }
    }

    /// Deserializes `bytes`; an accepted state is set, and the instance must still behave.
    unsafe fn deserialize(&mut self, input: &mut Input, bytes: &[u8]) {
        let (api, c) = (self.api, self.c);
        let mut slot = if input.u8().is_multiple_of(4) { self.state_handle(input) } else { std::ptr::null_mut() };
        let reused = !slot.is_null();
        let p = if bytes.is_empty() && input.bool() { std::ptr::null() } else { bytes.as_ptr() as *const c_char };
        unsafe {
            let s = (api.deserialize_fmu_state)(c, p, bytes.len(), &mut slot);
            if self.checked(s, "fmi2DeSerializeFMUstate") != OK {
                return;
            }
            if !reused {
                self.states.push(slot);
            }
            if self.checked((api.set_fmu_state)(c, slot), "fmi2SetFMUstate") == OK {
                self.still_behaves();
            }
        }
    }

    /// Every variable read, and one step from the instance's time: none may crash or panic.
    unsafe fn still_behaves(&mut self) {
        let (api, c) = (self.api, self.c);
        unsafe {
            let reals = self.vrs[0].clone();
            let mut v = buffer(reals.len(), 0.0);
            _ = self.checked((api.get_real)(c, reals.as_ptr(), reals.len(), v.as_mut_ptr()), "fmi2GetReal");
            for base in 1..3 {
                let vr = self.vrs[base].clone();
                let mut v = buffer(vr.len(), 0);
                let s = if base == 1 {
                    (api.get_integer)(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
                } else {
                    (api.get_boolean)(c, vr.as_ptr(), vr.len(), v.as_mut_ptr())
                };
                _ = self.checked(s, "fmi2GetInteger/Boolean");
            }
            let mut now = self.time;
            _ = self.checked((api.get_real_status)(c, fmi2LastSuccessfulTime, &mut now), "fmi2GetRealStatus");
            self.time = now;
            self.do_step(now, 1e-3, 0);
        }
    }
}
