//! In-process cost of `fmi2DoStep` and `fmi2GetReal` of an FMU library, for the benchmark
//! examples of the FMU crates (run in release; medians of batches, so a shared machine's
//! noise shows as a spread, not as a wrong figure).

use std::time::Instant;

use fmi_core::{BaseType, Causality};

use crate::{Fmu, OK};

/// Measured costs [ns].
#[derive(Debug, Clone, Copy)]
pub struct DoStepCost {
    pub steps: usize,
    pub step_size: f64,
    pub do_step_median: f64,
    pub do_step_min: f64,
    pub do_step_max: f64,
    pub get_real_all_outputs: f64,
    pub outputs: usize,
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// Steps a fresh instance over the default experiment at its default step, with the inputs
/// at their start values, in batches of 1000 steps.
pub fn measure_do_step(fmu: &Fmu) -> DoStepCost {
    let h = fmu.step_size();
    let stop = fmu.description.info.default_experiment.stop_time;
    let outputs = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    let instance = fmu.instantiate("bench");
    instance.initialize();
    let batch = 1000;
    let n_batches = ((stop / h).round() as usize / batch).max(1);
    let mut t = 0.0;
    let mut step_ns = Vec::with_capacity(n_batches);
    for _ in 0..n_batches {
        let start = Instant::now();
        for _ in 0..batch {
            assert_eq!(instance.do_step(t, h), OK, "fmi2DoStep at t = {t}: {:?}", instance.log_entries());
            t += h;
        }
        step_ns.push(start.elapsed().as_nanos() as f64 / batch as f64);
    }
    let mut get_ns = Vec::with_capacity(50);
    for _ in 0..50 {
        let start = Instant::now();
        for _ in 0..1000 {
            std::hint::black_box(instance.get_real(&outputs).expect("getReal"));
        }
        get_ns.push(start.elapsed().as_nanos() as f64 / 1000.0);
    }
    DoStepCost {
        steps: n_batches * batch,
        step_size: h,
        do_step_min: step_ns.iter().copied().fold(f64::INFINITY, f64::min),
        do_step_max: step_ns.iter().copied().fold(0.0, f64::max),
        do_step_median: median(step_ns),
        get_real_all_outputs: median(get_ns),
        outputs: outputs.len(),
    }
}

/// Prints one FMU's costs in the format `scripts/bench` collects (`key: value unit`).
pub fn print_do_step_cost(identifier: &str, cost: &DoStepCost) {
    println!(
        "{identifier} fmi2DoStep: {:.0} ns (median of {} batches of 1000 steps of {} s; min {:.0}, max {:.0}; {:.0}x real time)",
        cost.do_step_median,
        cost.steps / 1000,
        cost.step_size,
        cost.do_step_min,
        cost.do_step_max,
        cost.step_size * 1e9 / cost.do_step_median
    );
    println!(
        "{identifier} fmi2GetReal of all {} outputs: {:.0} ns (includes the harness's Vec allocation)",
        cost.outputs, cost.get_real_all_outputs
    );
}
