//! The layer's standard C-ABI tests on the example FMU.
fmi2_conformance::standard_tests!(fmu_example);
