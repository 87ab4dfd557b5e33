//! The plant FMU `AerialManipulator`: the adapter
//! [`aerial_manipulator::fmu::AerialManipulatorFmu`] of the quadrotor + 4-DOF arm plant,
//! exported with one line per standard.

fmi2::export_fmus!(model_exchange: aerial_manipulator::fmu::AerialManipulatorFmu);
fmi3::export_fmus!(aerial_manipulator::fmu::AerialManipulatorFmu);
