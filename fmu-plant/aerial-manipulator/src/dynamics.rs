//! Exact coupled dynamics of UAV + arm with prescribed joint motion (docs/models.md, "The plant"),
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
//! (`- w x J_b w` is often dropped: it vanishes for the paper's isotropic `J_b`, but not in
//! general, so it is kept here.) The system is solved exactly by block elimination: the
//! Schur complement `J + S S / m = J - m(|r_oc|^2 E - r_oc r_oc^T)` is the system inertia
//! about its centre of mass (SPD), factorised by a 3x3 Cholesky.
//!
//! Split for the integrator: everything that depends only on the arm configuration
//! (`rho_k, v_k, a_k, I_k^B`, the mutable inertia parameters of eqs. 6-7, `h_int`, the system
//! matrix and its factorisation) is [`ArmTerms`] ([`arm_terms`]); one stage
//! ([`stage_accelerations`], [`dynamics_with_arm_terms`]) then needs only the `w`-, `g^B`-
//! and input-dependent right-hand sides and two triangular solves. [`dynamics`] is the
//! composition of the two. The arm sums run over a [`ReducedArm`] (links beyond the last
//! moving joint merged into one rigid body).

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::inertia::{MutableInertia, mutable_inertia, mutable_inertia_of};
use crate::joints::JointMotion;
use crate::kinematics::{ReducedArm, arm_kinematics, chain_kinematics};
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
            return Err(crate::PlantError::InputNotFinite { name: "thrust".to_string(), value: self.thrust });
        }
        if let Some(i) = self.torque_body.iter().position(|x| !x.is_finite()) {
            return Err(crate::PlantError::InputNotFinite {
                name: format!("torque_body[{i}]"),
                value: self.torque_body[i],
            });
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

/// Everything in the dynamics that depends only on the arm configuration `(q, qd, qdd)`
/// (and the constant parameters), not on the base state or the inputs.
///
/// With prescribed joint motion the arm configuration is a function of time only, so within
/// one RK4 step the stages at `t + dt/2` (twice) and `t + dt` (also the end-of-step output
/// evaluation and the next step's first stage) share it: [`Plant::step`](crate::Plant::step)
/// computes these terms twice per step instead of five times and evaluates each stage with
/// [`stage_accelerations`]. The terms are a deterministic function of `(params, joints)`, so
/// a cached value and a recomputed one have the same bits.
///
/// In the notation of the module docs (docs/models.md, "The plant") they are: the mutable inertia
/// parameters `r_oc, I_m^o, dI_m^o/dt, h_int, dh_int/dt` (eqs. 6-7), the first moment
/// `c = m_UAM r_oc = sum m_k rho_k` and its body-frame derivatives `sum m_k v_k`,
/// `sum m_k a_k`, `J_o = J_b + I_m^o`, and the Cholesky factor of the Schur complement
/// `J_com = J_o + S S / m_UAM` of the 6x6 system (the same matrix for every stage).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ArmTerms {
    /// Mutable inertia parameters (eqs. 6-7) and the arm's internal angular momentum.
    pub inertia: MutableInertia,
    /// `c = m_UAM r_oc = m_m r_oc1`, body [kg m] (`S = [c]x`).
    pub first_moment_body: Vector3<f64>,
    /// `m_m rdot_oc1 = sum m_k v_k`, body [kg m/s].
    pub first_moment_dot_body: Vector3<f64>,
    /// `m_m rddot_oc1 = sum m_k a_k`, body [kg m/s^2].
    pub first_moment_ddot_body: Vector3<f64>,
    /// `J_o = J_b + I_m^o`: system inertia about `O` with the arm frozen, body [kg m^2].
    pub inertia_o_body: Matrix3<f64>,
    /// `1 / m_UAM` [1/kg].
    inv_total_mass: f64,
    /// Lower Cholesky factor `L` of `J_com = J_o - m_UAM (|r_oc|^2 E - r_oc r_oc^T)` (the
    /// system inertia about its COM, SPD), with the reciprocals of its diagonal on the
    /// diagonal. NaN if `J_com` is not positive definite (only with non-finite or non-SPD
    /// data), so that the solve propagates NaN to the caller's finiteness check.
    com_inertia_factor: Matrix3<f64>,
}

/// Cholesky factor of a 3x3 SPD matrix (lower triangle), with the reciprocal of each
/// diagonal entry stored on the diagonal; all NaN if `a` is not positive definite.
#[inline]
fn cholesky3_inv_diag(a: &Matrix3<f64>) -> Matrix3<f64> {
    let nan = Matrix3::repeat(f64::NAN);
    let d0 = a[(0, 0)];
    if d0.is_nan() || d0 <= 0.0 {
        return nan;
    }
    let i00 = 1.0 / d0.sqrt();
    let l10 = a[(1, 0)] * i00;
    let l20 = a[(2, 0)] * i00;
    let d1 = a[(1, 1)] - l10 * l10;
    if d1.is_nan() || d1 <= 0.0 {
        return nan;
    }
    let i11 = 1.0 / d1.sqrt();
    let l21 = (a[(2, 1)] - l20 * l10) * i11;
    let d2 = a[(2, 2)] - l20 * l20 - l21 * l21;
    if d2.is_nan() || d2 <= 0.0 {
        return nan;
    }
    Matrix3::new(
        i00,
        0.0,
        0.0, //
        l10,
        i11,
        0.0, //
        l20,
        l21,
        1.0 / d2.sqrt(),
    )
}

/// Solves `L L^T x = b` with the factor of [`cholesky3_inv_diag`].
#[inline]
fn cholesky3_solve(l: &Matrix3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    let y0 = b.x * l[(0, 0)];
    let y1 = (b.y - l[(1, 0)] * y0) * l[(1, 1)];
    let y2 = (b.z - l[(2, 0)] * y0 - l[(2, 1)] * y1) * l[(2, 2)];
    let x2 = y2 * l[(2, 2)];
    let x1 = (y1 - l[(2, 1)] * x2) * l[(1, 1)];
    let x0 = (y0 - l[(1, 0)] * x1 - l[(2, 0)] * x2) * l[(0, 0)];
    Vector3::new(x0, x1, x2)
}

/// The configuration-dependent terms [`ArmTerms`] of the dynamics (arm kinematics, mutable
/// inertia parameters, the factorised Schur complement of the 6x6 system).
#[inline]
pub fn arm_terms(params: &Params, joints: &JointMotion) -> ArmTerms {
    arm_terms_reduced(params, &ReducedArm::new(params, joints), joints)
}

/// [`arm_terms`] with the [`ReducedArm`] of `joints` given (`arm.fits(joints)`; the plant
/// keeps it while the held joint angles do not change). Identical bits to [`arm_terms`].
#[inline]
pub fn arm_terms_reduced(params: &Params, arm: &ReducedArm, joints: &JointMotion) -> ArmTerms {
    debug_assert!(arm.fits(joints));
    let links = arm.links();
    let kin = chain_kinematics(&params.dh, arm.twists(), links, joints);
    let mi = mutable_inertia_of(params, links, &kin.links[..links.len()]);
    let m = mi.total_mass;
    let inv_total_mass = 1.0 / m;
    let c = mi.r_oc_body * m;
    let inertia_o_body = params.base_inertia_body + mi.inertia_arm_o_body;
    // J_com = J_o + S S / m with S S = c c^T - |c|^2 E, i.e. J_o + r_oc c^T - (r_oc . c) E.
    let mut j_com = inertia_o_body + mi.r_oc_body * c.transpose();
    let c_r = c.dot(&mi.r_oc_body);
    for i in 0..3 {
        j_com[(i, i)] -= c_r;
    }
    ArmTerms {
        first_moment_body: c,
        first_moment_dot_body: mi.r_oc1_dot_body * mi.arm_mass,
        first_moment_ddot_body: mi.r_oc1_ddot_body * mi.arm_mass,
        inertia_o_body,
        inv_total_mass,
        com_inertia_factor: cholesky3_inv_diag(&j_com),
        inertia: mi,
    }
}

impl ArmTerms {
    /// Solves the 6x6 system `[[m E, -S], [S, J_o]] [a; wd] = [b1; b2]`, `S = [c]x`, by block
    /// elimination (exact): `wd = J_com^-1 (b2 - c x b1 / m)`, `a = (b1 + c x wd) / m`.
    #[inline]
    fn solve(&self, b1: &Vector3<f64>, b2: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let c = &self.first_moment_body;
        let wd = cholesky3_solve(&self.com_inertia_factor, &(b2 - c.cross(b1) * self.inv_total_mass));
        let a = (b1 + c.cross(&wd)) * self.inv_total_mass;
        (a, wd)
    }
}

/// The base-state-dependent part of one dynamics evaluation.
struct Stage {
    rot: Rotation3<f64>,
    g_body: Vector3<f64>,
    accel_body: Vector3<f64>,
    omega_dot: Vector3<f64>,
}

/// Right-hand sides and solve of the 6x6 system for given arm terms.
///
/// The arm sums of the module docs are regrouped with the mutable inertia parameters (the
/// same identities that turn them into `tau_cd` in form 8, exact up to round-off):
///
/// ```text
/// sum m_k c_k = w x (w x c) + 2 w x cdot + cddot                      (c = sum m_k rho_k)
/// sum [m_k rho_k x c_k + I_k^B (wdot_k + w x w_k) + (w + w_k) x I_k^B (w + w_k)]
///     = w x (I_m^o w) + dI_m^o/dt w + w x h_int + dh_int/dt
/// b1 = -F e3 + m g^B - (w x (w x c) + 2 w x cdot + cddot)
/// b2 = tau + c x g^B - w x (J_o w + h_int) - dI_m^o/dt w - dh_int/dt   (J_o = J_b + I_m^o)
/// ```
///
/// so a stage costs a few cross products and matrix-vector products plus the cached solve.
#[inline]
fn stage(params: &Params, arm: &ArmTerms, base: &BaseState, inputs: &Inputs) -> Stage {
    let mi = &arm.inertia;
    let w = base.omega_body;
    let rot = base.world_from_body.to_rotation_matrix();
    // g^B = R^T g e3 = g (third row of R)^T.
    let g_body = rot.matrix().row(2).transpose() * params.gravity;
    let c = &arm.first_moment_body;
    let mut b1 = g_body * mi.total_mass
        - (w.cross(&w.cross(c)) + w.cross(&arm.first_moment_dot_body) * 2.0 + arm.first_moment_ddot_body);
    b1.z -= inputs.thrust;
    let b2 = inputs.torque_body + c.cross(&g_body)
        - w.cross(&(arm.inertia_o_body * w + mi.h_int_body))
        - mi.inertia_arm_o_dot_body * w
        - mi.h_int_dot_body;
    let (accel_body, omega_dot) = arm.solve(&b1, &b2);
    Stage { rot, g_body, accel_body, omega_dot }
}

/// One RK4 stage: `(accel_world, omega_dot_body)` of [`dynamics`] with precomputed
/// [`ArmTerms`] (no `F_cd`, `tau_cd`). Same arithmetic as [`dynamics`] (identical bits).
#[inline]
pub fn stage_accelerations(
    params: &Params,
    arm: &ArmTerms,
    base: &BaseState,
    inputs: &Inputs,
) -> (Vector3<f64>, Vector3<f64>) {
    let s = stage(params, arm, base, inputs);
    (s.rot * s.accel_body, s.omega_dot)
}

/// [`dynamics`] with precomputed [`ArmTerms`] (`arm` must be [`arm_terms`] of the joint
/// motion meant; identical bits to [`dynamics`] then).
pub fn dynamics_with_arm_terms(params: &Params, arm: &ArmTerms, base: &BaseState, inputs: &Inputs) -> Derivatives {
    let Stage { rot, g_body, accel_body, omega_dot } = stage(params, arm, base, inputs);
    let mi = &arm.inertia;
    let w = base.omega_body;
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
        + mi.r_oc_body.cross(&(g_body - accel_body)) * mi.total_mass;

    Derivatives { accel_world, omega_dot_body: omega_dot, f_cd_world, tau_cd_body, inertia: *mi }
}

/// The single "dynamics evaluation": accelerations of the base given its state, the
/// prescribed joint motion and the inputs, plus `F_cd`, `tau_cd` (form 8) and the mutable
/// inertia parameters, all from the same exact solve (never lagged).
///
/// Implemented as [`arm_terms`] (configuration only) followed by the base-state-dependent
/// stage [`dynamics_with_arm_terms`]; the integrator uses the same two parts with the arm
/// terms cached per stage time.
///
/// Only orientation, velocity and angular velocity of `base` matter (not the position).
/// Allocation free. Non-finite inputs give non-finite outputs (checked by the caller).
pub fn dynamics(params: &Params, base: &BaseState, joints: &JointMotion, inputs: &Inputs) -> Derivatives {
    dynamics_with_arm_terms(params, &arm_terms(params, joints), base, inputs)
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
    let before_terms = arm_terms(params, before);
    let after_terms = arm_terms(params, after);
    let (p0, h0) = arm_momentum_bias(&before_terms.inertia);
    let (p1, h1) = arm_momentum_bias(&after_terms.inertia);
    let (dv_body, dw) = after_terms.solve(&(p0 - p1), &(h0 - h1));
    let mut out = *base;
    out.velocity_world += base.world_from_body * dv_body;
    out.omega_body += dw;
    out
}
