//! The FMI Cross-Check packages of every FMU: `fmu-pack cross-check --out DIR` writes
//! `DIR/fmus/2.0/cs/linux64/fmu-pack/<version>/<Model>/` with `<Model>.fmu`, `<Model>_ref.csv`
//! (outputs only), `<Model>_in.csv` (models with inputs), `<Model>_ref.opt` and `ReadMe.md`.
//!
//! The references are computed here, in-process, from the model crates through the
//! [`fmi_core::Model`] trait (their variable tables), not by an importer, so that an importer's
//! cross-check is an independent check:
//!
//! - the inputs come from the paper's closed loop (plant + controller, Gauss-Seidel with the
//!   controller first, as README "Wiring"), recorded at each communication point: the plant
//!   gets the FOFTSMC commands, each controller the plant outputs of its own loop;
//! - each model is then driven alone by its input file as `fmpy.simulate_fmu` applies one
//!   (read from FMPy 0.3.32, `simulation.py`: `Input.apply` and `simulateCS`): row 0 is set
//!   before fmi2ExitInitializationMode, row k at `t_k = k h` before
//!   `fmi2DoStep(t_k, t_{k+1} - t_k)` (FMPy computes `t_k = start + k h`, so the step sizes
//!   differ from h in the last bits, and so do ours); a row at exactly `t_k` is taken as it
//!   is (the linear interpolation has weight 1 on it; no two rows share a time, so no input
//!   events); the outputs are recorded after initialization and after every step.
//!
//! Duration and sampling: FMPy's `simulate_fmu`, which the cross-check calls without an
//! output interval, steps a Co-Simulation FMU with the DefaultExperiment's stepSize, doubled
//! until at most 1000 steps fit, and `fmpy.util.validate_result` builds each signal's tube on
//! 1000 uniform points over the reference's span. Every package has 999 steps of the
//! DefaultExperiment's stepSize (1 ms for the loop: 0.999 s; 10 ms for the Oscillator), so
//! that the tube's 1000 points are the 1000 samples: with 1001 samples (1 s) the tube's points
//! fall between them and outputs that switch sign from one 1 ms sample to the next (the
//! sliding-mode torques, the coupling terms they cause) leave the tube of their own reference
//! (measured with FMPy 0.3.32: 69 % of the FOFTSMC samples outside, `failed`, for a result
//! identical to the reference bit for bit). The CSVs hold every sample (at most 1 MB, checked),
//! each value in the shortest form that reads back to the same double.

use std::fmt::Write as _;
use std::fs;
use std::io::{Cursor, Read};
use std::path::{Path, PathBuf};

use aerial_manipulator::fmu::AerialManipulatorFmu;
use controllers::fmu::{FoftsmcFmu, FtsmcFmu, PidFmu};
use fmi_core::{Accessor, Causality, Logger, Model, Variable};
use oscillator::Oscillator;
use sensors::Sensors;

use crate::fmi2_xml;
use crate::registry::{self, Entry};

/// The exporting tool's name and version in the cross-check layout.
pub const TOOL: &str = "fmu-pack";
pub const TOOL_VERSION: &str = env!("CARGO_PKG_VERSION");
/// The cross-check rules' size limits.
pub const MAX_CSV_BYTES: u64 = 1_000_000;
pub const MAX_FMU_BYTES: u64 = 10_000_000;
/// Steps of every package (see the module documentation).
pub const STEPS: usize = 999;
/// The closed loop's communication step (the DefaultExperiment's stepSize of the plant and
/// the controllers).
pub const LOOP_STEP: f64 = 1e-3;
/// The relative tolerance written to `_ref.opt` (fixed-step models: not used by them).
const REL_TOL: f64 = 1e-4;

/// A time series: `rows[k][0]` is the time, then one value per name.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub names: Vec<&'static str>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// CSV as the cross-check reads it: a names line (`time` first), then the rows; each value
    /// in the shortest form that parses back to the same double (`{:e}`).
    pub fn csv(&self) -> String {
        let mut text = std::iter::once("time").chain(self.names.iter().copied()).collect::<Vec<_>>().join(",");
        text.push('\n');
        for row in &self.rows {
            let line: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            text.push_str(&line.join(","));
            text.push('\n');
        }
        text
    }

    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| *n == name)? + 1;
        Some(self.rows.iter().map(|row| row[j]).collect())
    }
}

/// One model instance driven through its variable table (no FMI layer: the reference must
/// not depend on the code the cross-check examines, beyond the model itself).
struct Unit<M: Model> {
    model: M,
    variables: Vec<Variable<M>>,
    logger: Logger,
}

impl<M: Model> Unit<M> {
    fn new() -> Self {
        Self { model: M::default(), variables: M::variables(), logger: Logger::silent() }
    }

    fn names(&self, causality: Causality) -> Vec<&'static str> {
        self.variables.iter().filter(|v| v.causality == causality).map(|v| v.name).collect()
    }

    fn variable(&self, name: &str) -> Result<&Variable<M>, String> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("{} has no variable '{name}'", M::info().model_identifier))
    }

    /// Reads `names` as doubles (Integer as its value, Boolean as 0 or 1).
    fn read(&self, names: &[&str]) -> Result<Vec<f64>, String> {
        names
            .iter()
            .map(|name| {
                Ok(match self.variable(name)?.accessor {
                    Accessor::Float64 { get, .. } => get(&self.model),
                    Accessor::Int32 { get, .. } => f64::from(get(&self.model)),
                    Accessor::Boolean { get, .. } => f64::from(u8::from(get(&self.model))),
                })
            })
            .collect()
    }

    /// Sets input `names[j]` to `values[j]` (a Boolean is true when non-zero).
    fn set(&mut self, names: &[&str], values: &[f64]) -> Result<(), String> {
        for (name, &value) in names.iter().zip(values) {
            match self.variable(name)?.accessor {
                Accessor::Float64 { set: Some(set), .. } => set(&mut self.model, value),
                Accessor::Boolean { set: Some(set), .. } => set(&mut self.model, value != 0.0),
                Accessor::Int32 { set: Some(set), .. } => set(&mut self.model, value as i32),
                _ => return Err(format!("{}: '{name}' cannot be set", M::info().model_identifier)),
            }
        }
        Ok(())
    }

    fn exit_initialization_mode(&mut self, start_time: f64) -> Result<(), String> {
        self.model
            .exit_initialization_mode(start_time, &self.logger)
            .map_err(|e| format!("{}: exit_initialization_mode: {e}", M::info().model_identifier))
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.model
            .do_step(t, h, &self.logger)
            .map_err(|e| format!("{}: do_step({t}, {h}): {e}", M::info().model_identifier))
    }
}

/// The Sensors FMU's inputs `NAME_true`: the plant outputs `NAME` that the FOFTSMC controller
/// receives in the closed loop over `n` steps of 1 ms.
fn sensor_inputs(n: usize) -> Result<Table, String> {
    let (_, measured) = closed_loop::<FoftsmcFmu>(n, LOOP_STEP)?;
    let names = Unit::<Sensors>::new().names(Causality::Input);
    let columns = names
        .iter()
        .map(|name| {
            let plant_output = name.strip_suffix("_true").unwrap_or(name);
            measured.names.iter().position(|m| *m == plant_output).map(|i| i + 1).ok_or_else(|| {
                format!("Sensors input '{name}': the controller receives no plant output '{plant_output}'")
            })
        })
        .collect::<Result<Vec<usize>, String>>()?;
    let rows = measured.rows.iter().map(|row| with_time(row[0], columns.iter().map(|&i| row[i]).collect())).collect();
    Ok(Table { names, rows })
}

/// `t_k = k h`, as FMPy's simulate_fmu computes its communication points from start time 0.
fn communication_point(k: usize, h: f64) -> f64 {
    k as f64 * h
}

fn with_time(t: f64, values: Vec<f64>) -> Vec<f64> {
    std::iter::once(t).chain(values).collect()
}

/// The closed loop plant + controller `C` over `n` steps of `h` (Gauss-Seidel, controller
/// first: plant outputs at t_k -> controller doStep -> controller outputs -> plant doStep);
/// returns every input of the plant and of the controller at t_0 .. t_n, the unconnected ones
/// at their start values. Row k of the plant's inputs is the command applied over
/// [t_k, t_{k+1}); its last row repeats the last command (an importer never applies it).
pub fn closed_loop<C: Model>(n: usize, h: f64) -> Result<(Table, Table), String> {
    let mut plant = Unit::<AerialManipulatorFmu>::new();
    let mut controller = Unit::<C>::new();
    let (plant_inputs, controller_inputs) = (plant.names(Causality::Input), controller.names(Causality::Input));
    let plant_outputs = plant.names(Causality::Output);
    let controller_outputs = controller.names(Causality::Output);
    let to_controller: Vec<&str> = controller_inputs.iter().copied().filter(|n| plant_outputs.contains(n)).collect();
    let to_plant: Vec<&str> = plant_inputs.iter().copied().filter(|n| controller_outputs.contains(n)).collect();
    if to_plant.is_empty() || to_controller.is_empty() {
        return Err(format!("{}: nothing to connect to the plant", C::info().model_identifier));
    }

    plant.exit_initialization_mode(0.0)?;
    controller.set(&to_controller, &plant.read(&to_controller)?)?;
    controller.exit_initialization_mode(0.0)?;
    let (mut plant_rows, mut controller_rows) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
    for k in 0..=n {
        let t = communication_point(k, h);
        controller.set(&to_controller, &plant.read(&to_controller)?)?;
        controller_rows.push(with_time(t, controller.read(&controller_inputs)?));
        if k < n {
            let step = communication_point(k + 1, h) - t;
            controller.do_step(t, step)?;
            plant.set(&to_plant, &controller.read(&to_plant)?)?;
            plant_rows.push(with_time(t, plant.read(&plant_inputs)?));
            plant.do_step(t, step)?;
        } else {
            plant_rows.push(with_time(t, plant.read(&plant_inputs)?));
        }
    }
    Ok((Table { names: plant_inputs, rows: plant_rows }, Table { names: controller_inputs, rows: controller_rows }))
}

/// Model `M` alone, driven by `inputs` (rows at t_k = k h) as fmpy.simulate_fmu applies an
/// input file (see the module documentation); `inputs = None`: no inputs, `n` steps. Returns
/// every output at t_0 .. t_n.
pub fn driven<M: Model>(inputs: Option<&Table>, n: usize, h: f64) -> Result<Table, String> {
    let mut unit = Unit::<M>::new();
    let outputs = unit.names(Causality::Output);
    let apply = |unit: &mut Unit<M>, k: usize| -> Result<(), String> {
        let Some(table) = inputs else { return Ok(()) };
        let row = &table.rows[k];
        if row[0] != communication_point(k, h) {
            return Err(format!(
                "input row {k} is at t = {}, expected the communication point {}",
                row[0],
                k as f64 * h
            ));
        }
        unit.set(&table.names, &row[1..])
    };
    if inputs.is_some_and(|t| t.rows.len() != n + 1) {
        return Err(format!("expected {} input rows (t_0 .. t_{n})", n + 1));
    }
    apply(&mut unit, 0)?;
    unit.exit_initialization_mode(0.0)?;
    let mut rows = vec![with_time(0.0, unit.read(&outputs)?)];
    for k in 0..n {
        let (t, t_next) = (communication_point(k, h), communication_point(k + 1, h));
        apply(&mut unit, k)?;
        unit.do_step(t, t_next - t)?;
        rows.push(with_time(t_next, unit.read(&outputs)?));
    }
    Ok(Table { names: outputs, rows })
}

/// Inputs of the Oscillator: a 0.5 Hz sine force of 1 N, the brake on over [4 s, 6 s).
fn oscillator_inputs(n: usize, h: f64) -> Table {
    let rows = (0..=n)
        .map(|k| {
            let t = communication_point(k, h);
            vec![t, libm::sin(std::f64::consts::PI * t), if (4.0..6.0).contains(&t) { 1.0 } else { 0.0 }]
        })
        .collect();
    Table { names: vec!["force", "brake"], rows }
}

/// Everything of one model's package but the FMU.
#[derive(Debug, Clone)]
pub struct Package {
    pub model_identifier: &'static str,
    pub stop_time: f64,
    pub step: f64,
    pub inputs: Option<Table>,
    pub reference: Table,
    /// What the inputs are (for ReadMe.md).
    pub scenario: String,
}

fn controller_package<C: Model>() -> Result<Package, String> {
    let n = STEPS;
    let (_, inputs) = closed_loop::<C>(n, LOOP_STEP)?;
    let id = C::info().model_identifier;
    Ok(Package {
        model_identifier: id,
        stop_time: communication_point(n, LOOP_STEP),
        step: LOOP_STEP,
        reference: driven::<C>(Some(&inputs), n, LOOP_STEP)?,
        inputs: Some(inputs),
        scenario: format!(
            "The inputs are the plant outputs of the paper's closed loop (AerialManipulator + {id}, \
             default parameters: take-off towards hover at z = -1 m), recorded at every communication \
             point of 1 ms; the reference inputs `*_ref_in` are unused (built-in reference) and held at \
             their start values. The reference outputs are the controller's response to them, which is \
             its output in that closed loop."
        ),
    })
}

/// The package of the FMU `model_identifier`.
pub fn package(model_identifier: &str) -> Result<Package, String> {
    let n = STEPS;
    match model_identifier {
        "AerialManipulator" => {
            let (inputs, _) = closed_loop::<FoftsmcFmu>(n, LOOP_STEP)?;
            Ok(Package {
                model_identifier: "AerialManipulator",
                stop_time: communication_point(n, LOOP_STEP),
                step: LOOP_STEP,
                reference: driven::<AerialManipulatorFmu>(Some(&inputs), n, LOOP_STEP)?,
                inputs: Some(inputs),
                scenario: "The inputs F, tau_x, tau_y, tau_z are the commands of the FOFTSMC controller in \
                           the paper's closed loop (default parameters: take-off towards hover at z = -1 m), \
                           one per communication point of 1 ms; the joint inputs `q*_in, qd*_in, qdd*_in` are \
                           unused (built-in arm trajectory, which starts at 10 s) and held at their start values. \
                           The plant is open-loop here: a run of under 1 s keeps it near the closed loop's path."
                    .into(),
            })
        }
        "Foftsmc" => controller_package::<FoftsmcFmu>(),
        "Ftsmc" => controller_package::<FtsmcFmu>(),
        "Pid" => controller_package::<PidFmu>(),
        "Oscillator" => {
            let h = Oscillator::info().default_experiment.step_size;
            let inputs = oscillator_inputs(n, h);
            Ok(Package {
                model_identifier: "Oscillator",
                stop_time: communication_point(n, h),
                step: h,
                reference: driven::<Oscillator>(Some(&inputs), n, h)?,
                inputs: Some(inputs),
                scenario: "The input force is a sine of 1 N at 0.5 Hz, the Boolean input brake is true over \
                           [4 s, 6 s), both given at every communication point (the DefaultExperiment's 10 ms)."
                    .into(),
            })
        }
        "Sensors" => {
            let inputs = sensor_inputs(n)?;
            Ok(Package {
                model_identifier: "Sensors",
                stop_time: communication_point(n, LOOP_STEP),
                step: LOOP_STEP,
                reference: driven::<Sensors>(Some(&inputs), n, LOOP_STEP)?,
                inputs: Some(inputs),
                scenario: "The true values `NAME_true` are the plant outputs `NAME` of the paper's closed loop \
                           with FOFTSMC, one per communication point of 1 ms. With the FMU's default parameters \
                           (no noise, no bias, a sample at every communication point) every output equals its \
                           input: the package checks the pass-through and the sampling, not the noise."
                    .into(),
            })
        }
        other => Err(format!("no cross-check scenario for FMU '{other}': add one in fmu-pack/src/cross_check.rs")),
    }
}

impl Package {
    pub fn ref_opt(&self) -> String {
        format!("StartTime, 0\nStopTime, {}\nStepSize, {}\nRelTol, {REL_TOL}\n", self.stop_time, self.step)
    }

    pub fn readme(&self) -> String {
        let id = self.model_identifier;
        let mut text = format!(
            "# {id}: FMI 2.0 Co-Simulation, linux64\n\n\
             Exported by {TOOL} {TOOL_VERSION} (this repository's packager; the FMU is a Rust cdylib).\n\n\
             Simulation: 0 to {} s, communication step {} s (StepSize of `{id}_ref.opt`; it is also \
             what FMPy's simulate_fmu takes from the DefaultExperiment for this duration).\n\n",
            self.stop_time, self.step
        );
        text.push_str(&self.scenario);
        if self.inputs.is_some() {
            let _ = write!(
                text,
                "\n\n`{id}_in.csv` has one row per communication point t_k = k * {} s. Apply row 0 before \
                 fmi2ExitInitializationMode and row k at t_k before fmi2DoStep(t_k, t_(k+1) - t_k); the FMU \
                 holds its inputs over the step. A row lies exactly on each communication point, so \
                 linear interpolation and sample-and-hold read the same values; no two rows share a \
                 time (no input events). This is how fmpy.simulate_fmu applies an input file.",
                self.step
            );
        }
        let _ = write!(
            text,
            "\n\n`{id}_ref.csv` holds every output after fmi2ExitInitializationMode (t = 0) and after \
             every step, computed by the packager from the model code alone (the same equations, not \
             through an importer), in the shortest decimal form that reads back to the same double.\n\n\
             Check it with FMPy 0.3.32: `python -m fmpy.cross_check.validate_vendor_repo .` (the \
             layout), and `python -m fmpy.cross_check --fmus_dir fmus --simulate` (the Res column of \
             report.html: 100 %, no sample outside the tube; FMPy's result equals the reference bit for \
             bit). With `--result_dir`, FMPy first plots each result with plotly, which fails for 18 or \
             more outputs and needs kaleido.\n"
        );
        text
    }
}

/// `modelDescription.xml` of an FMU archive.
fn model_description_of(fmu: &[u8]) -> Result<String, String> {
    let mut zip = zip::ZipArchive::new(Cursor::new(fmu)).map_err(|e| format!("not a zip archive: {e}"))?;
    let mut file = zip.by_name("modelDescription.xml").map_err(|e| format!("no modelDescription.xml: {e}"))?;
    let mut text = String::new();
    file.read_to_string(&mut text).map_err(|e| format!("reading modelDescription.xml: {e}"))?;
    Ok(text)
}

/// The folder of one model's package under `out`.
pub fn model_dir(out: &Path, model_identifier: &str) -> PathBuf {
    out.join(format!("fmus/2.0/cs/{}/{TOOL}/{TOOL_VERSION}/{model_identifier}", crate::archive::PLATFORM))
}

fn write_file(path: &Path, bytes: &[u8], limit: u64) -> Result<(PathBuf, u64), String> {
    if bytes.len() as u64 > limit {
        return Err(format!("{} would be {} bytes, more than the cross-check's {limit}", path.display(), bytes.len()));
    }
    fs::write(path, bytes).map_err(|e| format!("writing {}: {e}", path.display()))?;
    Ok((path.to_path_buf(), bytes.len() as u64))
}

/// Writes the package of `entry` under `out`, with the FMU `fmus/<modelIdentifier>.fmu`,
/// which must hold the modelDescription.xml of the current code. Returns the files written.
pub fn write(entry: &Entry, fmus: &Path, out: &Path) -> Result<Vec<(PathBuf, u64)>, String> {
    let id = entry.model_identifier();
    let fmu_path = fmus.join(format!("{id}.fmu"));
    let fmu = fs::read(&fmu_path)
        .map_err(|e| format!("reading {}: {e} (write it first: fmu-pack build)", fmu_path.display()))?;
    let expected = fmi2_xml::model_description_xml(&entry.describe()?)?;
    if model_description_of(&fmu).map_err(|e| format!("{}: {e}", fmu_path.display()))? != expected {
        return Err(format!(
            "{} is stale: its modelDescription.xml is not the current one (run fmu-pack build)",
            fmu_path.display()
        ));
    }
    let package = package(id)?;
    let dir = model_dir(out, id);
    fs::create_dir_all(&dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let mut written = vec![write_file(&dir.join(format!("{id}.fmu")), &fmu, MAX_FMU_BYTES)?];
    written.push(write_file(&dir.join(format!("{id}_ref.csv")), package.reference.csv().as_bytes(), MAX_CSV_BYTES)?);
    if let Some(inputs) = &package.inputs {
        written.push(write_file(&dir.join(format!("{id}_in.csv")), inputs.csv().as_bytes(), MAX_CSV_BYTES)?);
    }
    written.push(write_file(&dir.join(format!("{id}_ref.opt")), package.ref_opt().as_bytes(), MAX_CSV_BYTES)?);
    written.push(write_file(&dir.join("ReadMe.md"), package.readme().as_bytes(), MAX_CSV_BYTES)?);
    Ok(written)
}

/// Every registered FMU's package.
pub fn write_all(fmus: &Path, out: &Path) -> Result<Vec<(PathBuf, u64)>, String> {
    registry::check()?;
    let mut written = Vec::new();
    for entry in registry::entries() {
        written.extend(write(&entry, fmus, out)?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: usize = 200;

    #[test]
    fn every_registered_fmu_has_a_package_within_the_limits() {
        for entry in registry::entries() {
            let p = package(entry.model_identifier()).unwrap();
            let outputs: Vec<&str> = entry
                .describe()
                .unwrap()
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .map(|v| v.name)
                .collect();
            assert_eq!(p.reference.names, outputs, "{}: only (and all) outputs", p.model_identifier);
            // FMPy keeps the step (at most 1000 steps) and its tube's 1000 points are the samples.
            assert_eq!(p.stop_time, communication_point(STEPS, p.step));
            assert_eq!(p.reference.rows.len(), 1000);
            assert!(p.reference.csv().len() as u64 <= MAX_CSV_BYTES);
            let inputs = p.inputs.as_ref().unwrap();
            assert!(inputs.csv().len() as u64 <= MAX_CSV_BYTES);
            assert!(p.reference.rows.iter().flatten().all(|v| v.is_finite()));
        }
    }

    /// The controller driven by the recorded plant outputs is the closed loop's controller.
    #[test]
    fn driven_controller_reproduces_the_closed_loop() {
        let (plant_inputs, controller_inputs) = closed_loop::<FoftsmcFmu>(N, LOOP_STEP).unwrap();
        let alone = driven::<FoftsmcFmu>(Some(&controller_inputs), N, LOOP_STEP).unwrap();
        for name in ["F", "tau_x", "tau_y", "tau_z"] {
            let command = alone.column(name).unwrap();
            // Row k of the plant's inputs is the command computed in step k: the output at t_(k+1).
            assert_eq!(&plant_inputs.column(name).unwrap()[..N], &command[1..], "{name}");
        }
        assert!(alone.column("F").unwrap()[N] > 20.0); // thrust near hover
    }

    #[test]
    fn inputs_lie_on_the_communication_points() {
        let (plant_inputs, _) = closed_loop::<PidFmu>(N, LOOP_STEP).unwrap();
        for (k, row) in plant_inputs.rows.iter().enumerate() {
            assert_eq!(row[0], communication_point(k, LOOP_STEP));
        }
        let mut shifted = plant_inputs.clone();
        shifted.rows[3][0] += 1e-9;
        let err = driven::<AerialManipulatorFmu>(Some(&shifted), N, LOOP_STEP).unwrap_err();
        assert!(err.contains("input row 3"), "{err}");
    }

    #[test]
    fn csv_round_trips_every_double() {
        let values = [0.1, 0.1 + 0.2, 32.89293f64.next_up(), -f64::MIN_POSITIVE, 1e300, 0.0, -0.0, 1.0 / 3.0];
        let table = Table { names: vec!["a"], rows: values.iter().map(|&v| vec![0.001, v]).collect() };
        let text = table.csv();
        let parsed: Vec<f64> = text.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
        assert_eq!(parsed.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), values.map(f64::to_bits));
        assert!(text.starts_with("time,a\n1e-3,1e-1\n"), "{text}");
    }

    #[test]
    fn a_stale_or_missing_fmu_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let entry = registry::select(&["Oscillator".to_string()]).unwrap()[0];
        let err = write(&entry, dir.path(), dir.path()).unwrap_err();
        assert!(err.contains("Oscillator.fmu") && err.contains("fmu-pack build"), "{err}");
        let stale =
            crate::archive::archive(&crate::archive::entries("Oscillator", "<fmiModelDescription/>", vec![])).unwrap();
        fs::write(dir.path().join("Oscillator.fmu"), stale).unwrap();
        let err = write(&entry, dir.path(), dir.path()).unwrap_err();
        assert!(err.contains("stale"), "{err}");
    }
}
