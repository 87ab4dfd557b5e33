//! fmu-example through its FMI 3.0 C functions (see fmu_fuzz::v3).
#![no_main]

use std::sync::LazyLock;

static DESCRIPTIONS: LazyLock<Vec<fmi_core::ModelDescription>> =
    LazyLock::new(|| fmu_example::fmi3_descriptions().into_iter().map(|d| d.expect("a valid description")).collect());

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    fmu_fuzz::allow_injected_panics();
    fmu_fuzz::v3::run(&fmu_example::fmi3_abi::fmi3_api(), &DESCRIPTIONS, data)
});
