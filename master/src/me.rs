//! A Model Exchange unit in the fixed-step loop: the FMU's continuous states integrated between
//! communication points by DOP853 (Hairer's explicit Runge-Kutta 8(5,3) with adaptive step and
//! dense output) of the `differential-equations` crate, with relative tolerance `rtol` and
//! absolute tolerances `rtol * |nominal|` per state (as FMPy sets up CVode).
//!
//! One communication step [t, t + h] ([`MeIntegrator::step`]), the inputs held (set by the
//! loop before):
//!
//! 1. `fmi2SetTime(t)`; the solver starts afresh from the FMU's states at t (the input jumps at
//!    t, so the right-hand side is smooth only inside the step; and no solver history outlives
//!    a step, so FMU state get/set restores everything);
//! 2. it integrates to the next stop, t + h or the FMU's nextEventTime when that comes first;
//!    the solver's last step ends exactly at the stop, so the right-hand side is never
//!    evaluated past an unhandled time event;
//! 3. at a stop: `fmi2SetTime`, `fmi2SetContinuousStates`, `fmi2CompletedIntegratorStep`; at a
//!    time event or a step event: `fmi2EnterEventMode`, `fmi2NewDiscreteStates` until no new
//!    discrete states are needed (nextEventTime updated), `fmi2EnterContinuousTimeMode`.
//!
//! The right-hand side is `fmi2SetTime`, `fmi2SetContinuousStates`, `fmi2GetDerivatives`. Event
//! indicators (state events) are not supported: an FMU that declares some is refused when it is
//! instantiated as ME. Each step allocates the solver's work vectors (the CS path allocates
//! nothing; `tests/no_allocation.rs` covers that path only).

use std::cell::RefCell;

use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};

use crate::error::CallResult;

/// DOP853's relative tolerance for an ME unit unless the request gives one: the same default as
/// the FMPy host's CVode (`aerialfmu.cosim.me.DEFAULT_RELATIVE_TOLERANCE`). At the scenario's
/// 1 ms communication step DOP853 takes one step per communication step at any tolerance from
/// 1e-3 to 1e-13 (its error estimate is far below them), so there the figures do not depend on it.
pub const DEFAULT_RELATIVE_TOLERANCE: f64 = 1e-12;
/// The most internal solver steps per stretch (one communication step or part of one).
const MAX_STEPS: usize = 100_000;
/// The most `fmi2NewDiscreteStates` calls in one event iteration.
const MAX_EVENT_ITERATIONS: usize = 1000;

/// What `fmi2NewDiscreteStates` reports that the integrator uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteStates {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub next_event_time: Option<f64>,
}

/// The calls the integrator makes on an ME unit: an FMI 2.0 instance in the master, a system
/// with a closed-form solution in the tests.
pub trait ContinuousSystem {
    fn set_time(&mut self, t: f64) -> CallResult;
    fn set_continuous_states(&mut self, x: &[f64]) -> CallResult;
    fn get_continuous_states(&mut self, x: &mut [f64]) -> CallResult;
    fn get_derivatives(&mut self, dx: &mut [f64]) -> CallResult;
    fn get_nominals(&mut self, nominals: &mut [f64]) -> CallResult;
    /// `fmi2CompletedIntegratorStep`: (enterEventMode, terminateSimulation).
    fn completed_integrator_step(&mut self) -> Result<(bool, bool), (&'static str, String)>;
    fn enter_event_mode(&mut self) -> CallResult;
    fn new_discrete_states(&mut self) -> Result<DiscreteStates, (&'static str, String)>;
    fn enter_continuous_time_mode(&mut self) -> CallResult;
}

/// Counts over a run (for reports).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MeStats {
    /// Solver steps accepted and rejected.
    pub steps: usize,
    /// Right-hand-side evaluations (each: set time, set states, get derivatives).
    pub rhs_evaluations: usize,
    /// Events handled (time and step events, not counting the initial event iteration).
    pub events: usize,
}

/// The solver state of one ME unit between calls: the tolerances, the next time event, the
/// state buffers (sized once).
#[derive(Debug, Clone)]
pub struct MeIntegrator {
    rtol: f64,
    x: Vec<f64>,
    atol: Vec<f64>,
    next_event_time: Option<f64>,
    pub stats: MeStats,
}

/// Two times the same event: relative 1e-12 (as the FMPy host compares them).
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

/// The right-hand side for the solver: the system behind a RefCell (the solver's `diff` takes
/// `&self`), the first failed call kept (the solver's callback cannot return it).
struct Rhs<'s, S: ContinuousSystem> {
    system: RefCell<&'s mut S>,
    failed: RefCell<Option<(&'static str, String)>>,
    evaluations: RefCell<usize>,
}

impl<S: ContinuousSystem> ODE<f64, Vec<f64>> for Rhs<'_, S> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        *self.evaluations.borrow_mut() += 1;
        let mut system = self.system.borrow_mut();
        let result = system
            .set_time(t)
            .and_then(|()| system.set_continuous_states(y))
            .and_then(|()| system.get_derivatives(dydt));
        if let Err(e) = result {
            // NaN derivatives make the solver reject the step and stop; the call's error is
            // the step's error.
            dydt.iter_mut().for_each(|d| *d = f64::NAN);
            self.failed.borrow_mut().get_or_insert(e);
        }
    }
}

impl MeIntegrator {
    /// For `nx` continuous states; `rtol` in (0, 1).
    pub fn new(nx: usize, rtol: f64) -> Result<Self, String> {
        if !(rtol > 0.0 && rtol < 1.0) {
            return Err(format!("the ME relative tolerance must be in (0, 1), got {rtol:?}"));
        }
        Ok(Self { rtol, x: vec![0.0; nx], atol: vec![0.0; nx], next_event_time: None, stats: MeStats::default() })
    }

    pub fn relative_tolerance(&self) -> f64 {
        self.rtol
    }

    pub fn next_event_time(&self) -> Option<f64> {
        self.next_event_time
    }

    /// `fmi2NewDiscreteStates` until no new discrete states are needed; keeps nextEventTime.
    pub fn event_iteration<S: ContinuousSystem>(&mut self, system: &mut S) -> CallResult {
        for _ in 0..MAX_EVENT_ITERATIONS {
            let d = system.new_discrete_states()?;
            if d.terminate_simulation {
                return Err(("fmi2NewDiscreteStates", "the FMU set terminateSimulation".to_owned()));
            }
            self.next_event_time = d.next_event_time;
            if !d.new_discrete_states_needed {
                return Ok(());
            }
        }
        Err(("fmi2NewDiscreteStates", format!("no convergence in {MAX_EVENT_ITERATIONS} event iterations")))
    }

    /// After `fmi2ExitInitializationMode`: the initial event iteration, Continuous-Time Mode.
    pub fn start<S: ContinuousSystem>(&mut self, system: &mut S) -> CallResult {
        self.event_iteration(system)?;
        system.enter_continuous_time_mode()
    }

    /// Integrates [t, t + h] (module documentation).
    pub fn step<S: ContinuousSystem>(&mut self, system: &mut S, t: f64, h: f64) -> CallResult {
        let t_end = t + h;
        system.set_time(t)?;
        let mut tc = t;
        while !(tc >= t_end || same_time(tc, t_end)) {
            // A time event inside (tc, t_end] ends this stretch; one at tc was handled before.
            let (t_next, time_event) = match self.next_event_time {
                Some(te) if te > tc && !same_time(te, tc) && (te < t_end || same_time(te, t_end)) => {
                    (if same_time(te, t_end) { t_end } else { te }, true)
                }
                _ => (t_end, false),
            };
            self.integrate(system, tc, t_next)?;
            tc = t_next;
            system.set_time(tc)?;
            system.set_continuous_states(&self.x)?;
            let (step_event, terminate) = system.completed_integrator_step()?;
            if terminate {
                return Err(("fmi2CompletedIntegratorStep", format!("the FMU set terminateSimulation at t = {tc:?}")));
            }
            if time_event || step_event {
                self.stats.events += 1;
                system.enter_event_mode()?;
                self.event_iteration(system)?;
                system.enter_continuous_time_mode()?;
            }
        }
        Ok(())
    }

    /// DOP853 from the FMU's states at `t0` to `t1`; the result in `self.x`.
    fn integrate<S: ContinuousSystem>(&mut self, system: &mut S, t0: f64, t1: f64) -> CallResult {
        system.get_continuous_states(&mut self.x)?;
        system.get_nominals(&mut self.atol)?;
        for a in &mut self.atol {
            *a = self.rtol * a.abs().max(f64::MIN_POSITIVE);
        }
        let method = ExplicitRungeKutta::dop853().rtol(self.rtol).atol(self.atol.clone()).max_steps(MAX_STEPS);
        let rhs = Rhs { system: RefCell::new(system), failed: RefCell::new(None), evaluations: RefCell::new(0) };
        let solved = IVP::ode(&rhs, t0, t1, self.x.clone()).method(method).solve();
        self.stats.rhs_evaluations += *rhs.evaluations.borrow();
        if let Some(e) = rhs.failed.into_inner() {
            return Err(e);
        }
        let solution = solved.map_err(|e| ("DOP853", format!("over [{t0:?}, {t1:?}]: {e:?}")))?;
        self.stats.steps += solution.steps.total();
        let (t_last, y) = match (solution.t.last(), solution.y.last()) {
            (Some(&t), Some(y)) => (t, y),
            _ => return Err(("DOP853", format!("over [{t0:?}, {t1:?}]: no solution point"))),
        };
        if !same_time(t_last, t1) {
            return Err(("DOP853", format!("stopped at t = {t_last:?} before {t1:?} ({:?})", solution.status)));
        }
        self.x.copy_from_slice(y);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x' = -u x, u set per step; a time event at T_EVENT doubles x. Records the latest time a
    /// derivative was taken at before the event was handled.
    struct Decay {
        t: f64,
        x: f64,
        u: f64,
        event_done: bool,
        latest_rhs_before_event: f64,
        fail_after: Option<f64>,
    }

    const T_EVENT: f64 = 0.35;

    impl Decay {
        fn new() -> Self {
            Self { t: 0.0, x: 1.5, u: 0.0, event_done: false, latest_rhs_before_event: 0.0, fail_after: None }
        }
    }

    impl ContinuousSystem for Decay {
        fn set_time(&mut self, t: f64) -> CallResult {
            self.t = t;
            Ok(())
        }
        fn set_continuous_states(&mut self, x: &[f64]) -> CallResult {
            self.x = x[0];
            Ok(())
        }
        fn get_continuous_states(&mut self, x: &mut [f64]) -> CallResult {
            x[0] = self.x;
            Ok(())
        }
        fn get_derivatives(&mut self, dx: &mut [f64]) -> CallResult {
            if !self.event_done {
                self.latest_rhs_before_event = self.latest_rhs_before_event.max(self.t);
            }
            if self.fail_after.is_some_and(|t| self.t > t) {
                return Err(("fmi2GetDerivatives", "Error".to_owned()));
            }
            dx[0] = -self.u * self.x;
            Ok(())
        }
        fn get_nominals(&mut self, nominals: &mut [f64]) -> CallResult {
            nominals[0] = 1.0;
            Ok(())
        }
        fn completed_integrator_step(&mut self) -> Result<(bool, bool), (&'static str, String)> {
            Ok((false, false))
        }
        fn enter_event_mode(&mut self) -> CallResult {
            Ok(())
        }
        fn new_discrete_states(&mut self) -> Result<DiscreteStates, (&'static str, String)> {
            if !self.event_done && self.t >= T_EVENT - 1e-12 {
                self.x *= 2.0;
                self.event_done = true;
            }
            Ok(DiscreteStates {
                new_discrete_states_needed: false,
                terminate_simulation: false,
                next_event_time: (!self.event_done).then_some(T_EVENT),
            })
        }
        fn enter_continuous_time_mode(&mut self) -> CallResult {
            Ok(())
        }
    }

    const H: f64 = 0.1;

    fn closed_form(inputs: &[f64]) -> Vec<f64> {
        let mut x = 1.5;
        let mut out = vec![x];
        for (k, &u) in inputs.iter().enumerate() {
            let (t0, t1) = (k as f64 * H, (k + 1) as f64 * H);
            if t0 < T_EVENT && T_EVENT < t1 {
                x = 2.0 * x * libm::exp(-u * (T_EVENT - t0)) * libm::exp(-u * (t1 - T_EVENT));
            } else {
                x *= libm::exp(-u * H);
            }
            out.push(x);
        }
        out
    }

    #[test]
    fn held_inputs_and_a_time_event_match_the_closed_form() {
        let mut system = Decay::new();
        let mut integrator = MeIntegrator::new(1, 1e-10).unwrap();
        integrator.start(&mut system).unwrap();
        assert_eq!(integrator.next_event_time(), Some(T_EVENT));
        let inputs = [0.5, 2.0, 1.0, 3.0, 0.25, 1.5, 0.0, 4.0];
        let mut xs = vec![system.x];
        for (k, &u) in inputs.iter().enumerate() {
            system.u = u;
            integrator.step(&mut system, k as f64 * H, H).unwrap();
            xs.push(system.x);
        }
        for (k, (got, want)) in xs.iter().zip(closed_form(&inputs)).enumerate() {
            assert!((got - want).abs() <= 1e-8 * want.abs(), "x at step {k}: {got} vs {want}");
        }
        assert!(system.event_done);
        assert_eq!(integrator.stats.events, 1);
        assert!(system.latest_rhs_before_event <= T_EVENT, "{}", system.latest_rhs_before_event);
        assert!(integrator.stats.rhs_evaluations > 0 && integrator.stats.steps > 0);
    }

    #[test]
    fn a_failed_derivative_call_is_the_step_error() {
        let mut system = Decay { fail_after: Some(0.15), ..Decay::new() };
        let mut integrator = MeIntegrator::new(1, 1e-8).unwrap();
        integrator.start(&mut system).unwrap();
        system.u = 1.0;
        integrator.step(&mut system, 0.0, H).unwrap();
        let err = integrator.step(&mut system, H, H).unwrap_err();
        assert_eq!(err.0, "fmi2GetDerivatives");
    }

    #[test]
    fn tolerance_outside_zero_one_is_refused() {
        assert!(MeIntegrator::new(1, 0.0).is_err());
        assert!(MeIntegrator::new(1, 1.0).is_err());
        assert!(MeIntegrator::new(1, f64::NAN).is_err());
    }
}
