//! The controllers' error types.

use crate::fractional::OperatorError;

/// A parameter of a control law (or of its parts) outside its domain; the message names the
/// parameter and its value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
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
#[non_exhaustive]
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The messages are those of the former `Result<_, String>` and `ModelError::new` (the
    /// literals below); the controller FMU wraps a law's error in "invalid parameter: ".
    #[test]
    fn messages_are_unchanged() {
        let thrust = ParameterError::ThrustMax { thrust_min: 2.0, thrust_max: 1.0 };
        assert_eq!(thrust.to_string(), "allocation.thrust_max must be finite and > thrust_min = 2, got 1");
        let target = ParameterError::TakeoffTarget { position: [0.0, 0.0, f64::NAN], yaw: 0.5 };
        assert_eq!(target.to_string(), "takeoff target must be finite, got [0.0, 0.0, NaN], yaw 0.5");
        let operator = ParameterError::from(OperatorError::OrderOutOfRange(1.5));
        assert_eq!(operator.to_string(), "fractional order must be in [0, 1], got 1.5");
        let wrapped = ControllerFmuError::InvalidParameter(thrust);
        assert_eq!(
            fmi_core::ModelError::from(wrapped).to_string(),
            "invalid parameter: allocation.thrust_max must be finite and > thrust_min = 2, got 1"
        );
        let samples = ControllerFmuError::TooManySamples { h: 1e4, max_samples: 1e6, sample_period: 1e-3 };
        assert_eq!(samples.to_string(), "communicationStepSize 1e4 s is more than 1e6 sample periods of 0.001 s");
        let clock = ControllerFmuError::SampleClockMismatch { first: 2.0, t: 0.0, end: 0.01, sample_period: 0.001 };
        assert_eq!(clock.to_string(), "sample clock at 2 s does not match the step [0, 0.01) s (sample_period 0.001)");
        let modes = OperatorError::TooManyModes {
            max_modes: 63,
            window: 64,
            log_spacing: 0.2,
            horizon: 1e9,
            horizon_steps: 1e12,
            h: 1e-3,
        };
        assert_eq!(
            modes.to_string(),
            "bounded GL needs more than 63 modes (window 64, log_spacing 0.2, horizon 1000000000 s = 1e12 steps at \
             h = 0.001 s) but the state is limited to 128 floats: reduce the horizon or the window, or increase \
             log_spacing"
        );
        let state = OperatorError::StateParameters(Box::new(OperatorError::WindowOutOfRange(0)));
        assert_eq!(state.to_string(), "invalid BoundedGl state: bounded GL window must be in 1..=64, got 0");
    }
}
