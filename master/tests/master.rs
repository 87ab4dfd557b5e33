//! The master on the packaged FMUs in dist/ (build them with `cargo run --release -p fmu-pack -- build`).

use std::path::PathBuf;
use std::process::Command;

use fmu_master::{Config, ErrorKind, Fmu, Initialization, Setting, run_files, run_with_sensors};

fn dist(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../dist").join(name)
}

/// The FMU, or None (with a note) while it is not packaged yet.
fn packaged(name: &str) -> Option<PathBuf> {
    let p = dist(name);
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("note: {} not packaged yet; test body skipped", p.display());
        None
    }
}

fn config(stop_time: f64, step: f64, record_every: usize) -> Config {
    Config { stop_time, step, record_every, ..Config::default() }
}

/// The FMUs compute their outputs in Initialization Mode, so a master that exchanges values
/// there and one that first reads after fmi2ExitInitializationMode (FMPy's simulate_fmu,
/// fmusim) run the default scenario to the same bits, with every controller.
#[test]
fn initialization_exchange_and_after_exit_give_the_same_trajectory() {
    let Some(plant) = packaged("AerialManipulator.fmu") else { return };
    for controller in ["Foftsmc", "Ftsmc", "Pid"] {
        let exchange = config(40.0, 1e-3, 1);
        let after_exit = Config { initialization: Initialization::AfterExit, ..exchange.clone() };
        let a = run_files(&plant, Some(&dist(&format!("{controller}.fmu"))), &exchange).unwrap();
        let b = run_files(&plant, Some(&dist(&format!("{controller}.fmu"))), &after_exit).unwrap();
        assert_eq!(a.names, b.names);
        let first = a.data.iter().zip(&b.data).position(|(x, y)| x.to_bits() != y.to_bits());
        assert_eq!(first.map(|i| (a.names[i % a.names.len()].clone(), i / a.names.len())), None, "{controller}");
    }
}

#[test]
fn oscillator_alone_gives_finite_rows_on_the_time_grid() {
    let osc = dist("Oscillator.fmu");
    let rec = run_files(&osc, None, &config(1.0, 0.01, 1)).unwrap();
    assert_eq!(rec.n_steps, 100);
    assert_eq!(rec.n_rows(), 101);
    assert_eq!(rec.names[0], "time");
    assert_eq!(rec.units[0], "s");
    assert!(rec.names.iter().any(|n| n == "x"), "{:?}", rec.names);
    assert!(rec.data.iter().all(|v| v.is_finite()));
    // Time as the FMPy master computes it: t = k h (not accumulated); the last row at the stop time.
    let times = rec.column("time").unwrap();
    for (k, time) in times.iter().enumerate().take(100) {
        assert_eq!(time.to_bits(), (k as f64 * 0.01).to_bits(), "row {k}");
    }
    assert_eq!(times[100], 1.0);
    // The oscillator moves.
    let x = rec.column("x").unwrap();
    assert!(x.iter().any(|&v| v != x[0]));
}

#[test]
fn record_every_keeps_the_initial_row_every_kth_step_and_the_last_step() {
    let osc = dist("Oscillator.fmu");
    let full = run_files(&osc, None, &config(1.0, 0.01, 1)).unwrap();
    let sub = run_files(&osc, None, &config(1.0, 0.01, 30)).unwrap();
    // Rows at steps 0, 30, 60, 90 and the last row at the stop time (step 100).
    assert_eq!(sub.n_rows(), 5);
    for (r, full_row) in [0, 30, 60, 90, 100].into_iter().enumerate() {
        assert_eq!(sub.row(r), full.row(full_row));
    }
}

#[test]
fn set_changes_a_parameter_and_unknown_names_are_config_errors() {
    let osc = dist("Oscillator.fmu");
    let mut cfg = config(1.0, 0.01, 1);
    let base = run_files(&osc, None, &cfg).unwrap();
    cfg.settings.push(Setting::parse("plant.stiffness=9").unwrap());
    let stiff = run_files(&osc, None, &cfg).unwrap();
    assert_ne!(base.column("x").unwrap(), stiff.column("x").unwrap());

    cfg.settings = vec![Setting::parse("plant.stifness=9").unwrap()];
    let e = run_files(&osc, None, &cfg).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Config);
    assert_eq!(e.exit_code(), 2);
    assert!(e.message.contains("unknown variable 'stifness'") && e.message.contains("'stiffness'"), "{e}");

    cfg.settings = vec![Setting::parse("plant.stiffness=soft").unwrap()];
    assert_eq!(run_files(&osc, None, &cfg).unwrap_err().exit_code(), 2);
    cfg.settings = vec![Setting::parse("controller.stiffness=1").unwrap()];
    assert_eq!(run_files(&osc, None, &cfg).unwrap_err().exit_code(), 2);
}

#[test]
fn controller_with_unmatched_plant_still_runs() {
    // The Oscillator shares only `x` with the controller's inputs: one connection, finite rows.
    let rec = run_files(&dist("Oscillator.fmu"), Some(&dist("Foftsmc.fmu")), &config(0.1, 1e-3, 1)).unwrap();
    assert_eq!(rec.connections, ["plant.x -> controller.x"]);
    assert_eq!(rec.n_rows(), 101);
    assert!(rec.names.iter().any(|n| n == "F") && rec.names.iter().any(|n| n == "x"));
    assert!(rec.data.iter().all(|v| v.is_finite()));
}

#[test]
fn closed_loop_record_every_gives_the_rows_of_the_full_recording() {
    let Some(plant) = packaged("AerialManipulator.fmu") else { return };
    let controller = dist("Pid.fmu");
    let full = run_files(&plant, Some(&controller), &config(0.5, 1e-3, 1)).unwrap();
    // 500 steps: rows at 0, 7, ..., 497 and the stop time; unwired outputs are read only for them.
    let sub = run_files(&plant, Some(&controller), &config(0.5, 1e-3, 7)).unwrap();
    let rows: Vec<usize> = (0..500).step_by(7).chain([500]).collect();
    assert_eq!(sub.n_rows(), rows.len());
    for (r, &full_row) in rows.iter().enumerate() {
        assert_eq!(sub.row(r), full.row(full_row), "row {r} (step {full_row})");
    }
}

#[test]
fn closed_loop_with_foftsmc_climbs_toward_minus_one_metre() {
    let Some(plant) = packaged("AerialManipulator.fmu") else { return };
    let rec = run_files(&plant, Some(&dist("Foftsmc.fmu")), &config(1.0, 1e-3, 1)).unwrap();
    // F, tau_x..z into the plant; the measured state into the controller.
    for c in ["controller.F -> plant.F", "controller.tau_z -> plant.tau_z", "plant.z -> controller.z"] {
        assert!(rec.connections.iter().any(|s| s == c), "{c} missing from {:?}", rec.connections);
    }
    assert_eq!(rec.n_rows(), 1001);
    assert!(rec.data.iter().all(|v| v.is_finite()));
    let z = rec.column("z").unwrap();
    assert_eq!(z[0], 0.0);
    let z_end = *z.last().unwrap();
    // NED: climbing toward the reference z = -1 m means z decreasing.
    assert!(z_end < -0.01 && z_end > -1.0, "z(1 s) = {z_end}");
    // A transient of well under a micrometre at the start, then a steady climb.
    assert!(z.iter().all(|&v| v < 1e-6), "z rises above the start");
    let quarters = [z[250], z[500], z[750], z[1000]];
    assert!(quarters.windows(2).all(|w| w[1] < w[0]), "z not decreasing: {quarters:?}");
    // Hover: the horizontal drift stays small.
    let x_end = *rec.column("x").unwrap().last().unwrap();
    let y_end = *rec.column("y").unwrap().last().unwrap();
    assert!(x_end.abs() < 1e-2 && y_end.abs() < 1e-2, "x, y = {x_end}, {y_end}");
    let thrust = rec.column("F").unwrap();
    // Row 0 holds the controller output before its first step; afterwards thrust is positive.
    assert!(thrust[1..].iter().all(|&f| f > 0.0));
}

fn cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fmu-master")).args(args).output().unwrap()
}

#[test]
fn cli_help_run_csv_and_exit_codes() {
    let out = cli(&["--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("fmu-master run --plant"));

    let csv = std::env::temp_dir().join(format!("fmu-master-test-{}.csv", std::process::id()));
    let osc = dist("Oscillator.fmu");
    let args = ["run", "--plant", osc.to_str().unwrap(), "--stop-time", "0.5", "--step", "0.01"];
    let out = cli(&[&args[..], &["--out", csv.to_str().unwrap()]].concat());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("wall time") && stdout.contains("real-time factor"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::remove_file(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("time,x,"), "{}", lines[0]);
    assert!(lines[1].starts_with("s,m,"), "{}", lines[1]);
    assert_eq!(lines.len(), 2 + 51);
    assert!(lines[2..].iter().all(|l| l.split(',').all(|v| v.parse::<f64>().is_ok_and(f64::is_finite))));

    let out = cli(&[&args[..], &["--set", "plant.stifness=3"]].concat());
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("unknown variable 'stifness'") && stderr.contains("'stiffness'"), "{stderr}");

    let out = cli(&["run", "--plant", "no/such/file.fmu"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/file.fmu"));

    assert_eq!(cli(&["run", "--plant", osc.to_str().unwrap(), "--frobnicate"]).status.code(), Some(2));
    assert_eq!(cli(&["run", "--plant", osc.to_str().unwrap(), "--step", "0.3"]).status.code(), Some(2));
}

/// The FMI 3.0 FMUs (dist/fmi3/), and the mixed pairs, give the FMI 2.0 numbers bit for bit:
/// the paper's scenario with Foftsmc, 40 s at 1 ms.
#[test]
fn fmi3_fmus_and_mixed_pairs_give_the_fmi2_numbers() {
    let fmus = ["AerialManipulator.fmu", "Foftsmc.fmu", "fmi3/AerialManipulator.fmu", "fmi3/Foftsmc.fmu"].map(packaged);
    let [Some(plant2), Some(controller2), Some(plant3), Some(controller3)] = fmus else { return };
    let cfg = config(40.0, 0.001, 10);
    let reference = run_files(&plant2, Some(&controller2), &cfg).unwrap();
    let bits = |data: &[f64]| data.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    for (plant, controller, what) in [
        (&plant3, &controller3, "FMI 3.0 plant + FMI 3.0 controller"),
        (&plant3, &controller2, "FMI 3.0 plant + FMI 2.0 controller"),
        (&plant2, &controller3, "FMI 2.0 plant + FMI 3.0 controller"),
    ] {
        let rec = run_files(plant, Some(controller), &cfg).unwrap();
        assert_eq!((&rec.names, &rec.units), (&reference.names, &reference.units), "{what}");
        assert_eq!(rec.connections, reference.connections, "{what}: wiring by name");
        assert!(bits(&rec.data) == bits(&reference.data), "{what}: results differ from the FMI 2.0 run");
    }
}

/// plant -> Sensors -> controller: the Sensors naming scheme's wiring, and with the Sensors
/// FMU's defaults (no noise, no hold: it passes the true values through) the plant's
/// trajectory is the direct loop's, bit for bit; FMI 3.0 Sensors in the chain too.
#[test]
fn sensors_chain_wiring_and_pass_through() {
    let fmus = ["AerialManipulator.fmu", "Sensors.fmu", "Pid.fmu", "fmi3/Sensors.fmu"].map(packaged);
    let [Some(plant), Some(sensors), Some(controller), Some(sensors3)] = fmus else { return };
    let [plant, sensors, controller, sensors3] = [plant, sensors, controller, sensors3].map(|p| Fmu::load(p).unwrap());
    let cfg = Config { record: Some(vec!["plant.x".into(), "plant.theta".into(), "F".into()]), ..config(6.0, 1e-3, 1) };
    let direct = fmu_master::run(&plant, Some(&controller), &cfg).unwrap();
    let chain = run_with_sensors(&plant, &sensors, &controller, &cfg).unwrap();
    assert_eq!(chain.names, ["time", "x", "theta", "F"]);
    assert!(chain.connections.contains(&"plant.x -> sensors.x_true".to_owned()), "{:?}", chain.connections);
    assert!(chain.connections.contains(&"sensors.x -> controller.x".to_owned()), "{:?}", chain.connections);
    assert!(chain.connections.contains(&"controller.F -> plant.F".to_owned()), "{:?}", chain.connections);
    assert!(!chain.connections.contains(&"plant.x -> controller.x".to_owned()));
    let bits = |data: &[f64]| data.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert!(bits(&chain.data) == bits(&direct.data), "pass-through Sensors changed the trajectory");
    let chain3 = run_with_sensors(&plant, &sensors3, &controller, &cfg).unwrap();
    assert!(bits(&chain3.data) == bits(&direct.data), "FMI 3.0 Sensors differs");

    // Noise on the measured position moves the closed loop.
    let noisy = Config { settings: vec![Setting::parse("sensors.sigma_position=0.001").unwrap()], ..cfg.clone() };
    let moved = run_with_sensors(&plant, &sensors, &controller, &noisy).unwrap();
    assert!(bits(&moved.data) != bits(&direct.data));
    let again = run_with_sensors(&plant, &sensors, &controller, &noisy).unwrap();
    assert!(bits(&moved.data) == bits(&again.data), "the same seed gives the same noise");

    // Bad requests are configuration errors.
    let e = fmu_master::run(&plant, Some(&controller), &noisy).unwrap_err();
    assert_eq!((e.kind, e.to_string().contains("no --sensors")), (ErrorKind::Config, true), "{e}");
    let bad_record = Config { record: Some(vec!["x".into()]), ..cfg.clone() };
    let e = run_with_sensors(&plant, &sensors, &controller, &bad_record).unwrap_err();
    assert!(e.to_string().contains("several FMUs; write sensors.x") || e.to_string().contains("write plant.x"), "{e}");
}

#[test]
fn cli_sensors_needs_a_controller() {
    let (plant, sensors) = (dist("AerialManipulator.fmu"), dist("Sensors.fmu"));
    let out = cli(&["run", "--plant", plant.to_str().unwrap(), "--sensors", sensors.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--sensors needs --controller"));
}

/// The FMUs' warnings reach standard error: a communication step longer than the controller's
/// sample period is logged once by the controller (FMI 2.0 and FMI 3.0).
#[test]
fn cli_prints_the_fmus_warnings() {
    for dir in ["", "fmi3/"] {
        let [Some(plant), Some(controller)] =
            [format!("{dir}AerialManipulator.fmu"), format!("{dir}Pid.fmu")].map(|p| packaged(&p))
        else {
            return;
        };
        let args = ["run", "--plant", plant.to_str().unwrap(), "--controller", controller.to_str().unwrap()];
        let out = cli(&[&args[..], &["--stop-time", "0.1", "--step", "0.002"]].concat());
        assert!(out.status.success());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            stderr.matches("warning: communicationStepSize 0.002 s is longer than sample_period").count(),
            1,
            "{dir}: {stderr}"
        );
        let quiet = cli(&[&args[..], &["--stop-time", "0.1", "--step", "0.001"]].concat());
        assert!(quiet.status.success() && quiet.stderr.is_empty(), "{}", String::from_utf8_lossy(&quiet.stderr));
    }
}

/// The floor's replay (`bench --floor`) feeds each FMU the inputs it got in the loop and ends
/// with the loop's output bits (`ReplayInputs::time` fails otherwise), alone and alternating.
#[test]
fn the_floor_replays_reproduce_the_loop_bit_for_bit() {
    let Some(plant) = packaged("AerialManipulator.fmu") else { return };
    let plant = Fmu::load(plant).unwrap();
    for controller in ["Foftsmc", "Ftsmc", "Pid"] {
        let controller = Fmu::load(dist(&format!("{controller}.fmu"))).unwrap();
        // Past 10 s, where the arm starts moving.
        let replay = fmu_master::floor::ReplayInputs::record(&plant, &controller, &config(10.5, 1e-3, 1)).unwrap();
        let ns = replay.time().unwrap();
        assert!([ns.plant, ns.controller, ns.alternating, ns.all_calls].iter().all(|x| x.is_finite()));
    }
}
