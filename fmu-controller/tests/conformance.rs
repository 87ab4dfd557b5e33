//! The layer's standard C-ABI tests on each of the three controller FMUs.
fmi2_conformance::standard_tests!(fmu_controller);
