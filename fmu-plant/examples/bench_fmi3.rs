//! In-process cost of the plant FMU's FMI 3.0 entry points against its FMI 2.0 ones:
//! `fmi3DoStep` vs `fmi2DoStep` at the default communication step (1 ms) over the default
//! experiment (40 s, eq. (26) arm motion from 10 s), and `fmi3GetFloat64` vs `fmi2GetReal` of
//! all outputs, interleaved in blocks in one run (no ctypes, no importer).
//!
//! ```text
//! cargo run --release -p fmu-plant --example bench_fmi3
//! ```

use fmi3_conformance::bench;

fn main() {
    for fmu in fmi3_conformance::fmus!(fmu_plant) {
        let identifier = fmu.description.info.model_identifier;
        bench::print_fmi3_vs_fmi2(identifier, &bench::measure_fmi3_vs_fmi2(&fmu));
    }
}
