//! The FMI 3.0 importer of the fuzz targets (see the crate documentation).

use std::ffi::CString;

use fmi_core::{BaseType, Causality, ModelDescription};
use fmi3::Api;
use fmi3::types::*;

use crate::{Input, MAX_CALLS, buffer, check_logged, mutate_state, ptr};

const OK: fmi3Status = fmi3OK;

/// The importer's `fmi3LogMessageCallback`: reads every string the FMU passes.
unsafe extern "C" fn log_message(
    _environment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    assert!(status <= fmi3Fatal, "logMessage called with status {status}");
    // SAFETY: the FMU passes NULL or NUL-terminated strings; AddressSanitizer checks it.
    unsafe { check_logged(&[category, message]) };
}

/// Runs one input against the library behind `api`, which serves `descriptions`.
pub fn run(api: &Api, descriptions: &[ModelDescription], data: &[u8]) {
    let mut input = Input::new(data);
    let mut session = Session::new(api, descriptions);
    // SAFETY: the session calls the C ABI as an importer may (see `Session`).
    unsafe {
        let fuzzed = input.bool();
        session.instantiate(&mut input, fuzzed);
        for _ in 0..MAX_CALLS {
            if input.is_empty() {
                break;
            }
            session.call(&mut input);
        }
        session.free();
    }
}

/// One importer with at most one instance, under the same rules as FMI 2.0's (`v2`).
struct Session<'a> {
    api: &'a Api,
    descriptions: &'a [ModelDescription],
    c: fmi3Instance,
    model: usize,
    /// Value references by type: Float64 (with `time`), Int32, Boolean.
    vrs: [Vec<u32>; 3],
    /// The inputs among them.
    inputs: [Vec<u32>; 3],
    states: Vec<fmi3FMUState>,
    time: f64,
}

/// A numeric value of any type from the input's bytes.
trait FromInput: Copy + Default {
    fn from_input(input: &mut Input) -> Self;
}

macro_rules! from_bits {
    ($($t:ty),*) => {$(
        impl FromInput for $t {
            fn from_input(input: &mut Input) -> Self {
                match input.u8() % 4 {
                    0 => <$t>::MIN,
                    1 => <$t>::MAX,
                    2 => (input.u8() as i8) as $t,
                    _ => input.u64() as $t,
                }
            }
        }
    )*};
}
from_bits!(i8, u8, i16, u16, i32, u32, i64, u64);

impl FromInput for f64 {
    fn from_input(input: &mut Input) -> Self {
        input.f64()
    }
}

impl FromInput for f32 {
    fn from_input(input: &mut Input) -> Self {
        if input.bool() { input.f64() as f32 } else { f32::from_bits(input.u32()) }
    }
}

impl FromInput for bool {
    fn from_input(input: &mut Input) -> Self {
        input.bool()
    }
}

type Getter<T> = unsafe extern "C" fn(fmi3Instance, *const u32, usize, *mut T, usize) -> fmi3Status;
type Setter<T> = unsafe extern "C" fn(fmi3Instance, *const u32, usize, *const T, usize) -> fmi3Status;

impl<'a> Session<'a> {
    fn new(api: &'a Api, descriptions: &'a [ModelDescription]) -> Self {
        Session {
            api,
            descriptions,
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

    fn checked(&self, status: fmi3Status, function: &str) -> fmi3Status {
        if crate::tracing() {
            eprintln!("{function} -> {status}");
        }
        assert!(status <= fmi3Fatal, "{function} returned status {status}");
        status
    }

    unsafe fn free(&mut self) {
        unsafe { (self.api.free_instance)(self.c) };
        self.c = std::ptr::null_mut();
        self.states.clear();
    }

    unsafe fn instantiate(&mut self, input: &mut Input, fuzzed: bool) {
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
        self.vrs[0].push(fmi3::time_value_reference(description));
        let token = CString::new(description.guid.clone()).expect("token without NUL");
        let me = input.bool() && description.model_exchange.is_some();
        let callback: fmi3LogMessageCallback = Some(log_message);
        let (name, token, resources, callback, logging_on) = if fuzzed {
            let name = match input.u8() % 4 {
                0 => None,
                1 => Some(CString::default()),
                _ => Some(input.c_string()),
            };
            let token = match input.u8() % 6 {
                0 => None,
                1 => Some(token),
                2 => {
                    let mut bytes = token.into_bytes();
                    let i = input.u8() as usize % bytes.len();
                    bytes[i] = input.u8().max(1);
                    Some(CString::new(bytes).expect("no NUL"))
                }
                3 => Some(CString::new([token.as_bytes(), input.c_string().as_bytes()].concat()).expect("no NUL")),
                4 => Some(input.c_string()),
                _ => {
                    let other = &self.descriptions[input.u8() as usize % self.descriptions.len()];
                    Some(CString::new(other.guid.clone()).expect("no NUL"))
                }
            };
            // FMI 3.0 passes a native path (or NULL), which may be any string.
            let resources = if input.bool() { input.resource_uri() } else { Some(input.c_string()) };
            (name, token, resources, if input.u8().is_multiple_of(3) { None } else { callback }, input.bool())
        } else {
            let resources = CString::new("/tmp/fmu-fuzz/resources/").ok();
            (Some(CString::from(c"fuzz")), Some(token), resources, callback, input.bool())
        };
        let env = std::ptr::null_mut();
        self.c = unsafe {
            match (fuzzed, input.u8() % 8) {
                (_, _) if me => (self.api.instantiate_model_exchange)(
                    ptr(&name),
                    ptr(&token),
                    ptr(&resources),
                    false,
                    logging_on,
                    env,
                    callback,
                ),
                (true, 0) => (self.api.instantiate_scheduled_execution)(
                    ptr(&name),
                    ptr(&token),
                    ptr(&resources),
                    false,
                    logging_on,
                    env,
                    callback,
                    None,
                    None,
                    None,
                ),
                (true, 1) => (self.api.instantiate_model_exchange)(
                    ptr(&name),
                    ptr(&token),
                    ptr(&resources),
                    false,
                    logging_on,
                    env,
                    callback,
                ),
                (true, 2) => {
                    let required = self.vrs(input, 0);
                    let p = if input.bool() { std::ptr::null() } else { required.as_ptr() };
                    (self.api.instantiate_co_simulation)(
                        ptr(&name),
                        ptr(&token),
                        ptr(&resources),
                        false,
                        logging_on,
                        input.bool(),
                        input.bool(),
                        p,
                        required.len(),
                        env,
                        callback,
                        None,
                    )
                }
                _ => (self.api.instantiate_co_simulation)(
                    ptr(&name),
                    ptr(&token),
                    ptr(&resources),
                    false,
                    logging_on,
                    false,
                    input.bool(),
                    std::ptr::null(),
                    0,
                    env,
                    callback,
                    None,
                ),
            }
        };
        if crate::tracing() {
            eprintln!("fmi3Instantiate(model {}) -> {:?}", self.model, self.c);
        }
        self.time = 0.0;
    }

    fn vr(&self, input: &mut Input, base: usize) -> u32 {
        let n = self.description().variables.len() as u32;
        match input.u8() % 16 {
            0 => input.u32(),
            1 => n + (input.u8() % 4) as u32,
            2 => u32::MAX,
            3 => input.u8() as u32 % (n + 2),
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

    fn array<T>(v: &[T], null_if_empty: bool) -> *const T {
        if v.is_empty() && null_if_empty { std::ptr::null() } else { v.as_ptr() }
    }

    /// nValues: usually the number of value references, sometimes not.
    fn n_values(input: &mut Input, n: usize) -> usize {
        match input.u8() % 8 {
            0 => input.len(),
            1 => n + 1,
            _ => n,
        }
    }

    fn state_handle(&self, input: &mut Input) -> fmi3FMUState {
        match input.u8() % 8 {
            0 => std::ptr::null_mut(),
            1 => input.u64() as usize as fmi3FMUState,
            _ if self.states.is_empty() => std::ptr::null_mut(),
            _ => self.states[input.u8() as usize % self.states.len()],
        }
    }

    unsafe fn get_numeric<T: FromInput>(&self, input: &mut Input, base: usize, f: Getter<T>, name: &str) {
        let vr = self.vrs(input, base);
        let n = Self::n_values(input, vr.len());
        let mut v = buffer(n, T::default());
        let out = if input.u8() == 0 { std::ptr::null_mut() } else { v.as_mut_ptr() };
        let s = unsafe { f(self.c, Self::array(&vr, input.bool()), vr.len(), out, n) };
        self.checked(s, name);
    }

    unsafe fn set_numeric<T: FromInput>(&self, input: &mut Input, base: usize, f: Setter<T>, name: &str) {
        let vr = self.vrs(input, base);
        let n = Self::n_values(input, vr.len());
        let v: Vec<T> = (0..n).map(|_| T::from_input(input)).collect();
        let values = if input.u8() == 0 { std::ptr::null() } else { Self::array(&v, input.bool()) };
        let s = unsafe { f(self.c, Self::array(&vr, input.bool()), vr.len(), values, n) };
        self.checked(s, name);
    }

    unsafe fn get(&mut self, input: &mut Input) {
        let api = self.api;
        unsafe {
            match input.u8() % 14 {
                0 => self.get_numeric(input, 0, api.get_float32, "fmi3GetFloat32"),
                1 | 12 => self.get_numeric(input, 0, api.get_float64, "fmi3GetFloat64"),
                2 => self.get_numeric(input, 1, api.get_int8, "fmi3GetInt8"),
                3 => self.get_numeric(input, 1, api.get_uint8, "fmi3GetUInt8"),
                4 => self.get_numeric(input, 1, api.get_int16, "fmi3GetInt16"),
                5 => self.get_numeric(input, 1, api.get_uint16, "fmi3GetUInt16"),
                6 | 13 => self.get_numeric(input, 1, api.get_int32, "fmi3GetInt32"),
                7 => self.get_numeric(input, 1, api.get_uint32, "fmi3GetUInt32"),
                8 => self.get_numeric(input, 1, api.get_int64, "fmi3GetInt64"),
                9 => self.get_numeric(input, 1, api.get_uint64, "fmi3GetUInt64"),
                10 => self.get_numeric(input, 2, api.get_boolean, "fmi3GetBoolean"),
                _ => {
                    let vr = self.vrs(input, 0);
                    let n = Self::n_values(input, vr.len());
                    let p = Self::array(&vr, input.bool());
                    match input.u8() % 3 {
                        0 => {
                            let mut v: Vec<fmi3String> = buffer(n, std::ptr::null());
                            if self.checked((api.get_string)(self.c, p, vr.len(), v.as_mut_ptr(), n), "fmi3GetString")
                                == OK
                            {
                                check_logged(&v);
                            }
                        }
                        1 => {
                            let mut sizes = buffer(n, 0usize);
                            let mut v: Vec<fmi3Binary> = buffer(n, std::ptr::null());
                            let s = (api.get_binary)(self.c, p, vr.len(), sizes.as_mut_ptr(), v.as_mut_ptr(), n);
                            self.checked(s, "fmi3GetBinary");
                        }
                        _ => {
                            let mut v = buffer(vr.len(), false);
                            self.checked((api.get_clock)(self.c, p, vr.len(), v.as_mut_ptr()), "fmi3GetClock");
                        }
                    }
                }
            }
        }
    }

    unsafe fn set(&mut self, input: &mut Input) {
        let api = self.api;
        unsafe {
            match input.u8() % 14 {
                0 => self.set_numeric(input, 0, api.set_float32, "fmi3SetFloat32"),
                1 | 12 => self.set_numeric(input, 0, api.set_float64, "fmi3SetFloat64"),
                2 => self.set_numeric(input, 1, api.set_int8, "fmi3SetInt8"),
                3 => self.set_numeric(input, 1, api.set_uint8, "fmi3SetUInt8"),
                4 => self.set_numeric(input, 1, api.set_int16, "fmi3SetInt16"),
                5 => self.set_numeric(input, 1, api.set_uint16, "fmi3SetUInt16"),
                6 | 13 => self.set_numeric(input, 1, api.set_int32, "fmi3SetInt32"),
                7 => self.set_numeric(input, 1, api.set_uint32, "fmi3SetUInt32"),
                8 => self.set_numeric(input, 1, api.set_int64, "fmi3SetInt64"),
                9 => self.set_numeric(input, 1, api.set_uint64, "fmi3SetUInt64"),
                10 => self.set_numeric(input, 2, api.set_boolean, "fmi3SetBoolean"),
                _ => {
                    let vr = self.vrs(input, 0);
                    let n = Self::n_values(input, vr.len());
                    let p = Self::array(&vr, input.bool());
                    match input.u8() % 3 {
                        0 => {
                            let strings: Vec<Option<CString>> = (0..n)
                                .map(|_| if input.u8().is_multiple_of(4) { None } else { Some(input.c_string()) })
                                .collect();
                            let v: Vec<fmi3String> = strings.iter().map(ptr).collect();
                            self.checked((api.set_string)(self.c, p, vr.len(), v.as_ptr(), n), "fmi3SetString");
                        }
                        1 => {
                            let blobs: Vec<&[u8]> = (0..n).map(|_| input.short_bytes()).collect();
                            let sizes: Vec<usize> = blobs.iter().map(|b| b.len()).collect();
                            let v: Vec<fmi3Binary> = blobs
                                .iter()
                                .map(|b| if b.is_empty() { std::ptr::null() } else { b.as_ptr() })
                                .collect();
                            let s = (api.set_binary)(self.c, p, vr.len(), sizes.as_ptr(), v.as_ptr(), n);
                            self.checked(s, "fmi3SetBinary");
                        }
                        _ => {
                            let v: Vec<bool> = vr.iter().map(|_| input.bool()).collect();
                            self.checked((api.set_clock)(self.c, p, vr.len(), v.as_ptr()), "fmi3SetClock");
                        }
                    }
                }
            }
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
                0 => self.instantiate(input, true),
                1 => {
                    let (tolerance_defined, tolerance) = (input.bool(), input.f64());
                    let start = if input.bool() { 0.0 } else { input.f64() };
                    let (stop_defined, stop) = (input.bool(), input.f64());
                    let s = (api.enter_initialization_mode)(c, tolerance_defined, tolerance, start, stop_defined, stop);
                    if self.checked(s, "fmi3EnterInitializationMode") == OK {
                        self.time = start;
                    }
                }
                2 => _ = self.checked((api.exit_initialization_mode)(c), "fmi3ExitInitializationMode"),
                3 => _ = self.checked((api.terminate)(c), "fmi3Terminate"),
                4 => {
                    if self.checked((api.reset)(c), "fmi3Reset") == OK {
                        self.time = 0.0;
                    }
                }
                5 | 28 => self.get(input),
                6 | 29 => self.set(input),
                7 => {
                    let t = if !input.u8().is_multiple_of(4) { self.time } else { input.f64() };
                    let h = input.step_size();
                    let null = input.u8() == 0;
                    self.do_step(t, h, input.bool(), null);
                }
                8 => {
                    let mut slot =
                        if input.u8().is_multiple_of(4) { self.state_handle(input) } else { std::ptr::null_mut() };
                    let reused = !slot.is_null();
                    let s = (api.get_fmu_state)(c, if input.u8() == 0 { std::ptr::null_mut() } else { &mut slot });
                    if self.checked(s, "fmi3GetFMUState") == OK && !reused {
                        self.states.push(slot);
                    }
                }
                9 => {
                    let state = self.state_handle(input);
                    self.checked((api.set_fmu_state)(c, state), "fmi3SetFMUState");
                }
                10 => {
                    let mut slot = self.state_handle(input);
                    let old = slot;
                    if self.checked((api.free_fmu_state)(c, &mut slot), "fmi3FreeFMUState") == OK {
                        assert!(slot.is_null(), "fmi3FreeFMUState left the handle set");
                        self.states.retain(|&s| s != old);
                    }
                }
                11 => {
                    let state = self.state_handle(input);
                    let mut size = 0usize;
                    let size_ptr = if input.u8() == 0 { std::ptr::null_mut() } else { &mut size as *mut usize };
                    self.checked((api.serialized_fmu_state_size)(c, state, size_ptr), "fmi3SerializedFMUStateSize");
                    let n = match input.u8() % 4 {
                        0 => size.saturating_sub(1 + input.u8() as usize),
                        1 => size + input.u8() as usize,
                        _ => size,
                    };
                    let mut bytes = buffer::<u8>(n, 0);
                    let p = if n == 0 && input.bool() { std::ptr::null_mut() } else { bytes.as_mut_ptr() };
                    self.checked((api.serialize_fmu_state)(c, state, p, n), "fmi3SerializeFMUState");
                }
                12 => {
                    let n = input.u16() as usize % 4096;
                    let bytes = input.bytes(n).to_vec();
                    self.deserialize(input, &bytes);
                }
                13 => {
                    if let Some(valid) = self.snapshot() {
                        let bytes = mutate_state(&valid, input);
                        self.deserialize(input, &bytes);
                    }
                }
                14 => {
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
                    let pointers: Vec<fmi3String> = strings.iter().map(ptr).collect();
                    let array = if input.u8() == 0 { std::ptr::null() } else { pointers.as_ptr() };
                    let count = if array.is_null() { n + 1 } else { n };
                    self.checked((api.set_debug_logging)(c, input.bool(), count, array), "fmi3SetDebugLogging");
                }
                15 => _ = self.checked((api.enter_configuration_mode)(c), "fmi3EnterConfigurationMode"),
                16 => _ = self.checked((api.exit_configuration_mode)(c), "fmi3ExitConfigurationMode"),
                17 => _ = self.checked((api.enter_event_mode)(c), "fmi3EnterEventMode"),
                18 => {
                    let mut flags = [false; 5];
                    let mut next = 0.0;
                    let s = if input.u8() == 0 {
                        let n = std::ptr::null_mut();
                        (api.update_discrete_states)(c, n, n, n, n, n, std::ptr::null_mut())
                    } else {
                        let [a, b, d, e, f] = &mut flags;
                        (api.update_discrete_states)(c, a, b, d, e, f, &mut next)
                    };
                    self.checked(s, "fmi3UpdateDiscreteStates");
                }
                19 => _ = self.checked((api.enter_continuous_time_mode)(c), "fmi3EnterContinuousTimeMode"),
                20 => {
                    let (mut enter, mut terminate) = (false, false);
                    let s = if input.u8() == 0 {
                        (api.completed_integrator_step)(c, input.bool(), std::ptr::null_mut(), std::ptr::null_mut())
                    } else {
                        (api.completed_integrator_step)(c, input.bool(), &mut enter, &mut terminate)
                    };
                    self.checked(s, "fmi3CompletedIntegratorStep");
                }
                21 => {
                    let t = if input.bool() { self.time + input.step_size() } else { input.f64() };
                    if self.checked((api.set_time)(c, t), "fmi3SetTime") == OK {
                        self.time = t;
                    }
                }
                22 => {
                    let n = self.states_length(input);
                    let x: Vec<f64> = (0..n).map(|_| input.f64()).collect();
                    let s = (api.set_continuous_states)(c, Self::array(&x, input.bool()), n);
                    self.checked(s, "fmi3SetContinuousStates");
                }
                23 => {
                    let n = self.states_length(input);
                    let mut out = buffer(n, 0.0);
                    let p = if n == 0 && input.bool() { std::ptr::null_mut() } else { out.as_mut_ptr() };
                    let (s, name) = match input.u8() % 4 {
                        0 => ((api.get_continuous_state_derivatives)(c, p, n), "fmi3GetContinuousStateDerivatives"),
                        1 => ((api.get_event_indicators)(c, p, n), "fmi3GetEventIndicators"),
                        2 => ((api.get_continuous_states)(c, p, n), "fmi3GetContinuousStates"),
                        _ => ((api.get_nominals_of_continuous_states)(c, p, n), "fmi3GetNominalsOfContinuousStates"),
                    };
                    self.checked(s, name);
                }
                24 => {
                    let mut n = 0usize;
                    let p = if input.u8() == 0 { std::ptr::null_mut() } else { &mut n as *mut usize };
                    let s = if input.bool() {
                        (api.get_number_of_continuous_states)(c, p)
                    } else {
                        (api.get_number_of_event_indicators)(c, p)
                    };
                    self.checked(s, "fmi3GetNumberOf...");
                }
                25 => {
                    // The unsupported functions: refused, whatever the arguments.
                    let unknowns = self.vrs(input, 0);
                    let knowns = self.vrs(input, 0);
                    let seed = buffer(knowns.len(), 1.0);
                    let mut sensitivity = buffer(unknowns.len(), 0.0);
                    let f = if input.bool() { api.get_directional_derivative } else { api.get_adjoint_derivative };
                    let s = f(
                        c,
                        unknowns.as_ptr(),
                        unknowns.len(),
                        knowns.as_ptr(),
                        knowns.len(),
                        seed.as_ptr(),
                        seed.len(),
                        sensitivity.as_mut_ptr(),
                        sensitivity.len(),
                    );
                    self.checked(s, "fmi3Get{Directional,Adjoint}Derivative");
                    self.checked((api.evaluate_discrete_states)(c), "fmi3EvaluateDiscreteStates");
                    self.checked((api.enter_step_mode)(c), "fmi3EnterStepMode");
                    let mut deps = 0usize;
                    self.checked(
                        (api.get_number_of_variable_dependencies)(c, self.vr(input, 0), &mut deps),
                        "fmi3GetNumberOfVariableDependencies",
                    );
                    self.checked(
                        (api.activate_model_partition)(c, self.vr(input, 0), input.f64()),
                        "fmi3ActivateModelPartition",
                    );
                }
                26 => self.still_behaves(),
                _ => self.free(),
            }
        }
    }

    fn states_length(&self, input: &mut Input) -> usize {
        let nx = self.description().model_exchange.as_ref().map_or(0, |me| me.states.len());
        if !input.u8().is_multiple_of(4) { nx } else { input.len() }
    }

    unsafe fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool, null_outputs: bool) -> fmi3Status {
        let (mut event, mut terminate, mut early) = (false, false, false);
        let mut last = f64::NAN;
        let s = unsafe {
            if null_outputs {
                let n = std::ptr::null_mut();
                (self.api.do_step)(self.c, t, h, no_set_prior, n, n, n, std::ptr::null_mut())
            } else {
                (self.api.do_step)(self.c, t, h, no_set_prior, &mut event, &mut terminate, &mut early, &mut last)
            }
        };
        if self.checked(s, "fmi3DoStep") == OK && !null_outputs {
            self.time = last;
        }
        s
    }

    fn snapshot(&mut self) -> Option<Vec<u8>> {
        let (api, c) = (self.api, self.c);
        let mut state: fmi3FMUState = std::ptr::null_mut();
        // SAFETY: valid pointers of the right lengths.
        unsafe {
            if self.checked((api.get_fmu_state)(c, &mut state), "fmi3GetFMUState") != OK {
                return None;
            }
            let mut size = 0;
            let mut bytes = Vec::new();
            if self.checked((api.serialized_fmu_state_size)(c, state, &mut size), "fmi3SerializedFMUStateSize") == OK {
                bytes = buffer::<u8>(size, 0);
                let s = (api.serialize_fmu_state)(c, state, bytes.as_mut_ptr(), size);
                assert_eq!(self.checked(s, "fmi3SerializeFMUState"), OK, "a state whose size is known serializes");
            }
            assert_eq!(self.checked((api.free_fmu_state)(c, &mut state), "fmi3FreeFMUState"), OK);
            Some(bytes)
        }
    }

    unsafe fn deserialize(&mut self, input: &mut Input, bytes: &[u8]) {
        let (api, c) = (self.api, self.c);
        let mut slot = if input.u8().is_multiple_of(4) { self.state_handle(input) } else { std::ptr::null_mut() };
        let reused = !slot.is_null();
        let p = if bytes.is_empty() && input.bool() { std::ptr::null() } else { bytes.as_ptr() };
        unsafe {
            let s = (api.deserialize_fmu_state)(c, p, bytes.len(), &mut slot);
            if self.checked(s, "fmi3DeserializeFMUState") != OK {
                return;
            }
            if !reused {
                self.states.push(slot);
            }
            if self.checked((api.set_fmu_state)(c, slot), "fmi3SetFMUState") == OK {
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
            self.checked((api.get_float64)(c, reals.as_ptr(), reals.len(), v.as_mut_ptr(), v.len()), "fmi3GetFloat64");
            if let Some(&t) = v.last()
                && !reals.is_empty()
            {
                // `time` is the last value reference of the list.
                self.time = t;
            }
            let ints = self.vrs[1].clone();
            let mut v = buffer(ints.len(), 0i32);
            self.checked((api.get_int32)(c, ints.as_ptr(), ints.len(), v.as_mut_ptr(), v.len()), "fmi3GetInt32");
            let bools = self.vrs[2].clone();
            let mut v = buffer(bools.len(), false);
            self.checked((api.get_boolean)(c, bools.as_ptr(), bools.len(), v.as_mut_ptr(), v.len()), "fmi3GetBoolean");
            let t = self.time;
            self.do_step(t, 1e-3, false, false);
        }
    }
}
