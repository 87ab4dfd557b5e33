//! The instance's place in the calling sequence, in FMI 3.0 names. Each boundary maps it to
//! its standard's states (FMI 2.0: StepComplete, StepFailed; FMI 3.0 adds Configuration Mode
//! over it) and owns the table of which function is allowed where.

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
}
