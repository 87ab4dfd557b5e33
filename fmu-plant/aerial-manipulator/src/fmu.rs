//! The FMU adapter of the plant (for both standards): [`AerialManipulatorFmu`] implements
//! [`fmi_core::Model`] (modelIdentifier `AerialManipulator`).
//!
//! - Parameters (fixed, set before fmi2ExitInitializationMode) default to the paper's values
//!   ([`Params::default`], Tables 1-2, eq. 26). The plant is built from them in
//!   fmi2ExitInitializationMode.
//! - Inputs are held over each communication step (`F`, body torque, and in external arm mode
//!   the joint motion `q_in, qd_in, qdd_in` at currentCommunicationPoint).
//! - Outputs are cached at the end of each doStep (and at fmi2ExitInitializationMode), so they
//!   change only in doStep: no direct feedthrough. `F_cd`, `tau_cd` are the exact coupling
//!   terms of form (8), evaluated at the end of the step with the step's inputs.
//!
//! All dynamic data lives in the struct's fields (the [`Plant`] included): FMU state is a
//! clone, serialization is serde.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use fmi_core::{DefaultExperiment, LogCategory, Logger, Model, ModelError, ModelInfo, Status, Variable, variables};

use crate::error::PlantFmuError;

use crate::{
    ArmSource, ArmTrajectory, InitialState, Inputs, JointMotion, JointSine, N_LINKS, Params, Plant, StartMode,
    quaternion_from_euler_zyx,
};

/// Smallest accepted mass [kg] (masses must be > 0).
const MIN_MASS: f64 = 1e-9;
/// Allowed range of the internal RK4 step `dt_internal` [s].
const DT_INTERNAL_RANGE: (f64, f64) = (1e-6, 0.1);
/// Shortest accepted blend duration [s].
const MIN_BLEND_DURATION: f64 = 1e-6;

/// `arm_source` values.
const ARM_SOURCE_TRAJECTORY: i32 = 0;
const ARM_SOURCE_EXTERNAL: i32 = 1;
/// `arm_start_mode` values.
const START_PAPER: i32 = 0;
const START_IMPULSE: i32 = 1;
const START_BLENDED: i32 = 2;

/// Initial base state as set through the parameters `x0 .. r0`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct InitialBase {
    /// Position of `O`, world NED [m].
    pub position_world: Vector3<f64>,
    /// Velocity of `O`, world NED [m/s].
    pub velocity_world: Vector3<f64>,
    /// ZYX Euler angles `[phi, theta, psi]` of world_from_body [rad].
    pub euler_zyx: Vector3<f64>,
    /// Body angular velocity `[p, q, r]`, body FRD [rad/s].
    pub omega_body: Vector3<f64>,
}

/// Arm settings as set through the `arm_*` parameters (become [`Params::arm`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArmSettings {
    /// 0: eq. (26) trajectory, 1: external joint inputs.
    pub source: i32,
    /// 0: paper (no impulse), 1: momentum-consistent impulse, 2: smooth blend.
    pub start_mode: i32,
    /// Start time `t0` of eq. (26) [s].
    pub t0: f64,
    /// Duration of the smooth blend (start mode 2) [s].
    pub blend_duration: f64,
    /// `q_j = bias + A sin(omega (t - t0))` per joint (eq. 26).
    pub joints: [JointSine; N_LINKS],
}

impl Default for ArmSettings {
    fn default() -> Self {
        let tr = ArmTrajectory::default();
        ArmSettings {
            source: ARM_SOURCE_TRAJECTORY,
            start_mode: START_PAPER,
            t0: tr.t0,
            blend_duration: 2.0,
            joints: tr.joints,
        }
    }
}

impl ArmSettings {
    /// The plant's arm source.
    fn arm_source(&self) -> ArmSource {
        if self.source == ARM_SOURCE_EXTERNAL {
            return ArmSource::External;
        }
        let start = match self.start_mode {
            START_IMPULSE => StartMode::Impulse,
            START_BLENDED => StartMode::Blended { duration: self.blend_duration },
            _ => StartMode::Paper,
        };
        ArmSource::Trajectory(ArmTrajectory { t0: self.t0, joints: self.joints, start })
    }
}

/// Output values cached at the end of the last step (or at initialization).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Outputs {
    /// [m], world NED.
    pub position_world: Vector3<f64>,
    /// [m/s], world NED.
    pub velocity_world: Vector3<f64>,
    /// ZYX Euler `[phi, theta, psi]` [rad].
    pub euler_zyx: Vector3<f64>,
    /// `[p, q, r]` body FRD [rad/s].
    pub omega_body: Vector3<f64>,
    /// `q1..q4` [rad].
    pub joint_angles: [f64; N_LINKS],
    /// Coupling force `F_cd`, world [N] (form 8).
    pub f_cd_world: Vector3<f64>,
    /// Coupling torque `tau_cd`, body [N m] (form 8).
    pub tau_cd_body: Vector3<f64>,
    /// `O` -> system COM, body [m] (eq. 6).
    pub r_oc_body: Vector3<f64>,
}

impl Outputs {
    /// True when every output is finite. Every component is tested, with `&` (no early exit,
    /// no iterator adapters): straight-line code of about 3 instructions a value, against
    /// some 16 through a chained iterator (callgrind).
    fn all_finite(&self) -> bool {
        let vectors = [
            &self.position_world,
            &self.velocity_world,
            &self.euler_zyx,
            &self.omega_body,
            &self.f_cd_world,
            &self.tau_cd_body,
            &self.r_oc_body,
        ];
        let mut finite = self.joint_angles.iter().fold(true, |ok, x| ok & x.is_finite());
        for v in vectors {
            finite &= v.x.is_finite() & v.y.is_finite() & v.z.is_finite();
        }
        finite
    }

    /// The outputs of `plant` with its coupling terms taken from `derivatives`.
    pub(crate) fn of(plant: &Plant, derivatives: &crate::Derivatives) -> Self {
        Outputs {
            position_world: plant.position_world(),
            velocity_world: plant.velocity_world(),
            euler_zyx: plant.euler_zyx(),
            omega_body: plant.omega_body(),
            joint_angles: plant.joint_angles(),
            f_cd_world: derivatives.f_cd_world,
            tau_cd_body: derivatives.tau_cd_body,
            r_oc_body: derivatives.inertia.r_oc_body,
        }
    }
}

/// The aerial manipulator as an FMI 2.0 Co-Simulation model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AerialManipulatorFmu {
    /// Physical and numerical parameters; `params.arm` is replaced by `arm` at initialization.
    pub params: Params,
    /// Arm parameters.
    pub arm: ArmSettings,
    /// Initial state parameters.
    pub initial: InitialBase,
    /// Held inputs: thrust `F` [N] and body torque [N m].
    pub inputs: Inputs,
    /// Held joint inputs (external arm mode) at currentCommunicationPoint.
    pub joint_inputs: JointMotion,
    /// The plant, built in fmi2ExitInitializationMode.
    pub plant: Option<Plant>,
    /// Outputs at the last communication point.
    pub outputs: Outputs,
    /// Model Exchange states and discrete state ([`crate::fmu_me`]).
    pub me_state: crate::fmu_me::ModelExchangeState,
}

impl Default for AerialManipulatorFmu {
    fn default() -> Self {
        let params = Params::default();
        // Hover thrust m_UAM g, so that an unconnected plant hovers.
        let inputs = Inputs { thrust: params.total_mass() * params.gravity, torque_body: Vector3::zeros() };
        AerialManipulatorFmu {
            params,
            arm: ArmSettings::default(),
            initial: InitialBase::default(),
            inputs,
            joint_inputs: JointMotion::nominal(),
            plant: None,
            outputs: Outputs::default(),
            me_state: Default::default(),
        }
    }
}

/// Positive definiteness (the matrix is symmetric by construction: each off-diagonal
/// variable sets both entries).
fn check_inertia(names: &str, m: &Matrix3<f64>) -> Result<(), ModelError> {
    if m.cholesky().is_some() {
        Ok(())
    } else {
        Err(PlantFmuError::InertiaNotPositiveDefinite { names: names.to_string(), matrix: *m }.into())
    }
}

impl AerialManipulatorFmu {
    /// The plant's parameters and initial state from the parameter variables, with checks
    /// whose messages name the FMI variables.
    fn plant_setup(&self, start_time: f64) -> Result<(Params, InitialState), ModelError> {
        check_inertia("J_b_*", &self.params.base_inertia_body)?;
        for (j, link) in self.params.links.iter().enumerate() {
            check_inertia(&format!("link{}_I_*", j + 1), &link.inertia_com_link)?;
        }
        if !matches!(self.arm.source, ARM_SOURCE_TRAJECTORY | ARM_SOURCE_EXTERNAL) {
            return Err(PlantFmuError::InvalidArmSource(self.arm.source).into());
        }
        if !matches!(self.arm.start_mode, START_PAPER | START_IMPULSE | START_BLENDED) {
            return Err(PlantFmuError::InvalidArmStartMode(self.arm.start_mode).into());
        }
        let mut params = self.params.clone();
        params.arm = self.arm.arm_source();
        let init = InitialState {
            time: start_time,
            base: crate::BaseState {
                position_world: self.initial.position_world,
                velocity_world: self.initial.velocity_world,
                world_from_body: quaternion_from_euler_zyx(&self.initial.euler_zyx),
                omega_body: self.initial.omega_body,
            },
            external_joints: self.joint_inputs,
        };
        Ok((params, init))
    }
}

/// Sets entry `(r, c)` of a symmetric matrix and its mirror `(c, r)`.
fn set_symmetric(matrix: &mut Matrix3<f64>, (r, c): (usize, usize), value: f64) {
    matrix[(r, c)] = value;
    matrix[(c, r)] = value;
}

/// The eq. (26) amplitudes and frequencies can change between steps until the arm motion
/// starts: the past does not depend on them, so the run equals one that had them from the start.
fn arm_sines_tunable(m: &AerialManipulatorFmu) -> Option<String> {
    let plant = m.plant.as_ref()?;
    match &plant.params().arm {
        ArmSource::Trajectory(trajectory) if plant.time() < trajectory.t0 => None,
        ArmSource::Trajectory(trajectory) => {
            Some(format!("the arm motion started at arm_t0 = {} s (time is {} s)", trajectory.t0, plant.time()))
        }
        ArmSource::External => Some("arm_source = 1: the joints come from the inputs, not from eq. (26)".into()),
    }
}

impl Model for AerialManipulatorFmu {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "AerialManipulator",
            model_name: "AerialManipulator",
            description: "Quadrotor (NED/FRD) + 4-DOF arm with prescribed joint motion, coupled exactly through \
                          the mutable inertia parameters (Zheng et al., eqs. 1-8, 26); classic RK4 at dt_internal",
            author: "aerial-manipulator-fmu project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 40.0, step_size: 1e-3 },
        }
    }

    fn variables() -> Vec<Variable<Self>> {
        let mut table = variables! { AerialManipulatorFmu;
            // ---- Parameters: UAV (Section 4.1) ----
            parameter m_b: Float64 { unit: "kg", min: MIN_MASS, description: "UAV mass m_b", value: params.base_mass },
            for ($e, $i) in [("xx", 0), ("yy", 1), ("zz", 2)] {
                parameter ["J_b_", $e]: Float64 {
                    unit: "kg.m2", min: 0.0,
                    description: concat!("UAV inertia J_b about O, body axes, element ", $e),
                    value: params.base_inertia_body[($i, $i)],
                },
            },
            for ($e, $r, $c) in [("xy", 0, 1), ("xz", 0, 2), ("yz", 1, 2)] {
                parameter ["J_b_", $e]: Float64 {
                    unit: "kg.m2",
                    description: concat!("UAV inertia J_b about O, body axes, element ", $e),
                    get: |m| m.params.base_inertia_body[($r, $c)],
                    set: |m, v| set_symmetric(&mut m.params.base_inertia_body, ($r, $c), v),
                },
            },
            parameter wheelbase: Float64 {
                unit: "m", min: 0.0,
                description: "Wheelbase l (informational: thrust and torques are inputs)",
                value: params.wheelbase,
            },
            parameter gravity: Float64 {
                unit: "m/s2", description: "Gravitational acceleration g (world gravity +g e3, NED)", value: params.gravity,
            },

            // ---- Parameters: arm links (Table 1) and modified DH table (Table 2) ----
            for ($j) in [1, 2, 3, 4] {
                parameter ["link", $j, "_mass"]: Float64 {
                    unit: "kg", min: MIN_MASS,
                    description: concat!("Mass of link ", $j, " (Table 1)"),
                    value: params.links[$j - 1].mass,
                },
                for ($i, $x) in [(0, "x"), (1, "y"), (2, "z")] {
                    parameter ["link", $j, "_com_", $x]: Float64 {
                        unit: "m",
                        description: concat!("COM of link ", $j, ", ", $x, " in link frame ", $j, " (Table 1)"),
                        value: params.links[$j - 1].com_link[$i],
                    },
                },
                for ($e, $i) in [("xx", 0), ("yy", 1), ("zz", 2)] {
                    parameter ["link", $j, "_I_", $e]: Float64 {
                        unit: "kg.m2", min: 0.0,
                        description: concat!(
                            "Inertia matrix of link ", $j, " about its COM, link-frame axes, element ", $e, " (Table 1)"
                        ),
                        value: params.links[$j - 1].inertia_com_link[($i, $i)],
                    },
                },
                for ($e, $r, $c) in [("xy", 0, 1), ("xz", 0, 2), ("yz", 1, 2)] {
                    parameter ["link", $j, "_I_", $e]: Float64 {
                        unit: "kg.m2",
                        description: concat!(
                            "Inertia matrix of link ", $j, " about its COM, link-frame axes, element ", $e, " (Table 1)"
                        ),
                        get: |m| m.params.links[$j - 1].inertia_com_link[($r, $c)],
                        set: |m, v| set_symmetric(&mut m.params.links[$j - 1].inertia_com_link, ($r, $c), v),
                    },
                },
            },
            for ($j) in [1, 2, 3, 4] {
                parameter ["dh", $j, "_alpha"]: Float64 {
                    unit: "rad",
                    description: concat!("Modified DH alpha_{i-1} of row i = ", $j, " (Table 2)"),
                    value: params.dh[$j - 1].alpha_prev,
                },
                parameter ["dh", $j, "_a"]: Float64 {
                    unit: "m",
                    description: concat!("Modified DH a_{i-1} of row i = ", $j, " (Table 2)"),
                    value: params.dh[$j - 1].a_prev,
                },
                parameter ["dh", $j, "_d"]: Float64 {
                    unit: "m", description: concat!("Modified DH d_", $j, " (Table 2)"), value: params.dh[$j - 1].d,
                },
                parameter ["dh", $j, "_theta_offset"]: Float64 {
                    unit: "rad",
                    description: concat!("Joint offset: theta_", $j, " = q", $j, " + offset (Table 2)"),
                    value: params.dh[$j - 1].theta_offset,
                },
            },

            // ---- Parameters: integrator ----
            parameter dt_internal: Float64 {
                unit: "s", min: DT_INTERNAL_RANGE.0, max: DT_INTERNAL_RANGE.1,
                description: "Fixed internal step of the classic RK4 integrator",
                value: params.dt_internal,
            },

            // ---- Parameters: initial state ----
            for ($i, $x, $north) in [(0, "x", "north"), (1, "y", "east"), (2, "z", "down")] {
                parameter [$x, "0"]: Float64 {
                    unit: "m", description: concat!("Initial position of O, world ", $north), value: initial.position_world[$i],
                },
            },
            for ($i, $x, $north) in [(0, "x", "north"), (1, "y", "east"), (2, "z", "down")] {
                parameter ["v", $x, "0"]: Float64 {
                    unit: "m/s", description: concat!("Initial velocity of O, world ", $north), value: initial.velocity_world[$i],
                },
            },
            for ($i, $angle, $roll) in [(0, "phi", "roll"), (1, "theta", "pitch"), (2, "psi", "yaw")] {
                parameter [$angle, "0"]: Float64 {
                    unit: "rad", description: concat!("Initial ", $roll, " (ZYX Euler)"), value: initial.euler_zyx[$i],
                },
            },
            for ($i, $rate, $roll) in [(0, "p", "roll"), (1, "q", "pitch"), (2, "r", "yaw")] {
                parameter [$rate, "0"]: Float64 {
                    unit: "rad/s", description: concat!("Initial body ", $roll, " rate (FRD)"), value: initial.omega_body[$i],
                },
            },

            // ---- Parameters: arm motion (eq. 26) ----
            parameter arm_source: Int32 {
                min: ARM_SOURCE_TRAJECTORY, max: ARM_SOURCE_EXTERNAL,
                description: "Joint motion source: 0 = eq. (26) trajectory, 1 = external inputs q*_in, qd*_in, qdd*_in",
                value: arm.source,
            },
            parameter arm_start_mode: Int32 {
                min: START_PAPER, max: START_BLENDED,
                description: "Start of eq. (26) at arm_t0: 0 = paper (no impulse), 1 = momentum-consistent impulse, \
                              2 = smooth blend over arm_blend_duration",
                value: arm.start_mode,
            },
            parameter arm_t0: Float64 { unit: "s", description: "Start time t0 of the eq. (26) motion", value: arm.t0 },
            parameter arm_blend_duration: Float64 {
                unit: "s", min: MIN_BLEND_DURATION,
                description: "Duration of the quintic amplitude ramp (arm_start_mode = 2)",
                value: arm.blend_duration,
            },
            for ($j) in [1, 2, 3, 4] {
                parameter ["arm_q", $j, "_bias"]: Float64 {
                    unit: "rad",
                    description: concat!("Eq. (26): constant part of q", $j, " (also its value before arm_t0)"),
                    value: arm.joints[$j - 1].bias,
                },
                parameter ["arm_q", $j, "_amplitude"]: Float64 {
                    unit: "rad", tunable_while: arm_sines_tunable,
                    description: concat!("Eq. (26): amplitude of the sine of q", $j, " (tunable until arm_t0)"),
                    value: arm.joints[$j - 1].amplitude,
                },
                parameter ["arm_q", $j, "_omega"]: Float64 {
                    unit: "rad/s", tunable_while: arm_sines_tunable,
                    description: concat!("Eq. (26): angular frequency of the sine of q", $j, " (tunable until arm_t0)"),
                    value: arm.joints[$j - 1].omega,
                },
            },

            // ---- Inputs (held over the communication step) ----
            input F: Float64 {
                unit: "N", description: "Total rotor thrust along body -e3 (start: hover thrust m_UAM g)", value: inputs.thrust,
            },
            for ($i, $x) in [(0, "x"), (1, "y"), (2, "z")] {
                input ["tau_", $x]: Float64 {
                    unit: "N.m", description: concat!("Rotor torque, body ", $x, " (FRD)"), value: inputs.torque_body[$i],
                },
            },
            for ($j) in [1, 2, 3, 4] {
                input ["q", $j, "_in"]: Float64 {
                    unit: "rad",
                    description: concat!("Joint angle q", $j, " at currentCommunicationPoint (arm_source = 1)"),
                    value: joint_inputs.q[$j - 1],
                },
                input ["qd", $j, "_in"]: Float64 {
                    unit: "rad/s",
                    description: concat!("Joint rate of q", $j, " at currentCommunicationPoint (arm_source = 1)"),
                    value: joint_inputs.qd[$j - 1],
                },
                input ["qdd", $j, "_in"]: Float64 {
                    unit: "rad/s2",
                    description: concat!("Joint acceleration of q", $j, ", held over the step (arm_source = 1)"),
                    value: joint_inputs.qdd[$j - 1],
                },
            },

            // ---- Outputs (cached at the end of each step) ----
            for ($i, $x, $north) in [(0, "x", "north"), (1, "y", "east"), (2, "z", "down")] {
                output [$x]: Float64 {
                    unit: "m", description: concat!("Position of O, world ", $north, " (NED)"), value: outputs.position_world[$i],
                },
            },
            for ($i, $x, $north) in [(0, "x", "north"), (1, "y", "east"), (2, "z", "down")] {
                output ["v", $x]: Float64 {
                    unit: "m/s", description: concat!("Velocity of O, world ", $north, " (NED)"), value: outputs.velocity_world[$i],
                },
            },
            for ($i, $angle, $roll) in [(0, "phi", "Roll"), (1, "theta", "Pitch"), (2, "psi", "Yaw")] {
                output [$angle]: Float64 {
                    unit: "rad", description: concat!($roll, " (ZYX Euler)"), value: outputs.euler_zyx[$i],
                },
            },
            for ($i, $rate, $roll) in [(0, "p", "roll"), (1, "q", "pitch"), (2, "r", "yaw")] {
                output [$rate]: Float64 {
                    unit: "rad/s", description: concat!("Body ", $roll, " rate (FRD)"), value: outputs.omega_body[$i],
                },
            },
            for ($j) in [1, 2, 3, 4] {
                output ["q", $j]: Float64 {
                    unit: "rad", description: concat!("Joint angle q", $j), value: outputs.joint_angles[$j - 1],
                },
            },
            for ($i, $x, $north) in [(0, "x", "north"), (1, "y", "east"), (2, "z", "down")] {
                output ["F_cd_", $x]: Float64 {
                    unit: "N", description: concat!("Coupling force F_cd, world ", $north, " (form 8)"), value: outputs.f_cd_world[$i],
                },
            },
            for ($i, $x) in [(0, "x"), (1, "y"), (2, "z")] {
                output ["tau_cd_", $x]: Float64 {
                    unit: "N.m", description: concat!("Coupling torque tau_cd, body ", $x, " (form 8)"), value: outputs.tau_cd_body[$i],
                },
            },
            for ($i, $x) in [(0, "x"), (1, "y"), (2, "z")] {
                output ["r_oc_", $x]: Float64 {
                    unit: "m", description: concat!("O to system COM, body ", $x, " (eq. 6)"), value: outputs.r_oc_body[$i],
                },
            },

            // ---- Locals: total momentum (a conservation check), computed from the plant's
            // state when read (not on every step) ----
            for ($i, $x, $north) in [(0, "x", "north"), (1, "y", "east"), (2, "z", "down")] {
                local ["momentum_", $x]: Float64 {
                    unit: "N.s", description: concat!("Total linear momentum, world ", $north),
                    get: |m| m.plant.as_ref().map_or(0.0, |p| p.momentum().linear_world[$i]),
                },
            },
            for ($i, $x, $north) in [(0, "x", "north"), (1, "y", "east"), (2, "z", "down")] {
                local ["angular_momentum_", $x]: Float64 {
                    unit: "N.m.s", description: concat!("Total angular momentum about the world origin, ", $north),
                    get: |m| m.plant.as_ref().map_or(0.0, |p| p.momentum().angular_world[$i]),
                },
            },
        };
        // ---- Model Exchange: the continuous states and their derivatives ----
        table.extend(crate::fmu_me::state_variables());
        table
    }

    fn model_exchange() -> Option<fmi_core::ModelExchange<Self>> {
        Some(fmi_core::ModelExchange::of())
    }

    fn exit_initialization_mode(&mut self, start_time: f64, log: &Logger) -> Result<(), ModelError> {
        let (params, init) = self.plant_setup(start_time)?;
        let plant = Plant::new(params, init).map_err(PlantFmuError::InvalidParameters)?;
        // Initial outputs with the inputs held at initialization (the plant's own initial
        // derivatives use zero inputs).
        self.outputs = Outputs::of(&plant, &plant.evaluate(&self.inputs));
        log.log(
            Status::Ok,
            LogCategory::Model,
            &format!(
                "initialized at t = {start_time}: m_UAM = {} kg, arm {:?}, dt_internal = {} s",
                plant.params().total_mass(),
                plant.params().arm,
                plant.params().dt_internal
            ),
        );
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &Logger) -> Result<(), ModelError> {
        let plant = self.plant.as_mut().ok_or(PlantFmuError::NotInitialized)?;
        // Tunable arm sines (set since the last step) take effect now, if the motion has not started.
        if let ArmSource::Trajectory(trajectory) = &plant.params().arm {
            let wanted = (self.arm.joints.map(|j| j.amplitude), self.arm.joints.map(|j| j.omega));
            if wanted != (trajectory.joints.map(|j| j.amplitude), trajectory.joints.map(|j| j.omega)) {
                plant.retune_arm_sines(wanted.0, wanted.1)?;
            }
        }
        let arm = matches!(plant.params().arm, ArmSource::External).then_some(&self.joint_inputs);
        plant.step(t, h, &self.inputs, arm).map_err(|source| PlantFmuError::Step { t, source })?;
        self.outputs = Outputs::of(plant, plant.derivatives());
        Ok(())
    }

    /// The outputs are the fields of [`Outputs`], each read by exactly one output variable.
    fn outputs_finite(&self) -> Option<bool> {
        Some(self.outputs.all_finite())
    }

    fn validate_restored_state(&self) -> Result<(), ModelError> {
        if let Some(plant) = &self.plant {
            plant.params().validate()?;
            if !plant.base_state().is_finite() || !plant.joints().is_finite() {
                return Err(PlantFmuError::RestoredStateNotFinite.into());
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::{Accessor, Causality};

    /// Every inertia variable moves its entry and, off the diagonal, the mirror entry with it.
    #[test]
    fn inertia_variables_keep_the_matrices_symmetric() {
        let default = AerialManipulatorFmu::default();
        let mut m = default.clone();
        let mut count = 0;
        for v in AerialManipulatorFmu::variables() {
            if let (true, Accessor::Float64 { get, set: Some(set), .. }) =
                (v.name.starts_with("J_b_") || v.name.contains("_I_"), v.accessor)
            {
                let moved = get(&m) + 0.01;
                set(&mut m, moved);
                count += 1;
            }
        }
        assert_eq!(count, 6 * (1 + N_LINKS));
        assert_eq!(m.params.base_inertia_body, default.params.base_inertia_body.add_scalar(0.01));
        for (link, default) in m.params.links.iter().zip(&default.params.links) {
            assert_eq!(link.inertia_com_link, default.inertia_com_link.add_scalar(0.01));
        }
    }

    /// `outputs_finite` sees every output: a NaN in any field of [`Outputs`] is reported, and
    /// exactly one output variable reads that field.
    #[test]
    fn outputs_finite_covers_every_output_variable() {
        type Poke = fn(&mut Outputs, usize) -> bool;
        let pokes: [(Poke, usize); 8] = [
            (|o, i| std::mem::replace(&mut o.position_world[i], f64::NAN).is_finite(), 3),
            (|o, i| std::mem::replace(&mut o.velocity_world[i], f64::NAN).is_finite(), 3),
            (|o, i| std::mem::replace(&mut o.euler_zyx[i], f64::NAN).is_finite(), 3),
            (|o, i| std::mem::replace(&mut o.omega_body[i], f64::NAN).is_finite(), 3),
            (|o, i| std::mem::replace(&mut o.joint_angles[i], f64::NAN).is_finite(), N_LINKS),
            (|o, i| std::mem::replace(&mut o.f_cd_world[i], f64::NAN).is_finite(), 3),
            (|o, i| std::mem::replace(&mut o.tau_cd_body[i], f64::NAN).is_finite(), 3),
            (|o, i| std::mem::replace(&mut o.r_oc_body[i], f64::NAN).is_finite(), 3),
        ];
        let getters: Vec<_> = AerialManipulatorFmu::variables()
            .into_iter()
            .filter_map(|v| match v.accessor {
                Accessor::Float64 { get, .. } if v.causality == Causality::Output => Some(get),
                _ => None,
            })
            .collect();
        assert_eq!(getters.len(), pokes.iter().map(|p| p.1).sum::<usize>(), "every output is a field of Outputs");
        let clean = AerialManipulatorFmu::default();
        assert_eq!(clean.outputs_finite(), Some(true));
        for (poke, len) in pokes {
            for i in 0..len {
                let mut m = clean.clone();
                assert!(poke(&mut m.outputs, i));
                assert_eq!(m.outputs_finite(), Some(false));
                assert_eq!(getters.iter().filter(|get| get(&m).is_nan()).count(), 1);
            }
        }
    }
}
