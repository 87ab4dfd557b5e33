//! Exact coupled dynamics of UAV + arm with prescribed joint motion (DESIGN.md section 4),
//! the paper's coupling terms `F_cd`, `tau_cd` (form 8) and the total momentum.
//!
//! Unknowns: `R^T pdd` (acceleration of `O`, body axes) and `wdot` (body angular
//! acceleration). Newton-Euler for the whole system about `O` gives the 6x6 symmetric
//! positive definite system
//!
//! ```text
//! [ m E    -S ] [ R^T pdd ]   [ b1 ]        S = [m r_oc]x,  J = J_b + I_m^o
//! [ S       J ] [  wdot   ] = [ b2 ]
//! b1 = -F e3 + m g^B - sum m_k c_k,     c_k = w x (w x rho_k) + 2 w x v_k + a_k
//! b2 = tau + m r_oc x g^B - w x J_b w
//!      - sum [ m_k rho_k x c_k + I_k^B (wdot_k + w x w_k) + (w + w_k) x I_k^B (w + w_k) ]
//! ```
//!
//! (DESIGN.md omits `- w x J_b w`; it vanishes for the paper's isotropic `J_b` but not in
//! general, so it is kept here.) The system is solved exactly by block elimination: the
//! Schur complement `J + S S / m = J - m(|r_oc|^2 E - r_oc r_oc^T)` is the system inertia
//! about its centre of mass (SPD), factorised by a 3x3 Cholesky.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::inertia::{MutableInertia, mutable_inertia};
use crate::kinematics::{JointMotion, arm_kinematics};
use crate::params::Params;

/// Rigid-body state of the UAV (the arm's state is prescribed by [`JointMotion`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BaseState {
    /// Position of `O` in world NED [m].
    pub position_world: Vector3<f64>,
    /// Velocity of `O` in world NED [m/s].
    pub velocity_world: Vector3<f64>,
    /// Attitude `^I R_B` as a unit quaternion (world_from_body).
    pub world_from_body: UnitQuaternion<f64>,
    /// Body angular velocity `^B omega_b` in body FRD axes [rad/s].
    pub omega_body: Vector3<f64>,
}

impl Default for BaseState {
    /// At rest at the world origin, level, heading north.
    fn default() -> Self {
        BaseState {
            position_world: Vector3::zeros(),
            velocity_world: Vector3::zeros(),
            world_from_body: UnitQuaternion::identity(),
            omega_body: Vector3::zeros(),
        }
    }
}

impl BaseState {
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.position_world.iter().all(|x| x.is_finite())
            && self.velocity_world.iter().all(|x| x.is_finite())
            && self.world_from_body.coords.iter().all(|x| x.is_finite())
            && self.omega_body.iter().all(|x| x.is_finite())
    }
}

/// Control inputs of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Inputs {
    /// Total rotor thrust `F` [N]; acts at `O` along body `-e3` (up).
    pub thrust: f64,
    /// Rotor torque `tau` in body axes [N m].
    pub torque_body: Vector3<f64>,
}

impl Inputs {
    /// Checks that every input is finite; the message names the quantity.
    pub fn check(&self) -> Result<(), crate::PlantError> {
        if !self.thrust.is_finite() {
            return Err(crate::PlantError(format!("input thrust must be finite, got {}", self.thrust)));
        }
        if let Some(i) = self.torque_body.iter().position(|x| !x.is_finite()) {
            return Err(crate::PlantError(format!(
                "input torque_body[{i}] must be finite, got {}",
                self.torque_body[i]
            )));
        }
        Ok(())
    }
}

/// Result of one dynamics evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Derivatives {
    /// `pdd = vdot_b`: acceleration of `O` in world NED [m/s^2].
    pub accel_world: Vector3<f64>,
    /// `^B wdot_b`: body angular acceleration, body axes [rad/s^2].
    pub omega_dot_body: Vector3<f64>,
    /// Coupling force `F_cd` in world axes [N], such that (form 8)
    /// `vdot = (-F R e3 + F_cd) / m_UAM + g e3`.
    pub f_cd_world: Vector3<f64>,
    /// Coupling torque `^B tau_cd` in body axes [N m], such that (form 8)
    /// `J_b wdot = tau - w x J_b w + tau_cd`.
    pub tau_cd_body: Vector3<f64>,
    /// Mutable inertia parameters at this state.
    pub inertia: MutableInertia,
}

/// Total momentum of UAV + arm.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Momentum {
    /// Linear momentum in world axes [kg m/s].
    pub linear_world: Vector3<f64>,
    /// Angular momentum about the world origin, world axes [kg m^2/s].
    pub angular_world: Vector3<f64>,
}

/// Solves the 6x6 system `[[m E, -S], [S, J]] [a; wd] = [b1; b2]`, `S = [m r_oc]x`, by
/// block elimination (exact). Returns `None` if the COM inertia is not positive definite.
fn solve_mass_matrix(
    total_mass: f64,
    r_oc: &Vector3<f64>,
    j_o: &Matrix3<f64>,
    b1: &Vector3<f64>,
    b2: &Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let c = r_oc * total_mass;
    // J + S S / m, with S S = c c^T - |c|^2 E.
    let j_com = j_o + (c * c.transpose() - Matrix3::identity() * c.norm_squared()) / total_mass;
    let wd = j_com.cholesky()?.solve(&(b2 - c.cross(b1) / total_mass));
    let a = (b1 + c.cross(&wd)) / total_mass;
    Some((a, wd))
}

/// The single "dynamics evaluation": accelerations of the base given its state, the
/// prescribed joint motion and the inputs, plus `F_cd`, `tau_cd` (form 8) and the mutable
/// inertia parameters, all from the same exact solve (never lagged).
///
/// Only orientation, velocity and angular velocity of `base` matter (not the position).
/// Allocation free. Non-finite inputs give non-finite outputs (checked by the caller).
pub fn dynamics(params: &Params, base: &BaseState, joints: &JointMotion, inputs: &Inputs) -> Derivatives {
    let kin = arm_kinematics(params, joints);
    let mi = mutable_inertia(params, &kin);
    let m = mi.total_mass;
    let w = base.omega_body;
    let rot = base.world_from_body.to_rotation_matrix();
    let e3 = Vector3::z();
    let g_body = rot.inverse_transform_vector(&(e3 * params.gravity)); // g^B = R^T g e3
    let j_b = &params.base_inertia_body;

    // Right-hand sides b1 (force, body axes) and b2 (moment about O, body axes).
    let mut b1 = -e3 * inputs.thrust + g_body * m;
    let mut b2 = inputs.torque_body + mi.r_oc_body.cross(&g_body) * m - w.cross(&(j_b * w));
    for (link, k) in params.links.iter().zip(&kin.links) {
        let c_k = w.cross(&w.cross(&k.com)) + w.cross(&k.com_vel) * 2.0 + k.com_acc;
        let w_abs = w + k.omega;
        b1 -= c_k * link.mass;
        b2 -= k.com.cross(&c_k) * link.mass
            + k.inertia_body * (k.omega_dot + w.cross(&k.omega))
            + w_abs.cross(&(k.inertia_body * w_abs));
    }
    let j_o = j_b + mi.inertia_arm_o_body;
    let (accel_body, omega_dot) = solve_mass_matrix(m, &mi.r_oc_body, &j_o, &b1, &b2).unwrap_or_else(|| {
        // Only reachable with non-finite state/inputs or non-SPD parameters (validated
        // in Plant::new): propagate NaN so the caller's finiteness check reports it.
        (Vector3::repeat(f64::NAN), Vector3::repeat(f64::NAN))
    });
    let accel_world = rot * accel_body;

    // Coupling force, form (8). Correction to eq. (5): the factor is m_m, not m_UAM (taken
    // literally the paper's F_cd is m_UAM/m_m = 4.77x too large); no inertial-velocity terms.
    let r1 = &mi.r_oc1_body;
    let f_cd_body =
        -(omega_dot.cross(r1) + w.cross(&w.cross(r1)) + w.cross(&mi.r_oc1_dot_body) * 2.0 + mi.r_oc1_ddot_body)
            * mi.arm_mass;
    let f_cd_world = rot * f_cd_body;

    // Coupling torque, form (8). Corrections to eq. (5): the `r_o`-velocity (inertial
    // velocity) terms break Galilean invariance and are removed; the arm's internal angular
    // momentum h_int replaces the point-mass term m_m r_oc1 x rdot_oc1; uses the current
    // wdot and pdd from the solve above.
    let i_m = &mi.inertia_arm_o_body;
    let tau_cd_body = -(i_m * omega_dot)
        - mi.inertia_arm_o_dot_body * w
        - w.cross(&(i_m * w))
        - mi.h_int_dot_body
        - w.cross(&mi.h_int_body)
        + mi.r_oc_body.cross(&(g_body - accel_body)) * m;

    Derivatives { accel_world, omega_dot_body: omega_dot, f_cd_world, tau_cd_body, inertia: mi }
}

/// Body-axes momentum bias of the arm's relative motion: `(m_m rdot_oc1, h_int)`, i.e. the
/// part of the momentum about `O` that does not come from the base velocity.
fn arm_momentum_bias(mi: &MutableInertia) -> (Vector3<f64>, Vector3<f64>) {
    (mi.r_oc1_dot_body * mi.arm_mass, mi.h_int_body)
}

/// Total linear momentum and angular momentum about the world origin of UAV + arm.
///
/// Body axes about `O`: `P_B = m v_B - S w + m_m rdot_oc1`, `H_O = S v_B + (J_b + I_m^o) w
/// + h_int`; world: `P = R P_B`, `L = p x P + R H_O`.
pub fn momentum(params: &Params, base: &BaseState, joints: &JointMotion) -> Momentum {
    let kin = arm_kinematics(params, joints);
    let mi = mutable_inertia(params, &kin);
    let rot = base.world_from_body.to_rotation_matrix();
    let v_b = rot.inverse_transform_vector(&base.velocity_world);
    let w = base.omega_body;
    let c = mi.r_oc_body * mi.total_mass;
    let (bias_p, bias_h) = arm_momentum_bias(&mi);
    let p_body = v_b * mi.total_mass - c.cross(&w) + bias_p;
    let h_o_body = c.cross(&v_b) + (params.base_inertia_body + mi.inertia_arm_o_body) * w + bias_h;
    let linear_world = rot * p_body;
    Momentum { linear_world, angular_world: base.position_world.cross(&linear_world) + rot * h_o_body }
}

/// Momentum-consistent base velocity jump when the joint velocities jump from
/// `before.qd` to `after.qd` at the same configuration (`before.q == after.q`): the base
/// velocity and angular velocity change so that total linear momentum and angular momentum
/// are conserved (the position and attitude are continuous). Returns the new base state.
pub fn momentum_conserving_jump(
    params: &Params,
    base: &BaseState,
    before: &JointMotion,
    after: &JointMotion,
) -> BaseState {
    let mi_before = mutable_inertia(params, &arm_kinematics(params, before));
    let mi_after = mutable_inertia(params, &arm_kinematics(params, after));
    let (p0, h0) = arm_momentum_bias(&mi_before);
    let (p1, h1) = arm_momentum_bias(&mi_after);
    let j_o = params.base_inertia_body + mi_after.inertia_arm_o_body;
    let (dv_body, dw) = solve_mass_matrix(mi_after.total_mass, &mi_after.r_oc_body, &j_o, &(p0 - p1), &(h0 - h1))
        .unwrap_or((Vector3::repeat(f64::NAN), Vector3::repeat(f64::NAN)));
    let mut out = *base;
    out.velocity_world += base.world_from_body * dv_body;
    out.omega_body += dw;
    out
}
