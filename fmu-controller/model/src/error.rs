//! The controllers' error types.

use crate::fractional::OperatorError;

/// A parameter of a control law (or of its parts) outside its domain; the message names the
/// parameter and its value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParameterError {
    #[error("{name} must be finite and > 0, got {value}")]
    NotPositive { name: String, value: f64 },
    #[error("{name} must be finite and >= 0, got {value}")]
    Negative { name: String, value: f64 },
    #[error("{name} must be in [0, 1], got {value}")]
    OutsideUnitInterval { name: String, value: f64 },
    #[error("allocation.tilt_max must be in (0, pi/2) rad, got {0}")]
    TiltMax(f64),
    #[error("allocation.thrust_max must be finite and > thrust_min = {thrust_min}, got {thrust_max}")]
    ThrustMax { thrust_min: f64, thrust_max: f64 },
    #[error("allocation.min_vertical_fraction must be in (0, 1], got {0}")]
    MinVerticalFraction(f64),
    #[error("takeoff.start_time must be finite, got {0}")]
    TakeoffStartTime(f64),
    #[error("takeoff target must be finite, got {position:?}, yaw {yaw}")]
    TakeoffTarget { position: [f64; 3], yaw: f64 },
    /// A fractional operator of the law cannot be built.
    #[error(transparent)]
    Operator(#[from] OperatorError),
}

/// Error of the controllers' FMU adapter ([`crate::fmu`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerFmuError {
    #[error("internal error: controller used before exitInitializationMode")]
    NotInitialized,
    #[error("communicationStepSize {h:e} s is more than {max_samples:e} sample periods of {sample_period} s")]
    TooManySamples { h: f64, max_samples: f64, sample_period: f64 },
    /// The sample clock of a (tampered) state is not within one period of the step.
    #[error("sample clock at {first} s does not match the step [{t}, {end}) s (sample_period {sample_period})")]
    SampleClockMismatch { first: f64, t: f64, end: f64, sample_period: f64 },
    #[error("invalid parameter: {0}")]
    InvalidParameter(ParameterError),
    /// The parameters of a restored state do not form a valid law.
    #[error("invalid parameters: {0}")]
    InvalidRestoredParameters(ParameterError),
    #[error("the control law's parameters differ from the FMU's")]
    LawParametersDiffer,
    #[error("the control law and the reference are not both initialized")]
    NotBothInitialized,
}

impl From<ControllerFmuError> for fmi_core::ModelError {
    fn from(e: ControllerFmuError) -> Self {
        fmi_core::ModelError::model(e)
    }
}
