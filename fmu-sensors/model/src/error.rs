//! The Sensors FMU's error type.

use crate::noise::DegenerateGenerator;

/// Error of the Sensors FMU.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensorsError {
    #[error("internal error: Sensors used before exitInitializationMode")]
    NotInitialized,
    #[error("seed {0} < 0")]
    NegativeSeed(i32),
    #[error(
        "communicationStepSize {h} s from {t} s needs {due} samples of sample_period {period} s (at most {max_samples})"
    )]
    TooManySamples { h: f64, t: f64, due: f64, period: f64, max_samples: f64 },
    #[error(transparent)]
    Noise(#[from] DegenerateGenerator),
    #[error("restored inputs or start time are not finite")]
    RestoredInputsNotFinite,
    #[error("restored sensor group {group} holds non-finite values")]
    RestoredGroupNotFinite { group: usize },
    #[error("restored noise generator of sensor group {group} is degenerate")]
    RestoredGeneratorDegenerate { group: usize },
}

impl From<SensorsError> for fmi_core::ModelError {
    fn from(e: SensorsError) -> Self {
        fmi_core::ModelError::model(e)
    }
}
