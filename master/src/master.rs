//! The fixed-step master: Gauss-Seidel (default) or Jacobi over FMUs in a stepping order, the
//! same algorithm as the FMPy master (`python/aerialfmu/cosim/master.py`), call for call, so
//! the two agree to the bit (checked by `tests/python/test_rust_master.py` and
//! `tests/python/test_native_engine.py`). The systems:
//!
//! - [`run`]: plant and controller, stepped controller first; every Real input is wired from
//!   the other FMU's Real output of the same name. Or the plant alone.
//! - [`run_with_sensors`]: plant, Sensors FMU and controller, stepped sensors, controller,
//!   plant; wired by the Sensors naming scheme (README, "The sensors"): for every Sensors input
//!   `NAME_true`, `plant.NAME -> sensors.NAME_true` and `sensors.NAME -> controller.NAME`; every
//!   other controller input from the plant output of the same name; the plant's inputs from
//!   the controller's outputs of the same name.
//!
//! Initialization: setupExperiment, start values and enterInitializationMode for each FMU;
//! then ([`Initialization::Exchange`], the default) every FMU's outputs are read, every FMU's
//! inputs set from them (in stepping order); then exitInitializationMode is called and the
//! outputs read again, FMU by FMU. [`Initialization::AfterExit`] skips the exchange and first
//! reads after exitInitializationMode, as FMPy's simulate_fmu and fmusim do; the FMUs compute
//! their outputs in InitializationMode, so in the default scenario both give the same bits.
//!
//! Per communication step k = 0..N-1 at `t = k h` (computed, not accumulated), Gauss-Seidel:
//! each FMU in stepping order sets its inputs from the latest outputs, steps `doStep(t, h)`
//! and reads its outputs; when k is a recorded step, one row at time `t` is taken just before
//! the last FMU (the plant) steps: plant outputs at t, the command computed at t.
//!
//! [`Algorithm::Jacobi`]: every FMU's inputs are set from the outputs of step k - 1, one row is
//! recorded, then every FMU steps and reads its outputs (the command reaches the plant one step
//! later). A last row at the stop time holds the last outputs of every FMU.
//!
//! The wiring is computed once. Every FMU's outputs are read with one fmi2GetReal into one
//! shared buffer, and outputs that are not wired only when a row will record them; an FMU's
//! inputs are set with one fmi2SetReal straight from that buffer when they lie in it as one
//! run (the usual case), else gathered first. Only the columns asked for (`Config::record`)
//! are read and recorded. Inside the loop nothing is allocated (`tests/no_allocation.rs`):
//! rows go into a buffer reserved for all of them up front.

use std::time::{Duration, Instant};

use crate::error::CallResult;
use crate::error::Error;
use crate::fmu::{Causality, Fmu, VarType, Variable};
use crate::instance::Instance;

/// Which FMU a `--set` applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Plant,
    Controller,
    Sensors,
}

impl Target {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Plant => "plant",
            Self::Controller => "controller",
            Self::Sensors => "sensors",
        }
    }
}

/// A start value, set after fmi2SetupExperiment and before fmi2EnterInitializationMode.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    pub target: Target,
    pub name: String,
    /// As written on the command line; parsed by the variable's type.
    pub value: String,
}

impl Setting {
    /// Parses `plant.NAME=VALUE`, `controller.NAME=VALUE` or `sensors.NAME=VALUE`.
    pub fn parse(spec: &str) -> Result<Self, Error> {
        let bad = || {
            Error::config(format!(
                "--set expects plant.NAME=VALUE, controller.NAME=VALUE or sensors.NAME=VALUE, got '{spec}'"
            ))
        };
        let (lhs, value) = spec.split_once('=').ok_or_else(bad)?;
        let (target, name) = lhs.split_once('.').ok_or_else(bad)?;
        let target = match target {
            "plant" => Target::Plant,
            "controller" => Target::Controller,
            "sensors" => Target::Sensors,
            _ => return Err(bad()),
        };
        if name.is_empty() {
            return Err(bad());
        }
        Ok(Self { target, name: name.to_owned(), value: value.trim().to_owned() })
    }
}

/// What the master does between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Initialization {
    /// Read every FMU's outputs and set every FMU's inputs from them (controller first).
    #[default]
    Exchange,
    /// Nothing: the first outputs are read after fmi2ExitInitializationMode.
    AfterExit,
}

impl Initialization {
    pub fn parse(s: &str) -> Result<Self, Error> {
        match s.trim() {
            "exchange" => Ok(Self::Exchange),
            "after-exit" => Ok(Self::AfterExit),
            other => Err(Error::config(format!("--initialization expects exchange or after-exit but got '{other}'"))),
        }
    }
}

/// The order of a communication step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Algorithm {
    /// Controller first, on the plant's outputs at t; the plant then on the new command.
    #[default]
    GaussSeidel,
    /// Both on the other's outputs of the previous step (a delay of one step in the loop).
    Jacobi,
}

impl Algorithm {
    pub fn parse(s: &str) -> Result<Self, Error> {
        match s.trim() {
            "gauss-seidel" => Ok(Self::GaussSeidel),
            "jacobi" => Ok(Self::Jacobi),
            other => Err(Error::config(format!("--algorithm expects gauss-seidel or jacobi but got '{other}'"))),
        }
    }
}

/// How the plant is hosted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlantInterface {
    /// Its Co-Simulation interface: `doStep` (the plant's own integrator).
    CoSimulation,
    /// Its FMI 2.0 Model Exchange interface, integrated between communication points by DOP853
    /// at this relative tolerance ([`crate::me`]).
    ModelExchange { rtol: f64 },
}

impl PlantInterface {
    /// `cs` or `me` (`rtol`: the ME relative tolerance, default
    /// [`crate::me::DEFAULT_RELATIVE_TOLERANCE`]).
    pub fn parse(s: &str, rtol: Option<f64>) -> Result<Self, Error> {
        match s {
            "cs" => Ok(Self::CoSimulation),
            "me" => Ok(Self::ModelExchange { rtol: rtol.unwrap_or(crate::me::DEFAULT_RELATIVE_TOLERANCE) }),
            _ => Err(Error::config(format!("unknown plant interface '{s}'; expected cs or me"))),
        }
    }
}

/// One simulation request.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// Stop time in s (the start time is 0).
    pub stop_time: f64,
    /// Communication step size h in s.
    pub step: f64,
    /// Record a row every this many steps (>= 1).
    pub record_every: usize,
    pub settings: Vec<Setting>,
    pub initialization: Initialization,
    pub algorithm: Algorithm,
    /// The recorded columns besides time, as `NAME` (the output of one FMU) or `unit.NAME`
    /// (a Real output of that FMU); `None`: every Real output of every FMU. A column is named
    /// `NAME` when no other recorded column has that name, else `unit.NAME`.
    pub record: Option<Vec<String>>,
    /// The plant's interface (default: Co-Simulation).
    pub plant_interface: PlantInterface,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            stop_time: 40.0,
            step: 1e-3,
            record_every: 1,
            settings: Vec::new(),
            initialization: Initialization::Exchange,
            algorithm: Algorithm::GaussSeidel,
            record: None,
            plant_interface: PlantInterface::CoSimulation,
        }
    }
}

impl Config {
    /// The number of communication steps N = round(stop / h); it must be whole (1e-9 relative).
    pub fn n_steps(&self) -> Result<usize, Error> {
        if !(self.step > 0.0 && self.step.is_finite()) {
            return Err(Error::config(format!("--step must be a positive number, got {:?}", self.step)));
        }
        if !(self.stop_time > 0.0 && self.stop_time.is_finite()) {
            return Err(Error::config(format!("--stop-time must be a positive number, got {:?}", self.stop_time)));
        }
        if self.record_every == 0 {
            return Err(Error::config("--record-every must be >= 1, got 0"));
        }
        let n = (self.stop_time / self.step).round();
        if n < 1.0 || (n * self.step - self.stop_time).abs() > 1e-9 * self.stop_time.max(1.0) {
            return Err(Error::config(format!(
                "--stop-time / --step = {:?} / {:?} = {:?} is not a whole number of steps",
                self.stop_time,
                self.step,
                self.stop_time / self.step
            )));
        }
        Ok(n as usize)
    }
}

/// The recorded trajectories, row-major: `data[r * names.len() + j]` is column `names[j]` of
/// row `r`; column 0 is `time`.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub names: Vec<String>,
    /// One per column; `s` for time, `1` (FMI's dimensionless) where no unit is declared.
    pub units: Vec<String>,
    pub data: Vec<f64>,
    /// Connections made, as "plant.x -> controller.x".
    pub connections: Vec<String>,
    pub n_steps: usize,
    /// Instantiate, setupExperiment, start values, initialization.
    pub init_time: Duration,
    /// The communication-step loop.
    pub loop_time: Duration,
    /// The ME plant's solver counts (None: a Co-Simulation plant).
    pub me_stats: Option<crate::me::MeStats>,
}

impl Recording {
    pub fn n_cols(&self) -> usize {
        self.names.len()
    }

    pub fn n_rows(&self) -> usize {
        self.data.len() / self.names.len()
    }

    pub fn row(&self, r: usize) -> &[f64] {
        let n = self.names.len();
        &self.data[r * n..(r + 1) * n]
    }

    /// The column called `name`, if recorded.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        Some((0..self.n_rows()).map(|r| self.row(r)[j]).collect())
    }
}

/// One FMU instance in the loop. Its outputs live in the loop's shared output buffer (one
/// `Vec<f64>` for every FMU) at `out_offset..out_offset + out_vrs.len()`.
struct Unit<'a> {
    role: Target,
    fmu: &'a Fmu,
    instance: Instance,
    /// Real variables read after each step: the outputs wired to another FMU first
    /// (`n_wired_out` of them), then the recorded ones.
    out_vrs: Vec<u32>,
    n_wired_out: usize,
    out_offset: usize,
    /// Wired inputs: value references, and where each value comes from.
    in_vrs: Vec<u32>,
    inputs: Inputs,
}

/// Where a unit's wired input values are in the shared output buffer, in `in_vrs` order.
enum Inputs {
    /// One contiguous run (the usual case: the source reads its wired outputs in the order of
    /// the destination's inputs): fmi2SetReal takes that slice, nothing is copied.
    Slice(std::ops::Range<usize>),
    /// Scattered: gathered into `buf` before each fmi2SetReal.
    Gather { src: Vec<usize>, buf: Vec<f64> },
}

impl Inputs {
    /// The cheapest form for inputs taken from `src` (indices into the shared output buffer).
    fn new(src: Vec<usize>) -> Self {
        match src.first() {
            Some(&first) if src.iter().enumerate().all(|(k, &s)| s == first + k) => {
                Self::Slice(first..first + src.len())
            }
            _ => Self::Gather { buf: vec![0.0; src.len()], src },
        }
    }
}

impl Unit<'_> {
    fn fail(&self, call: &str, t: f64, e: impl std::fmt::Display) -> Error {
        Error::runtime(format!("{} ({}): {call} returned {e} at t = {t:?}", self.role.as_str(), self.fmu.model_name()))
    }

    /// The error of a failed call at time `t`, naming the C function.
    fn check(&self, result: CallResult, t: f64) -> Result<(), Error> {
        result.map_err(|(call, e)| self.fail(call, t, e))
    }

    /// Reads the wired outputs into `outputs` (the shared buffer), and the recorded ones too
    /// when `all`.
    fn get_outputs(&mut self, outputs: &mut [f64], all: bool, t: f64) -> Result<(), Error> {
        let n = if all { self.out_vrs.len() } else { self.n_wired_out };
        if n > 0 {
            let out = &mut outputs[self.out_offset..self.out_offset + n];
            let result = self.instance.get_real(&self.out_vrs[..n], out);
            self.check(result, t)?;
        }
        Ok(())
    }

    /// Sets the wired inputs from `outputs` (the shared buffer).
    fn set_inputs(&mut self, outputs: &[f64], t: f64) -> Result<(), Error> {
        if self.in_vrs.is_empty() {
            return Ok(());
        }
        let values = match &mut self.inputs {
            Inputs::Slice(range) => &outputs[range.clone()],
            Inputs::Gather { src, buf } => {
                for (dst, &s) in buf.iter_mut().zip(src.iter()) {
                    *dst = outputs[s];
                }
                &buf[..]
            }
        };
        let result = self.instance.set_real(&self.in_vrs, values);
        self.check(result, t)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        let result = self.instance.do_step(t, h);
        self.check(result, t)
    }
}

/// A connection `src.name -> dst.name` between two FMUs of the system, by role.
#[derive(Debug, Clone, PartialEq)]
struct Connection {
    src: Target,
    src_var: String,
    dst: Target,
    dst_var: String,
}

impl Connection {
    fn new(src: Target, src_var: &str, dst: Target, dst_var: &str) -> Self {
        Self { src, src_var: src_var.to_owned(), dst, dst_var: dst_var.to_owned() }
    }
}

impl std::fmt::Display for Connection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{} -> {}.{}", self.src.as_str(), self.src_var, self.dst.as_str(), self.dst_var)
    }
}

fn real_output<'f>(fmu: &'f Fmu, name: &str) -> Option<&'f Variable> {
    fmu.variable(name).filter(|v| v.var_type == VarType::Real && v.causality == Causality::Output)
}

/// Every Real input of every FMU from the Real output of the same name of another FMU (in
/// stepping order of the destinations). An input that several FMUs could feed is an error.
fn connect_by_name(units: &[(Target, &Fmu)]) -> Result<Vec<Connection>, Error> {
    let mut connections = Vec::new();
    for &(dst, dst_fmu) in units {
        for input in dst_fmu.reals(Causality::Input) {
            let sources: Vec<Target> = units
                .iter()
                .filter(|&&(src, fmu)| src != dst && real_output(fmu, &input.name).is_some())
                .map(|&(src, _)| src)
                .collect();
            match sources.as_slice() {
                [] => {}
                [src] => connections.push(Connection::new(*src, &input.name, dst, &input.name)),
                _ => {
                    let names: Vec<&str> = sources.iter().map(|s| s.as_str()).collect();
                    return Err(Error::config(format!(
                        "input {}.{} matches outputs of several FMUs ({})",
                        dst.as_str(),
                        input.name,
                        names.join(", ")
                    )));
                }
            }
        }
    }
    Ok(connections)
}

/// The Sensors naming scheme (module documentation), as the FMPy study engine wires it
/// (`python/aerialfmu/study/run.py::sensors_connections`).
fn connect_through_sensors(plant: &Fmu, sensors: &Fmu, controller: &Fmu) -> Result<Vec<Connection>, Error> {
    let mut measured: Vec<&str> =
        sensors.reals(Causality::Input).filter_map(|v| v.name.strip_suffix("_true")).collect();
    measured.sort_unstable();
    let mut connections = Vec::new();
    for &name in &measured {
        if real_output(plant, name).is_none() {
            return Err(Error::config(format!(
                "the Sensors FMU measures '{name}' (input {name}_true) but the plant ({}) has no Real output '{name}'",
                plant.model_name()
            )));
        }
        connections.push(Connection::new(Target::Plant, name, Target::Sensors, &format!("{name}_true")));
    }
    for input in controller.reals(Causality::Input) {
        let name = input.name.as_str();
        if measured.binary_search(&name).is_ok() {
            if real_output(sensors, name).is_none() {
                return Err(Error::config(format!(
                    "the Sensors FMU has the input {name}_true but no Real output '{name}'"
                )));
            }
            connections.push(Connection::new(Target::Sensors, name, Target::Controller, name));
        } else if real_output(plant, name).is_some() {
            connections.push(Connection::new(Target::Plant, name, Target::Controller, name));
        }
    }
    for input in plant.reals(Causality::Input) {
        if real_output(controller, &input.name).is_some() {
            connections.push(Connection::new(Target::Controller, &input.name, Target::Plant, &input.name));
        }
    }
    Ok(connections)
}

/// Loads `plant` (and `controller`, if given) and runs `config` (see [`run`]).
pub fn run_files(
    plant: &std::path::Path,
    controller: Option<&std::path::Path>,
    config: &Config,
) -> Result<Recording, Error> {
    let plant = Fmu::load(plant)?;
    let controller = controller.map(Fmu::load).transpose()?;
    run(&plant, controller.as_ref(), config)
}

/// Runs the closed loop of `plant` and `controller`, stepped controller first and wired by
/// name, or `plant` alone (module documentation).
pub fn run(plant: &Fmu, controller: Option<&Fmu>, config: &Config) -> Result<Recording, Error> {
    let mut units = Vec::with_capacity(2);
    units.extend(controller.map(|c| (Target::Controller, c)));
    units.push((Target::Plant, plant));
    let connections = connect_by_name(&units)?;
    run_system(&units, &connections, config)
}

/// Runs plant, Sensors FMU and controller, stepped sensors, controller, plant and wired by
/// the Sensors naming scheme (module documentation).
pub fn run_with_sensors(plant: &Fmu, sensors: &Fmu, controller: &Fmu, config: &Config) -> Result<Recording, Error> {
    let connections = connect_through_sensors(plant, sensors, controller)?;
    let units = [(Target::Sensors, sensors), (Target::Controller, controller), (Target::Plant, plant)];
    run_system(&units, &connections, config)
}

/// The recorded columns as (unit index, variable): `config.record`, or every Real output of
/// the plant and then of the others in stepping order.
fn recorded_columns<'f>(units: &[(Target, &'f Fmu)], config: &Config) -> Result<Vec<(usize, &'f Variable)>, Error> {
    let Some(record) = &config.record else {
        let plant_first = (0..units.len())
            .filter(|&i| units[i].0 == Target::Plant)
            .chain((0..units.len()).filter(|&i| units[i].0 != Target::Plant));
        return Ok(plant_first.flat_map(|i| units[i].1.reals(Causality::Output).map(move |v| (i, v))).collect());
    };
    let mut columns = Vec::with_capacity(record.len());
    for item in record {
        let prefixed = item
            .split_once('.')
            .and_then(|(role, name)| units.iter().position(|(r, _)| r.as_str() == role).map(|i| (i, name)));
        if let Some((i, name)) = prefixed {
            let var = units[i].1.lookup(units[i].0.as_str(), name)?;
            if var.var_type != VarType::Real {
                return Err(Error::config(format!("--record {item}: only Real variables are recorded")));
            }
            columns.push((i, var));
            continue;
        }
        let owners: Vec<usize> = (0..units.len()).filter(|&i| real_output(units[i].1, item).is_some()).collect();
        match owners.as_slice() {
            [i] => columns.push((*i, real_output(units[*i].1, item).expect("owner"))),
            [] => return Err(Error::config(format!("--record {item}: no FMU has a Real output '{item}'"))),
            _ => {
                return Err(Error::config(format!(
                    "--record {item}: an output of several FMUs; write {}.{item}",
                    units[owners[0]].0.as_str()
                )));
            }
        }
    }
    Ok(columns)
}

/// Runs `units` (in stepping order; the last one is the plant) wired by `connections`.
fn run_system(units: &[(Target, &Fmu)], connections: &[Connection], config: &Config) -> Result<Recording, Error> {
    let n_steps = config.n_steps()?;
    let h = config.step;
    let index = |role: Target| units.iter().position(|&(r, _)| r == role);
    // Resolve every --set and --record before instantiating anything, so a typo costs nothing.
    let mut settings = Vec::with_capacity(config.settings.len());
    for s in &config.settings {
        let i = index(s.target).ok_or_else(|| {
            Error::config(format!("--set {}.{} given but no --{}", s.target.as_str(), s.name, s.target.as_str()))
        })?;
        let var = units[i].1.lookup(s.target.as_str(), &s.name)?;
        settings.push((i, var.clone(), parse_value(s, var)?));
    }
    let columns = recorded_columns(units, config)?;

    let t_init = Instant::now();
    let mut loop_units = Vec::with_capacity(units.len());
    for &(role, fmu) in units {
        loop_units.push(new_unit(role, fmu, config.plant_interface)?);
    }
    let mut units = loop_units;
    let mut labels = Vec::with_capacity(connections.len());
    // Each wired input as (source unit, index in its out_vrs), per destination unit.
    let mut in_src: Vec<Vec<(usize, usize)>> = vec![Vec::new(); units.len()];
    for c in connections {
        let (src, dst) = (index(c.src).expect("wired FMU"), index(c.dst).expect("wired FMU"));
        let out = real_output(units[src].fmu, &c.src_var).expect("wired output");
        let input = units[dst].fmu.variable(&c.dst_var).expect("wired input");
        let pos = read_position(&mut units[src], out.value_reference);
        units[dst].in_vrs.push(input.value_reference);
        in_src[dst].push((src, pos));
        labels.push(c.to_string());
    }
    for u in &mut units {
        u.n_wired_out = u.out_vrs.len();
    }
    // Columns: time, then the recorded variables; a name two columns share is prefixed by the role.
    let columns_at: Vec<(usize, usize)> =
        columns.iter().map(|&(i, v)| (i, read_position(&mut units[i], v.value_reference))).collect();
    // The shared output buffer: every unit's out_vrs values, unit after unit.
    let mut n_outputs = 0;
    for u in &mut units {
        u.out_offset = n_outputs;
        n_outputs += u.out_vrs.len();
    }
    let mut outputs = vec![0.0; n_outputs];
    for (u, src) in in_src.into_iter().enumerate() {
        let src = src.into_iter().map(|(s, pos)| units[s].out_offset + pos).collect();
        units[u].inputs = Inputs::new(src);
    }
    let plan = row_runs(columns_at.iter().map(|&(i, pos)| units[i].out_offset + pos));
    let mut names = vec!["time".to_owned()];
    let mut units_of_columns = vec!["s".to_owned()];
    for &(i, v) in &columns {
        let clash = columns.iter().filter(|(_, w)| w.name == v.name).count() > 1;
        names.push(if clash { format!("{}.{}", units[i].role.as_str(), v.name) } else { v.name.clone() });
        units_of_columns.push(v.unit.clone().unwrap_or_else(|| "1".to_owned()));
    }

    // Initialization, as the FMPy master does it.
    for (i, u) in units.iter_mut().enumerate() {
        let result = u.instance.setup_experiment(0.0);
        u.check(result, 0.0)?;
        for (_, var, value) in settings.iter().filter(|(target, _, _)| *target == i) {
            set_start_value(u, var, *value)?;
        }
        let result = u.instance.enter_initialization_mode(0.0);
        u.check(result, 0.0)?;
    }
    if units.len() > 1 && config.initialization == Initialization::Exchange {
        for u in &mut units {
            u.get_outputs(&mut outputs, true, 0.0)?;
        }
        for u in &mut units {
            u.set_inputs(&outputs, 0.0)?;
        }
    }
    for u in &mut units {
        let result = u.instance.exit_initialization_mode();
        u.check(result, 0.0)?;
        u.get_outputs(&mut outputs, true, 0.0)?;
    }

    let n_cols = names.len();
    let n_rows = n_steps / config.record_every + 1 + usize::from(n_steps % config.record_every != 0);
    let mut data: Vec<f64> = Vec::with_capacity(n_rows * n_cols);
    let init_time = t_init.elapsed();

    let t_loop = Instant::now();
    step_loop(&mut units, &mut outputs, &mut data, &plan, config, n_steps)?;
    let t = n_steps as f64 * h;
    record(&mut data, config.stop_time, &plan, &outputs);
    let loop_time = t_loop.elapsed();
    debug_assert_eq!(data.len(), n_rows * n_cols);

    let me_stats = units.iter().find_map(|u| u.instance.me_stats());
    for u in &mut units {
        let result = u.instance.terminate();
        u.check(result, t)?;
    }
    Ok(Recording { names, units: units_of_columns, data, connections: labels, n_steps, init_time, loop_time, me_stats })
}

/// The communication steps 0..n_steps (module documentation), appending the recorded rows
/// but the last to `data`. Its own function, never inlined, so that a profile can isolate the
/// loop (`scripts/callgrind_master_share` counts its instructions).
#[inline(never)]
fn step_loop(
    units: &mut [Unit<'_>],
    outputs: &mut [f64],
    data: &mut Vec<f64>,
    plan: &[std::ops::Range<usize>],
    config: &Config,
    n_steps: usize,
) -> Result<(), Error> {
    let h = config.step;
    // Outputs that are not wired are read only when a row will record them: the row at step k
    // takes the outputs of step k of the FMUs before the last and those of step k - 1 of the
    // last; the row at the stop time (step n_steps) those of step n_steps - 1 of every FMU.
    // Step k records a row when k is a multiple of record_every (or k = n_steps, after the
    // loop): `phase` = k mod record_every, counted rather than divided every step.
    let every = config.record_every;
    let mut phase = 0;
    let last = units.len() - 1;
    let jacobi = config.algorithm == Algorithm::Jacobi;
    for k in 0..n_steps {
        let t = k as f64 * h;
        let row_now = phase == 0;
        phase = if phase + 1 == every { 0 } else { phase + 1 };
        let row_next = phase == 0 || k + 1 == n_steps;
        if jacobi {
            for u in units.iter_mut() {
                u.set_inputs(outputs, t)?;
            }
            if row_now {
                record(data, t, plan, outputs);
            }
            for u in units.iter_mut() {
                u.do_step(t, h)?;
            }
            for u in units.iter_mut() {
                u.get_outputs(outputs, row_next, t)?;
            }
            continue;
        }
        for (i, u) in units.iter_mut().enumerate() {
            u.set_inputs(outputs, t)?;
            if i == last && row_now {
                record(data, t, plan, outputs);
            }
            u.do_step(t, h)?;
            let read_all = if i == last { row_next } else { row_now || k + 1 == n_steps };
            u.get_outputs(outputs, read_all, t)?;
        }
    }
    Ok(())
}

fn new_unit(role: Target, fmu: &Fmu, plant_interface: PlantInterface) -> Result<Unit<'_>, Error> {
    let instance = match (role, plant_interface) {
        (Target::Plant, PlantInterface::ModelExchange { rtol }) => fmu.instantiate_me(role.as_str(), rtol)?,
        _ => fmu.instantiate(role.as_str())?,
    };
    Ok(Unit {
        role,
        fmu,
        instance,
        out_vrs: Vec::new(),
        n_wired_out: 0,
        out_offset: 0,
        in_vrs: Vec::new(),
        inputs: Inputs::Slice(0..0),
    })
}

/// The index of `vr` in `u.out_vrs`, appended if absent.
fn read_position(u: &mut Unit<'_>, vr: u32) -> usize {
    u.out_vrs.iter().position(|&r| r == vr).unwrap_or_else(|| {
        u.out_vrs.push(vr);
        u.out_vrs.len() - 1
    })
}

/// The recorded values' indices in the shared output buffer, in column order, as runs of
/// consecutive indices (one copy per run).
fn row_runs(indices: impl Iterator<Item = usize>) -> Vec<std::ops::Range<usize>> {
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    for p in indices {
        match runs.last_mut() {
            Some(run) if run.end == p => run.end += 1,
            _ => runs.push(p..p + 1),
        }
    }
    runs
}

/// Appends one row: `t`, then the recorded values (`plan`: runs of their indices in
/// `outputs`, see [`row_runs`]). The row fits in `data`'s reserved capacity.
#[inline]
fn record(data: &mut Vec<f64>, t: f64, plan: &[std::ops::Range<usize>], outputs: &[f64]) {
    data.push(t);
    for run in plan {
        data.extend_from_slice(&outputs[run.clone()]);
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

fn parse_value(s: &Setting, var: &Variable) -> Result<Value, Error> {
    let what = format!("--set {}.{}={}", s.target.as_str(), s.name, s.value);
    if !matches!(var.causality, Causality::Parameter | Causality::Input) {
        return Err(Error::config(format!(
            "{what}: '{}' has causality {}; only parameters and inputs can be set",
            var.name,
            var.causality.as_str()
        )));
    }
    let bad = |ty: &str| Error::config(format!("{what}: expected {ty} value for '{}' but got '{}'", var.name, s.value));
    match var.var_type {
        VarType::Real => s.value.parse::<f64>().map(Value::Real).map_err(|_| bad("a Real")),
        VarType::Integer | VarType::Enumeration => {
            s.value.parse::<i32>().map(Value::Integer).map_err(|_| bad("an Integer"))
        }
        VarType::Boolean => match s.value.as_str() {
            "true" | "1" => Ok(Value::Boolean(true)),
            "false" | "0" => Ok(Value::Boolean(false)),
            _ => Err(bad("a Boolean (true/false/1/0)")),
        },
        VarType::String => Err(Error::config(format!("{what}: String variables are not supported by --set"))),
        VarType::Other => {
            Err(Error::config(format!("{what}: variables of this FMI 3.0 type are not supported by --set")))
        }
    }
}

fn set_start_value(u: &mut Unit<'_>, var: &Variable, value: Value) -> Result<(), Error> {
    let vr = [var.value_reference];
    let result = match value {
        Value::Real(x) => u.instance.set_real(&vr, &[x]),
        Value::Integer(i) => u.instance.set_integer(&vr, &[i]),
        Value::Boolean(b) => u.instance.set_boolean(&vr, &[b]),
    };
    result.map_err(|(call, e)| u.fail(&format!("{call} of '{}'", var.name), 0.0, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_in_one_run_are_a_slice_else_gathered() {
        assert!(matches!(Inputs::new(vec![3, 4, 5]), Inputs::Slice(r) if r == (3..6)));
        for scattered in [vec![3, 5], vec![4, 3], vec![2, 2]] {
            match Inputs::new(scattered.clone()) {
                Inputs::Gather { src, buf } => assert_eq!((src, buf.len()), (scattered.clone(), scattered.len())),
                Inputs::Slice(r) => panic!("{scattered:?} taken as the run {r:?}"),
            }
        }
    }

    #[test]
    fn row_runs_merge_consecutive_indices_in_column_order() {
        assert_eq!(row_runs([0, 1, 2, 7, 8, 4].into_iter()), vec![0..3, 7..9, 4..5]);
        assert_eq!(row_runs([5, 5].into_iter()), vec![5..6, 5..6]);
        assert!(row_runs(std::iter::empty()).is_empty());
    }
}
