//! The conformance suites (FMI 2.0 and 3.0) on fmu-example, built with AddressSanitizer by
//! scripts/fuzz: the same tests as fmu-example/tests/conformance*.rs.
mod v2 {
    fmi2_conformance::standard_tests!(fmu_example);
}
mod v3 {
    fmi3_conformance::standard_tests!(fmu_example);
}
