//! The FMUs under load (issue 22, item 4), in-process through the FMI 2.0 C ABI as an importer
//! drives them: many live instances, instances stepped in several threads, a long closed-loop
//! flight, FMU-state cycles. The benchmark `examples/bench_load.rs` prints the figures; the
//! tests bound them with allocator counts (never with time).
//!
//! Two FMU libraries cannot be linked into one binary (each defines the `fmi2*` C symbols),
//! so this library exports every shipped model with the same one line the shipped libraries
//! use; the model is chosen by the GUID given to `fmi2Instantiate`, as in each of them.

// A test harness: it calls the C ABI like any importer, and counts heap bytes.
#![allow(unsafe_code)]

pub mod live_memory;
pub mod load;

fmi2::export_fmus!(
    aerial_manipulator::fmu::AerialManipulatorFmu,
    controllers::fmu::FoftsmcFmu,
    controllers::fmu::FtsmcFmu,
    controllers::fmu::PidFmu,
    sensors::Sensors,
    oscillator::Oscillator,
);
