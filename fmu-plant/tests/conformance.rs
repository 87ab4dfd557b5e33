//! The layer's standard C-ABI tests on the plant FMU, Co-Simulation and Model Exchange.
fmi2_conformance::standard_tests!(fmu_plant);
fmi2_conformance::model_exchange_tests!(fmu_plant);
