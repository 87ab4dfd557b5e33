//! The instance's place in the calling sequence, in FMI 3.0 names. Each boundary maps it to
//! its standard's states (FMI 2.0: StepComplete, StepFailed; FMI 3.0 adds Configuration Mode
//! over it; Model Exchange adds Event Mode and Continuous-Time Mode) and owns the table of which function is allowed where.

use serde::{Deserialize, Serialize};

/// States of an instance. Serialized FMU states store the variant's index: keep the order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum InstanceState {
    Instantiated,
    InitializationMode,
    /// FMI 2.0 StepComplete.
    StepMode,
    /// FMI 2.0 StepFailed: after a doStep that returned Discard.
    StepDiscarded,
    /// FMI 2.0 StepCanceled (never entered: doStep is synchronous).
    StepCanceled,
    Terminated,
    Error,
    Fatal,
    /// Model Exchange: Event Mode (after initialization and at every event).
    EventMode,
    /// Model Exchange: Continuous-Time Mode (the importer's solver integrates).
    ContinuousTimeMode,
}

impl InstanceState {
    /// Whether the state belongs to the Model Exchange calling sequence only.
    pub const fn is_model_exchange(self) -> bool {
        matches!(self, InstanceState::EventMode | InstanceState::ContinuousTimeMode)
    }

    /// Whether the state belongs to the Co-Simulation calling sequence only.
    pub const fn is_co_simulation(self) -> bool {
        matches!(self, InstanceState::StepMode | InstanceState::StepDiscarded | InstanceState::StepCanceled)
    }
}
