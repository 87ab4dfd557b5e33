//! In-process cost of each controller FMU's FMI 3.0 entry points against its FMI 2.0 ones:
//! `fmi3DoStep` vs `fmi2DoStep` at the default communication step (1 ms = one sample of the
//! law) over 40 s with the inputs at their start values (take-off), and `fmi3GetFloat64` vs
//! `fmi2GetReal` of all outputs, interleaved in blocks in one run (no ctypes, no importer).
//!
//! ```text
//! cargo run --release -p fmu-controller --example bench_fmi3
//! ```

use fmi3_conformance::bench;

fn main() {
    for fmu in fmi3_conformance::fmus!(fmu_controller) {
        let identifier = fmu.description.info.model_identifier;
        bench::print_fmi3_vs_fmi2(identifier, &bench::measure_fmi3_vs_fmi2(&fmu));
    }
}
