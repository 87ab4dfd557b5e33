//! The plant FMU's Model Exchange right-hand side (fmi2SetTime, fmi2SetContinuousStates,
//! fmi2GetDerivatives) makes no heap allocation. Its own test binary, so that the counting
//! allocator sees only this test.

use fmi2_conformance::{Fmu, alloc_counter::CountingAllocator, model_exchange};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn the_derivative_path_does_not_allocate() {
    let fmu = Fmu::new(fmu_plant::fmi2_api(), fmu_plant::fmi2_descriptions().remove(0).unwrap());
    // The arm moves from the start (eq. 26 with t0 = -1 s): 2000 evaluations 1 ms apart, each
    // at a new joint motion, so the arm terms are recomputed each time.
    let i = model_exchange::continuous_time_instance_with(&fmu, &[("arm_t0", -1.0)]);
    assert_eq!(
        model_exchange::allocations_in_derivatives(&i, 2_000, 1e-3),
        0,
        "heap allocations in fmi2GetDerivatives"
    );
}
