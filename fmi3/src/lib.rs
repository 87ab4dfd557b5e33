//! The FMI 3.0 Co-Simulation boundary over the version-neutral [`fmi_core`].
//!
//! The model-facing core (the [`fmi_core::Model`] trait, variable tables, set/get checks,
//! doStep time checks, the FMU-state store and its serialized format) is `fmi_core`'s; this
//! crate adds only what is FMI 3.0's: its C types, its one function list (`functions.rs`), its
//! states and calling-sequence table, its logger callback, the C boundary, the export macro
//! and the table of typed function pointers ([`Api`]) for in-process tests. A library exports both standards
//! with two lines, one binary serving two archives:
//!
//! ```ignore
//! fmi2::export_fmus!(my_models::Oscillator);
//! fmi3::export_fmus!(my_models::Oscillator);
//! ```
//!
//! Interface facts (see the README): the instantiationToken is the GUID; the value
//! references are the FMI 2.0 ones, and the independent variable `time` (which FMI 3.0
//! requires) gets the next free one, [`time_value_reference`].

pub mod api;
mod export;
pub mod ffi;
mod functions;
mod state_machine;
pub mod types;

pub use api::Api;
pub use state_machine::{Function, State, StateSet};

#[doc(hidden)]
pub use fmi_abi as __abi;
#[doc(hidden)]
pub use fmi_core as __core;

/// The value reference of the independent variable `time`: one past the model's variables,
/// so every FMI 2.0 value reference keeps its meaning in FMI 3.0.
pub fn time_value_reference(description: &fmi_core::ModelDescription) -> u32 {
    description.variables.len() as u32
}
