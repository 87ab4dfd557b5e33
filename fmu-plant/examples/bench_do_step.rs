//! In-process cost of the plant FMU's `fmi2DoStep` at the default communication step (1 ms)
//! over the default experiment (40 s, eq. (26) arm motion from 10 s), and of `fmi2GetReal`
//! of all outputs.
//!
//! ```text
//! cargo run --release -p fmu-plant --example bench_do_step
//! ```

use fmi2_conformance::{Fmu, bench};

fn main() {
    let fmu = Fmu::new(fmu_plant::fmi2_api(), fmu_plant::fmi2_descriptions().remove(0).expect("model description"));
    bench::print_do_step_cost("AerialManipulator", &bench::measure_do_step(&fmu));
}
