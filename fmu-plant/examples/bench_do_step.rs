//! In-process benchmark of the plant FMU's C functions: ns per `fmi2DoStep` at the default
//! communication step (1 ms, one RK4 sub-step at the default dt_internal) over the default
//! experiment (40 s, the eq. (26) arm motion from 10 s), and ns per `fmi2GetReal` of all
//! outputs. Medians of batches.
//!
//! ```text
//! cargo run --release -p fmu-plant --example bench_do_step
//! ```
//!
//! Like any importer it calls the C ABI, which needs `unsafe`.
#![allow(unsafe_code)]

use std::time::Instant;

use fmi2::{BaseType, Causality};
use fmi2_conformance::{Fmu, OK};

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn main() {
    let description = fmu_plant::fmi2_descriptions().remove(0).expect("model description");
    let fmu = Fmu::new(fmu_plant::fmi2_api(), description);
    let api = fmu.api;
    let h = fmu.step_size();
    let stop = fmu.description.info.default_experiment.stop_time;
    let outputs = fmu.value_references(BaseType::Real, Some(Causality::Output));

    let instance = fmu.instantiate("bench");
    instance.initialize();
    let c = instance.c;

    // fmi2DoStep: batches of `batch` steps over [0, stop].
    let batch = 1000;
    let n_batches = (stop / h).round() as usize / batch;
    let mut t = 0.0;
    let mut step_ns = Vec::with_capacity(n_batches);
    for _ in 0..n_batches {
        let start = Instant::now();
        for _ in 0..batch {
            // SAFETY: `c` is a live instance in StepComplete; scalar arguments only.
            let status = unsafe { (api.do_step)(c, t, h, 1) };
            assert_eq!(status, OK, "fmi2DoStep at t = {t}: {:?}", instance.log_entries());
            t += h;
        }
        step_ns.push(start.elapsed().as_nanos() as f64 / batch as f64);
    }

    // fmi2GetReal of all outputs.
    let mut values = vec![0.0; outputs.len()];
    let reps = 10_000;
    let mut get_ns = Vec::with_capacity(50);
    for _ in 0..50 {
        let start = Instant::now();
        for _ in 0..reps {
            // SAFETY: `outputs` and `values` both have `outputs.len()` elements.
            let status = unsafe { (api.get_real)(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()) };
            assert_eq!(status, OK);
            std::hint::black_box(&mut values);
        }
        get_ns.push(start.elapsed().as_nanos() as f64 / reps as f64);
    }

    let (step_median, get_median) = (median(step_ns.clone()), median(get_ns));
    println!("AerialManipulator, communication step {h} s, {} steps to t = {t:.3} s", n_batches * batch);
    println!(
        "fmi2DoStep: {step_median:.0} ns per step (median of {n_batches} batches of {batch}; min {:.0}, max {:.0}), \
         {:.0}x real time",
        step_ns.iter().copied().fold(f64::INFINITY, f64::min),
        step_ns.iter().copied().fold(0.0, f64::max),
        h * 1e9 / step_median
    );
    println!(
        "fmi2GetReal of all {} outputs: {get_median:.0} ns per call ({:.1} ns per value)",
        outputs.len(),
        get_median / outputs.len() as f64
    );
}
