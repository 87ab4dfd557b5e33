//! What a model implements to become an FMU: a variable table and a few step functions.

use serde::{Serialize, de::DeserializeOwned};

use crate::{ModelError, ModelExchange, Variable, logging::Logger};

/// The `<DefaultExperiment>` of modelDescription.xml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    /// The default communication step size [s] (FMPy uses it as output interval).
    pub step_size: f64,
}

/// The identity of a model: the `fmiModelDescription` attributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    /// `modelIdentifier`: the FMU's file name and the shared library's name.
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub default_experiment: DefaultExperiment,
}

/// A Co-Simulation model.
///
/// All dynamic data lives in the model's fields, so FMU state is a clone and serialization
/// is serde. Parameters and inputs are written through the variable table's setters.
pub trait Model: Clone + Default + Send + Serialize + DeserializeOwned + 'static {
    /// The model's identity and default experiment.
    fn info() -> ModelInfo;

    /// The variable table. The value reference of a variable is its index in this table.
    fn variables() -> Vec<Variable<Self>>;

    /// Leaves InitializationMode: compute the initial state and outputs from the parameters,
    /// the inputs and the start values, with the experiment's start time.
    ///
    /// The layer also calls it on a copy of the model (with a silent logger) when a master
    /// reads a variable in InitializationMode, and the getters read that copy: so the outputs
    /// read in InitializationMode are the ones this function computes from what has been set
    /// so far, and equal the ones read right after ExitInitializationMode. It must
    /// therefore depend on the model's fields only.
    fn exit_initialization_mode(&mut self, start_time: f64, log: &Logger) -> Result<(), ModelError>;

    /// Advances the model from `current_communication_point` by `communication_step_size`,
    /// with inputs held at the values set before the call. The time passed is the instance's
    /// own (start time plus the sum of the steps), which the layer has checked to match the
    /// master's currentCommunicationPoint within round-off.
    fn do_step(
        &mut self,
        current_communication_point: f64,
        communication_step_size: f64,
        log: &Logger,
    ) -> Result<(), ModelError>;

    /// Checks a state that was deserialized from bytes (beyond what its type guarantees).
    fn validate_restored_state(&self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Whether every Real output is finite, if the model can tell faster than the layer,
    /// which otherwise reads each output through its getter after every step. Only `true` is
    /// taken at its word: `Some(false)` or `None` (the default) runs the per-output check,
    /// which also names the offending output.
    fn outputs_finite(&self) -> Option<bool> {
        None
    }

    /// The Model Exchange interface, if the model offers one (`None`, the default: Co-Simulation
    /// only). A [`ContinuousModel`](crate::ContinuousModel) returns
    /// `Some(ModelExchange::of::<Self>())`.
    fn model_exchange() -> Option<ModelExchange<Self>> {
        None
    }
}
