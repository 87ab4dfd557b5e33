//! The FMI 3.0 standard C-ABI tests on the plant FMU, Co-Simulation and Model Exchange.
fmi3_conformance::standard_tests!(fmu_plant);
fmi3_conformance::model_exchange_tests!(fmu_plant);
