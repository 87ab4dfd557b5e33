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

use fmi_core::{DefaultExperiment, LogCategory, Logger, Model, ModelError, ModelInfo, Status, Variable};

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
    /// True when every output is finite.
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
        vectors.iter().flat_map(|v| v.iter()).chain(&self.joint_angles).all(|x| x.is_finite())
    }

    /// The outputs of `plant` with its coupling terms taken from `derivatives`.
    fn of(plant: &Plant, derivatives: &crate::Derivatives) -> Self {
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
        Err(ModelError::new(format!(
            "parameters {names} must form a positive definite inertia matrix, got {:?}",
            m.as_slice()
        )))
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
            return Err(ModelError::new(format!("parameter arm_source must be 0 or 1, got {}", self.arm.source)));
        }
        if !matches!(self.arm.start_mode, START_PAPER | START_IMPULSE | START_BLENDED) {
            return Err(ModelError::new(format!(
                "parameter arm_start_mode must be 0, 1 or 2, got {}",
                self.arm.start_mode
            )));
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

/// `$j`-th link (1-based literal): mass, COM, inertia tensor (paper Table 1).
macro_rules! link_variables {
    ($vars:ident, $j:literal) => {{
        const J: usize = $j - 1;
        $vars.push(
            V::parameter(
                concat!("link", $j, "_mass"),
                "kg",
                concat!("Mass of link ", $j, " (Table 1)"),
                |m| m.params.links[J].mass,
                |m, v| m.params.links[J].mass = v,
            )
            .min(MIN_MASS),
        );
        $vars.push(V::parameter(
            concat!("link", $j, "_com_x"),
            "m",
            concat!("COM of link ", $j, ", x in link frame ", $j, " (Table 1)"),
            |m| m.params.links[J].com_link.x,
            |m, v| m.params.links[J].com_link.x = v,
        ));
        $vars.push(V::parameter(
            concat!("link", $j, "_com_y"),
            "m",
            concat!("COM of link ", $j, ", y in link frame ", $j, " (Table 1)"),
            |m| m.params.links[J].com_link.y,
            |m, v| m.params.links[J].com_link.y = v,
        ));
        $vars.push(V::parameter(
            concat!("link", $j, "_com_z"),
            "m",
            concat!("COM of link ", $j, ", z in link frame ", $j, " (Table 1)"),
            |m| m.params.links[J].com_link.z,
            |m, v| m.params.links[J].com_link.z = v,
        ));
        inertia_variable!($vars, $j, "xx", 0, 0);
        inertia_variable!($vars, $j, "yy", 1, 1);
        inertia_variable!($vars, $j, "zz", 2, 2);
        inertia_variable!($vars, $j, "xy", 0, 1);
        inertia_variable!($vars, $j, "xz", 0, 2);
        inertia_variable!($vars, $j, "yz", 1, 2);
    }};
}

/// One entry of link `$j`'s inertia matrix about its COM (sets both symmetric entries).
macro_rules! inertia_variable {
    ($vars:ident, $j:literal, $entry:literal, $r:literal, $c:literal) => {{
        let v = V::parameter(
            concat!("link", $j, "_I_", $entry),
            "kg.m2",
            concat!("Inertia matrix of link ", $j, " about its COM, link-frame axes, element ", $entry, " (Table 1)"),
            |m| m.params.links[$j - 1].inertia_com_link[($r, $c)],
            |m, v| {
                m.params.links[$j - 1].inertia_com_link[($r, $c)] = v;
                m.params.links[$j - 1].inertia_com_link[($c, $r)] = v;
            },
        );
        $vars.push(if $r == $c { v.min(0.0) } else { v });
    }};
}

/// Modified-DH row `$j` (paper Table 2).
macro_rules! dh_variables {
    ($vars:ident, $j:literal) => {{
        const J: usize = $j - 1;
        $vars.push(V::parameter(
            concat!("dh", $j, "_alpha"),
            "rad",
            concat!("Modified DH alpha_{i-1} of row i = ", $j, " (Table 2)"),
            |m| m.params.dh[J].alpha_prev,
            |m, v| m.params.dh[J].alpha_prev = v,
        ));
        $vars.push(V::parameter(
            concat!("dh", $j, "_a"),
            "m",
            concat!("Modified DH a_{i-1} of row i = ", $j, " (Table 2)"),
            |m| m.params.dh[J].a_prev,
            |m, v| m.params.dh[J].a_prev = v,
        ));
        $vars.push(V::parameter(
            concat!("dh", $j, "_d"),
            "m",
            concat!("Modified DH d_", $j, " (Table 2)"),
            |m| m.params.dh[J].d,
            |m, v| m.params.dh[J].d = v,
        ));
        $vars.push(V::parameter(
            concat!("dh", $j, "_theta_offset"),
            "rad",
            concat!("Joint offset: theta_", $j, " = q", $j, " + offset (Table 2)"),
            |m| m.params.dh[J].theta_offset,
            |m, v| m.params.dh[J].theta_offset = v,
        ));
    }};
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

/// Eq. (26) trajectory of joint `$j`: `q = bias + A sin(omega (t - t0))`.
macro_rules! trajectory_variables {
    ($vars:ident, $j:literal) => {{
        const J: usize = $j - 1;
        $vars.push(V::parameter(
            concat!("arm_q", $j, "_bias"),
            "rad",
            concat!("Eq. (26): constant part of q", $j, " (also its value before arm_t0)"),
            |m| m.arm.joints[J].bias,
            |m, v| m.arm.joints[J].bias = v,
        ));
        $vars.push(
            V::parameter(
                concat!("arm_q", $j, "_amplitude"),
                "rad",
                concat!("Eq. (26): amplitude of the sine of q", $j, " (tunable until arm_t0)"),
                |m| m.arm.joints[J].amplitude,
                |m, v| m.arm.joints[J].amplitude = v,
            )
            .tunable_while(arm_sines_tunable),
        );
        $vars.push(
            V::parameter(
                concat!("arm_q", $j, "_omega"),
                "rad/s",
                concat!("Eq. (26): angular frequency of the sine of q", $j, " (tunable until arm_t0)"),
                |m| m.arm.joints[J].omega,
                |m, v| m.arm.joints[J].omega = v,
            )
            .tunable_while(arm_sines_tunable),
        );
    }};
}

/// External joint inputs `q_in`, `qd_in`, `qdd_in` of joint `$j`.
macro_rules! joint_inputs {
    ($vars:ident, $j:literal) => {{
        const J: usize = $j - 1;
        $vars.push(V::input(
            concat!("q", $j, "_in"),
            "rad",
            concat!("Joint angle q", $j, " at currentCommunicationPoint (arm_source = 1)"),
            |m| m.joint_inputs.q[J],
            |m, v| m.joint_inputs.q[J] = v,
        ));
        $vars.push(V::input(
            concat!("qd", $j, "_in"),
            "rad/s",
            concat!("Joint rate of q", $j, " at currentCommunicationPoint (arm_source = 1)"),
            |m| m.joint_inputs.qd[J],
            |m, v| m.joint_inputs.qd[J] = v,
        ));
        $vars.push(V::input(
            concat!("qdd", $j, "_in"),
            "rad/s2",
            concat!("Joint acceleration of q", $j, ", held over the step (arm_source = 1)"),
            |m| m.joint_inputs.qdd[J],
            |m, v| m.joint_inputs.qdd[J] = v,
        ));
    }};
}

type V = Variable<AerialManipulatorFmu>;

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
        let mut vars: Vec<V> = Vec::with_capacity(160);

        // ---- Parameters: UAV (Section 4.1) ----
        vars.push(
            V::parameter("m_b", "kg", "UAV mass m_b", |m| m.params.base_mass, |m, v| m.params.base_mass = v)
                .min(MIN_MASS),
        );
        macro_rules! base_inertia {
            ($entry:literal, $r:literal, $c:literal) => {{
                let v = V::parameter(
                    concat!("J_b_", $entry),
                    "kg.m2",
                    concat!("UAV inertia J_b about O, body axes, element ", $entry),
                    |m| m.params.base_inertia_body[($r, $c)],
                    |m, v| {
                        m.params.base_inertia_body[($r, $c)] = v;
                        m.params.base_inertia_body[($c, $r)] = v;
                    },
                );
                vars.push(if $r == $c { v.min(0.0) } else { v });
            }};
        }
        base_inertia!("xx", 0, 0);
        base_inertia!("yy", 1, 1);
        base_inertia!("zz", 2, 2);
        base_inertia!("xy", 0, 1);
        base_inertia!("xz", 0, 2);
        base_inertia!("yz", 1, 2);
        vars.push(
            V::parameter(
                "wheelbase",
                "m",
                "Wheelbase l (informational: thrust and torques are inputs)",
                |m| m.params.wheelbase,
                |m, v| m.params.wheelbase = v,
            )
            .min(0.0),
        );
        vars.push(V::parameter(
            "gravity",
            "m/s2",
            "Gravitational acceleration g (world gravity +g e3, NED)",
            |m| m.params.gravity,
            |m, v| m.params.gravity = v,
        ));

        // ---- Parameters: arm links (Table 1) and modified DH table (Table 2) ----
        link_variables!(vars, 1);
        link_variables!(vars, 2);
        link_variables!(vars, 3);
        link_variables!(vars, 4);
        dh_variables!(vars, 1);
        dh_variables!(vars, 2);
        dh_variables!(vars, 3);
        dh_variables!(vars, 4);

        // ---- Parameters: integrator ----
        vars.push(
            V::parameter(
                "dt_internal",
                "s",
                "Fixed internal step of the classic RK4 integrator",
                |m| m.params.dt_internal,
                |m, v| m.params.dt_internal = v,
            )
            .range(DT_INTERNAL_RANGE.0, DT_INTERNAL_RANGE.1),
        );

        // ---- Parameters: initial state ----
        macro_rules! initial {
            ($name:literal, $unit:literal, $desc:literal, $field:ident, $i:literal) => {
                vars.push(V::parameter($name, $unit, $desc, |m| m.initial.$field[$i], |m, v| m.initial.$field[$i] = v))
            };
        }
        initial!("x0", "m", "Initial position of O, world north", position_world, 0);
        initial!("y0", "m", "Initial position of O, world east", position_world, 1);
        initial!("z0", "m", "Initial position of O, world down", position_world, 2);
        initial!("vx0", "m/s", "Initial velocity of O, world north", velocity_world, 0);
        initial!("vy0", "m/s", "Initial velocity of O, world east", velocity_world, 1);
        initial!("vz0", "m/s", "Initial velocity of O, world down", velocity_world, 2);
        initial!("phi0", "rad", "Initial roll (ZYX Euler)", euler_zyx, 0);
        initial!("theta0", "rad", "Initial pitch (ZYX Euler)", euler_zyx, 1);
        initial!("psi0", "rad", "Initial yaw (ZYX Euler)", euler_zyx, 2);
        initial!("p0", "rad/s", "Initial body roll rate (FRD)", omega_body, 0);
        initial!("q0", "rad/s", "Initial body pitch rate (FRD)", omega_body, 1);
        initial!("r0", "rad/s", "Initial body yaw rate (FRD)", omega_body, 2);

        // ---- Parameters: arm motion (eq. 26) ----
        vars.push(
            V::integer_parameter(
                "arm_source",
                "Joint motion source: 0 = eq. (26) trajectory, 1 = external inputs q*_in, qd*_in, qdd*_in",
                |m| m.arm.source,
                |m, v| m.arm.source = v,
            )
            .int_range(ARM_SOURCE_TRAJECTORY, ARM_SOURCE_EXTERNAL),
        );
        vars.push(
            V::integer_parameter(
                "arm_start_mode",
                "Start of eq. (26) at arm_t0: 0 = paper (no impulse), 1 = momentum-consistent impulse, \
                 2 = smooth blend over arm_blend_duration",
                |m| m.arm.start_mode,
                |m, v| m.arm.start_mode = v,
            )
            .int_range(START_PAPER, START_BLENDED),
        );
        vars.push(V::parameter(
            "arm_t0",
            "s",
            "Start time t0 of the eq. (26) motion",
            |m| m.arm.t0,
            |m, v| m.arm.t0 = v,
        ));
        vars.push(
            V::parameter(
                "arm_blend_duration",
                "s",
                "Duration of the quintic amplitude ramp (arm_start_mode = 2)",
                |m| m.arm.blend_duration,
                |m, v| m.arm.blend_duration = v,
            )
            .min(MIN_BLEND_DURATION),
        );
        trajectory_variables!(vars, 1);
        trajectory_variables!(vars, 2);
        trajectory_variables!(vars, 3);
        trajectory_variables!(vars, 4);

        // ---- Inputs (held over the communication step) ----
        vars.push(V::input(
            "F",
            "N",
            "Total rotor thrust along body -e3 (start: hover thrust m_UAM g)",
            |m| m.inputs.thrust,
            |m, v| m.inputs.thrust = v,
        ));
        vars.push(V::input(
            "tau_x",
            "N.m",
            "Rotor torque, body x (FRD)",
            |m| m.inputs.torque_body.x,
            |m, v| m.inputs.torque_body.x = v,
        ));
        vars.push(V::input(
            "tau_y",
            "N.m",
            "Rotor torque, body y (FRD)",
            |m| m.inputs.torque_body.y,
            |m, v| m.inputs.torque_body.y = v,
        ));
        vars.push(V::input(
            "tau_z",
            "N.m",
            "Rotor torque, body z (FRD)",
            |m| m.inputs.torque_body.z,
            |m, v| m.inputs.torque_body.z = v,
        ));
        joint_inputs!(vars, 1);
        joint_inputs!(vars, 2);
        joint_inputs!(vars, 3);
        joint_inputs!(vars, 4);

        // ---- Outputs (cached at the end of each step) ----
        macro_rules! output {
            ($name:literal, $unit:literal, $desc:literal, $field:ident, $i:literal) => {
                vars.push(V::output($name, $unit, $desc, |m| m.outputs.$field[$i]))
            };
        }
        // Locals are computed from the plant's state when read (not on every step).
        macro_rules! local {
            ($name:literal, $unit:literal, $desc:literal, $field:ident, $i:literal) => {
                vars.push(V::local($name, $unit, $desc, |m| m.plant.as_ref().map_or(0.0, |p| p.momentum().$field[$i])))
            };
        }
        output!("x", "m", "Position of O, world north (NED)", position_world, 0);
        output!("y", "m", "Position of O, world east (NED)", position_world, 1);
        output!("z", "m", "Position of O, world down (NED)", position_world, 2);
        output!("vx", "m/s", "Velocity of O, world north (NED)", velocity_world, 0);
        output!("vy", "m/s", "Velocity of O, world east (NED)", velocity_world, 1);
        output!("vz", "m/s", "Velocity of O, world down (NED)", velocity_world, 2);
        output!("phi", "rad", "Roll (ZYX Euler)", euler_zyx, 0);
        output!("theta", "rad", "Pitch (ZYX Euler)", euler_zyx, 1);
        output!("psi", "rad", "Yaw (ZYX Euler)", euler_zyx, 2);
        output!("p", "rad/s", "Body roll rate (FRD)", omega_body, 0);
        output!("q", "rad/s", "Body pitch rate (FRD)", omega_body, 1);
        output!("r", "rad/s", "Body yaw rate (FRD)", omega_body, 2);
        output!("q1", "rad", "Joint angle q1", joint_angles, 0);
        output!("q2", "rad", "Joint angle q2", joint_angles, 1);
        output!("q3", "rad", "Joint angle q3", joint_angles, 2);
        output!("q4", "rad", "Joint angle q4", joint_angles, 3);
        output!("F_cd_x", "N", "Coupling force F_cd, world north (form 8)", f_cd_world, 0);
        output!("F_cd_y", "N", "Coupling force F_cd, world east (form 8)", f_cd_world, 1);
        output!("F_cd_z", "N", "Coupling force F_cd, world down (form 8)", f_cd_world, 2);
        output!("tau_cd_x", "N.m", "Coupling torque tau_cd, body x (form 8)", tau_cd_body, 0);
        output!("tau_cd_y", "N.m", "Coupling torque tau_cd, body y (form 8)", tau_cd_body, 1);
        output!("tau_cd_z", "N.m", "Coupling torque tau_cd, body z (form 8)", tau_cd_body, 2);
        output!("r_oc_x", "m", "O to system COM, body x (eq. 6)", r_oc_body, 0);
        output!("r_oc_y", "m", "O to system COM, body y (eq. 6)", r_oc_body, 1);
        output!("r_oc_z", "m", "O to system COM, body z (eq. 6)", r_oc_body, 2);

        // ---- Locals: total momentum (a conservation check) ----
        local!("momentum_x", "N.s", "Total linear momentum, world north", linear_world, 0);
        local!("momentum_y", "N.s", "Total linear momentum, world east", linear_world, 1);
        local!("momentum_z", "N.s", "Total linear momentum, world down", linear_world, 2);
        local!("angular_momentum_x", "N.m.s", "Total angular momentum about the world origin, north", angular_world, 0);
        local!("angular_momentum_y", "N.m.s", "Total angular momentum about the world origin, east", angular_world, 1);
        local!("angular_momentum_z", "N.m.s", "Total angular momentum about the world origin, down", angular_world, 2);
        vars.extend(crate::fmu_me::state_variables());
        vars
    }

    fn model_exchange() -> Option<fmi_core::ModelExchange<Self>> {
        Some(fmi_core::ModelExchange::of())
    }

    fn exit_initialization_mode(&mut self, start_time: f64, log: &Logger) -> Result<(), ModelError> {
        let (params, init) = self.plant_setup(start_time)?;
        let plant = Plant::new(params, init).map_err(|e| ModelError::new(format!("invalid parameters: {e}")))?;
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
        let plant = self.plant.as_mut().ok_or_else(|| ModelError::new("doStep before initialization"))?;
        // Tunable arm sines (set since the last step) take effect now, if the motion has not started.
        if let ArmSource::Trajectory(trajectory) = &plant.params().arm {
            let wanted = (self.arm.joints.map(|j| j.amplitude), self.arm.joints.map(|j| j.omega));
            if wanted != (trajectory.joints.map(|j| j.amplitude), trajectory.joints.map(|j| j.omega)) {
                plant.retune_arm_sines(wanted.0, wanted.1).map_err(|e| ModelError::new(e.0))?;
            }
        }
        let arm = matches!(plant.params().arm, ArmSource::External).then_some(&self.joint_inputs);
        plant
            .step(t, h, &self.inputs, arm)
            .map_err(|e| ModelError::new(format!("step from currentCommunicationPoint {t}: {e}")))?;
        self.outputs = Outputs::of(plant, plant.derivatives());
        Ok(())
    }

    /// The outputs are the fields of [`Outputs`], each read by exactly one output variable.
    fn outputs_finite(&self) -> Option<bool> {
        Some(self.outputs.all_finite())
    }

    fn validate_restored_state(&self) -> Result<(), ModelError> {
        if let Some(plant) = &self.plant {
            plant.params().validate().map_err(|e| ModelError::new(e.0))?;
            if !plant.base_state().is_finite() || !plant.joints().is_finite() {
                return Err(ModelError::new("restored plant state is not finite"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::{Accessor, Causality};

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
