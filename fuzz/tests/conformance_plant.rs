//! The conformance suites (FMI 2.0 and 3.0) on fmu-plant, built with AddressSanitizer by
//! scripts/fuzz: the same tests as fmu-plant/tests/conformance*.rs.
mod v2 {
    fmi2_conformance::standard_tests!(fmu_plant);
    fmi2_conformance::model_exchange_tests!(fmu_plant);
}
mod v3 {
    fmi3_conformance::standard_tests!(fmu_plant);
    fmi3_conformance::model_exchange_tests!(fmu_plant);
}
