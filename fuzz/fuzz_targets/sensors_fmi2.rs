//! fmu-sensors through its FMI 2.0 C functions (see fmu_fuzz::v2).
#![no_main]

use std::sync::LazyLock;

static DESCRIPTIONS: LazyLock<Vec<fmi_core::ModelDescription>> =
    LazyLock::new(|| fmu_sensors::fmi2_descriptions().into_iter().map(|d| d.expect("a valid description")).collect());

libfuzzer_sys::fuzz_target!(|data: &[u8]| fmu_fuzz::v2::run(&fmu_sensors::fmi2_api(), &DESCRIPTIONS, data));
