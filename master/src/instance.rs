//! One Co-Simulation instance of either standard behind the few calls the master makes, so the
//! loop is the same for FMI 2.0, FMI 3.0 and a mixed pair. Errors carry the C function's name.

use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::{CoSimulation as _, Common as _, GetSet as _};

/// An instance of an FMI 2.0 or an FMI 3.0 FMU.
// A few per co-simulation, each used in place: the size difference (the FMI 2.0 binding table
// is held inline) costs nothing, a box would cost an indirection per call.
#[allow(clippy::large_enum_variant)]
pub enum Instance {
    Fmi2(fmi::fmi2::instance::InstanceCS),
    Fmi3(fmi::fmi3::instance::InstanceCS),
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Instance::Fmi2(_) => "Instance::Fmi2",
            Instance::Fmi3(_) => "Instance::Fmi3",
        })
    }
}

/// A failed call: the C function and the importer's error.
pub type CallResult = Result<(), (&'static str, String)>;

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
            Instance::Fmi3(_) => Ok(()),
        }
    }

    pub fn enter_initialization_mode(&mut self, start_time: f64) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2EnterInitializationMode", i.enter_initialization_mode()),
            Instance::Fmi3(i) => {
                named("fmi3EnterInitializationMode", i.enter_initialization_mode(None, start_time, None))
            }
        }
    }

    pub fn exit_initialization_mode(&mut self) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2ExitInitializationMode", i.exit_initialization_mode()),
            Instance::Fmi3(i) => named("fmi3ExitInitializationMode", i.exit_initialization_mode()),
        }
    }

    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2GetReal", i.get_real(vrs, values)),
            Instance::Fmi3(i) => named("fmi3GetFloat64", i.get_float64(vrs, values)),
        }
    }

    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2SetReal", i.set_real(vrs, values)),
            Instance::Fmi3(i) => named("fmi3SetFloat64", i.set_float64(vrs, values)),
        }
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2SetInteger", i.set_integer(vrs, values)),
            Instance::Fmi3(i) => named("fmi3SetInt32", i.set_int32(vrs, values)),
        }
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        match self {
            Instance::Fmi2(i) => {
                let ints: Vec<i32> = values.iter().map(|&b| i32::from(b)).collect();
                named("fmi2SetBoolean", i.set_boolean(vrs, &ints))
            }
            Instance::Fmi3(i) => named("fmi3SetBoolean", i.set_boolean(vrs, values)),
        }
    }

    /// One communication step. FMI 3.0: the out-arguments must report a plain completed step.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        match self {
            Instance::Fmi2(i) => named("fmi2DoStep", i.do_step(t, h, true)),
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
            Instance::Fmi3(i) => named("fmi3Terminate", i.terminate()),
        }
    }
}
