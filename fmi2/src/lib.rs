//! The FMI 2.0 Co-Simulation boundary over the version-neutral [`fmi_core`].
//!
//! This crate holds only what is FMI 2.0's: its C types ([`types`]), its states and
//! calling-sequence table ([`State`], [`Function`]), its logger callback, the C boundary
//! ([`ffi`]), the export macro and the table of typed function pointers ([`Api`]) for
//! in-process tests. A library exports a model with one line:
//!
//! ```ignore
//! fmi2::export_fmus!(my_models::Oscillator);
//! ```
//!
//! Its `unsafe` code is in `ffi.rs`, `logging.rs` and the bodies of the function list
//! (`functions.rs`).

pub mod api;
mod export;
pub mod ffi;
mod functions;
mod logging;
mod state_machine;
pub mod types;

pub use api::Api;
pub use state_machine::{Function, State, StateSet};

#[doc(hidden)]
pub use fmi_abi as __abi;
#[doc(hidden)]
pub use fmi_core as __core;
