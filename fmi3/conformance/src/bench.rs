//! In-process cost of the FMI 3.0 entry points `fmi3DoStep` and `fmi3GetFloat64` of an FMU
//! library against its FMI 2.0 `fmi2DoStep` and `fmi2GetReal` (the same model, the same
//! library), for the benchmark examples of the FMU crates (`examples/bench_fmi3.rs`; run in
//! release). Mirrors `fmi2_conformance::bench`, without ctypes or any importer in between.
//!
//! The two versions run in alternating blocks in one process (FMI 2.0 first in even blocks,
//! FMI 3.0 first in odd ones), each instance stepping over the same default experiment from
//! its start values, so block i of both covers the same simulated interval and drifting load
//! hits both alike. Each figure is the median over the blocks with the min and max; the
//! ratio is taken per block pair, so its spread is that of the pairs, not of the machine.

use std::time::Instant;

use fmi_core::{BaseType, Causality};

use crate::{Fmu, OK};

/// Steps per doStep block, calls per get block, get block pairs.
const STEP_BLOCK: usize = 1000;
const GET_BLOCK: usize = 1000;
const GET_BLOCKS: usize = 50;

/// Median, min and max of block samples.
#[derive(Debug, Clone, Copy)]
pub struct Spread {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

impl Spread {
    fn of(mut samples: Vec<f64>) -> Self {
        assert!(!samples.is_empty());
        samples.sort_by(f64::total_cmp);
        Spread { median: samples[samples.len() / 2], min: samples[0], max: samples[samples.len() - 1] }
    }
}

/// One entry point of both versions [ns per call] and the ratio FMI 3.0 / FMI 2.0 per block pair.
#[derive(Debug, Clone, Copy)]
pub struct Pair {
    pub fmi2: Spread,
    pub fmi3: Spread,
    pub ratio: Spread,
    pub blocks: usize,
}

impl Pair {
    fn of(fmi2: Vec<f64>, fmi3: Vec<f64>) -> Self {
        let ratio = fmi3.iter().zip(&fmi2).map(|(a, b)| a / b).collect();
        Pair { blocks: fmi2.len(), fmi2: Spread::of(fmi2), fmi3: Spread::of(fmi3), ratio: Spread::of(ratio) }
    }
}

/// Measured costs of one model.
#[derive(Debug, Clone, Copy)]
pub struct Fmi3VsFmi2 {
    pub step_size: f64,
    pub outputs: usize,
    /// fmi3DoStep vs fmi2DoStep, per step.
    pub do_step: Pair,
    /// fmi3GetFloat64 vs fmi2GetReal of all Float64/Real outputs into a preallocated buffer, per call.
    pub get_outputs: Pair,
}

/// Instantiates the model once per version (FMI 2.0 through the same library's fmi2 entry
/// points, with no logger), steps both over the default experiment at the default step with the
/// inputs at their start values in alternating blocks of 1000 steps, then times getting every
/// output in 50 alternating blocks of 1000 calls.
pub fn measure_fmi3_vs_fmi2(fmu: &Fmu) -> Fmi3VsFmi2 {
    let h = fmu.step_size();
    let stop = fmu.description.info.default_experiment.stop_time;
    let n_blocks = ((stop / h).round() as usize / STEP_BLOCK).max(1);
    let outputs = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    let mut y2 = vec![0.0; outputs.len()];
    let mut y3 = vec![0.0; outputs.len()];

    let fmi3 = fmu.instantiate("bench3");
    fmi3.initialize();
    let api3 = &fmu.api;
    let (do_step3, get3) = (api3.do_step, api3.get_float64);
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);

    let api2 = &fmu.fmi2;
    let c2 = fmu.fmi2_initialized(c"bench2");

    let (mut t2, mut t3) = (0.0, 0.0);
    let mut step2 = Vec::with_capacity(n_blocks);
    let mut step3 = Vec::with_capacity(n_blocks);
    for block in 0..n_blocks {
        for fmi3_now in if block % 2 == 0 { [false, true] } else { [true, false] } {
            let start = Instant::now();
            if fmi3_now {
                for _ in 0..STEP_BLOCK {
                    // SAFETY: a live instance and four writable out-arguments.
                    let status =
                        unsafe { do_step3(fmi3.c, t3, h, false, &mut event, &mut terminate, &mut early, &mut last) };
                    assert_eq!(status, OK, "fmi3DoStep at t = {t3}: {:?}", fmi3.log_entries());
                    t3 += h;
                }
                step3.push(start.elapsed().as_nanos() as f64 / STEP_BLOCK as f64);
            } else {
                for _ in 0..STEP_BLOCK {
                    // SAFETY: a live instance.
                    let status = unsafe { (api2.do_step)(c2, t2, h, 1) };
                    assert_eq!(status, OK, "fmi2DoStep at t = {t2}");
                    t2 += h;
                }
                step2.push(start.elapsed().as_nanos() as f64 / STEP_BLOCK as f64);
            }
        }
    }
    assert!(!terminate && !early, "fmi3DoStep set terminateSimulation or earlyReturn");

    let n = outputs.len();
    let mut get2 = Vec::with_capacity(GET_BLOCKS);
    let mut get3_ns = Vec::with_capacity(GET_BLOCKS);
    for block in 0..GET_BLOCKS {
        for fmi3_now in if block % 2 == 0 { [false, true] } else { [true, false] } {
            let start = Instant::now();
            if fmi3_now {
                for _ in 0..GET_BLOCK {
                    // SAFETY: arrays of n elements.
                    assert_eq!(unsafe { get3(fmi3.c, outputs.as_ptr(), n, y3.as_mut_ptr(), n) }, OK);
                    std::hint::black_box(&mut y3);
                }
                get3_ns.push(start.elapsed().as_nanos() as f64 / GET_BLOCK as f64);
            } else {
                for _ in 0..GET_BLOCK {
                    // SAFETY: arrays of n elements.
                    assert_eq!(unsafe { (api2.get_real)(c2, outputs.as_ptr(), n, y2.as_mut_ptr()) }, OK);
                    std::hint::black_box(&mut y2);
                }
                get2.push(start.elapsed().as_nanos() as f64 / GET_BLOCK as f64);
            }
        }
    }
    assert_eq!(
        y2.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        y3.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        "FMI 2.0 and FMI 3.0 outputs differ after the same steps"
    );
    // SAFETY: freed once.
    unsafe { (api2.free_instance)(c2) };
    drop(fmi3);
    Fmi3VsFmi2 { step_size: h, outputs: n, do_step: Pair::of(step2, step3), get_outputs: Pair::of(get2, get3_ns) }
}

fn spread(s: &Spread, digits: usize) -> String {
    format!("{:.digits$} [{:.digits$}-{:.digits$}]", s.median, s.min, s.max)
}

/// Prints one model's comparison in the `key: value unit` style of `scripts/bench`.
pub fn print_fmi3_vs_fmi2(identifier: &str, cost: &Fmi3VsFmi2) {
    let d = &cost.do_step;
    println!(
        "{identifier} fmi3DoStep: {} ns, fmi2DoStep: {} ns; ratio 3/2 {} (median [min-max] of {} interleaved block pairs of {STEP_BLOCK} steps of {} s)",
        spread(&d.fmi3, 0),
        spread(&d.fmi2, 0),
        spread(&d.ratio, 3),
        d.blocks,
        cost.step_size
    );
    let g = &cost.get_outputs;
    println!(
        "{identifier} fmi3GetFloat64 of all {} outputs: {} ns, fmi2GetReal: {} ns; ratio 3/2 {} ({} interleaved block pairs of {GET_BLOCK} calls, preallocated buffer)",
        cost.outputs,
        spread(&g.fmi3, 0),
        spread(&g.fmi2, 0),
        spread(&g.ratio, 3),
        g.blocks
    );
}
