//! The version-neutral core of the FMU layer: everything a model needs and everything both
//! standards share, without a C type or an `unsafe` block.
//!
//! A model implements [`Model`] (identity, variable table, initialization and step functions)
//! and depends on this crate only. The boundary crates `fmi2` and `fmi3` hold the C types, the
//! exported symbols and the mapping of statuses and states; each exports a model with one
//! line, `fmi2::export_fmus!(MyModel);` and `fmi3::export_fmus!(MyModel);`.
//!
//! Here: the variable table and its checks ([`Variable`]), the instance with its fast paths,
//! doStep time checks and FMU-state store ([`AnyInstance`]), the serialized state format
//! ([`serialization`]), logging through a standard's sink ([`Logger`], [`LogSink`]) and the
//! data behind modelDescription.xml ([`describe`]). Names are FMI 3.0's (`Float64`, `Int32`,
//! step mode); the writers spell them per standard.
#![forbid(unsafe_code)]

mod continuous;
pub mod description;
mod entry;
mod instance;
mod logging;
mod model;
pub mod serialization;
mod state;
mod status;
mod variables;

pub use continuous::{ContinuousModel, EventUpdate, ModelExchange};
pub use description::{
    ModelDescription, ModelExchangeDescription, StartValue, UnitDefinition, VariableDescription, describe,
};
pub use entry::{ModelEntry, panic_message, resource_directory};
pub use instance::{AnyInstance, Interface, StateHandle};
pub use logging::{LOG_CATEGORIES, LogCategory, LogSink, Logger};
pub use model::{DefaultExperiment, Model, ModelInfo};
pub use state::InstanceState;
pub use status::{Fault, FmiResult, ModelError, Status};
pub use variables::{Accessor, BaseType, Causality, Initial, Variability, Variable};
