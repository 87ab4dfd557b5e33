//! The standard checks. Each takes an [`Fmu`] and panics with a message on failure.

use std::ffi::c_void;

use fmi_core::{BaseType, Causality, Variability};
use fmi3::types::*;
use fmi3::{Function, State};

use crate::{ERROR, Fmu, Instance, OK, bits};

/// Steps used by the run-based checks.
const STEPS: usize = 200;

/// The states a Co-Simulation instance without Event Mode can be brought to, and how.
const REACHABLE: [State; 7] = [
    State::Instantiated,
    State::ConfigurationMode,
    State::InitializationMode,
    State::StepMode,
    State::ReconfigurationMode,
    State::Terminated,
    State::Error,
];

/// Functions this FMU implements (the others must answer fmi3Error, "not supported").
pub fn is_supported(function: Function) -> bool {
    use Function::*;
    let typed_without_variables = [
        GetFloat32, GetInt8, GetUInt8, GetInt16, GetUInt16, GetUInt32, GetInt64, GetUInt64, GetString, GetBinary,
        SetFloat32, SetInt8, SetUInt8, SetInt16, SetUInt16, SetUInt32, SetInt64, SetUInt64, SetString, SetBinary,
    ];
    let implemented = [
        SetDebugLogging,
        FreeInstance,
        EnterInitializationMode,
        ExitInitializationMode,
        Terminate,
        Reset,
        GetFloat64,
        GetInt32,
        GetBoolean,
        SetFloat64,
        SetInt32,
        SetBoolean,
        GetFMUState,
        SetFMUState,
        FreeFMUState,
        SerializedFMUStateSize,
        SerializeFMUState,
        DeserializeFMUState,
        EnterConfigurationMode,
        ExitConfigurationMode,
        DoStep,
    ];
    implemented.contains(&function) || typed_without_variables.contains(&function) || is_model_exchange(function)
}

/// The Model Exchange functions (with fmi3EnterEventMode and fmi3UpdateDiscreteStates, which
/// a Co-Simulation instance without Event Mode never reaches): implemented for a model with
/// `<ModelExchange>`, and an illegal call in any state of a Co-Simulation instance.
pub fn is_model_exchange(function: Function) -> bool {
    use Function::*;
    matches!(
        function,
        EnterEventMode
            | UpdateDiscreteStates
            | EnterContinuousTimeMode
            | CompletedIntegratorStep
            | SetTime
            | SetContinuousStates
            | GetContinuousStateDerivatives
            | GetEventIndicators
            | GetContinuousStates
            | GetNominalsOfContinuousStates
            | GetNumberOfEventIndicators
            | GetNumberOfContinuousStates
    )
}

/// The calling sequence of FMI 3.0.1 (section 4.3 and the function descriptions), written out
/// here independently of the layer's table, for a Co-Simulation FMU without Event Mode.
fn standard_allows(function: Function, state: State) -> bool {
    use Function::*;
    use State::*;
    let name = function.c_name();
    if is_model_exchange(function) {
        return false;
    }
    if !is_supported(function) || matches!(function, SetDebugLogging | Reset) || name.contains("FMUState") {
        return state != Fatal;
    }
    if name.starts_with("fmi3Get") {
        return !matches!(state, Fatal);
    }
    if name.starts_with("fmi3Set") {
        return matches!(state, Instantiated | ConfigurationMode | InitializationMode | StepMode | ReconfigurationMode);
    }
    match function {
        FreeInstance => true,
        EnterInitializationMode => state == Instantiated,
        ExitInitializationMode => state == InitializationMode,
        Terminate => matches!(state, StepMode | StepDiscarded),
        EnterConfigurationMode => matches!(state, Instantiated | StepMode),
        ExitConfigurationMode => matches!(state, ConfigurationMode | ReconfigurationMode),
        DoStep => state == StepMode,
        _ => unreachable!("{name} is covered above"),
    }
}

/// A fresh instance brought to `state`.
fn instance_in<'a>(fmu: &'a Fmu, state: State) -> Instance<'a> {
    let i = fmu.instantiate("sequence");
    let api = &fmu.api;
    // SAFETY: live instance.
    let configure = || assert_eq!(unsafe { (api.enter_configuration_mode)(i.c) }, OK, "{:?}", i.log_entries());
    match state {
        State::Instantiated => {}
        State::ConfigurationMode => configure(),
        State::InitializationMode => assert_eq!(i.enter_initialization(0.0, None), OK),
        State::StepMode => i.initialize(),
        State::ReconfigurationMode => {
            i.initialize();
            configure();
        }
        // SAFETY: live instance.
        State::Terminated => {
            i.initialize();
            assert_eq!(unsafe { (api.terminate)(i.c) }, OK);
        }
        State::Error => assert_eq!(i.do_step(0.0, fmu.step_size()).0, ERROR, "doStep before initialization"),
        State::StepDiscarded | State::Fatal | State::EventMode | State::ContinuousTimeMode => {
            unreachable!("{state:?} is not reachable with a Co-Simulation instance of these models")
        }
    }
    i.log.0.lock().unwrap().clear();
    i
}

/// Calls `function` with benign, valid arguments (empty arrays, live locals).
pub fn call(i: &Instance<'_>, function: Function) -> fmi3Status {
    use Function::*;
    let (api, c, h) = (&i.fmu.api, i.c, i.fmu.step_size());
    let no_vr: *const u32 = std::ptr::null();
    let (mut flag, mut real, mut size) = (false, 0.0, 0usize);
    let mut state: fmi3FMUState = std::ptr::null_mut();
    let (mut flags, mut u64s) = ([false; 6], [0u64; 2]);
    let mut_null = std::ptr::null_mut::<c_void>();
    // SAFETY: every pointer is NULL with a zero length, or points to a live local.
    unsafe {
        match function {
            SetDebugLogging => (api.set_debug_logging)(c, false, 0, std::ptr::null()),
            FreeInstance => OK, // not called here: it would end the instance
            EnterInitializationMode => (api.enter_initialization_mode)(c, false, 0.0, 0.0, false, 0.0),
            ExitInitializationMode => (api.exit_initialization_mode)(c),
            EnterEventMode => (api.enter_event_mode)(c),
            Terminate => (api.terminate)(c),
            Reset => (api.reset)(c),
            GetFloat32 => (api.get_float32)(c, no_vr, 0, mut_null.cast(), 0),
            GetFloat64 => (api.get_float64)(c, no_vr, 0, &mut real, 0),
            GetInt8 => (api.get_int8)(c, no_vr, 0, mut_null.cast(), 0),
            GetUInt8 => (api.get_uint8)(c, no_vr, 0, mut_null.cast(), 0),
            GetInt16 => (api.get_int16)(c, no_vr, 0, mut_null.cast(), 0),
            GetUInt16 => (api.get_uint16)(c, no_vr, 0, mut_null.cast(), 0),
            GetInt32 => (api.get_int32)(c, no_vr, 0, mut_null.cast(), 0),
            GetUInt32 => (api.get_uint32)(c, no_vr, 0, mut_null.cast(), 0),
            GetInt64 => (api.get_int64)(c, no_vr, 0, mut_null.cast(), 0),
            GetUInt64 => (api.get_uint64)(c, no_vr, 0, mut_null.cast(), 0),
            GetBoolean => (api.get_boolean)(c, no_vr, 0, &mut flag, 0),
            GetString => (api.get_string)(c, no_vr, 0, mut_null.cast(), 0),
            GetBinary => (api.get_binary)(c, no_vr, 0, &mut size, mut_null.cast(), 0),
            GetClock => (api.get_clock)(c, no_vr, 0, &mut flag),
            SetFloat32 => (api.set_float32)(c, no_vr, 0, std::ptr::null(), 0),
            SetFloat64 => (api.set_float64)(c, no_vr, 0, &real, 0),
            SetInt8 => (api.set_int8)(c, no_vr, 0, std::ptr::null(), 0),
            SetUInt8 => (api.set_uint8)(c, no_vr, 0, std::ptr::null(), 0),
            SetInt16 => (api.set_int16)(c, no_vr, 0, std::ptr::null(), 0),
            SetUInt16 => (api.set_uint16)(c, no_vr, 0, std::ptr::null(), 0),
            SetInt32 => (api.set_int32)(c, no_vr, 0, std::ptr::null(), 0),
            SetUInt32 => (api.set_uint32)(c, no_vr, 0, std::ptr::null(), 0),
            SetInt64 => (api.set_int64)(c, no_vr, 0, std::ptr::null(), 0),
            SetUInt64 => (api.set_uint64)(c, no_vr, 0, std::ptr::null(), 0),
            SetBoolean => (api.set_boolean)(c, no_vr, 0, &flag, 0),
            SetString => (api.set_string)(c, no_vr, 0, std::ptr::null(), 0),
            SetBinary => (api.set_binary)(c, no_vr, 0, &size, std::ptr::null(), 0),
            SetClock => (api.set_clock)(c, no_vr, 0, &flag),
            GetNumberOfVariableDependencies => (api.get_number_of_variable_dependencies)(c, 0, &mut size),
            GetVariableDependencies => (api.get_variable_dependencies)(
                c,
                0,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                0,
            ),
            GetFMUState => {
                let s = (api.get_fmu_state)(c, &mut state);
                if s == OK {
                    (api.free_fmu_state)(c, &mut state);
                }
                s
            }
            SetFMUState => (api.set_fmu_state)(c, std::ptr::dangling_mut::<u8>().cast()),
            FreeFMUState => (api.free_fmu_state)(c, &mut state),
            SerializedFMUStateSize => (api.serialized_fmu_state_size)(c, std::ptr::null_mut(), &mut size),
            SerializeFMUState => (api.serialize_fmu_state)(c, std::ptr::null_mut(), std::ptr::null_mut(), 0),
            DeserializeFMUState => (api.deserialize_fmu_state)(c, std::ptr::null(), 0, &mut state),
            GetDirectionalDerivative => (api.get_directional_derivative)(c, no_vr, 0, no_vr, 0, &real, 0, &mut real, 0),
            GetAdjointDerivative => (api.get_adjoint_derivative)(c, no_vr, 0, no_vr, 0, &real, 0, &mut real, 0),
            EnterConfigurationMode => (api.enter_configuration_mode)(c),
            ExitConfigurationMode => (api.exit_configuration_mode)(c),
            GetIntervalDecimal => (api.get_interval_decimal)(c, no_vr, 0, &mut real, mut_null.cast()),
            GetIntervalFraction => {
                let [a, b] = &mut u64s;
                (api.get_interval_fraction)(c, no_vr, 0, a, b, mut_null.cast())
            }
            GetShiftDecimal => (api.get_shift_decimal)(c, no_vr, 0, &mut real),
            GetShiftFraction => {
                let [a, b] = &mut u64s;
                (api.get_shift_fraction)(c, no_vr, 0, a, b)
            }
            SetIntervalDecimal => (api.set_interval_decimal)(c, no_vr, 0, &real),
            SetIntervalFraction => (api.set_interval_fraction)(c, no_vr, 0, &u64s[0], &u64s[1]),
            SetShiftDecimal => (api.set_shift_decimal)(c, no_vr, 0, &real),
            SetShiftFraction => (api.set_shift_fraction)(c, no_vr, 0, &u64s[0], &u64s[1]),
            EvaluateDiscreteStates => (api.evaluate_discrete_states)(c),
            UpdateDiscreteStates => {
                let [a, b, d, e, g, _] = &mut flags;
                (api.update_discrete_states)(c, a, b, d, e, g, &mut real)
            }
            EnterContinuousTimeMode => (api.enter_continuous_time_mode)(c),
            CompletedIntegratorStep => {
                let [a, b, ..] = &mut flags;
                (api.completed_integrator_step)(c, false, a, b)
            }
            SetTime => (api.set_time)(c, 0.0),
            SetContinuousStates => (api.set_continuous_states)(c, &real, 0),
            GetContinuousStateDerivatives => (api.get_continuous_state_derivatives)(c, &mut real, 0),
            GetEventIndicators => (api.get_event_indicators)(c, &mut real, 0),
            GetContinuousStates => (api.get_continuous_states)(c, &mut real, 0),
            GetNominalsOfContinuousStates => (api.get_nominals_of_continuous_states)(c, &mut real, 0),
            GetNumberOfEventIndicators => (api.get_number_of_event_indicators)(c, &mut size),
            GetNumberOfContinuousStates => (api.get_number_of_continuous_states)(c, &mut size),
            EnterStepMode => (api.enter_step_mode)(c),
            GetOutputDerivatives => (api.get_output_derivatives)(c, no_vr, 0, std::ptr::null(), &mut real, 0),
            DoStep => i.do_step(0.0, h).0,
            ActivateModelPartition => (api.activate_model_partition)(c, 0, 0.0),
        }
    }
}

/// Every Float64 input refuses NaN and the infinities in Step Mode.
pub fn non_finite_inputs(fmu: &Fmu) {
    for input in fmu.value_references(BaseType::Float64, Some(Causality::Input)) {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let i = instance_in(fmu, State::StepMode);
            assert_eq!(i.set_float64(&[input], &[bad]), ERROR, "non-finite input {bad} accepted (vr {input})");
            assert!(i.logged("must be finite"), "{:?}", i.log_entries());
        }
    }
}

/// Full lifecycle with every start value set; time reads the instance's time; terminate; a
/// reset run reproduces the first one bit for bit.
pub fn lifecycle(fmu: &Fmu) {
    let i = fmu.instantiate("lifecycle");
    // SAFETY: a live instance, a NULL category list of length 0.
    let api = &fmu.api;
    let version = unsafe { std::ffi::CStr::from_ptr((api.get_version)()) };
    assert_eq!(version.to_str(), Ok("3.0"));
    assert_eq!(i.enter_initialization(0.0, Some(1e6)), OK, "{:?}", i.log_entries());
    for v in fmu.description.variables.iter().filter(|v| v.base_type == BaseType::Float64) {
        if let Some(fmi_core::StartValue::Float64(x)) = v.start {
            assert_eq!(i.set_float64(&[v.value_reference], &[x]), OK, "setting '{}': {:?}", v.name, i.log_entries());
        }
    }
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.log_entries());
    let h = fmu.step_size();
    let first = i.run(0.0, h, STEPS);
    let t_end = (0..STEPS).fold(0.0, |t, _| t + h);
    assert_eq!(i.get_float64(&[fmu.time_value_reference()]), Ok(vec![t_end]), "time after {STEPS} steps");
    assert_eq!(i.set_float64(&[fmu.time_value_reference()], &[0.0]), ERROR, "setting time must fail");
    assert!(i.logged("independent variable"));
    let i = fmu.instantiate("lifecycle after reset");
    i.initialize();
    i.run(0.0, h, 3);
    // SAFETY: live instance.
    assert_eq!(unsafe { (api.reset)(i.c) }, OK, "{:?}", i.log_entries());
    i.initialize();
    assert_eq!(bits(&i.run(0.0, h, STEPS)), bits(&first), "run after fmi3Reset differs");
    // SAFETY: live instance.
    assert_eq!(unsafe { (api.terminate)(i.c) }, OK);
    assert!(i.get_float64(&fmu.value_references(BaseType::Float64, None)).is_ok(), "get after terminate");
    assert!(!i.log_entries().iter().any(|e| e.status >= ERROR), "errors logged: {:?}", i.log_entries());
}

/// Every function in every reachable state: illegal calls return fmi3Error and log "Illegal
/// call sequence"; legal ones never log it.
pub fn calling_sequence(fmu: &Fmu) {
    for state in REACHABLE {
        for &function in Function::ALL {
            let i = instance_in(fmu, state);
            let status = call(&i, function);
            let illegal = i.logged("Illegal call sequence");
            if standard_allows(function, state) {
                assert!(!illegal, "{} in {state:?} is legal: {:?}", function.c_name(), i.log_entries());
                legal_call_status(&i, function, status, &format!("{state:?}"));
            } else {
                assert_eq!(status, ERROR, "{} in {state:?} must fail", function.c_name());
                assert!(illegal, "{} in {state:?}: no 'Illegal call sequence' logged", function.c_name());
            }
        }
    }
}

/// The status of a legal call with [`call`]'s benign arguments: fmi3OK, except for a function
/// of a missing capability (fmi3Error, "not supported": [`is_supported`]) and where those
/// arguments are not valid for the function (an FMU state this instance did not make, an empty
/// serialized state: fmi3Error with the reason).
fn legal_call_status(i: &Instance<'_>, f: Function, status: fmi3Status, state: &str) {
    let name = f.c_name();
    let reason = |text: &str| {
        assert_eq!(status, ERROR, "{name} in {state}: {:?}", i.log_entries());
        assert!(i.logged(text), "{name} in {state}: no '{text}' logged: {:?}", i.log_entries());
    };
    match f {
        _ if !is_supported(f) => reason("not supported"),
        Function::SetFMUState | Function::SerializedFMUStateSize | Function::SerializeFMUState => {
            reason("was not created by this instance")
        }
        Function::DeserializeFMUState => reason("shorter than the smallest valid state"),
        _ => assert_eq!(status, OK, "{name} in {state} with valid arguments: {:?}", i.log_entries()),
    }
}

/// Each function of a missing interface type or capability: fmi3Error and "not supported"
/// logged, and the instance is in Error afterwards (only reset, free and FMU-state restore help).
pub fn unsupported_functions(fmu: &Fmu) {
    for &function in Function::ALL.iter().filter(|&&f| !is_supported(f)) {
        let i = instance_in(fmu, State::StepMode);
        assert_eq!(call(&i, function), ERROR, "{}", function.c_name());
        assert!(i.logged("not supported"), "{}: {:?}", function.c_name(), i.log_entries());
        assert_eq!(
            i.do_step(0.0, fmu.step_size()).0,
            ERROR,
            "the instance must be in Error after {}",
            function.c_name()
        );
    }
    let api = &fmu.api;
    let log = Box::new(crate::LogSink::default());
    let env = &*log as *const crate::LogSink as *mut c_void;
    let token = std::ffi::CString::new(fmu.description.guid.clone()).unwrap();
    // SAFETY: valid C strings; the logger's environment outlives the calls.
    unsafe {
        let me = (api.instantiate_model_exchange)(
            c"me".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            env,
            Some(crate::record),
        );
        let se = (api.instantiate_scheduled_execution)(
            c"se".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            env,
            Some(crate::record),
            None,
            None,
            None,
        );
        assert!(se.is_null(), "Scheduled Execution must be refused");
        if fmu.description.model_exchange.is_some() {
            assert!(
                !me.is_null(),
                "Model Exchange refused by a model with <ModelExchange>: {:?}",
                log.0.lock().unwrap()
            );
            (api.free_instance)(me);
        } else {
            assert!(me.is_null(), "Model Exchange must be refused by a Co-Simulation-only model");
        }
    }
    let entries = log.0.lock().unwrap();
    let co_simulation_only = |what: &str| entries.iter().any(|e| e.message.contains(what));
    assert!(co_simulation_only("fmi3InstantiateScheduledExecution: not supported"), "{entries:?}");
    assert_eq!(
        co_simulation_only("Co-Simulation only (use fmi3InstantiateCoSimulation)"),
        fmu.description.model_exchange.is_none(),
        "{entries:?}"
    );
}

/// NULL instance for every function (no crash, fmi3Error); NULL arrays with a length.
pub fn null_arguments(fmu: &Fmu) {
    let api = &fmu.api;
    let null = std::ptr::null_mut();
    // SAFETY: the layer must reject a NULL instance without dereferencing anything.
    unsafe {
        assert_eq!((api.do_step)(null, 0.0, 0.1, false, null.cast(), null.cast(), null.cast(), null.cast()), ERROR);
        assert_eq!((api.get_float64)(null, std::ptr::null(), 0, null.cast(), 0), ERROR);
        assert_eq!((api.exit_initialization_mode)(null), ERROR);
        (api.free_instance)(null);
    }
    let i = instance_in(fmu, State::StepMode);
    let vr = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    // SAFETY: NULL arrays with non-zero lengths must be refused.
    unsafe {
        assert_eq!((api.get_float64)(i.c, std::ptr::null(), 1, null.cast(), 1), ERROR);
        assert!(i.logged("is NULL"));
        let i = instance_in(fmu, State::StepMode);
        assert_eq!((api.get_float64)(i.c, vr.as_ptr(), 1, null.cast(), 1), ERROR);
        let i = instance_in(fmu, State::StepMode);
        let mut flag = false;
        let h = fmu.step_size();
        assert_eq!((api.do_step)(i.c, 0.0, h, false, &mut flag, &mut flag, null.cast(), null.cast()), ERROR);
        assert!(i.logged("earlyReturn is NULL"), "{:?}", i.log_entries());
        let i = instance_in(fmu, State::StepMode);
        assert_eq!((api.get_fmu_state)(i.c, null.cast()), ERROR);
    }
}

/// Wrong token, empty name, eventModeUsed, required intermediate variables: NULL, logged.
pub fn instantiation(fmu: &Fmu) {
    let cases = [
        (
            "instantiationToken",
            crate::Instantiation { token: "{00000000-0000-0000-0000-000000000000}".into(), ..fmu.instantiation("x") },
        ),
        ("instanceName", fmu.instantiation("")),
        ("eventModeUsed", crate::Instantiation { event_mode_used: true, ..fmu.instantiation("x") }),
        (
            "requiredIntermediateVariables",
            crate::Instantiation { n_required_intermediate_variables: 2, ..fmu.instantiation("x") },
        ),
    ];
    for (what, how) in cases {
        let log = fmu.try_instantiate(&how).expect_err(what);
        assert!(log.iter().any(|e| e.status == ERROR && e.message.contains(what)), "{what}: {log:?}");
    }
    // Two instances of one model are independent.
    let (a, b) = (fmu.instantiate("a"), fmu.instantiate("b"));
    a.initialize();
    assert_eq!(b.do_step(0.0, fmu.step_size()).0, ERROR, "b was not initialized");
    assert_eq!(a.do_step(0.0, fmu.step_size()).0, OK);
}

/// fmi3DoStep's out-arguments on success; on failure nothing is written. Communication
/// point, step size and stop time are checked; variable steps work.
pub fn do_step_out_arguments(fmu: &Fmu) {
    let h = fmu.step_size();
    let i = fmu.instantiate("step");
    assert_eq!(i.enter_initialization(0.0, Some(3.0 * h)), OK);
    assert_eq!(i.exit_initialization(), OK);
    let (status, r) = i.do_step(0.0, h);
    assert_eq!(status, OK, "{:?}", i.log_entries());
    assert_eq!((r.event_handling_needed, r.terminate_simulation, r.early_return), (false, false, false));
    assert_eq!(r.last_successful_time, h);
    let (status, r) = i.do_step(h, 0.5 * h);
    assert_eq!((status, r.last_successful_time), (OK, 1.5 * h), "a half step");
    for (t, step, why) in [
        (0.0, h, "expected currentCommunicationPoint"),
        (1.5 * h, 0.0, "communicationStepSize"),
        (1.5 * h, 10.0 * h, "stopTime"),
    ] {
        let i = fmu.instantiate("bad step");
        assert_eq!(i.enter_initialization(0.0, Some(3.0 * h)), OK);
        assert_eq!(i.exit_initialization(), OK);
        assert_eq!(i.do_step(0.0, h).0, OK);
        assert_eq!(i.do_step(h, 0.5 * h).0, OK);
        let (status, r) = i.do_step(t, step);
        assert_eq!(status, ERROR, "{why}");
        assert!(i.logged(why), "{why}: {:?}", i.log_entries());
        assert!(r.early_return && r.last_successful_time.is_nan(), "out-arguments written on failure: {r:?}");
    }
}

/// nValues must equal nValueReferences (all variables are scalars) in get and set.
pub fn n_values(fmu: &Fmu) {
    let vr = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    let api = &fmu.api;
    let mut values = vec![0.0; vr.len() + 1];
    for n_values in [vr.len() - 1, vr.len() + 1] {
        let i = instance_in(fmu, State::StepMode);
        // SAFETY: `values` holds at least n_values elements.
        let status = unsafe { (api.get_float64)(i.c, vr.as_ptr(), vr.len(), values.as_mut_ptr(), n_values) };
        assert_eq!(status, ERROR);
        assert!(
            i.logged(&format!("nValues = {n_values} but nValueReferences = {}", vr.len())),
            "{:?}",
            i.log_entries()
        );
        let inputs = fmu.value_references(BaseType::Float64, Some(Causality::Input));
        let parameters: Vec<u32> = fmu
            .description
            .variables
            .iter()
            .filter(|v| {
                v.base_type == BaseType::Float64
                    && v.causality == Causality::Parameter
                    && v.variability == Variability::Tunable
            })
            .map(|v| v.value_reference)
            .collect();
        let settable = if inputs.is_empty() { parameters } else { inputs };
        let i = instance_in(fmu, State::InitializationMode);
        let x = i.get_float64(&settable).expect("get");
        // SAFETY: `x` holds settable.len() elements, nValues is one less.
        let status =
            unsafe { (api.set_float64)(i.c, settable.as_ptr(), settable.len(), x.as_ptr(), settable.len() - 1) };
        assert_eq!(status, ERROR, "fmi3SetFloat64 with nValues != nValueReferences");
        assert!(i.logged("nValues"), "{:?}", i.log_entries());
    }
}

/// Configuration Mode (from Instantiated) and Reconfiguration Mode (from Step Mode): enter
/// and exit return to where they came from and the run continues bit for bit; this FMU has no
/// structural parameters, so a set there is refused.
pub fn configuration_mode(fmu: &Fmu) {
    let h = fmu.step_size();
    let reference = {
        let i = instance_in(fmu, State::StepMode);
        i.run(0.0, h, STEPS)
    };
    let api = &fmu.api;
    let i = instance_in(fmu, State::ConfigurationMode);
    // SAFETY: live instance.
    assert_eq!(unsafe { (api.exit_configuration_mode)(i.c) }, OK);
    i.initialize();
    i.run(0.0, h, STEPS / 2);
    // SAFETY: live instance.
    assert_eq!(unsafe { (api.enter_configuration_mode)(i.c) }, OK, "Reconfiguration Mode from Step Mode");
    assert_eq!(i.do_step((0..STEPS / 2).fold(0.0, |t, _| t + h), h).0, ERROR, "doStep in Reconfiguration Mode");
    // The failed call put the instance in Error: restart from a fresh one for the second half.
    let i = instance_in(fmu, State::StepMode);
    let mut trace = i.run(0.0, h, STEPS / 2);
    // SAFETY: live instance.
    unsafe {
        assert_eq!((api.enter_configuration_mode)(i.c), OK);
        assert_eq!((api.exit_configuration_mode)(i.c), OK);
    }
    trace.extend(i.run((0..STEPS / 2).fold(0.0, |t, _| t + h), h, STEPS / 2));
    assert_eq!(bits(&trace), bits(&reference), "run through Reconfiguration Mode differs");
    let vr = fmu.value_references(BaseType::Float64, None)[0];
    let i = instance_in(fmu, State::ConfigurationMode);
    assert_eq!(i.set_float64(&[vr], &[0.0]), ERROR, "set in Configuration Mode");
    assert!(i.logged("structural parameters"), "{:?}", i.log_entries());
}

/// Get/set FMU state: a rollback reproduces the steps bit for bit; a reused slot is
/// overwritten; a freed or foreign state is an error.
pub fn state_rollback(fmu: &Fmu) {
    let h = fmu.step_size();
    let i = instance_in(fmu, State::StepMode);
    i.run(0.0, h, STEPS / 2);
    let t = (0..STEPS / 2).fold(0.0, |t, _| t + h);
    let state = i.get_state().expect("fmi3GetFMUState");
    let first = i.run(t, h, STEPS / 2);
    assert_eq!(i.set_state(state), OK, "{:?}", i.log_entries());
    assert_eq!(bits(&i.run(t, h, STEPS / 2)), bits(&first), "rollback run differs");
    assert_eq!(i.free_state(state), OK);
    assert_eq!(i.set_state(state), ERROR, "a freed state must be rejected");
    let other = instance_in(fmu, State::StepMode);
    let foreign = other.get_state().unwrap();
    let i = instance_in(fmu, State::StepMode);
    assert_eq!(i.set_state(foreign), ERROR, "a state of another instance must be rejected");
}

/// A serialized state deserialized into a fresh instance continues bit for bit; a state
/// serialized through FMI 2.0 restores through FMI 3.0 (same core, same format and GUID).
pub fn serialized_state(fmu: &Fmu) {
    let h = fmu.step_size();
    let i = instance_in(fmu, State::StepMode);
    i.run(0.0, h, STEPS / 2);
    let t = (0..STEPS / 2).fold(0.0, |t, _| t + h);
    let state = i.get_state().unwrap();
    let bytes = i.serialize(state).expect("serialize");
    let expected = i.run(t, h, STEPS / 2);
    let fresh = fmu.instantiate("fresh");
    let restored = fresh.deserialize(&bytes).expect("deserialize");
    assert_eq!(fresh.set_state(restored), OK, "{:?}", fresh.log_entries());
    assert_eq!(bits(&fresh.run(t, h, STEPS / 2)), bits(&expected), "restored run differs");
}

/// Every truncation and a bit flip in every byte: rejected with fmi3Error, never a panic.
pub fn corrupted_states(fmu: &Fmu) {
    let i = instance_in(fmu, State::StepMode);
    i.run(0.0, fmu.step_size(), 10);
    let bytes = i.serialize(i.get_state().unwrap()).unwrap();
    let fresh = fmu.instantiate("fresh");
    for len in 0..bytes.len() {
        assert!(fresh.deserialize(&bytes[..len]).is_err(), "truncation to {len} bytes accepted");
    }
    for byte in 0..bytes.len() {
        let mut flipped = bytes.clone();
        flipped[byte] ^= 1 << (byte % 8);
        assert!(fresh.deserialize(&flipped).is_err(), "bit flip in byte {byte} accepted");
    }
    assert!(fresh.logged("serialized FMU state rejected"));
}

/// Two instances stepping in two threads give the results of a sequential run.
pub fn threads(fmu: &Fmu) {
    let h = fmu.step_size();
    let sequential = instance_in(fmu, State::StepMode).run(0.0, h, STEPS);
    let traces: Vec<Vec<Vec<f64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2)
            .map(|_| {
                let i = instance_in(fmu, State::StepMode);
                scope.spawn(move || i.run(0.0, h, STEPS))
            })
            .collect();
        handles.into_iter().map(|t| t.join().expect("thread")).collect()
    });
    for trace in traces {
        assert_eq!(bits(&trace), bits(&sequential), "a threaded run differs");
    }
}

/// The FMI 3.0 entry points give the FMI 2.0 numbers, bit for bit (same core, same model).
pub fn same_numbers_as_fmi2(fmu: &Fmu) {
    let h = fmu.step_size();
    let fmi3_trace = instance_in(fmu, State::StepMode).run(0.0, h, STEPS);
    let api = &fmu.fmi2;
    let outputs = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    let mut fmi2_trace = Vec::with_capacity(STEPS);
    let c = fmu.fmi2_initialized(c"fmi2");
    // SAFETY: a live instance; arrays of the stated lengths; freed once.
    unsafe {
        let mut t = 0.0;
        for _ in 0..STEPS {
            assert_eq!((api.do_step)(c, t, h, 1), OK);
            t += h;
            let mut y = vec![0.0; outputs.len()];
            assert_eq!((api.get_real)(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr()), OK);
            fmi2_trace.push(y);
        }
        (api.free_instance)(c);
    }
    assert_eq!(bits(&fmi3_trace), bits(&fmi2_trace), "FMI 3.0 and FMI 2.0 runs differ");
}

/// fmi3DoStep with a huge (1e300) or infinite communicationStepSize, or NaN, runs no unbounded
/// loop: refused (fmi3Error or fmi3Discard) with a short message that prints the step in a
/// short form and, for a finite step, names the count it would exceed ("more than 1e6 sample
/// periods", "more than 1e8 sub-steps"), or done (fmi3OK: the Sensors' work does not grow with
/// the step). Non-finite steps are always refused. No wall-clock limit: this runs under Wine
/// and qemu as well.
pub fn huge_and_non_finite_steps(fmu: &Fmu) {
    for h in [1e300, f64::INFINITY, f64::NAN] {
        let i = instance_in(fmu, State::StepMode);
        let (status, _) = i.do_step(0.0, h);
        if h.is_finite() {
            assert!([OK, fmi3Discard, ERROR].contains(&status), "fmi3DoStep(0, {h:e}) returned {status}");
            assert!(status == OK || i.logged("more than"), "no count bound named: {:?}", i.log_entries());
        } else {
            assert_eq!(status, ERROR, "fmi3DoStep(0, {h}) accepted");
        }
        assert!(status == OK || !i.log_entries().is_empty(), "fmi3DoStep(0, {h:e}) refused without a message");
        for entry in i.log_entries() {
            let digits = entry.message.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0);
            assert!(digits < 30 && entry.message.len() < 400, "a message too long for a user: {}", entry.message);
        }
    }
}
