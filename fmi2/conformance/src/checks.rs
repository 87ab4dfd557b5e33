//! The standard checks. Each takes an [`Fmu`] and panics with a message on failure.

use fmi_core::{BaseType, Causality, StartValue, Variability};
use fmi2::types::*;
use fmi2::{Function, State};

use crate::{DISCARD, ERROR, Fmu, Instance, OK, bits, call};

/// Steps used by the run-based checks.
const STEPS: usize = 200;

fn step_times(h: f64, n: usize) -> f64 {
    (0..n).fold(0.0, |t, _| t + h)
}

/// Full lifecycle; reset reproduces the first run bit for bit.
pub fn lifecycle(fmu: &Fmu) {
    let i = fmu.instantiate("lifecycle");
    // Warnings and discards are logged only when enabled: enable them, so that the check at
    // the end sees any.
    let categories = [c"logStatusWarning".as_ptr(), c"logStatusDiscard".as_ptr()];
    // SAFETY: two valid C strings.
    assert_eq!(unsafe { (fmu.api.set_debug_logging)(i.c, 1, 2, categories.as_ptr()) }, OK);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    // Set every parameter and input to its start value (exercises the setters).
    for v in &fmu.description.variables {
        let status = match v.start {
            Some(StartValue::Float64(x)) => i.set_real(&[v.value_reference], &[x]),
            Some(StartValue::Int32(x)) => i.set_integer(&[v.value_reference], &[x]),
            Some(StartValue::Boolean(_)) | None => OK,
        };
        assert_eq!(status, OK, "setting '{}' to its start value: {:?}", v.name, i.log_entries());
    }
    let reals = fmu.value_references(BaseType::Float64, None);
    assert!(i.get_real(&reals).is_ok(), "getReal in InitializationMode: {:?}", i.log_entries());
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.log_entries());
    let h = fmu.step_size();
    let first = i.run(0.0, h, STEPS);
    for (name, value) in fmu
        .description
        .variables
        .iter()
        .filter(|v| v.base_type == BaseType::Float64)
        .map(|v| v.name)
        .zip(i.get_real(&reals).unwrap())
    {
        assert!(value.is_finite(), "{name} = {value} after {STEPS} steps");
    }
    assert!(i.get_integer(&fmu.value_references(BaseType::Int32, None)).is_ok());
    assert!(i.get_boolean(&fmu.value_references(BaseType::Boolean, None)).is_ok());
    assert_eq!(i.terminate(), OK);
    assert!(i.get_real(&reals).is_ok(), "getReal after fmi2Terminate");
    assert_eq!(i.reset(), OK);
    i.initialize();
    let again = i.run(0.0, h, STEPS);
    assert_eq!(bits(&first), bits(&again), "a run after fmi2Reset differs from the first run");
    assert!(i.log_entries().iter().all(|e| e.status == OK), "unexpected messages: {:?}", i.log_entries());
}

/// NULL component: fmi2Error from every function, no crash. NULL arrays with a non-zero length:
/// fmi2Error with a message. NULL arrays with length zero: fine.
pub fn null_arguments(fmu: &Fmu) {
    let null = Instance { fmu, c: std::ptr::null_mut(), log: Box::default(), _callbacks: Box::new(empty_callbacks()) };
    for &f in Function::ALL {
        if f != Function::FreeInstance {
            assert_eq!(call(&null, f), ERROR, "{} with a NULL component", f.c_name());
        }
    }
    // Its Drop frees NULL, which must be a no-op (and frees the logger and callbacks; forgetting
    // it leaked them, which LeakSanitizer reports in the ASan conformance run).
    drop(null);
    // SAFETY: freeing NULL must be a no-op.
    unsafe { (fmu.api.free_instance)(std::ptr::null_mut()) };

    let api = &fmu.api;
    let reals = fmu.value_references(BaseType::Float64, None);
    let vr = reals[0];
    type Case = (&'static str, fn(&Api, fmi2Component, u32) -> fmi2Status);
    use fmi2::Api;
    let cases: [Case; 8] = [
        ("getReal vr NULL", |a, c, _| unsafe { (a.get_real)(c, std::ptr::null(), 1, &mut 0.0) }),
        ("getReal value NULL", |a, c, vr| unsafe { (a.get_real)(c, &vr, 1, std::ptr::null_mut()) }),
        ("setReal value NULL", |a, c, vr| unsafe { (a.set_real)(c, &vr, 1, std::ptr::null()) }),
        ("getInteger vr NULL", |a, c, _| unsafe { (a.get_integer)(c, std::ptr::null(), 1, &mut 0) }),
        ("getBoolean value NULL", |a, c, vr| unsafe { (a.get_boolean)(c, &vr, 1, std::ptr::null_mut()) }),
        ("getFMUstate NULL", |a, c, _| unsafe { (a.get_fmu_state)(c, std::ptr::null_mut()) }),
        ("setFMUstate NULL", |a, c, _| unsafe { (a.set_fmu_state)(c, std::ptr::null_mut()) }),
        ("deSerializeFMUstate bytes NULL", |a, c, _| unsafe {
            (a.deserialize_fmu_state)(c, std::ptr::null(), 64, &mut std::ptr::null_mut())
        }),
    ];
    for (what, case) in cases {
        let i = fmu.instantiate("null-arrays");
        i.initialize();
        assert_eq!(case(api, i.c, vr), ERROR, "{what}");
        assert!(i.log_entries().iter().any(|e| e.status == ERROR), "{what}: no error logged");
    }
    let i = fmu.instantiate("empty-arrays");
    i.initialize();
    // SAFETY: zero-length arrays may be NULL.
    unsafe {
        assert_eq!((api.get_real)(i.c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        assert_eq!((api.set_real)(i.c, std::ptr::null(), 0, std::ptr::null()), OK);
        assert_eq!((api.free_fmu_state)(i.c, std::ptr::null_mut()), OK);
    }
    // fmi2Instantiate with NULL strings returns NULL; with NULL callbacks it still works.
    let guid = fmu.guid();
    // SAFETY: NULL or valid C strings.
    unsafe {
        let c = (api.instantiate)(
            std::ptr::null(),
            fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(c.is_null(), "NULL instanceName accepted");
        let c = (api.instantiate)(
            c"x".as_ptr(),
            fmi2CoSimulation,
            std::ptr::null(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(c.is_null(), "NULL fmuGUID accepted");
        let c =
            (api.instantiate)(c"x".as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 1);
        assert!(!c.is_null(), "NULL callbacks and NULL resource location should be tolerated");
        assert_eq!((api.do_step)(c, 0.0, 1.0, 0), ERROR, "illegal call without a logger");
        (api.free_instance)(c);
    }
}

fn empty_callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// Drives a fresh instance into `state`.
fn instance_in(fmu: &Fmu, state: State) -> Instance<'_> {
    let i = fmu.instantiate("sequence");
    match state {
        State::Instantiated => {}
        State::InitializationMode => {
            assert_eq!(i.setup(0.0, None), OK);
            assert_eq!(i.enter_initialization(), OK);
        }
        State::StepComplete => i.initialize(),
        State::Terminated => {
            i.initialize();
            assert_eq!(i.terminate(), OK);
        }
        State::Error => {
            assert_eq!(i.do_step(0.0, fmu.step_size()), ERROR);
        }
        other => panic!("state {other:?} is not reachable in this check"),
    }
    i.clear_log();
    i
}

/// The calling-sequence table of the FMI 2.0.4 standard (section 4.2.4), written out here
/// independently of the layer's own table, for the states a test can reach.
/// Columns: Instantiated, InitializationMode, StepComplete, Terminated, Error.
const STANDARD_TABLE: [(Function, [bool; 5]); 40] = {
    const X: bool = true;
    const O: bool = false;
    [
        (Function::SetDebugLogging, [X, X, X, X, X]),
        (Function::SetupExperiment, [X, O, O, O, O]),
        (Function::EnterInitializationMode, [X, O, O, O, O]),
        (Function::ExitInitializationMode, [O, X, O, O, O]),
        (Function::Terminate, [O, O, X, O, O]),
        (Function::Reset, [X, X, X, X, X]),
        (Function::GetReal, [O, X, X, X, X]),
        (Function::GetInteger, [O, X, X, X, X]),
        (Function::GetBoolean, [O, X, X, X, X]),
        (Function::GetString, [O, X, X, X, X]),
        (Function::SetReal, [X, X, X, O, O]),
        (Function::SetInteger, [X, X, X, O, O]),
        (Function::SetBoolean, [X, X, X, O, O]),
        (Function::SetString, [X, X, X, O, O]),
        (Function::GetFMUstate, [X, X, X, X, X]),
        (Function::SetFMUstate, [X, X, X, X, X]),
        (Function::FreeFMUstate, [X, X, X, X, X]),
        (Function::SerializedFMUstateSize, [X, X, X, X, X]),
        (Function::SerializeFMUstate, [X, X, X, X, X]),
        (Function::DeSerializeFMUstate, [X, X, X, X, X]),
        (Function::GetDirectionalDerivative, [O, X, X, X, X]),
        (Function::SetRealInputDerivatives, [X, X, X, O, O]),
        (Function::GetRealOutputDerivatives, [O, O, X, X, X]),
        (Function::DoStep, [O, O, X, O, O]),
        (Function::CancelStep, [O, O, O, O, O]),
        (Function::GetStatus, [O, O, X, X, O]),
        (Function::GetRealStatus, [O, O, X, X, O]),
        (Function::GetIntegerStatus, [O, O, X, X, O]),
        (Function::GetBooleanStatus, [O, O, X, X, O]),
        (Function::GetStringStatus, [O, O, X, X, O]),
        // Model Exchange functions: never in a Co-Simulation instance.
        (Function::EnterEventMode, [O, O, O, O, O]),
        (Function::NewDiscreteStates, [O, O, O, O, O]),
        (Function::EnterContinuousTimeMode, [O, O, O, O, O]),
        (Function::CompletedIntegratorStep, [O, O, O, O, O]),
        (Function::SetTime, [O, O, O, O, O]),
        (Function::SetContinuousStates, [O, O, O, O, O]),
        (Function::GetDerivatives, [O, O, O, O, O]),
        (Function::GetEventIndicators, [O, O, O, O, O]),
        (Function::GetContinuousStates, [O, O, O, O, O]),
        (Function::GetNominalsOfContinuousStates, [O, O, O, O, O]),
    ]
};

/// Every function in every reachable state, against the standard's table: an illegal call
/// returns fmi2Error and logs "Illegal call sequence"; a legal one does not, and returns the
/// status its benign arguments call for ([`legal_call_status`]).
pub fn calling_sequence(fmu: &Fmu) {
    let states = [State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated, State::Error];
    assert_eq!(STANDARD_TABLE.len(), Function::ALL.len() - 1, "every function but fmi2FreeInstance is listed");
    for (f, allowed) in STANDARD_TABLE {
        for (state, legal) in states.into_iter().zip(allowed) {
            let i = instance_in(fmu, state);
            let status = call(&i, f);
            let illegal = i.logged("Illegal call sequence");
            if legal {
                assert!(!illegal, "{} in {state:?} is legal but was refused: {:?}", f.c_name(), i.log_entries());
                legal_call_status(&i, f, status, &format!("{state:?}"));
            } else {
                assert_eq!(status, ERROR, "{} in {state:?}", f.c_name());
                assert!(
                    illegal,
                    "{} in {state:?}: no 'Illegal call sequence' message: {:?}",
                    f.c_name(),
                    i.log_entries()
                );
            }
        }
    }
}

/// The status of a legal call with [`call`]'s benign arguments: fmi2OK, except where those
/// arguments are not valid for the function (an FMU state this instance did not make, an
/// empty serialized state: fmi2Error with the reason), where the FMU lacks the capability
/// (fmi2Error, "not supported"), and for the asynchronous step's status (fmi2DoStepStatus,
/// fmi2PendingStatus: fmi2Discard, as the standard says when no step is pending).
fn legal_call_status(i: &Instance<'_>, f: Function, status: fmi2Status, state: &str) {
    let name = f.c_name();
    let reason = |text: &str| {
        assert_eq!(status, ERROR, "{name} in {state}: {:?}", i.log_entries());
        assert!(i.logged(text), "{name} in {state}: no '{text}' logged: {:?}", i.log_entries());
    };
    match f {
        Function::SetFMUstate | Function::SerializedFMUstateSize | Function::SerializeFMUstate => {
            reason("was not created by this instance")
        }
        Function::DeSerializeFMUstate => reason("shorter than the smallest valid state"),
        Function::GetDirectionalDerivative | Function::SetRealInputDerivatives | Function::GetRealOutputDerivatives
            if status != OK =>
        {
            reason("not supported")
        }
        Function::GetStatus | Function::GetIntegerStatus | Function::GetStringStatus if status != OK => {
            assert_eq!(status, DISCARD, "{name} in {state}: {:?}", i.log_entries())
        }
        _ => assert_eq!(status, OK, "{name} in {state} with valid arguments: {:?}", i.log_entries()),
    }
}

/// Wrong GUID, a Model Exchange request to a Co-Simulation-only model (accepted by a model
/// with Model Exchange), an unknown fmuType or an empty name: NULL and a logged reason.
pub fn wrong_instantiation(fmu: &Fmu) {
    let (i, log) = fmu.try_instantiate("x", "{00000000-0000-0000-0000-000000000000}", fmi2CoSimulation);
    assert!(i.is_none(), "wrong GUID accepted");
    assert!(log.iter().any(|e| e.status == ERROR && e.message.contains("fmuGUID")), "{log:?}");
    let (i, log) = fmu.try_instantiate("x", &fmu.description.guid, fmi2ModelExchange);
    if fmu.description.model_exchange.is_some() {
        assert!(i.is_some(), "fmi2ModelExchange refused by a model with <ModelExchange>: {log:?}");
    } else {
        assert!(i.is_none(), "fmi2ModelExchange accepted by a Co-Simulation-only model");
        assert!(
            log.iter().any(|e| e.message.contains("fmuType") && e.message.contains("Co-Simulation only")),
            "{log:?}"
        );
    }
    let (i, log) = fmu.try_instantiate("x", &fmu.description.guid, 7);
    assert!(i.is_none(), "fmuType 7 accepted");
    assert!(log.iter().any(|e| e.message.contains("fmuType")), "{log:?}");
    let (i, log) = fmu.try_instantiate("", &fmu.description.guid, fmi2CoSimulation);
    assert!(i.is_none(), "empty instance name accepted");
    assert!(log.iter().any(|e| e.message.contains("instanceName")), "{log:?}");
}

/// Unknown value references and references of another type: fmi2Error, nothing written.
pub fn unknown_value_references(fmu: &Fmu) {
    let n = fmu.description.variables.len() as u32;
    let i = instance_in(fmu, State::StepComplete);
    let mut value = [12.5];
    // SAFETY: arrays of one element.
    let status = unsafe { (fmu.api.get_real)(i.c, &n, 1, value.as_mut_ptr()) };
    assert_eq!(status, ERROR);
    assert_eq!(value[0], 12.5, "output written on failure");
    assert!(i.logged("unknown value reference"), "{:?}", i.log_entries());
    let i = instance_in(fmu, State::StepComplete);
    assert_eq!(i.set_real(&[u32::MAX], &[1.0]), ERROR);
    if let Some(&int_vr) = fmu.value_references(BaseType::Int32, None).first() {
        let i = instance_in(fmu, State::StepComplete);
        assert_eq!(i.get_real(&[int_vr]), Err(ERROR));
        assert!(i.logged("not Real"), "{:?}", i.log_entries());
    }
    let i = instance_in(fmu, State::StepComplete);
    let mut s: fmi2String = std::ptr::null();
    // SAFETY: arrays of one element.
    assert_eq!(unsafe { (fmu.api.get_string)(i.c, &0, 1, &mut s) }, ERROR);
}

/// Outputs cannot be set; fixed parameters only before initialization ends; inputs must be finite.
pub fn bad_set_values(fmu: &Fmu) {
    let outputs = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    let i = instance_in(fmu, State::StepComplete);
    assert_eq!(i.set_real(&outputs[..1], &[0.0]), ERROR);
    assert!(i.logged("cannot be set"), "{:?}", i.log_entries());
    let fixed = fmu.description.variables.iter().find(|v| {
        v.causality == Causality::Parameter && v.variability == Variability::Fixed && v.base_type == BaseType::Float64
    });
    if let Some(p) = fixed {
        let i = instance_in(fmu, State::StepComplete);
        let Some(StartValue::Float64(start)) = p.start else { panic!("parameter without start") };
        assert_eq!(i.set_real(&[p.value_reference], &[start]), ERROR, "fixed parameter set during simulation");
        assert!(i.logged("before fmi2ExitInitializationMode"), "{:?}", i.log_entries());
    }
    if let Some(&input) = fmu.value_references(BaseType::Float64, Some(Causality::Input)).first() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let i = instance_in(fmu, State::StepComplete);
            assert_eq!(i.set_real(&[input], &[bad]), ERROR, "non-finite input {bad} accepted");
            assert!(i.logged("must be finite"), "{:?}", i.log_entries());
        }
    }
}

/// currentCommunicationPoint must match; steps may vary; stopTime is enforced.
pub fn communication_points(fmu: &Fmu) {
    let h = fmu.step_size();
    let i = instance_in(fmu, State::StepComplete);
    assert_eq!(i.do_step(0.0, h), OK);
    assert_eq!(i.do_step(0.5 * h, h), ERROR);
    assert!(i.logged("expected currentCommunicationPoint"), "{:?}", i.log_entries());
    for bad_h in [0.0, -h, f64::NAN] {
        let i = instance_in(fmu, State::StepComplete);
        assert_eq!(i.do_step(0.0, bad_h), ERROR, "communicationStepSize {bad_h} accepted");
    }
    let i = instance_in(fmu, State::StepComplete);
    let mut t = 0.0;
    for step in [0.5 * h, 2.0 * h, 0.25 * h, 3.0 * h, h] {
        assert_eq!(i.do_step(t, step), OK, "variable step {step} at t = {t}: {:?}", i.log_entries());
        t += step;
    }
    let i = fmu.instantiate("stop-time");
    assert_eq!(i.setup(0.0, Some(2.0 * h)), OK);
    assert_eq!(i.enter_initialization(), OK);
    assert_eq!(i.exit_initialization(), OK);
    assert_eq!(i.do_step(0.0, h), OK);
    assert_eq!(i.do_step(h, h), OK);
    assert_eq!(i.do_step(2.0 * h, h), ERROR);
    assert!(i.logged("stopTime"), "{:?}", i.log_entries());
    let mut last = 0.0;
    let i = instance_in(fmu, State::StepComplete);
    assert_eq!(i.do_step(0.0, h), OK);
    // SAFETY: a writable f64.
    assert_eq!(unsafe { (fmu.api.get_real_status)(i.c, fmi2LastSuccessfulTime, &mut last) }, OK);
    assert_eq!(last, h);
    let mut status = 0;
    // SAFETY: a writable int.
    assert_eq!(unsafe { (fmu.api.get_status)(i.c, fmi2DoStepStatus, &mut status) }, DISCARD);
}

/// fmi2SetDebugLogging accepts the declared categories and rejects others.
pub fn debug_logging(fmu: &Fmu) {
    let i = instance_in(fmu, State::StepComplete);
    let categories = [c"logCalls".as_ptr()];
    // SAFETY: one valid C string.
    assert_eq!(unsafe { (fmu.api.set_debug_logging)(i.c, 1, 1, categories.as_ptr()) }, OK);
    assert_eq!(i.do_step(0.0, fmu.step_size()), OK);
    assert!(i.log_entries().iter().any(|e| e.category == "logCalls" && e.message.contains("fmi2DoStep")));
    for (name, _) in fmu.description.log_categories {
        let name = std::ffi::CString::new(*name).unwrap();
        // SAFETY: one valid C string.
        assert_eq!(unsafe { (fmu.api.set_debug_logging)(i.c, 0, 1, &name.as_ptr()) }, OK);
    }
    // SAFETY: one valid C string.
    assert_eq!(unsafe { (fmu.api.set_debug_logging)(i.c, 1, 1, &c"noSuchCategory".as_ptr()) }, ERROR);
    assert!(i.logged("unknown log category"), "{:?}", i.log_entries());
}

/// get/set FMU state: rolling back reproduces the run bit for bit; `*state` is reused; a
/// freed or foreign state pointer is rejected.
pub fn state_rollback(fmu: &Fmu) {
    let h = fmu.step_size();
    let i = instance_in(fmu, State::StepComplete);
    i.run(0.0, h, STEPS / 4);
    let t = step_times(h, STEPS / 4);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(i.get_state(&mut state), OK);
    let first = i.run(t, h, STEPS);
    assert_eq!(i.set_state(state), OK);
    let second = i.run(t, h, STEPS);
    assert_eq!(bits(&first), bits(&second), "rollback with fmi2SetFMUstate does not reproduce the run");
    let kept = state;
    assert_eq!(i.get_state(&mut state), OK);
    assert_eq!(state, kept, "fmi2GetFMUstate must reuse a non-NULL *FMUstate");
    assert_eq!(i.free_state(&mut state), OK);
    assert!(state.is_null(), "fmi2FreeFMUstate must set *FMUstate to NULL");
    assert_eq!(i.set_state(kept), ERROR, "a freed state was accepted");
    let other = fmu.instantiate("other");
    let mut foreign: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(other.get_state(&mut foreign), OK);
    let i = instance_in(fmu, State::StepComplete);
    assert_eq!(i.set_state(foreign), ERROR, "a state of another instance was accepted");
}

/// A serialized state restored in a fresh instance continues bit-identically.
pub fn serialized_state(fmu: &Fmu) {
    let h = fmu.step_size();
    let a = instance_in(fmu, State::StepComplete);
    a.run(0.0, h, STEPS / 4);
    let t = step_times(h, STEPS / 4);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(a.get_state(&mut state), OK);
    let bytes = a.serialize(state).expect("serialize");
    let expected = a.run(t, h, STEPS);
    let b = fmu.instantiate("restored"); // still Instantiated: the state carries StepComplete
    let restored = b.deserialize(&bytes).expect("deserialize");
    assert_eq!(b.set_state(restored), OK, "{:?}", b.log_entries());
    let continued = b.run(t, h, STEPS);
    assert_eq!(bits(&expected), bits(&continued), "restored state does not continue bit-identically");
    assert_eq!(b.serialize(restored).expect("re-serialize"), bytes, "serialization is not canonical");
}

/// Truncated, bit-flipped and foreign blobs are rejected with fmi2Error.
pub fn corrupted_states(fmu: &Fmu) {
    let i = instance_in(fmu, State::StepComplete);
    i.run(0.0, fmu.step_size(), 10);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(i.get_state(&mut state), OK);
    let bytes = i.serialize(state).unwrap();
    let checker = fmu.instantiate("checker");
    let stride = if bytes.len() * 8 <= 200_000 { 1 } else { 8 };
    for bit in (0..bytes.len() * 8).step_by(stride) {
        let mut flipped = bytes.clone();
        flipped[bit / 8] ^= 1 << (bit % 8);
        assert_eq!(checker.deserialize(&flipped), Err(ERROR), "bit {bit} flip accepted");
    }
    for len in (0..bytes.len()).step_by((bytes.len() / 97).max(1)).chain([bytes.len() - 1]) {
        assert_eq!(checker.deserialize(&bytes[..len]), Err(ERROR), "truncation to {len} bytes accepted");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert_eq!(checker.deserialize(&longer), Err(ERROR), "trailing byte accepted");
    assert!(checker.logged("rejected"), "{:?}", checker.log_entries().last());
    assert!(checker.deserialize(&bytes).is_ok(), "the intact state must still be accepted");
}

/// Two instances on two threads give exactly the results of sequential runs.
pub fn threads(fmu: &Fmu) {
    let h = fmu.step_size();
    let run = || {
        let i = instance_in(fmu, State::StepComplete);
        bits(&i.run(0.0, h, STEPS * 2))
    };
    let sequential = (run(), run());
    let parallel = std::thread::scope(|s| {
        let a = s.spawn(run);
        let b = s.spawn(run);
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(sequential.0, parallel.0);
    assert_eq!(sequential.1, parallel.1);
}

/// Payload edits with a recomputed checksum (so they get past the CRC and reach decoding and
/// validation): each byte of the payload in turn is changed. A crafted state is either
/// rejected or, if it is a state the FMU accepts, stepping from it returns an error or
/// succeeds: never a panic inside the model, never a hang (the test would not finish).
pub fn tampered_states(fmu: &Fmu) {
    let h = fmu.step_size();
    let i = instance_in(fmu, State::StepComplete);
    i.run(0.0, h, 10);
    let t = step_times(h, 10);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(i.get_state(&mut state), OK);
    let bytes = i.serialize(state).unwrap();
    let payload_start = 16 + fmu.description.guid.len() + 8;
    let checker = fmu.instantiate("tampered");
    let (mut accepted, mut rejected) = (0, 0);
    for at in payload_start..bytes.len() - 4 {
        let mut edited = bytes.clone();
        edited[at] ^= 0x55;
        let body = edited.len() - 4;
        let crc = crate::crc32(&edited[..body]);
        edited[body..].copy_from_slice(&crc.to_le_bytes());
        match checker.deserialize(&edited) {
            Err(_) => rejected += 1,
            Ok(restored) => {
                accepted += 1;
                if checker.set_state(restored) == OK {
                    let mut tk = t;
                    for _ in 0..3 {
                        if checker.do_step(tk, h) != OK {
                            break;
                        }
                        tk += h;
                    }
                }
                let mut restored = restored;
                checker.free_state(&mut restored);
            }
        }
        assert!(!checker.logged("panic in model code"), "byte {at}: {:?}", checker.log_entries().last());
        checker.clear_log();
    }
    assert!(rejected > 0, "no edited payload was rejected ({accepted} accepted)");
}

/// fmi2DoStep with a huge (1e300) or infinite communicationStepSize, or NaN, runs no unbounded
/// loop: refused (fmi2Error or fmi2Discard) with a short message that prints the step in a
/// short form and, for a finite step, names the count it would exceed ("more than 1e6 sample
/// periods", "more than 1e8 sub-steps"), or done (fmi2OK: the Sensors' work does not grow with
/// the step). Non-finite steps are always refused. No wall-clock limit: this runs under Wine
/// and qemu as well.
pub fn huge_and_non_finite_steps(fmu: &Fmu) {
    for h in [1e300, f64::INFINITY, f64::NAN] {
        let i = instance_in(fmu, State::StepComplete);
        let status = i.do_step(0.0, h);
        if h.is_finite() {
            assert!([OK, DISCARD, ERROR].contains(&status), "fmi2DoStep(0, {h:e}) returned {status}");
            assert!(status == OK || i.logged("more than"), "no count bound named: {:?}", i.log_entries());
        } else {
            assert_eq!(status, ERROR, "fmi2DoStep(0, {h}) accepted");
        }
        assert!(status == OK || !i.log_entries().is_empty(), "fmi2DoStep(0, {h:e}) refused without a message");
        for entry in i.log_entries() {
            let digits = entry.message.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0);
            assert!(digits < 30 && entry.message.len() < 400, "a message too long for a user: {}", entry.message);
        }
    }
}
