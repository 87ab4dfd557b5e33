//! `aerialfmu_native`: one closed-loop case through the native master (crate `fmu-master`,
//! on the `fmi` crate) from Python, in-process: no process per case.
//!
//! ```python
//! import aerialfmu_native
//! engine = aerialfmu_native.Engine()          # keeps every loaded (unzipped, parsed) FMU
//! columns = engine.run_case("dist/AerialManipulator.fmu", "dist/Foftsmc.fmu",
//!                           {"plant.x0": 0.1, "controller.sample_period": 1e-3},
//!                           stop_time=40.0, step=1e-3, record_every=1)
//! columns["time"], columns["x"]               # numpy arrays, one per recorded column
//! # plant -> Sensors -> controller (the Sensors naming scheme), recording only some columns:
//! columns = engine.run_case("dist/AerialManipulator.fmu", "dist/Foftsmc.fmu",
//!                           {"sensors.sigma_position": 5e-4, "sensors.seed": 7},
//!                           sensors_fmu="dist/Sensors.fmu", record=["plant.x", "controller.x_r"])
//! ```
//!
//! The algorithms are the master's (`gauss-seidel`: controller first; `jacobi`; `t = k h`),
//! call for call the FMPy master's, so the trajectories are bit-identical
//! (tests/python/test_native_engine.py).
//! Errors: a bad request (unknown variable, unparsable value, bad step) raises `ValueError`,
//! a failure while loading or running (missing file, an FMI call failed) `RuntimeError`. The
//! GIL is released while a case runs.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use numpy::IntoPyArray;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

use fmu_master::{Algorithm, Config, ErrorKind, Fmu, PlantInterface, Setting};

fn to_py_err(e: fmu_master::Error) -> PyErr {
    match e.kind {
        ErrorKind::Config => PyValueError::new_err(e.message),
        ErrorKind::Runtime => PyRuntimeError::new_err(e.message),
    }
}

/// `{"plant.NAME": value, "controller.NAME": value, "sensors.NAME": value}` as the master's
/// start-value settings.
/// Floats are written in Rust's shortest round-trip form, so the master parses the same bits.
fn settings(parameters: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Setting>> {
    let Some(parameters) = parameters else { return Ok(Vec::new()) };
    let mut out = Vec::with_capacity(parameters.len());
    for (key, value) in parameters.iter() {
        let key: String = key.extract().map_err(|_| PyValueError::new_err("parameter names must be strings"))?;
        let text = if value.is_instance_of::<PyBool>() {
            value.extract::<bool>()?.to_string()
        } else if value.is_instance_of::<PyInt>() {
            value.extract::<i64>()?.to_string()
        } else if value.is_instance_of::<PyFloat>() {
            format!("{:?}", value.extract::<f64>()?)
        } else if value.is_instance_of::<PyString>() {
            value.extract::<String>()?
        } else {
            return Err(PyValueError::new_err(format!(
                "parameter '{key}': expected a float, int, bool or str, got {}",
                value.get_type().name()?
            )));
        };
        out.push(Setting::parse(&format!("{key}={text}")).map_err(to_py_err)?);
    }
    Ok(out)
}

/// Loaded FMUs, kept between cases (an FMU is unzipped and parsed once per path).
#[pyclass]
#[derive(Debug, Default)]
struct Engine {
    fmus: HashMap<PathBuf, Fmu>,
}

impl Engine {
    fn load(&mut self, path: &Path) -> PyResult<()> {
        if !self.fmus.contains_key(path) {
            let fmu = Fmu::load(path).map_err(to_py_err)?;
            self.fmus.insert(path.to_path_buf(), fmu);
        }
        Ok(())
    }
}

#[pymethods]
impl Engine {
    #[new]
    fn new() -> Self {
        Self::default()
    }

    /// Runs one case and returns its recorded columns as numpy arrays: `time` and every Real
    /// output, or the columns of `record` (`NAME` or `unit.NAME`); a name two columns share is
    /// prefixed `plant.` / `controller.` / `sensors.`. With `sensors_fmu` (which needs a
    /// controller) the Sensors FMU sits between plant and controller. `plant_interface` "me":
    /// the plant's FMI 2.0 Model Exchange interface under DOP853 at `me_tolerance`
    /// (`fmu_master::me`).
    #[pyo3(signature = (plant_fmu, controller_fmu, parameters=None, stop_time=40.0, step=1e-3,
                        algorithm="gauss-seidel", record_every=1, sensors_fmu=None, record=None,
                        plant_interface="cs", me_tolerance=None))]
    #[allow(clippy::too_many_arguments)]
    fn run_case<'py>(
        &mut self,
        py: Python<'py>,
        plant_fmu: PathBuf,
        controller_fmu: Option<PathBuf>,
        parameters: Option<&Bound<'py, PyDict>>,
        stop_time: f64,
        step: f64,
        algorithm: &str,
        record_every: usize,
        sensors_fmu: Option<PathBuf>,
        record: Option<Vec<String>>,
        plant_interface: &str,
        me_tolerance: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let algorithm = Algorithm::parse(algorithm).map_err(to_py_err)?;
        let plant_interface = PlantInterface::parse(plant_interface, me_tolerance).map_err(to_py_err)?;
        let settings = settings(parameters)?;
        let config =
            Config { stop_time, step, record_every, settings, algorithm, record, plant_interface, ..Config::default() };
        if sensors_fmu.is_some() && controller_fmu.is_none() {
            return Err(PyValueError::new_err("sensors_fmu needs a controller_fmu"));
        }
        for path in std::iter::once(&plant_fmu).chain(&controller_fmu).chain(&sensors_fmu) {
            self.load(path)?;
        }
        let plant = &self.fmus[&plant_fmu];
        let controller = controller_fmu.as_ref().map(|path| &self.fmus[path]);
        let sensors = sensors_fmu.as_ref().map(|path| &self.fmus[path]);
        let recording = py
            .detach(|| match (sensors, controller) {
                (Some(sensors), Some(controller)) => fmu_master::run_with_sensors(plant, sensors, controller, &config),
                _ => fmu_master::run(plant, controller, &config),
            })
            .map_err(to_py_err)?;
        let columns = PyDict::new(py);
        let (n_rows, n_cols) = (recording.n_rows(), recording.n_cols());
        for (j, name) in recording.names.iter().enumerate() {
            let column: Vec<f64> = (0..n_rows).map(|r| recording.data[r * n_cols + j]).collect();
            columns.set_item(name, column.into_pyarray(py))?;
        }
        Ok(columns)
    }

    /// The paths of the FMUs loaded so far.
    fn loaded(&self) -> Vec<PathBuf> {
        let mut paths: Vec<PathBuf> = self.fmus.keys().cloned().collect();
        paths.sort();
        paths
    }
}

#[pymodule]
fn aerialfmu_native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Engine>()?;
    Ok(())
}
