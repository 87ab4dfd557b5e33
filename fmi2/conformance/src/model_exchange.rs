//! Model Exchange through the C ABI: the importer's side of the FMI 2.0 ME calling sequence
//! (section 3.2.3) for an FMU with `<ModelExchange>`, the cost of `fmi2GetDerivatives`, and
//! the checks that `model_exchange_tests!` runs.

use std::time::Instant;

use fmi2::types::*;

use fmi2::Function;

use crate::{Fmu, Instance, OK, alloc_counter};

impl Fmu {
    /// Number of continuous states (0 without `<ModelExchange>`).
    pub fn number_of_states(&self) -> usize {
        self.description.model_exchange.as_ref().map_or(0, |me| me.states.len())
    }

    /// A Model Exchange instance (panics when fmi2Instantiate refuses).
    pub fn instantiate_model_exchange(&self, name: &str) -> Instance<'_> {
        let (instance, log) = self.try_instantiate(name, &self.description.guid, fmi2ModelExchange);
        instance.unwrap_or_else(|| panic!("fmi2Instantiate(fmi2ModelExchange) failed: {log:?}"))
    }
}

impl Instance<'_> {
    /// setupExperiment(0), Initialization Mode, exit: the instance is in Event Mode.
    pub fn initialize_model_exchange(&self) {
        assert_eq!(self.setup(0.0, None), OK);
        assert_eq!(self.enter_initialization(), OK);
        assert_eq!(self.exit_initialization(), OK, "{:?}", self.log_entries());
    }

    /// Event iteration until no new discrete states are needed; returns the last event info.
    pub fn event_iteration(&self) -> fmi2EventInfo {
        loop {
            let info = self.new_discrete_states().expect("fmi2NewDiscreteStates");
            if info.newDiscreteStatesNeeded == fmi2False {
                return info;
            }
        }
    }

    pub fn enter_event_mode(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.enter_event_mode)(self.c) }
    }

    pub fn new_discrete_states(&self) -> Result<fmi2EventInfo, fmi2Status> {
        let mut info = fmi2EventInfo::default();
        // SAFETY: live instance, writable struct.
        let s = unsafe { (self.fmu.api.new_discrete_states)(self.c, &mut info) };
        if s == OK { Ok(info) } else { Err(s) }
    }

    pub fn enter_continuous_time_mode(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.enter_continuous_time_mode)(self.c) }
    }

    /// `(enterEventMode, terminateSimulation)`.
    pub fn completed_integrator_step(&self) -> Result<(bool, bool), fmi2Status> {
        let (mut enter, mut terminate) = (fmi2False, fmi2False);
        // SAFETY: live instance, writable locals.
        let s = unsafe { (self.fmu.api.completed_integrator_step)(self.c, fmi2True, &mut enter, &mut terminate) };
        if s == OK { Ok((enter != fmi2False, terminate != fmi2False)) } else { Err(s) }
    }

    pub fn set_time(&self, t: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.set_time)(self.c, t) }
    }

    pub fn set_continuous_states(&self, x: &[f64]) -> fmi2Status {
        // SAFETY: an array of x.len() elements.
        unsafe { (self.fmu.api.set_continuous_states)(self.c, x.as_ptr(), x.len()) }
    }

    fn state_vector(
        &self,
        f: unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status,
    ) -> Result<Vec<f64>, fmi2Status> {
        let mut v = vec![0.0; self.fmu.number_of_states()];
        // SAFETY: an array of v.len() elements.
        let s = unsafe { f(self.c, v.as_mut_ptr(), v.len()) };
        if s == OK { Ok(v) } else { Err(s) }
    }

    pub fn continuous_states(&self) -> Result<Vec<f64>, fmi2Status> {
        self.state_vector(self.fmu.api.get_continuous_states)
    }

    pub fn derivatives(&self) -> Result<Vec<f64>, fmi2Status> {
        self.state_vector(self.fmu.api.get_derivatives)
    }

    pub fn nominals(&self) -> Result<Vec<f64>, fmi2Status> {
        self.state_vector(self.fmu.api.get_nominals_of_continuous_states)
    }

    /// Explicit Euler over `[t0, t0 + n h]` in Continuous-Time Mode, as the simplest importer
    /// does (handles no events: the caller keeps clear of them); returns the states at the end,
    /// which the instance then holds.
    pub fn euler(&self, t0: f64, h: f64, n: usize) -> Vec<f64> {
        let mut x = self.continuous_states().expect("fmi2GetContinuousStates");
        for k in 0..n {
            let t = t0 + k as f64 * h;
            assert_eq!(self.set_time(t), OK);
            assert_eq!(self.set_continuous_states(&x), OK, "{:?}", self.log_entries());
            let dx = self.derivatives().expect("fmi2GetDerivatives");
            for (xi, di) in x.iter_mut().zip(&dx) {
                *xi += h * di;
            }
            assert_eq!(self.completed_integrator_step(), Ok((false, false)));
        }
        // The instance holds the returned states at the end time.
        assert_eq!(self.set_time(t0 + n as f64 * h), OK);
        assert_eq!(self.set_continuous_states(&x), OK);
        x
    }
}

/// An ME instance in Continuous-Time Mode at t = 0.
pub fn continuous_time_instance(fmu: &Fmu) -> Instance<'_> {
    continuous_time_instance_with(fmu, &[])
}

/// An ME instance in Continuous-Time Mode at t = 0, with the Real parameters `(name, value)`
/// set in Initialization Mode.
pub fn continuous_time_instance_with<'a>(fmu: &'a Fmu, parameters: &[(&str, f64)]) -> Instance<'a> {
    let i = fmu.instantiate_model_exchange("model-exchange");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    for &(name, value) in parameters {
        assert_eq!(i.set_real(&[fmu.vr(name)], &[value]), OK, "{name}: {:?}", i.log_entries());
    }
    assert_eq!(i.exit_initialization(), OK, "{:?}", i.log_entries());
    i.event_iteration();
    assert_eq!(i.enter_continuous_time_mode(), OK);
    i
}

/// Heap allocations of `n` solver evaluations (fmi2SetTime, fmi2SetContinuousStates,
/// fmi2GetDerivatives) through the raw C functions with fixed buffers.
pub fn allocations_in_derivatives(instance: &Instance<'_>, n: usize, h: f64) -> u64 {
    let probe = alloc_counter::count_allocations(|| drop(std::hint::black_box(Box::new(1u8))));
    assert_eq!(probe, 1, "alloc_counter::CountingAllocator is not the global allocator of this test binary");
    let api = &instance.fmu.api;
    let mut x = instance.continuous_states().expect("states");
    let mut dx = vec![0.0; x.len()];
    alloc_counter::count_allocations(|| {
        for k in 0..n {
            // SAFETY: arrays of the stated lengths, live instance.
            unsafe {
                assert_eq!((api.set_time)(instance.c, k as f64 * h), OK);
                assert_eq!((api.set_continuous_states)(instance.c, x.as_ptr(), x.len()), OK);
                assert_eq!((api.get_derivatives)(instance.c, dx.as_mut_ptr(), dx.len()), OK);
            }
            for (xi, di) in x.iter_mut().zip(&dx) {
                *xi += h * di;
            }
        }
    })
}

/// Median cost [ns] of one `fmi2GetDerivatives` after a new time and new states (what a
/// solver's right-hand side costs), and of `fmi2GetDerivatives` alone at unchanged inputs.
#[derive(Debug, Clone, Copy)]
pub struct DerivativeCost {
    pub set_time_states_derivatives: f64,
    pub derivatives_only: f64,
}

/// Measures [`DerivativeCost`] on `instance` (in Continuous-Time Mode) in batches of 1000
/// calls along an Euler path of step `h`.
pub fn measure_derivatives(instance: &Instance<'_>, h: f64) -> DerivativeCost {
    let api = &instance.fmu.api;
    let mut x = instance.continuous_states().expect("states");
    let mut dx = vec![0.0; x.len()];
    let (mut full, mut only) = (Vec::new(), Vec::new());
    let mut t = 0.0;
    for _ in 0..100 {
        let start = Instant::now();
        for _ in 0..1000 {
            // SAFETY: arrays of the stated lengths, live instance.
            unsafe {
                (api.set_time)(instance.c, t);
                (api.set_continuous_states)(instance.c, x.as_ptr(), x.len());
                (api.get_derivatives)(instance.c, dx.as_mut_ptr(), dx.len());
            }
            for (xi, di) in x.iter_mut().zip(&dx) {
                *xi += h * di;
            }
            t += h;
        }
        full.push(start.elapsed().as_nanos() as f64 / 1000.0);
        let start = Instant::now();
        for _ in 0..1000 {
            // SAFETY: as above.
            unsafe { (api.get_derivatives)(instance.c, dx.as_mut_ptr(), dx.len()) };
            std::hint::black_box(&dx);
        }
        only.push(start.elapsed().as_nanos() as f64 / 1000.0);
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    DerivativeCost { set_time_states_derivatives: median(full), derivatives_only: median(only) }
}

/// The Model Exchange states a check can reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeState {
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
}

const ME_STATES: [MeState; 6] = [
    MeState::Instantiated,
    MeState::InitializationMode,
    MeState::EventMode,
    MeState::ContinuousTimeMode,
    MeState::Terminated,
    MeState::Error,
];

/// Drives a fresh Model Exchange instance into `state`.
pub fn me_instance_in(fmu: &Fmu, state: MeState) -> Instance<'_> {
    let i = fmu.instantiate_model_exchange("me-sequence");
    match state {
        MeState::Instantiated => {}
        MeState::InitializationMode => {
            assert_eq!(i.setup(0.0, None), OK);
            assert_eq!(i.enter_initialization(), OK);
        }
        MeState::EventMode => i.initialize_model_exchange(),
        MeState::ContinuousTimeMode => {
            i.initialize_model_exchange();
            i.event_iteration();
            assert_eq!(i.enter_continuous_time_mode(), OK);
        }
        MeState::Terminated => {
            i.initialize_model_exchange();
            assert_eq!(i.terminate(), OK);
        }
        MeState::Error => {
            i.initialize_model_exchange();
            assert_eq!(i.set_time(f64::NAN), crate::ERROR);
        }
    }
    i.clear_log();
    i
}

/// The Model Exchange calling-sequence table of the FMI 2.0.4 standard (section 3.2.3),
/// written out here independently of the layer's table. Columns: Instantiated,
/// InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error.
const ME_TABLE: [(Function, [bool; 6]); 40] = {
    const X: bool = true;
    const O: bool = false;
    [
        (Function::SetDebugLogging, [X, X, X, X, X, X]),
        (Function::SetupExperiment, [X, O, O, O, O, O]),
        (Function::EnterInitializationMode, [X, O, O, O, O, O]),
        (Function::ExitInitializationMode, [O, X, O, O, O, O]),
        (Function::Terminate, [O, O, X, X, O, O]),
        (Function::Reset, [X, X, X, X, X, X]),
        (Function::GetReal, [O, X, X, X, X, X]),
        (Function::GetInteger, [O, X, X, X, X, X]),
        (Function::GetBoolean, [O, X, X, X, X, X]),
        (Function::GetString, [O, X, X, X, X, X]),
        (Function::SetReal, [X, X, X, X, O, O]),
        (Function::SetInteger, [X, X, X, O, O, O]),
        (Function::SetBoolean, [X, X, X, O, O, O]),
        (Function::SetString, [X, X, X, O, O, O]),
        (Function::GetFMUstate, [X, X, X, X, X, X]),
        (Function::SetFMUstate, [X, X, X, X, X, X]),
        (Function::FreeFMUstate, [X, X, X, X, X, X]),
        (Function::SerializedFMUstateSize, [X, X, X, X, X, X]),
        (Function::SerializeFMUstate, [X, X, X, X, X, X]),
        (Function::DeSerializeFMUstate, [X, X, X, X, X, X]),
        (Function::GetDirectionalDerivative, [O, X, X, X, X, X]),
        // Co-Simulation functions: never in a Model Exchange instance.
        (Function::SetRealInputDerivatives, [O, O, O, O, O, O]),
        (Function::GetRealOutputDerivatives, [O, O, O, O, O, O]),
        (Function::DoStep, [O, O, O, O, O, O]),
        (Function::CancelStep, [O, O, O, O, O, O]),
        (Function::GetStatus, [O, O, O, O, O, O]),
        (Function::GetRealStatus, [O, O, O, O, O, O]),
        (Function::GetIntegerStatus, [O, O, O, O, O, O]),
        (Function::GetBooleanStatus, [O, O, O, O, O, O]),
        (Function::GetStringStatus, [O, O, O, O, O, O]),
        (Function::EnterEventMode, [O, O, X, X, O, O]),
        (Function::NewDiscreteStates, [O, O, X, O, O, O]),
        (Function::EnterContinuousTimeMode, [O, O, X, O, O, O]),
        (Function::CompletedIntegratorStep, [O, O, O, X, O, O]),
        (Function::SetTime, [O, O, X, X, O, O]),
        (Function::SetContinuousStates, [O, O, O, X, O, O]),
        (Function::GetDerivatives, [O, O, X, X, X, X]),
        (Function::GetEventIndicators, [O, X, X, X, X, X]),
        (Function::GetContinuousStates, [O, X, X, X, X, X]),
        (Function::GetNominalsOfContinuousStates, [X, O, X, X, X, X]),
    ]
};

/// Every function in every reachable Model Exchange state, against the standard's table:
/// an illegal call returns fmi2Error and logs "Illegal call sequence"; a legal one does not.
pub fn me_calling_sequence(fmu: &Fmu) {
    assert_eq!(ME_TABLE.len(), Function::ALL.len() - 1, "every function but fmi2FreeInstance is listed");
    for (f, allowed) in ME_TABLE {
        for (state, legal) in ME_STATES.into_iter().zip(allowed) {
            let i = me_instance_in(fmu, state);
            let status = crate::call(&i, f);
            let illegal = i.logged("Illegal call sequence");
            if legal {
                assert!(!illegal, "{} in ME {state:?} is legal but was refused: {:?}", f.c_name(), i.log_entries());
            } else {
                assert_eq!(status, crate::ERROR, "{} in ME {state:?}", f.c_name());
                assert!(illegal, "{} in ME {state:?}: no 'Illegal call sequence': {:?}", f.c_name(), i.log_entries());
            }
        }
    }
}

/// The whole ME sequence: initial states in Initialization Mode equal those after it,
/// nominals positive, an Euler integration, FMU state and serialized state in
/// Continuous-Time Mode continue bit for bit, terminate.
pub fn me_lifecycle(fmu: &Fmu) {
    let nx = fmu.number_of_states();
    assert!(nx > 0, "a model with <ModelExchange> has continuous states");
    let i = fmu.instantiate_model_exchange("me-lifecycle");
    let nominals = i.nominals().expect("nominals in Instantiated");
    assert!(nominals.iter().all(|n| n.is_finite() && *n > 0.0), "{nominals:?}");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_initialization(), OK);
    let initial = i.continuous_states().expect("states in Initialization Mode");
    assert_eq!(i.exit_initialization(), OK);
    assert_eq!(i.continuous_states().expect("states in Event Mode"), initial);
    let info = i.event_iteration();
    assert_eq!(info.terminateSimulation, fmi2False);
    let h = 1e-4;
    // Stay clear of a first time event.
    let n = if info.nextEventTimeDefined != fmi2False { ((info.nextEventTime / h) as usize).min(500) } else { 500 };
    assert_eq!(i.enter_continuous_time_mode(), OK);
    let half = i.euler(0.0, h, n / 2);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(i.get_state(&mut state), OK);
    let bytes = i.serialize(state).expect("serialize in Continuous-Time Mode");
    let t_half = (n / 2) as f64 * h;
    let end = i.euler(t_half, h, n - n / 2);
    assert!(end.iter().all(|v| v.is_finite()));
    assert_ne!(end, half, "the states move");
    assert_eq!(i.set_state(state), OK);
    assert_eq!(i.continuous_states().unwrap(), half, "fmi2SetFMUstate restores the states");
    let again = i.euler(t_half, h, n - n / 2);
    assert_eq!(
        crate::bits(&[again]),
        crate::bits(std::slice::from_ref(&end)),
        "continues bit for bit after fmi2SetFMUstate"
    );
    assert_eq!(i.free_state(&mut state), OK);
    let mut restored = i.deserialize(&bytes).expect("deserialize in Continuous-Time Mode");
    assert_eq!(i.set_state(restored), OK);
    assert_eq!(i.continuous_states().unwrap(), half, "the deserialized state holds the states");
    let third = i.euler(t_half, h, n - n / 2);
    assert_eq!(crate::bits(&[third]), crate::bits(&[end]), "continues bit for bit after deserialization");
    assert_eq!(i.free_state(&mut restored), OK);
    // Outputs are readable and finite at the current time and states.
    let outputs = fmu.value_references(fmi_core::BaseType::Float64, Some(fmi_core::Causality::Output));
    assert!(i.get_real(&outputs).expect("outputs").iter().all(|v| v.is_finite()));
    assert_eq!(i.enter_event_mode(), OK);
    assert_eq!(i.terminate(), OK);
    assert!(i.derivatives().is_ok(), "fmi2GetDerivatives in Terminated");
}

/// Misuse that an importer must not commit: NULL arrays and wrong lengths, non-finite time
/// and states, NULL instance, NULL event info, a state of the other interface. Each returns
/// fmi2Error (the instance goes to Error), none panics.
pub fn me_misuse(fmu: &Fmu) {
    let nx = fmu.number_of_states();
    let api = &fmu.api;
    let fresh = || continuous_time_instance(fmu);
    let refused = |i: &Instance<'_>, s: fmi2Status, what: &str| {
        assert_eq!(s, crate::ERROR, "{what} accepted");
        assert!(!i.logged("panic"), "{what}: {:?}", i.log_entries());
        assert!(!i.log_entries().is_empty(), "{what}: no message");
    };
    let null: *mut f64 = std::ptr::null_mut();
    // SAFETY: every call passes NULL arrays with non-zero lengths or wrong lengths of live
    // buffers no longer than the buffer: the layer must refuse them without reading.
    unsafe {
        let i = fresh();
        refused(&i, (api.get_derivatives)(i.c, null, nx), "fmi2GetDerivatives(NULL, nx)");
        let i = fresh();
        refused(&i, (api.set_continuous_states)(i.c, null, nx), "fmi2SetContinuousStates(NULL, nx)");
        let i = fresh();
        refused(&i, (api.get_continuous_states)(i.c, null, nx), "fmi2GetContinuousStates(NULL, nx)");
        let i = fresh();
        refused(&i, (api.get_nominals_of_continuous_states)(i.c, null, nx), "fmi2GetNominals(NULL, nx)");
        let mut buffer = vec![0.0; nx + 1];
        for n in [0, nx - 1, nx + 1] {
            let i = fresh();
            refused(&i, (api.get_derivatives)(i.c, buffer.as_mut_ptr(), n), &format!("fmi2GetDerivatives(nx = {n})"));
            let i = fresh();
            refused(
                &i,
                (api.set_continuous_states)(i.c, buffer.as_ptr(), n),
                &format!("fmi2SetContinuousStates(nx = {n})"),
            );
        }
        let i = fresh();
        refused(&i, (api.get_event_indicators)(i.c, buffer.as_mut_ptr(), 1), "fmi2GetEventIndicators(ni = 1)");
        for bad in [f64::NAN, f64::INFINITY] {
            let i = fresh();
            let mut x = i.continuous_states().unwrap();
            x[0] = bad;
            refused(&i, i.set_continuous_states(&x), &format!("a state {bad}"));
            let i = fresh();
            refused(&i, i.set_time(bad), &format!("fmi2SetTime({bad})"));
        }
        let i = fresh();
        let zeros = vec![0.0; nx];
        let s = i.set_continuous_states(&zeros);
        if s != OK {
            refused(&i, s, "all-zero states");
        }
        let i = me_instance_in(fmu, MeState::EventMode);
        refused(&i, (api.new_discrete_states)(i.c, std::ptr::null_mut()), "fmi2NewDiscreteStates(NULL)");
        let i = fresh();
        refused(
            &i,
            (api.completed_integrator_step)(i.c, fmi2True, std::ptr::null_mut(), std::ptr::null_mut()),
            "fmi2CompletedIntegratorStep(NULL, NULL)",
        );
        // NULL instance: fmi2Error, nothing else to see.
        let c = std::ptr::null_mut();
        assert_eq!((api.enter_event_mode)(c), crate::ERROR);
        assert_eq!((api.new_discrete_states)(c, &mut fmi2EventInfo::default()), crate::ERROR);
        assert_eq!((api.enter_continuous_time_mode)(c), crate::ERROR);
        assert_eq!((api.set_time)(c, 0.0), crate::ERROR);
        assert_eq!((api.set_continuous_states)(c, buffer.as_ptr(), nx), crate::ERROR);
        assert_eq!((api.get_derivatives)(c, buffer.as_mut_ptr(), nx), crate::ERROR);
        assert_eq!((api.get_continuous_states)(c, buffer.as_mut_ptr(), nx), crate::ERROR);
        assert_eq!((api.get_nominals_of_continuous_states)(c, buffer.as_mut_ptr(), nx), crate::ERROR);
        assert_eq!((api.get_event_indicators)(c, buffer.as_mut_ptr(), 0), crate::ERROR);
    }
    // An FMU state of one interface is refused by an instance of the other.
    let me = fresh();
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(me.get_state(&mut state), OK);
    let me_bytes = me.serialize(state).unwrap();
    let cs = fmu.instantiate("cs");
    cs.initialize();
    assert!(cs.deserialize(&me_bytes).is_err(), "a Continuous-Time Mode state accepted by a CS instance");
    assert!(cs.logged("other interface"), "{:?}", cs.log_entries());
    let cs = fmu.instantiate("cs");
    cs.initialize();
    let mut cs_state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(cs.get_state(&mut cs_state), OK);
    let cs_bytes = cs.serialize(cs_state).unwrap();
    let me = fresh();
    assert!(me.deserialize(&cs_bytes).is_err(), "a StepComplete state accepted by an ME instance");
    assert!(me.logged("other interface"), "{:?}", me.log_entries());
}

/// The Model Exchange `#[test]`s for an FMU library whose models all offer Model Exchange
/// (`$lib`, e.g. `fmu_plant`).
#[macro_export]
macro_rules! model_exchange_tests {
    ($lib:ident) => {
        fn model_exchange_fmus() -> Vec<$crate::Fmu> {
            $lib::fmi2_descriptions()
                .into_iter()
                .map(|d| $crate::Fmu::new($lib::fmi2_api(), d.expect("model description")))
                .filter(|fmu| fmu.description.model_exchange.is_some())
                .collect()
        }
        #[test]
        fn model_exchange_every_function_in_every_state() {
            let fmus = model_exchange_fmus();
            assert!(!fmus.is_empty(), "no model of this library offers Model Exchange");
            for fmu in fmus {
                $crate::model_exchange::me_calling_sequence(&fmu);
            }
        }
        #[test]
        fn model_exchange_lifecycle_states_and_fmu_state() {
            for fmu in model_exchange_fmus() {
                $crate::model_exchange::me_lifecycle(&fmu);
            }
        }
        #[test]
        fn model_exchange_misuse_never_panics() {
            for fmu in model_exchange_fmus() {
                $crate::model_exchange::me_misuse(&fmu);
            }
        }
    };
}
