//! Model Exchange through the C ABI: the importer's side of the FMI 2.0 ME calling sequence
//! (section 3.2.3) for an FMU with `<ModelExchange>`, the cost of `fmi2GetDerivatives`, and
//! the checks that `model_exchange_tests!` runs.

use std::time::Instant;

use fmi2::types::*;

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
    /// does (handles no events: the caller keeps clear of them); returns the states at the end.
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
