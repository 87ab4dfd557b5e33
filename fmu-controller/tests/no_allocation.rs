//! The controller FMUs' step path (fmi2SetReal, fmi2DoStep, fmi2GetReal) makes no heap
//! allocation. Its own test binary, so that the counting allocator sees only this test.

use fmi_core::{BaseType, Causality};
use fmi2_conformance::{Fmu, alloc_counter::CountingAllocator, allocations_in_steps};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn the_step_path_does_not_allocate() {
    for description in fmu_controller::fmi2_descriptions() {
        let fmu = Fmu::new(fmu_controller::fmi2_api(), description.unwrap());
        let inputs = fmu.vrs(&["x", "y", "z", "phi", "theta", "psi", "F_cd_x", "tau_cd_y"]);
        let outputs = fmu.value_references(BaseType::Float64, Some(Causality::Output));
        let i = fmu.instantiate("no-allocation");
        i.initialize();
        let drive = |t: f64, u: &mut [f64]| {
            for (k, v) in u.iter_mut().enumerate() {
                *v = 0.01 * libm::sin(t * (1.0 + k as f64));
            }
        };
        let n = allocations_in_steps(&i, &inputs, &outputs, 0.0, 1e-3, 5_000, drive);
        assert_eq!(n, 0, "{}: heap allocations in the step path", fmu.description.info.model_identifier);
    }
}
