//! Mutable inertia parameters (paper eqs. 6-7, corrected as in docs/models.md, "The plant").
//!
//! All quantities are in body axes and their derivatives are taken in the body frame
//! (they depend only on the arm's motion relative to the UAV).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::kinematics::{ArmKinematics, LinkKinematics};
use crate::params::{Link, Params};

/// The mutable inertia parameters and the arm's internal angular momentum.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MutableInertia {
    /// Arm mass `m_m` [kg].
    pub arm_mass: f64,
    /// Total mass `m_UAM` [kg].
    pub total_mass: f64,
    /// `^B r_oc1`: `O` -> arm COM `c1` [m]; `r_oc1 = sum m_j p_cj / m_m` (eq. 6).
    pub r_oc1_body: Vector3<f64>,
    /// Body-frame derivative of `r_oc1` [m/s].
    pub r_oc1_dot_body: Vector3<f64>,
    /// Second body-frame derivative of `r_oc1` [m/s^2].
    pub r_oc1_ddot_body: Vector3<f64>,
    /// `^B r_oc`: `O` -> system COM `c` [m]; `r_oc = m_m r_oc1 / m_UAM` (eq. 6).
    pub r_oc_body: Vector3<f64>,
    /// Body-frame derivative of `r_oc` [m/s].
    pub r_oc_dot_body: Vector3<f64>,
    /// `^B I_m^o`: arm inertia about `O`, body axes [kg m^2]
    /// `= sum [R_j I_j R_j^T + m_j (|p_cj|^2 E - p_cj p_cj^T)]` (eqs. 6-7).
    pub inertia_arm_o_body: Matrix3<f64>,
    /// Body-frame derivative `dI_m^o/dt` [kg m^2/s]
    /// `= sum [S(w_j) I_j^B - I_j^B S(w_j) + m_j (2 p.v E - p v^T - v p^T)]` (eqs. 6-7).
    pub inertia_arm_o_dot_body: Matrix3<f64>,
    /// Internal angular momentum of the arm about `O` due to its motion relative to the body
    /// `h_int = sum (m_j p_cj x v_cj + I_j^B w_j)` [kg m^2/s]. Correction to eqs. (2)-(5):
    /// the arm's internal angular momentum is not that of a point mass at its COM.
    pub h_int_body: Vector3<f64>,
    /// Body-frame derivative of `h_int` [kg m^2/s^2]
    /// `= sum (m_j p_cj x a_cj + w_j x I_j^B w_j + I_j^B wdot_j)`.
    pub h_int_dot_body: Vector3<f64>,
}

/// Computes the mutable inertia parameters from the arm kinematics.
///
/// The `E`-multiples and outer products of eqs. (6)-(7) are accumulated as sums over the
/// links first (`sum m_j |p_j|^2`, `sum m_j p_j p_j^T`, `sum m_j p_j . v_j`,
/// `sum m_j p_j v_j^T`, `sum S(w_j) I_j^B`) and combined once at the end.
#[inline]
pub fn mutable_inertia(params: &Params, kin: &ArmKinematics) -> MutableInertia {
    mutable_inertia_of(params, &params.links, &kin.links)
}

/// [`mutable_inertia`] summed over the bodies `links` with kinematics `kin` (the links of
/// the arm or those of a [`ReducedArm`](crate::kinematics::ReducedArm)); the masses
/// `m_m`, `m_UAM` come from `params`.
#[inline]
pub(crate) fn mutable_inertia_of(params: &Params, links: &[Link], kin: &[LinkKinematics]) -> MutableInertia {
    let arm_mass = params.arm_mass();
    let total_mass = params.base_mass + arm_mass;
    let mut first_moment = Vector3::zeros();
    let mut first_moment_dot = Vector3::zeros();
    let mut first_moment_ddot = Vector3::zeros();
    let mut inertia_com_sum = Matrix3::zeros(); // sum I_j^B
    let mut pp = Matrix3::zeros(); // sum m_j p p^T
    let mut p2 = 0.0; // sum m_j |p|^2
    let mut pv = Matrix3::zeros(); // sum m_j p v^T
    let mut p_dot_v = 0.0; // sum m_j p . v
    let mut s_i = Matrix3::zeros(); // sum S(w_j) I_j^B
    let mut h_int = Vector3::zeros();
    let mut h_int_dot = Vector3::zeros();
    for (link, k) in links.iter().zip(kin) {
        let m = link.mass;
        let (p, v, a) = (k.com, k.com_vel, k.com_acc);
        let mp = p * m;
        first_moment += mp;
        first_moment_dot += v * m;
        first_moment_ddot += a * m;
        inertia_com_sum += k.inertia_body;
        pp += mp * p.transpose();
        p2 += mp.dot(&p);
        pv += mp * v.transpose();
        p_dot_v += mp.dot(&v);
        // S(w) I^B column by column.
        let w = &k.omega;
        let ib = &k.inertia_body;
        s_i += Matrix3::from_columns(&[
            w.cross(&ib.column(0).into_owned()),
            w.cross(&ib.column(1).into_owned()),
            w.cross(&ib.column(2).into_owned()),
        ]);
        let iw = ib * w;
        h_int += mp.cross(&v) + iw;
        h_int_dot += mp.cross(&a) + w.cross(&iw) + ib * k.omega_dot;
    }
    // eq. (7) "perp p": sum [I_j^B + m_j (|p|^2 E - p p^T)].
    let mut inertia = inertia_com_sum - pp;
    // eqs. (6)-(7): d/dt(R I R^T) = S(w) I^B - I^B S(w) = S(w) I^B + (S(w) I^B)^T (I^B is
    // symmetric); "perp pv" = 2 p.v E - p v^T - v p^T.
    let mut inertia_dot = s_i + s_i.transpose() - pv - pv.transpose();
    for i in 0..3 {
        inertia[(i, i)] += p2;
        inertia_dot[(i, i)] += 2.0 * p_dot_v;
    }
    let (inv_arm_mass, inv_total_mass) = (1.0 / arm_mass, 1.0 / total_mass);
    MutableInertia {
        arm_mass,
        total_mass,
        r_oc1_body: first_moment * inv_arm_mass,
        r_oc1_dot_body: first_moment_dot * inv_arm_mass,
        r_oc1_ddot_body: first_moment_ddot * inv_arm_mass,
        r_oc_body: first_moment * inv_total_mass,
        r_oc_dot_body: first_moment_dot * inv_total_mass,
        inertia_arm_o_body: inertia,
        inertia_arm_o_dot_body: inertia_dot,
        h_int_body: h_int,
        h_int_dot_body: h_int_dot,
    }
}
