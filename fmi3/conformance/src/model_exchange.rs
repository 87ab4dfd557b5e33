//! FMI 3.0 Model Exchange through the C ABI (section 3.3) for an FMU with `<ModelExchange>`:
//! the calling sequence in every reachable ME state, a lifecycle with FMU state and
//! serialization in Continuous-Time Mode, and misuse. Run by `model_exchange_tests!`.

use std::ffi::{CString, c_void};

use fmi3::Function;
use fmi3::types::*;

use crate::checks::{call, is_model_exchange, is_supported};
use crate::{ERROR, Fmu, Instance, LogSink, OK, bits};

impl Fmu {
    /// Number of continuous states (0 without `<ModelExchange>`).
    pub fn number_of_states(&self) -> usize {
        self.description.model_exchange.as_ref().map_or(0, |me| me.states.len())
    }

    /// An fmi3InstantiateModelExchange instance (panics when refused).
    pub fn instantiate_model_exchange(&self, name: &str) -> Instance<'_> {
        let log = Box::new(LogSink::default());
        let name = CString::new(name).unwrap();
        let token = CString::new(self.description.guid.clone()).unwrap();
        // SAFETY: valid C strings and a logger whose environment outlives the instance.
        let c = unsafe {
            (self.api.instantiate_model_exchange)(
                name.as_ptr(),
                token.as_ptr(),
                c"/tmp/fmu resources/".as_ptr(),
                false,
                false,
                &*log as *const LogSink as *mut c_void,
                Some(crate::record),
            )
        };
        assert!(!c.is_null(), "fmi3InstantiateModelExchange refused: {:?}", log.0.lock().unwrap());
        Instance { fmu: self, c, log }
    }
}

/// What fmi3UpdateDiscreteStates reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteStatesUpdate {
    pub need_update: bool,
    pub terminate: bool,
    pub values_changed: bool,
    pub next_event_time: Option<f64>,
}

impl Instance<'_> {
    pub fn update_discrete_states(&self) -> Result<DiscreteStatesUpdate, fmi3Status> {
        let mut f = [false; 5];
        let mut next = 0.0;
        let [a, b, c, d, e] = &mut f;
        // SAFETY: live instance, writable locals.
        let s = unsafe { (self.fmu.api.update_discrete_states)(self.c, a, b, c, d, e, &mut next) };
        if s != OK {
            return Err(s);
        }
        Ok(DiscreteStatesUpdate {
            need_update: f[0],
            terminate: f[1],
            values_changed: f[3],
            next_event_time: f[4].then_some(next),
        })
    }

    /// Initialization Mode at t = 0 and out of it: the instance is in Event Mode.
    pub fn initialize_model_exchange(&self) {
        assert_eq!(self.enter_initialization(0.0, None), OK);
        assert_eq!(self.exit_initialization(), OK, "{:?}", self.log_entries());
    }

    /// Event Mode -> one event iteration -> Continuous-Time Mode.
    pub fn enter_continuous_time_mode(&self) {
        let update = self.update_discrete_states().expect("fmi3UpdateDiscreteStates");
        assert!(!update.need_update && !update.terminate);
        // SAFETY: live instance.
        assert_eq!(unsafe { (self.fmu.api.enter_continuous_time_mode)(self.c) }, OK);
    }

    pub fn set_time(&self, t: f64) -> fmi3Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.set_time)(self.c, t) }
    }

    pub fn set_continuous_states(&self, x: &[f64]) -> fmi3Status {
        // SAFETY: an array of x.len() elements.
        unsafe { (self.fmu.api.set_continuous_states)(self.c, x.as_ptr(), x.len()) }
    }

    pub fn continuous_states(&self) -> Result<Vec<f64>, fmi3Status> {
        let mut x = vec![0.0; self.fmu.number_of_states()];
        // SAFETY: an array of x.len() elements.
        let s = unsafe { (self.fmu.api.get_continuous_states)(self.c, x.as_mut_ptr(), x.len()) };
        if s == OK { Ok(x) } else { Err(s) }
    }

    pub fn derivatives(&self) -> Result<Vec<f64>, fmi3Status> {
        let mut dx = vec![0.0; self.fmu.number_of_states()];
        // SAFETY: an array of dx.len() elements.
        let s = unsafe { (self.fmu.api.get_continuous_state_derivatives)(self.c, dx.as_mut_ptr(), dx.len()) };
        if s == OK { Ok(dx) } else { Err(s) }
    }

    /// Explicit Euler over `[t0, t0 + n h]`; the instance holds the returned end states.
    pub fn euler(&self, t0: f64, h: f64, n: usize) -> Vec<f64> {
        let mut x = self.continuous_states().expect("states");
        let (mut enter, mut terminate) = (false, false);
        for k in 0..n {
            assert_eq!(self.set_time(t0 + k as f64 * h), OK);
            assert_eq!(self.set_continuous_states(&x), OK, "{:?}", self.log_entries());
            let dx = self.derivatives().expect("derivatives");
            x.iter_mut().zip(&dx).for_each(|(xi, di)| *xi += h * di);
            // SAFETY: live instance, writable locals.
            let s = unsafe { (self.fmu.api.completed_integrator_step)(self.c, true, &mut enter, &mut terminate) };
            assert_eq!((s, enter, terminate), (OK, false, false));
        }
        assert_eq!(self.set_time(t0 + n as f64 * h), OK);
        assert_eq!(self.set_continuous_states(&x), OK);
        x
    }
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

/// A fresh ME instance brought to `state`.
pub fn me_instance_in(fmu: &Fmu, state: MeState) -> Instance<'_> {
    let i = fmu.instantiate_model_exchange("me-sequence");
    match state {
        MeState::Instantiated => {}
        MeState::InitializationMode => assert_eq!(i.enter_initialization(0.0, None), OK),
        MeState::EventMode => i.initialize_model_exchange(),
        MeState::ContinuousTimeMode => {
            i.initialize_model_exchange();
            i.enter_continuous_time_mode();
        }
        MeState::Terminated => {
            i.initialize_model_exchange();
            // SAFETY: live instance.
            assert_eq!(unsafe { (fmu.api.terminate)(i.c) }, OK);
        }
        MeState::Error => {
            i.initialize_model_exchange();
            assert_eq!(i.set_time(f64::NAN), ERROR);
        }
    }
    i.log.0.lock().unwrap().clear();
    i
}

/// The ME calling sequence of FMI 3.0.1 (section 3.3 and the function descriptions), written
/// out here independently of the layer's table.
fn me_standard_allows(function: Function, state: MeState) -> bool {
    use Function::*;
    use MeState::*;
    let name = function.c_name();
    match function {
        DoStep | EnterStepMode | GetOutputDerivatives => return false,
        EnterEventMode => return state == ContinuousTimeMode,
        UpdateDiscreteStates | EnterContinuousTimeMode => return state == EventMode,
        CompletedIntegratorStep | SetContinuousStates => return state == ContinuousTimeMode,
        SetTime => return matches!(state, EventMode | ContinuousTimeMode),
        GetContinuousStateDerivatives => return matches!(state, EventMode | ContinuousTimeMode | Terminated | Error),
        GetEventIndicators | GetContinuousStates => return state != Instantiated,
        GetNominalsOfContinuousStates | GetNumberOfEventIndicators | GetNumberOfContinuousStates => return true,
        _ => {}
    }
    if !is_supported(function) || matches!(function, SetDebugLogging | Reset) || name.contains("FMUState") {
        return true;
    }
    if name.starts_with("fmi3Get") {
        return true;
    }
    if function == SetFloat64 {
        return matches!(state, Instantiated | InitializationMode | EventMode | ContinuousTimeMode);
    }
    if name.starts_with("fmi3Set") {
        return matches!(state, Instantiated | InitializationMode | EventMode);
    }
    match function {
        FreeInstance => true,
        EnterInitializationMode | EnterConfigurationMode => state == Instantiated,
        ExitInitializationMode => state == InitializationMode,
        Terminate => matches!(state, EventMode | ContinuousTimeMode),
        ExitConfigurationMode => false,
        _ => unreachable!("{name} is covered above"),
    }
}

/// Every function in every reachable ME state against the standard's table.
pub fn me_calling_sequence(fmu: &Fmu) {
    use MeState::*;
    for state in [Instantiated, InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error] {
        for &function in Function::ALL {
            let i = me_instance_in(fmu, state);
            let status = call(&i, function);
            let illegal = i.logged("Illegal call sequence");
            if me_standard_allows(function, state) {
                assert!(!illegal, "{} in ME {state:?} is legal: {:?}", function.c_name(), i.log_entries());
            } else {
                assert_eq!(status, ERROR, "{} in ME {state:?} must fail", function.c_name());
                assert!(illegal, "{} in ME {state:?}: no 'Illegal call sequence' logged", function.c_name());
            }
        }
    }
    assert!(Function::ALL.iter().any(|&f| is_model_exchange(f)));
}

/// Counts, a time event, an Euler run, FMU state and serialization in Continuous-Time Mode
/// continuing bit for bit, `time` reading the solver's time.
pub fn me_lifecycle(fmu: &Fmu) {
    let nx = fmu.number_of_states();
    assert!(nx > 0);
    let i = fmu.instantiate_model_exchange("me-lifecycle");
    let (mut n_states, mut n_indicators) = (0usize, 7usize);
    // SAFETY: live instance, writable locals.
    unsafe {
        assert_eq!((fmu.api.get_number_of_continuous_states)(i.c, &mut n_states), OK);
        assert_eq!((fmu.api.get_number_of_event_indicators)(i.c, &mut n_indicators), OK);
    }
    assert_eq!((n_states, n_indicators), (nx, 0));
    i.initialize_model_exchange();
    let update = i.update_discrete_states().unwrap();
    let h = 1e-4;
    let n = update.next_event_time.map_or(400, |t| ((t / h) as usize).min(400));
    // SAFETY: live instance.
    assert_eq!(unsafe { (fmu.api.enter_continuous_time_mode)(i.c) }, OK);
    let half = i.euler(0.0, h, n / 2);
    let t_half = (n / 2) as f64 * h;
    assert_eq!(i.get_float64(&[fmu.time_value_reference()]), Ok(vec![t_half]), "time is the solver's");
    let state = i.get_state().expect("fmi3GetFMUState in Continuous-Time Mode");
    let bytes = i.serialize(state).expect("serialize");
    let end = i.euler(t_half, h, n - n / 2);
    assert_ne!(end, half);
    assert_eq!(i.set_state(state), OK);
    assert_eq!(i.continuous_states().unwrap(), half);
    let again = i.euler(t_half, h, n - n / 2);
    assert_eq!(bits(&[again]), bits(std::slice::from_ref(&end)), "continues bit for bit after fmi3SetFMUState");
    let restored = i.deserialize(&bytes).expect("deserialize");
    assert_eq!(i.set_state(restored), OK);
    let third = i.euler(t_half, h, n - n / 2);
    assert_eq!(bits(&[third]), bits(&[end]), "continues bit for bit after deserialization");
    assert_eq!(i.free_state(state), OK);
    assert_eq!(i.free_state(restored), OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!((fmu.api.enter_event_mode)(i.c), OK);
        assert_eq!((fmu.api.terminate)(i.c), OK);
    }
    assert!(i.derivatives().is_ok(), "derivatives in Terminated");
}

/// NULL arrays and outputs, wrong lengths, non-finite values, NULL instance: fmi3Error, no panic.
pub fn me_misuse(fmu: &Fmu) {
    let nx = fmu.number_of_states();
    let api = &fmu.api;
    let fresh = || {
        let i = me_instance_in(fmu, MeState::ContinuousTimeMode);
        i.log.0.lock().unwrap().clear();
        i
    };
    let refused = |i: &Instance<'_>, s: fmi3Status, what: &str| {
        assert_eq!(s, ERROR, "{what} accepted");
        assert!(!i.logged("panic"), "{what}: {:?}", i.log_entries());
        assert!(!i.log_entries().is_empty(), "{what}: no message");
    };
    let null: *mut f64 = std::ptr::null_mut();
    let mut buffer = vec![0.0; nx + 1];
    // SAFETY: NULL arrays with non-zero lengths, or lengths no longer than the live buffer.
    unsafe {
        let i = fresh();
        refused(&i, (api.get_continuous_state_derivatives)(i.c, null, nx), "derivatives(NULL, nx)");
        let i = fresh();
        refused(&i, (api.set_continuous_states)(i.c, null, nx), "setContinuousStates(NULL, nx)");
        for n in [0, nx - 1, nx + 1] {
            let i = fresh();
            refused(&i, (api.get_continuous_state_derivatives)(i.c, buffer.as_mut_ptr(), n), "derivatives(wrong n)");
            let i = fresh();
            refused(&i, (api.get_continuous_states)(i.c, buffer.as_mut_ptr(), n), "states(wrong n)");
        }
        let i = fresh();
        refused(&i, i.set_time(f64::INFINITY), "setTime(inf)");
        let i = fresh();
        let mut x = i.continuous_states().unwrap();
        x[0] = f64::NAN;
        refused(&i, i.set_continuous_states(&x), "a NaN state");
        let i = fresh();
        refused(&i, (api.get_number_of_continuous_states)(i.c, std::ptr::null_mut()), "number of states(NULL)");
        let i = me_instance_in(fmu, MeState::EventMode);
        let mut f = false;
        let s = (api.update_discrete_states)(
            i.c,
            &mut f,
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
        );
        refused(&i, s, "updateDiscreteStates(NULL)");
        let c = std::ptr::null_mut();
        assert_eq!((api.set_time)(c, 0.0), ERROR);
        assert_eq!((api.get_continuous_state_derivatives)(c, buffer.as_mut_ptr(), nx), ERROR);
        assert_eq!((api.set_continuous_states)(c, buffer.as_ptr(), nx), ERROR);
        assert_eq!((api.enter_continuous_time_mode)(c), ERROR);
    }
}

/// The FMI 3.0 Model Exchange `#[test]`s for an FMU library with ME models (`$lib`).
#[macro_export]
macro_rules! model_exchange_tests {
    ($lib:ident) => {
        fn model_exchange_fmus() -> Vec<$crate::Fmu> {
            $crate::fmus!($lib).into_iter().filter(|fmu| fmu.description.model_exchange.is_some()).collect()
        }
        #[test]
        fn fmi3_model_exchange_every_function_in_every_state() {
            let fmus = model_exchange_fmus();
            assert!(!fmus.is_empty(), "no model of this library offers Model Exchange");
            for fmu in fmus {
                $crate::model_exchange::me_calling_sequence(&fmu);
            }
        }
        #[test]
        fn fmi3_model_exchange_lifecycle_and_fmu_state() {
            for fmu in model_exchange_fmus() {
                $crate::model_exchange::me_lifecycle(&fmu);
            }
        }
        #[test]
        fn fmi3_model_exchange_misuse_never_panics() {
            for fmu in model_exchange_fmus() {
                $crate::model_exchange::me_misuse(&fmu);
            }
        }
    };
}
