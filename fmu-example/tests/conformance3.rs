//! The FMI 3.0 standard C-ABI tests on the example FMU.
fmi3_conformance::standard_tests!(fmu_example);
