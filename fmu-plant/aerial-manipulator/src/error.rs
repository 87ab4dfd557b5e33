//! The plant's error types (a leaf module).

use nalgebra::Matrix3;

/// Error of the plant; the message names the offending quantity and its value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlantError {
    #[error("parameter {name} must be finite and > 0, got {value}")]
    ParameterNotPositive { name: String, value: f64 },
    #[error("parameter {name} must be finite, got {value}")]
    ParameterNotFinite { name: String, value: f64 },
    /// A parameter with several components, one of which is not finite.
    #[error("parameter {name} must be finite")]
    ParameterComponentNotFinite { name: String },
    #[error("parameter {name} must be a finite symmetric positive definite matrix, got {matrix}")]
    InertiaNotPositiveDefinite { name: String, matrix: Matrix3<f64> },
    /// `value` is the quantity as printed (`{:?}` for a composite one).
    #[error("initial {quantity} must be finite, got {value}")]
    InitialNotFinite { quantity: &'static str, value: String },
    #[error("currentCommunicationPoint must be finite, got {t}")]
    CommunicationPointNotFinite { t: f64 },
    #[error("communicationStepSize must be finite and > 0, got {h}")]
    StepSizeNotPositive { h: f64 },
    #[error("communicationStepSize {h:e} needs more than {max_substeps:e} sub-steps of dt_internal {dt_internal}")]
    TooManySubsteps { h: f64, max_substeps: f64, dt_internal: f64 },
    #[error("input {name} must be finite, got {value}")]
    InputNotFinite { name: String, value: f64 },
    /// `motion` is the joint motion as printed with `{:?}`.
    #[error("input joint motion must be finite, got {motion}")]
    JointMotionNotFinite { motion: String },
    #[error("joint motion given but the arm source is Trajectory (expected None)")]
    UnexpectedJointMotion,
    #[error("arm source is External but no joint motion was given")]
    MissingJointMotion,
    #[error("accelerations became non-finite at t = {t}")]
    AccelerationsNotFinite { t: f64 },
    #[error("state {name} became non-finite ({value}) at t = {t}")]
    StateNotFinite { name: &'static str, value: f64, t: f64 },
    #[error("state {name} = {value} exceeds the divergence limit {limit} at t = {t}")]
    Diverged { name: &'static str, value: f64, limit: f64, t: f64 },
    #[error("state world_from_body became non-finite at t = {t}")]
    AttitudeNotFinite { t: f64 },
    #[error("the arm sines can only be changed in trajectory mode")]
    RetuneWithoutTrajectory,
    #[error("the arm sines can only be changed before the motion starts at t0 = {t0} (time is {time})")]
    RetuneAfterStart { t0: f64, time: f64 },
    #[error("arm amplitudes {amplitudes:?} and omegas {omegas:?} must be finite")]
    RetuneNotFinite { amplitudes: [f64; 4], omegas: [f64; 4] },
}

/// Error of the plant's FMU adapter ([`crate::fmu`]): its messages name the FMI variables.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlantFmuError {
    /// The matrix is printed in column-major order.
    #[error("parameters {names} must form a positive definite inertia matrix, got {:?}", .matrix.as_slice())]
    InertiaNotPositiveDefinite { names: String, matrix: Matrix3<f64> },
    #[error("parameter arm_source must be 0 or 1, got {0}")]
    InvalidArmSource(i32),
    #[error("parameter arm_start_mode must be 0, 1 or 2, got {0}")]
    InvalidArmStartMode(i32),
    #[error("invalid parameters: {0}")]
    InvalidParameters(PlantError),
    #[error("doStep before initialization")]
    NotInitialized,
    #[error("step from currentCommunicationPoint {t}: {source}")]
    Step { t: f64, source: PlantError },
    #[error("restored plant state is not finite")]
    RestoredStateNotFinite,
    #[error("Model Exchange call before initialization")]
    ModelExchangeNotInitialized,
    /// The quaternion's four components in nalgebra's order (i, j, k, then the scalar).
    #[error("the quaternion states must not be (near) zero, got {0:?}")]
    ZeroQuaternion(nalgebra::Vector4<f64>),
}

impl From<PlantError> for fmi_core::ModelError {
    fn from(e: PlantError) -> Self {
        fmi_core::ModelError::model(e)
    }
}

impl From<PlantFmuError> for fmi_core::ModelError {
    fn from(e: PlantFmuError) -> Self {
        fmi_core::ModelError::model(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The messages are those of the former `PlantError(String)` (the literals below).
    #[test]
    fn messages_name_the_quantity_and_its_value() {
        let cases: [(PlantError, &str); 6] = [
            (
                PlantError::ParameterNotPositive { name: "links[2].mass".into(), value: -1.0 },
                "parameter links[2].mass must be finite and > 0, got -1",
            ),
            (PlantError::ParameterComponentNotFinite { name: "dh[3]".into() }, "parameter dh[3] must be finite"),
            (
                PlantError::TooManySubsteps { h: 1e3, max_substeps: 1e8, dt_internal: 1e-6 },
                "communicationStepSize 1e3 needs more than 1e8 sub-steps of dt_internal 0.000001",
            ),
            (
                PlantError::Diverged { name: "|omega_body| [rad/s]", value: 12.5, limit: 10.0, t: 0.01 },
                "state |omega_body| [rad/s] = 12.5 exceeds the divergence limit 10 at t = 0.01",
            ),
            (
                PlantError::RetuneNotFinite { amplitudes: [0.0, f64::NAN, 0.0, 0.0], omegas: [1.0; 4] },
                "arm amplitudes [0.0, NaN, 0.0, 0.0] and omegas [1.0, 1.0, 1.0, 1.0] must be finite",
            ),
            (
                PlantError::InitialNotFinite { quantity: "time", value: f64::INFINITY.to_string() },
                "initial time must be finite, got inf",
            ),
        ];
        for (error, message) in cases {
            assert_eq!(error.to_string(), message);
        }
        let singular = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0);
        let adapter = PlantFmuError::InertiaNotPositiveDefinite { names: "J_b_*".into(), matrix: singular };
        assert_eq!(
            adapter.to_string(),
            "parameters J_b_* must form a positive definite inertia matrix, got \
             [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0]"
        );
        let step = PlantFmuError::Step { t: 0.5, source: PlantError::StepSizeNotPositive { h: 0.0 } };
        assert_eq!(
            step.to_string(),
            "step from currentCommunicationPoint 0.5: communicationStepSize must be finite and > 0, got 0"
        );
        assert_eq!(fmi_core::ModelError::from(step.clone()).to_string(), step.to_string());
    }
}
