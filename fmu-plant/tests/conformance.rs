//! The layer's standard C-ABI tests on the plant FMU.
fmi2_conformance::standard_tests!(fmu_plant);
