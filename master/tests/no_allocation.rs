//! The master's communication-step loop makes no heap allocation: a run's allocations
//! (instantiation, buffers, the recording reserved up front) do not grow with the number of
//! steps. Its own test binary, so that the counting allocator (fmi2-conformance's, counting
//! the current thread only) sees only this test. The FMUs' own step paths are checked by
//! fmu-plant's and fmu-controller's `no_allocation` tests (a loaded FMU library allocates
//! through its own allocator, not this one).

use std::path::PathBuf;

use fmi2_conformance::alloc_counter::{CountingAllocator, count_allocations};
use fmu_master::{Algorithm, Config, Fmu, run, run_with_sensors};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn load(name: &str) -> Fmu {
    Fmu::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../dist").join(name)).expect("packaged FMU")
}

/// The study's recorded columns (python/aerialfmu/study/run.py, RECORD).
fn study_columns() -> Vec<String> {
    ["plant.x", "plant.y", "plant.z", "plant.phi", "plant.theta", "plant.psi"]
        .into_iter()
        .chain(["controller.x_r", "controller.y_r", "controller.z_r", "controller.psi_r"])
        .map(str::to_owned)
        .collect()
}

#[test]
fn the_loop_allocates_nothing_per_step() {
    let probe = count_allocations(|| drop(std::hint::black_box(Box::new(1u8))));
    assert_eq!(probe, 1, "CountingAllocator is not the global allocator of this test binary");
    let (plant, sensors) = (load("AerialManipulator.fmu"), load("Sensors.fmu"));
    let controllers = [load("Foftsmc.fmu"), load("Pid.fmu"), load("fmi3/Ftsmc.fmu")];
    let gauss_seidel = Config { stop_time: 0.5, ..Config::default() };
    let configs = [
        ("every output", gauss_seidel.clone()),
        ("the study's columns", Config { record: Some(study_columns()), ..gauss_seidel.clone() }),
        ("every 7th step", Config { record_every: 7, ..gauss_seidel.clone() }),
        ("jacobi", Config { algorithm: Algorithm::Jacobi, ..gauss_seidel.clone() }),
    ];
    for controller in &controllers {
        for (what, short) in &configs {
            let long = Config { stop_time: 4.0 * short.stop_time, ..short.clone() };
            let count = |config: &Config| {
                count_allocations(|| drop(run(&plant, Some(controller), config).expect("closed loop runs")))
            };
            let (n_short, n_long) = (count(short), count(&long));
            assert!(n_short > 0, "the counter sees the run's set-up");
            assert_eq!(n_long, n_short, "{}, {what}: 2000 steps allocate more than 500", controller.model_name());
        }
    }
    let short = Config { record: Some(study_columns()), ..gauss_seidel };
    let long = Config { stop_time: 2.0, ..short.clone() };
    let count = |config: &Config| {
        count_allocations(|| {
            drop(run_with_sensors(&plant, &sensors, &controllers[0], config).expect("sensors chain runs"))
        })
    };
    assert_eq!(count(&long), count(&short), "plant -> Sensors -> controller: the loop allocates");
}
