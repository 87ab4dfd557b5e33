//! One Co-Simulation instance of either standard, or one FMI 2.0 Model Exchange instance with
//! its solver ([`crate::me`]), behind the few calls the master makes, so the loop is the same
//! for FMI 2.0, FMI 3.0, a mixed pair and an ME unit. Errors carry the C function's name.

use fmi::EventFlags;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::{CoSimulation as _, Common as _, GetSet as _};

use crate::error::CallResult;
use crate::me::{ContinuousSystem, DiscreteStates, MeIntegrator};

/// An instance of an FMI 2.0 or an FMI 3.0 FMU.
// A few per co-simulation, each used in place: the size difference (the FMI 2.0 binding table
// is held inline) costs nothing, a box would cost an indirection per call.
#[allow(clippy::large_enum_variant)]
pub enum Instance {
    Fmi2(fmi::fmi2::instance::InstanceCS),
    Fmi3(fmi::fmi3::instance::InstanceCS),
    /// An FMI 2.0 Model Exchange instance; `do_step` integrates it ([`crate::me`]).
    Fmi2Me(Box<MeUnit>),
}

/// An FMI 2.0 ME instance and the solver state that integrates it between communication points.
pub struct MeUnit {
    pub instance: fmi::fmi2::instance::InstanceME,
    pub integrator: MeIntegrator,
}

impl std::fmt::Debug for MeUnit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MeUnit").field("integrator", &self.integrator).finish_non_exhaustive()
    }
}

impl ContinuousSystem for fmi::fmi2::instance::InstanceME {
    fn set_time(&mut self, t: f64) -> CallResult {
        named("fmi2SetTime", fmi::fmi2::instance::ModelExchange::set_time(self, t))
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> CallResult {
        named("fmi2SetContinuousStates", fmi::fmi2::instance::ModelExchange::set_continuous_states(self, x))
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> CallResult {
        named("fmi2GetContinuousStates", fmi::fmi2::instance::ModelExchange::get_continuous_states(self, x))
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> CallResult {
        named("fmi2GetDerivatives", fmi::fmi2::instance::ModelExchange::get_derivatives(self, dx))
    }
    fn get_nominals(&mut self, nominals: &mut [f64]) -> CallResult {
        named(
            "fmi2GetNominalsOfContinuousStates",
            fmi::fmi2::instance::ModelExchange::get_nominals_of_continuous_states(self, nominals),
        )
    }
    fn completed_integrator_step(&mut self) -> Result<(bool, bool), (&'static str, String)> {
        let (mut enter_event_mode, mut terminate) = (false, false);
        named(
            "fmi2CompletedIntegratorStep",
            fmi::fmi2::instance::ModelExchange::completed_integrator_step(
                self,
                true,
                &mut enter_event_mode,
                &mut terminate,
            ),
        )?;
        Ok((enter_event_mode, terminate))
    }
    fn enter_event_mode(&mut self) -> CallResult {
        named("fmi2EnterEventMode", fmi::fmi2::instance::ModelExchange::enter_event_mode(self))
    }
    fn new_discrete_states(&mut self) -> Result<DiscreteStates, (&'static str, String)> {
        let mut flags = EventFlags::default();
        named("fmi2NewDiscreteStates", fmi::fmi2::instance::ModelExchange::new_discrete_states(self, &mut flags))?;
        Ok(DiscreteStates {
            new_discrete_states_needed: flags.discrete_states_need_update,
            terminate_simulation: flags.terminate_simulation,
            next_event_time: flags.next_event_time,
        })
    }
    fn enter_continuous_time_mode(&mut self) -> CallResult {
        named("fmi2EnterContinuousTimeMode", fmi::fmi2::instance::ModelExchange::enter_continuous_time_mode(self))
    }
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Instance::Fmi2(_) => "Instance::Fmi2",
            Instance::Fmi3(_) => "Instance::Fmi3",
            Instance::Fmi2Me(_) => "Instance::Fmi2Me",
        })
    }
}

#[inline]
fn named<T, E: std::fmt::Display>(name: &'static str, r: Result<T, E>) -> CallResult {
    r.map(|_| ()).map_err(|e| (name, e.to_string()))
}

impl Instance {
    /// Experiment setup and Initialization Mode: FMI 2.0 `fmi2SetupExperiment`; FMI 3.0 passes
    /// the start time to `fmi3EnterInitializationMode`, so it is called here as well (FMI 2.0
    /// enters in [`Self::enter_initialization_mode`]).
    pub fn setup_experiment(&mut self, start_time: f64) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2SetupExperiment", i.setup_experiment(None, start_time, None)),
            Instance::Fmi2Me(u) => named("fmi2SetupExperiment", u.instance.setup_experiment(None, start_time, None)),
            Instance::Fmi3(_) => Ok(()),
        }
    }

    pub fn enter_initialization_mode(&mut self, start_time: f64) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2EnterInitializationMode", i.enter_initialization_mode()),
            Instance::Fmi2Me(u) => named("fmi2EnterInitializationMode", u.instance.enter_initialization_mode()),
            Instance::Fmi3(i) => {
                named("fmi3EnterInitializationMode", i.enter_initialization_mode(None, start_time, None))
            }
        }
    }

    /// An ME unit then runs the initial event iteration and enters Continuous-Time Mode.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2ExitInitializationMode", i.exit_initialization_mode()),
            Instance::Fmi2Me(u) => {
                named("fmi2ExitInitializationMode", u.instance.exit_initialization_mode())?;
                u.integrator.start(&mut u.instance)
            }
            Instance::Fmi3(i) => named("fmi3ExitInitializationMode", i.exit_initialization_mode()),
        }
    }

    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2GetReal", i.get_real(vrs, values)),
            Instance::Fmi2Me(u) => named("fmi2GetReal", u.instance.get_real(vrs, values)),
            Instance::Fmi3(i) => named("fmi3GetFloat64", i.get_float64(vrs, values)),
        }
    }

    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2SetReal", i.set_real(vrs, values)),
            Instance::Fmi2Me(u) => named("fmi2SetReal", u.instance.set_real(vrs, values)),
            Instance::Fmi3(i) => named("fmi3SetFloat64", i.set_float64(vrs, values)),
        }
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2SetInteger", i.set_integer(vrs, values)),
            Instance::Fmi2Me(u) => named("fmi2SetInteger", u.instance.set_integer(vrs, values)),
            Instance::Fmi3(i) => named("fmi3SetInt32", i.set_int32(vrs, values)),
        }
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        match self {
            Instance::Fmi2(i) => {
                let ints: Vec<i32> = values.iter().map(|&b| i32::from(b)).collect();
                named("fmi2SetBoolean", i.set_boolean(vrs, &ints))
            }
            Instance::Fmi2Me(u) => {
                let ints: Vec<i32> = values.iter().map(|&b| i32::from(b)).collect();
                named("fmi2SetBoolean", u.instance.set_boolean(vrs, &ints))
            }
            Instance::Fmi3(i) => named("fmi3SetBoolean", i.set_boolean(vrs, values)),
        }
    }

    /// One communication step. FMI 3.0: the out-arguments must report a plain completed step.
    /// An ME unit: its states integrated over [t, t + h] ([`MeIntegrator::step`]).
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2DoStep", i.do_step(t, h, true)),
            Instance::Fmi2Me(u) => u.integrator.step(&mut u.instance, t, h),
            Instance::Fmi3(i) => {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
                named("fmi3DoStep", i.do_step(t, h, true, &mut event, &mut terminate, &mut early, &mut last))?;
                if event || terminate || early {
                    return Err((
                        "fmi3DoStep",
                        format!("eventHandlingNeeded={event}, terminateSimulation={terminate}, earlyReturn={early}"),
                    ));
                }
                Ok(())
            }
        }
    }

    pub fn terminate(&mut self) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2Terminate", i.terminate()),
            Instance::Fmi2Me(u) => named("fmi2Terminate", u.instance.terminate()),
            Instance::Fmi3(i) => named("fmi3Terminate", i.terminate()),
        }
    }
}

impl Instance {
    /// The ME unit's solver counts, or None for a Co-Simulation instance.
    pub fn me_stats(&self) -> Option<crate::me::MeStats> {
        match self {
            Instance::Fmi2Me(u) => Some(u.integrator.stats),
            _ => None,
        }
    }
}
