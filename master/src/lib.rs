//! A native Co-Simulation master for the aerial-manipulator FMUs, FMI 2.0 or FMI 3.0 (each FMU
//! either; a mixed pair works), on the `fmi` crate (rust-fmi) as importer.
//!
//! - [`fmu`]: loading an `.fmu` (unzip, modelDescription, units) and variable lookup by name,
//! - [`instance`]: one instance of either standard behind the master's calls (a Co-Simulation
//!   instance, or an FMI 2.0 Model Exchange instance with its solver),
//! - [`me`]: a Model Exchange unit's integration between communication points (DOP853),
//! - [`master`]: the fixed-step Gauss-Seidel loop (controller, then plant),
//! - [`floor`]: the FMU-compute floor of a closed loop, replayed in-process (`bench --floor`),
//! - [`csv`]: exact CSV output,
//! - [`fmu_log`]: the FMUs' warnings and errors on standard error,
//! - [`python_host`]: libpython for FMUs that leave the Python C API to their host (PythonFMU),
//! - [`cli`]: the `fmu-master` command line (`run`, `bench`).

pub mod cli;
pub mod csv;
pub mod error;
pub mod floor;
pub mod fmu;
pub mod fmu_log;
pub mod instance;
pub mod master;
pub mod me;
pub mod python_host;

pub use error::{Error, ErrorKind};
pub use fmu::{Fmu, Variable};
pub use master::{
    Algorithm, Config, Initialization, PlantInterface, Recording, Setting, Target, run, run_files, run_with_sensors,
};
