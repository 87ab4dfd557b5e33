//! The plant FMU's step path (fmi2SetReal, fmi2DoStep, fmi2GetReal) makes no heap allocation,
//! before and after the arm starts moving (eq. (26) from 10 s). Its own test binary, so that
//! the counting allocator sees only this test.

use fmi_core::{BaseType, Causality};
use fmi2_conformance::{Fmu, alloc_counter::CountingAllocator, allocations_in_steps};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn the_step_path_does_not_allocate() {
    let fmu = Fmu::new(fmu_plant::fmi2_api(), fmu_plant::fmi2_descriptions().remove(0).unwrap());
    let inputs = fmu.vrs(&["F", "tau_x", "tau_y", "tau_z"]);
    let outputs = fmu.value_references(BaseType::Float64, Some(Causality::Output));
    let i = fmu.instantiate("no-allocation");
    i.initialize();
    let h = 1e-3;
    let drive = |t: f64, u: &mut [f64]| {
        u[0] = 32.9 + 0.1 * libm::sin(t);
        u[1] = 1e-3 * libm::cos(t);
        u[2] = 0.0;
        u[3] = 0.0;
    };
    let before_t0 = allocations_in_steps(&i, &inputs, &outputs, 0.0, h, 9_500, drive);
    let t = (0..9_500).fold(0.0, |t, _| t + h);
    let across_t0 = allocations_in_steps(&i, &inputs, &outputs, t, h, 2_000, drive);
    assert_eq!((before_t0, across_t0), (0, 0), "heap allocations in the step path");
}
