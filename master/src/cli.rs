//! The `fmu-master` command line.

use std::path::PathBuf;
use std::time::Instant;

use crate::error::Error;
use crate::floor::{FloorNs, ReplayInputs};
use crate::fmu::Fmu;
use crate::master::{Algorithm, Config, Initialization, PlantInterface, Setting};

pub const HELP: &str = "\
fmu-master: a native FMI 2.0 / 3.0 Co-Simulation master (fixed step; Gauss-Seidel: controller, then plant; or Jacobi)

USAGE:
    fmu-master run --plant FILE.fmu [--controller FILE.fmu [--sensors FILE.fmu]] [OPTIONS]
    fmu-master bench [--plant FILE.fmu] [--controllers A.fmu,B.fmu,...] [OPTIONS]
    fmu-master --help

RUN OPTIONS:
    --plant FILE.fmu         the plant FMU (stepped alone when no --controller is given)
    --controller FILE.fmu    the controller FMU; its inputs are fed from the plant outputs of
                             the same name, the plant inputs from its outputs of the same name
    --sensors FILE.fmu       a Sensors FMU between plant and controller (stepped sensors, controller,
                             plant): plant.NAME -> sensors.NAME_true, sensors.NAME -> controller.NAME
                             for each Sensors input NAME_true; needs --controller
    --stop-time T            stop time in s [default: 40]
    --step H                 communication step size in s [default: 1e-3]
    --record-every K         record a row every K steps (and at the stop time) [default: 1]
    --set plant.NAME=VALUE   start value of a parameter or input (repeatable; also controller.NAME=VALUE,
                             sensors.NAME=VALUE)
    --record LIST            comma-separated columns to record, NAME (an output of one FMU) or
                             unit.NAME (plant, controller, sensors) [default: every Real output]
    --algorithm ALG          gauss-seidel (controller, then plant on the new command) or jacobi
                             (both on the other's outputs of the previous step) [default: gauss-seidel]
    --initialization MODE    exchange: in Initialization Mode, read the outputs and set the inputs
                             (controller, then plant); after-exit: first read after
                             fmi2ExitInitializationMode, as FMPy's simulate_fmu does [default: exchange]
    --plant-interface IF     cs: the plant's fmi2DoStep (its own RK4); me: its FMI 2.0 Model Exchange
                             interface, integrated between communication points by DOP853
                             (differential-equations crate), stopping at its time events [default: cs]
    --me-tolerance RTOL      DOP853's relative tolerance for --plant-interface me (absolute: RTOL x
                             each state's nominal) [default: 1e-12]
    --out FILE.csv           write the recorded columns (exact floats)

BENCH OPTIONS:
    --plant FILE.fmu         [default: dist/AerialManipulator.fmu]
    --controllers LIST       comma-separated controller FMUs [default: dist/Foftsmc.fmu,dist/Ftsmc.fmu,dist/Pid.fmu]
    --repeat N               runs per controller, the fastest is reported [default: 3]
    --floor                  also measure the FMU-compute floor in this process, interleaved with the
                             loops (floor::ReplayInputs: each FMU replays the inputs it got at every
                             step of one run, alone and both in turn); prints the loop's share of
                             the floor, fastest floor / fastest loop, against 85 %
    --stop-time, --step, --record-every, --record as for run

Gauss-Seidel step k = 0..N-1 at t = k h: controller inputs <- plant outputs; controller.doStep(t, h);
plant inputs <- controller outputs; a row at t (plant outputs at t, the command computed at t);
plant.doStep(t, h). Jacobi: both inputs <- the other's outputs of step k - 1; a row at t; both step.
A last row at the stop time holds the last outputs.

EXIT CODES: 0 success, 1 failure while loading or running (e.g. missing file), 2 bad request
(unknown option or variable, bad value).
";

/// Runs the command line `args` (without the program name); returns the exit code.
pub fn main(args: &[String]) -> i32 {
    crate::fmu_log::install();
    match dispatch(args) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("fmu-master: error: {e}");
            e.exit_code()
        }
    }
}

fn dispatch(args: &[String]) -> Result<(), Error> {
    match args.first().map(String::as_str) {
        None | Some("-h" | "--help" | "help") => {
            print!("{HELP}");
            Ok(())
        }
        Some("run") => run_cmd(&args[1..]),
        Some("bench") => bench_cmd(&args[1..]),
        Some(other) => Err(Error::config(format!("unknown command '{other}' (expected run or bench; see --help)"))),
    }
}

/// Options of `run` and `bench`.
#[derive(Debug, Default)]
struct Options {
    plant: Option<PathBuf>,
    controller: Option<PathBuf>,
    sensors: Option<PathBuf>,
    controllers: Option<Vec<PathBuf>>,
    /// `--floor`: measure the FMU-compute floor too.
    floor: bool,
    out: Option<PathBuf>,
    repeat: usize,
    help: bool,
    config: Config,
    plant_interface: Option<String>,
    me_tolerance: Option<f64>,
}

fn parse_options(args: &[String], bench: bool) -> Result<Options, Error> {
    let mut o = Options { repeat: 3, ..Options::default() };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let (key, inline) = match arg.split_once('=') {
            Some((k, v)) if k.starts_with("--") => (k, Some(v.to_owned())),
            _ => (arg.as_str(), None),
        };
        if key == "-h" || key == "--help" {
            o.help = true;
            continue;
        }
        let mut value = || -> Result<String, Error> {
            inline.clone().or_else(|| it.next().cloned()).ok_or_else(|| Error::config(format!("{key} needs a value")))
        };
        match (key, bench) {
            ("--plant", _) => o.plant = Some(value()?.into()),
            ("--controller", false) => o.controller = Some(value()?.into()),
            ("--sensors", false) => o.sensors = Some(value()?.into()),
            ("--record", _) => {
                o.config.record =
                    Some(value()?.split(',').map(str::trim).filter(|s| !s.is_empty()).map(str::to_owned).collect())
            }
            ("--controllers", true) => {
                o.controllers = Some(value()?.split(',').filter(|s| !s.is_empty()).map(PathBuf::from).collect())
            }
            ("--out", false) => o.out = Some(value()?.into()),
            ("--set", false) => o.config.settings.push(Setting::parse(&value()?)?),
            ("--stop-time", _) => o.config.stop_time = number(key, &value()?)?,
            ("--step", _) => o.config.step = number(key, &value()?)?,
            ("--record-every", _) => o.config.record_every = count(key, &value()?)?,
            ("--algorithm", _) => o.config.algorithm = Algorithm::parse(&value()?)?,
            ("--initialization", _) => o.config.initialization = Initialization::parse(&value()?)?,
            ("--plant-interface", _) => o.plant_interface = Some(value()?),
            ("--me-tolerance", _) => o.me_tolerance = Some(number(key, &value()?)?),
            ("--repeat", true) => o.repeat = count(key, &value()?)?,
            ("--floor", true) => {
                if inline.is_some() {
                    return Err(Error::config("--floor takes no value"));
                }
                o.floor = true;
            }
            _ => {
                let cmd = if bench { "bench" } else { "run" };
                return Err(Error::config(format!("unknown option '{arg}' for {cmd} (see --help)")));
            }
        }
    }
    if o.plant_interface.is_some() || o.me_tolerance.is_some() {
        if o.plant_interface.as_deref() != Some("me") && o.me_tolerance.is_some() {
            return Err(Error::config("--me-tolerance needs --plant-interface me"));
        }
        o.config.plant_interface = PlantInterface::parse(o.plant_interface.as_deref().unwrap_or("cs"), o.me_tolerance)?;
    }
    Ok(o)
}

fn number(key: &str, s: &str) -> Result<f64, Error> {
    s.trim().parse().map_err(|_| Error::config(format!("{key} expects a number but got '{s}'")))
}

/// The share of the FMU-compute floor a loop reaches, the target of issue 23.
pub const FLOOR_SHARE_TARGET: f64 = 0.85;

fn count(key: &str, s: &str) -> Result<usize, Error> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(Error::config(format!("{key} expects a whole number >= 1 but got '{s}'"))),
    }
}

fn run_cmd(args: &[String]) -> Result<(), Error> {
    let o = parse_options(args, false)?;
    if o.help {
        print!("{HELP}");
        return Ok(());
    }
    let plant = o.plant.ok_or_else(|| Error::config("run needs --plant FILE.fmu (see --help)"))?;
    let wall = Instant::now();
    let rec = match (&o.sensors, &o.controller) {
        (None, controller) => crate::master::run_files(&plant, controller.as_deref(), &o.config)?,
        (Some(_), None) => return Err(Error::config("--sensors needs --controller (see --help)")),
        (Some(sensors), Some(controller)) => {
            let (plant, sensors, controller) = (Fmu::load(&plant)?, Fmu::load(sensors)?, Fmu::load(controller)?);
            crate::master::run_with_sensors(&plant, &sensors, &controller, &o.config)?
        }
    };
    let sim_wall = wall.elapsed();
    if let Some(out) = &o.out {
        crate::csv::write_csv(&rec, out)?;
    }
    let total = wall.elapsed().as_secs_f64();
    let sim = sim_wall.as_secs_f64();
    println!(
        "{} steps of {:?} s to t = {:?} s; {} connections; {} rows x {} columns{}",
        rec.n_steps,
        o.config.step,
        o.config.stop_time,
        rec.connections.len(),
        rec.n_rows(),
        rec.n_cols(),
        o.out.as_ref().map(|p| format!(" -> {}", p.display())).unwrap_or_default()
    );
    println!(
        "wall time {sim:.3} s (load+init {:.3} s, loop {:.3} s; {total:.3} s with CSV); \
         real-time factor {:.0}x (loop only {:.0}x)",
        sim - rec.loop_time.as_secs_f64(),
        rec.loop_time.as_secs_f64(),
        o.config.stop_time / sim,
        o.config.stop_time / rec.loop_time.as_secs_f64()
    );
    if let (Some(stats), PlantInterface::ModelExchange { rtol }) = (rec.me_stats, o.config.plant_interface) {
        println!(
            "ME plant (DOP853, rtol {rtol:e}): {} solver steps, {} derivative evaluations, {} events",
            stats.steps, stats.rhs_evaluations, stats.events
        );
    }
    Ok(())
}

fn bench_cmd(args: &[String]) -> Result<(), Error> {
    let o = parse_options(args, true)?;
    if o.help {
        print!("{HELP}");
        return Ok(());
    }
    let plant_path = o.plant.unwrap_or_else(|| "dist/AerialManipulator.fmu".into());
    let controllers = o
        .controllers
        .unwrap_or_else(|| ["Foftsmc", "Ftsmc", "Pid"].iter().map(|n| format!("dist/{n}.fmu").into()).collect());
    let plant = Fmu::load(&plant_path)?;
    let n_steps = o.config.n_steps()?;
    println!(
        "plant {} ({}), {n_steps} steps of {:?} s to {:?} s, record every {}, best of {}",
        plant.model_name(),
        plant_path.display(),
        o.config.step,
        o.config.stop_time,
        o.config.record_every,
        o.repeat
    );
    let record = o.config.record.as_ref().map_or_else(|| "every Real output".to_owned(), |r| r.join(","));
    println!("recorded: {record}");
    println!(
        "{:<12} {:>10} {:>10} {:>10} {:>12} {:>12} {:>10} {:>8} {:>10} {:>8} {:>10} {:>8}",
        "controller",
        "load [s]",
        "init [s]",
        "loop [s]",
        "wall [s]",
        "RTF [x]",
        "floor [s]",
        "share",
        "alt. [s]",
        "share",
        "calls [s]",
        "share"
    );
    for path in &controllers {
        let t_load = Instant::now();
        let controller = Fmu::load(path)?;
        let load = t_load.elapsed().as_secs_f64();
        let replay = if o.floor { Some(ReplayInputs::record(&plant, &controller, &o.config)?) } else { None };
        let mut best: Option<(f64, f64)> = None;
        let mut floor: Option<FloorNs> = None;
        // Loops and floor replays alternate, so that both see the machine in the same state.
        for _ in 0..o.repeat {
            let rec = crate::master::run(&plant, Some(&controller), &o.config)?;
            let (init, lp) = (rec.init_time.as_secs_f64(), rec.loop_time.as_secs_f64());
            if best.is_none_or(|(bi, bl)| init + lp < bi + bl) {
                best = Some((init, lp));
            }
            if let Some(replay) = &replay {
                let round = replay.time()?;
                floor = Some(floor.map_or(round, |f| f.min(round)));
            }
        }
        let (init, lp) = best.expect("repeat >= 1");
        let wall = init + lp;
        let seconds = |ns: f64| ns * 1e-9 * n_steps as f64;
        let cells = |ns: Option<f64>| match ns {
            Some(ns) => (format!("{:.4}", seconds(ns)), format!("{:.1} %", 100.0 * seconds(ns) / lp)),
            None => ("-".to_owned(), "-".to_owned()),
        };
        let (floor_col, share_col) = cells(floor.map(|f| f.isolated()));
        let (alt_col, alt_share_col) = cells(floor.map(|f| f.alternating));
        let (calls_col, calls_share_col) = cells(floor.map(|f| f.all_calls));
        println!(
            "{:<12} {load:>10.4} {init:>10.4} {lp:>10.4} {wall:>12.4} {:>12.0} {floor_col:>10} {share_col:>8} \
             {alt_col:>10} {alt_share_col:>8} {calls_col:>10} {calls_share_col:>8}",
            controller.model_name(),
            o.config.stop_time / wall
        );
        if let Some(f) = floor {
            println!(
                "{:<12} floor per step: plant {:.0} ns + {} {:.0} ns alone = {:.0} ns; alternately {:.0} ns; \
                 with the loop's set and get calls {:.0} ns",
                "",
                f.plant,
                controller.model_name(),
                f.controller,
                f.isolated(),
                f.alternating,
                f.all_calls
            );
        }
    }
    println!("wall = init + loop (instantiate .. last doStep, in memory); RTF = stop time / wall");
    if o.floor {
        println!(
            "floor = fmi2DoStep ns per step x {n_steps} steps, the fastest of {} replays of one run's inputs \
             interleaved with the loops, less the set calls: each FMU alone (floor), or both in turn as in \
             the loop (alt.); calls = both in turn with the loop's set and get calls, nothing subtracted \
             (the loop without the master's own code); share = floor / fastest loop (target: {:.0} % or more)",
            o.repeat,
            100.0 * FLOOR_SHARE_TARGET
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_owned).collect()
    }

    #[test]
    fn parses_run_options() {
        let o = parse_options(
            &args("--plant p.fmu --controller c.fmu --sensors s.fmu --stop-time=2 --step 0.01 --record-every 10 --set plant.m=1.5 --record x,controller.x_r --out r.csv"),
            false,
        )
        .unwrap();
        assert_eq!(o.plant.unwrap(), PathBuf::from("p.fmu"));
        assert_eq!(o.controller.unwrap(), PathBuf::from("c.fmu"));
        assert_eq!(o.sensors.unwrap(), PathBuf::from("s.fmu"));
        assert_eq!(o.config.record, Some(vec!["x".to_owned(), "controller.x_r".to_owned()]));
        assert_eq!(o.config.stop_time, 2.0);
        assert_eq!(o.config.step, 0.01);
        assert_eq!(o.config.record_every, 10);
        assert_eq!(o.config.settings[0].name, "m");
        assert_eq!(o.out.unwrap(), PathBuf::from("r.csv"));
    }

    #[test]
    fn parses_bench_floor_and_record() {
        let o = parse_options(&args("--floor --record plant.x,x_r"), true).unwrap();
        assert!(o.floor);
        assert_eq!(o.config.record, Some(vec!["plant.x".to_owned(), "x_r".to_owned()]));
        assert!(!parse_options(&args("--record x"), true).unwrap().floor);
        assert_eq!(parse_options(&args("--floor=yes"), true).unwrap_err().exit_code(), 2);
        assert_eq!(parse_options(&args("--floor"), false).unwrap_err().exit_code(), 2);
    }

    #[test]
    fn bad_options_are_config_errors() {
        for bad in [
            "--bogus 1",
            "--step",
            "--step abc",
            "--record-every 0",
            "--set m=1",
            "--set motor.m=1",
            "--initialization x",
            "--algorithm gs",
        ] {
            let e = parse_options(&args(bad), false).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{bad}: {e}");
        }
    }
}
