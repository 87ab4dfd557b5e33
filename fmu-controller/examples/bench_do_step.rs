//! In-process cost of `fmi2DoStep` of each controller FMU at the default communication step
//! (1 ms = one sample of the law) over 40 s, inputs at their start values (take-off).
//!
//! ```text
//! cargo run --release -p fmu-controller --example bench_do_step
//! ```

use fmi2_conformance::{Fmu, bench};

fn main() {
    for description in fmu_controller::fmi2_descriptions() {
        let fmu = Fmu::new(fmu_controller::fmi2_api(), description.expect("model description"));
        let identifier = fmu.description.info.model_identifier;
        bench::print_do_step_cost(identifier, &bench::measure_do_step(&fmu));
    }
}
