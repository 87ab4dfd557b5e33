//! The Sensors FMU's error type.

use crate::noise::DegenerateGenerator;

/// Error of the Sensors FMU.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The messages are those of the former `ModelError::new` calls (the literals below).
    #[test]
    fn messages_are_unchanged() {
        let many = SensorsError::TooManySamples { h: 10.0, t: 0.0, due: 2e6, period: 5e-6, max_samples: 1e6 };
        assert_eq!(
            many.to_string(),
            "communicationStepSize 10 s from 0 s needs 2000000 samples of sample_period 0.000005 s (at most 1000000)"
        );
        assert_eq!(SensorsError::NegativeSeed(-3).to_string(), "seed -3 < 0");
        assert_eq!(SensorsError::from(DegenerateGenerator).to_string(), "degenerate noise generator state");
        let restored = fmi_core::ModelError::from(SensorsError::RestoredGroupNotFinite { group: 2 });
        assert_eq!(restored.to_string(), "restored sensor group 2 holds non-finite values");
    }
}
