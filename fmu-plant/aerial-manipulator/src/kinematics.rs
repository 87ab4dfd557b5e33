//! Arm kinematics relative to the UAV body: modified DH link frames, link COM positions,
//! velocities and accelerations, link angular velocities and accelerations (all in body
//! axes, derivatives taken in the body frame, i.e. as seen by an observer fixed to the UAV).
//!
//! Standard outward recursion (Craig ch. 6) with the body as a fixed base; the joint axis of
//! link `i` is `z_i = R_i e3`.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::joints::{JointMotion, N_LINKS};
use crate::params::{DhRow, Link, Params};

/// Kinematics of one link relative to the body (body axes, body-frame derivatives).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LinkKinematics {
    /// `^B R_j`: rotation body_from_link.
    pub body_from_link: Matrix3<f64>,
    /// Origin `o_j` of DH frame `j` [m].
    pub origin: Vector3<f64>,
    /// Joint axis `z_j = R_j e3` (unit).
    pub axis: Vector3<f64>,
    /// COM position `^B p_cj = o_j + R_j r_cj` [m] (eq. 6, corrected: the paper drops `o_j`).
    pub com: Vector3<f64>,
    /// COM velocity `^B v_cj` relative to the body [m/s].
    pub com_vel: Vector3<f64>,
    /// COM acceleration relative to the body [m/s^2].
    pub com_acc: Vector3<f64>,
    /// Link angular velocity relative to the body `^B w_j = J_wj qd` [rad/s].
    pub omega: Vector3<f64>,
    /// Its body-frame derivative [rad/s^2].
    pub omega_dot: Vector3<f64>,
    /// Link inertia about its COM in body axes, `R_j I_j R_j^T` [kg m^2].
    pub inertia_body: Matrix3<f64>,
}

/// Kinematics of the whole arm.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ArmKinematics {
    /// Links 1..4.
    pub links: [LinkKinematics; N_LINKS],
}

/// `(sin alpha, cos alpha)` of a DH twist, `None` for `alpha = 0` (the common case in Table 2,
/// whose RotX product is skipped).
#[inline]
pub(crate) fn twist(alpha: f64) -> Option<(f64, f64)> {
    (alpha != 0.0).then(|| libm::sincos(alpha))
}

/// `r_prev RotX(alpha) RotZ(theta)` in closed form (column combinations: 12 or 24
/// multiplications instead of a 27-multiplication 3x3 product); `twist` = [`twist`]`(alpha)`.
#[inline]
fn times_rot_x_rot_z(r_prev: &Matrix3<f64>, twist: Option<(f64, f64)>, theta: f64) -> Matrix3<f64> {
    let (st, ct) = libm::sincos(theta);
    let (c1, c2) = match twist {
        None => (r_prev.column(1).into_owned(), r_prev.column(2).into_owned()),
        // RotX(alpha) columns: e1, (0, ca, sa), (0, -sa, ca).
        Some((sa, ca)) => {
            (r_prev.column(1) * ca + r_prev.column(2) * sa, r_prev.column(2) * ca - r_prev.column(1) * sa)
        }
    };
    let c0 = r_prev.column(0);
    // RotZ(theta) columns: (ct, st, 0), (-st, ct, 0), e3.
    Matrix3::from_columns(&[c0 * ct + c1 * st, c1 * ct - c0 * st, c2])
}

/// `R I R^T` for a symmetric `I`, computing the 6 distinct entries only.
#[inline]
fn rotate_symmetric(r: &Matrix3<f64>, i: &Matrix3<f64>) -> Matrix3<f64> {
    let ri = r * i;
    let e = |a: usize, b: usize| ri.row(a).dot(&r.row(b));
    let (xx, xy, xz, yy, yz, zz) = (e(0, 0), e(0, 1), e(0, 2), e(1, 1), e(1, 2), e(2, 2));
    Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
}

/// Forward kinematics of the arm relative to the body from the modified DH table.
#[inline]
pub fn arm_kinematics(params: &Params, joints: &JointMotion) -> ArmKinematics {
    chain_kinematics(&params.dh, &params.dh.map(|row| twist(row.alpha_prev)), &params.links, joints)
}

/// Forward kinematics of the first `links.len()` links (DH rows `dh` with their [`twist`]s,
/// inertial data `links`); the entries of the result beyond them are left at their defaults.
#[inline]
pub(crate) fn chain_kinematics(
    dh: &[DhRow],
    twists: &[Option<(f64, f64)>],
    links: &[Link],
    joints: &JointMotion,
) -> ArmKinematics {
    let mut out = ArmKinematics::default();
    // Frame 0 = body frame: R_0 = E, o_0 = 0, at rest relative to the body.
    let mut r_prev: Matrix3<f64> = Matrix3::identity();
    let mut o_prev: Vector3<f64> = Vector3::zeros();
    let mut vo_prev = Vector3::zeros();
    let mut ao_prev = Vector3::zeros();
    let mut w_prev = Vector3::zeros();
    let mut wd_prev = Vector3::zeros();
    for (j, ((dh, &twist), link)) in dh.iter().zip(twists).zip(links).enumerate() {
        let theta = joints.q[j] + dh.theta_offset;
        let r_j = times_rot_x_rot_z(&r_prev, twist, theta);
        let axis: Vector3<f64> = r_j.column(2).into();
        // o_j = o_{j-1} + R_{j-1} [a, 0, 0] + R_j [0, 0, d]; this lever is fixed in frame j-1.
        let lever = r_prev.column(0) * dh.a_prev + axis * dh.d;
        let o_j = o_prev + lever;
        let vo_j = vo_prev + w_prev.cross(&lever);
        let ao_j = ao_prev + wd_prev.cross(&lever) + w_prev.cross(&w_prev.cross(&lever));
        // Revolute joint about z_j.
        let w_j = w_prev + axis * joints.qd[j];
        let wd_j = wd_prev + axis * joints.qdd[j] + w_prev.cross(&axis) * joints.qd[j];
        let rc = r_j * link.com_link;
        out.links[j] = LinkKinematics {
            body_from_link: r_j,
            origin: o_j,
            axis,
            com: o_j + rc,
            com_vel: vo_j + w_j.cross(&rc),
            com_acc: ao_j + wd_j.cross(&rc) + w_j.cross(&w_j.cross(&rc)),
            omega: w_j,
            omega_dot: wd_j,
            inertia_body: rotate_symmetric(&r_j, &link.inertia_com_link),
        };
        r_prev = r_j;
        o_prev = o_j;
        vo_prev = vo_j;
        ao_prev = ao_j;
        w_prev = w_j;
        wd_prev = wd_j;
    }
    out
}

/// The arm as its dynamics see it: the links up to the last moving joint, the last of them
/// merged with the links beyond it into one rigid body.
///
/// A joint with `qd = qdd = 0` holds its link rigidly to the previous one, so the links
/// after the last moving joint move as one rigid body with the link of that joint. Its mass,
/// COM and inertia about the COM (composite-rigid-body sums, in that link's frame) depend
/// only on the held joint angles, so they are computed once per held configuration and the
/// per-evaluation kinematics and inertia sums run over fewer links. In eq. (26) only q1 and
/// q2 move: 2 links instead of 4. The sums of eqs. (6)-(7) and `h_int` are unchanged up to
/// round-off (the parallel-axis theorem is exact for rigid bodies).
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedArm {
    /// Number of effective links: 1 + index of the last moving joint (1 if none moves).
    count: usize,
    /// Bits of the held joint angles `q[count..]` the composite was built from.
    held_q_bits: [u64; N_LINKS],
    /// `params.links[..count - 1]`, then the composite of `params.links[count - 1..]`.
    links: [Link; N_LINKS],
    /// [`twist`] of each DH row (constant; kept here so that no evaluation recomputes it).
    twists: [Option<(f64, f64)>; N_LINKS],
}

impl ReducedArm {
    /// The reduced arm for the joint motion `joints`.
    pub fn new(params: &Params, joints: &JointMotion) -> Self {
        let count = effective_link_count(joints);
        let mut links = params.links.clone();
        if count < N_LINKS {
            links[count - 1] = rigid_composite(&params.dh[count..], &params.links[count - 1..], &joints.q[count..]);
        }
        ReducedArm {
            count,
            held_q_bits: held_q_bits(joints, count),
            links,
            twists: params.dh.map(|row| twist(row.alpha_prev)),
        }
    }

    /// True when `joints` reduce to this arm (same moving joints, same held angles in bits),
    /// i.e. [`ReducedArm::new`] would give exactly `self`.
    pub fn fits(&self, joints: &JointMotion) -> bool {
        effective_link_count(joints) == self.count && held_q_bits(joints, self.count) == self.held_q_bits
    }

    /// The effective links: individual links, the last one carrying the held ones.
    pub fn links(&self) -> &[Link] {
        &self.links[..self.count]
    }

    /// The [`twist`]s of the DH rows.
    pub(crate) fn twists(&self) -> &[Option<(f64, f64)>] {
        &self.twists
    }
}

/// 1 + the index of the last joint with `qd != 0` or `qdd != 0` (1 when no joint moves).
fn effective_link_count(joints: &JointMotion) -> usize {
    1 + (0..N_LINKS).rev().find(|&j| joints.qd[j] != 0.0 || joints.qdd[j] != 0.0).unwrap_or(0)
}

/// Bits of `q[count..]` (zeros before `count`).
fn held_q_bits(joints: &JointMotion, count: usize) -> [u64; N_LINKS] {
    std::array::from_fn(|j| if j < count { 0 } else { joints.q[j].to_bits() })
}

/// `links[0]` and the links after it, rigidly attached through the DH rows `dh` (one per
/// later link) at the joint angles `q`, as one body in the frame of `links[0]`:
/// `M = sum m_j`, `c = sum m_j p_j / M`, `I_c = sum [R_j I_j R_j^T + m_j (|d_j|^2 E - d_j d_j^T)]`
/// with `d_j = p_j - c` (parallel-axis theorem).
fn rigid_composite(dh: &[DhRow], links: &[Link], q: &[f64]) -> Link {
    // (R_k, p_k): rotation and COM of links[k] in the frame of links[0] (same recursion as
    // `chain_kinematics`, without velocities).
    let mut parts = [(Matrix3::zeros(), Vector3::zeros()); N_LINKS];
    let (mut r, mut o) = (Matrix3::identity(), Vector3::zeros());
    for (k, link) in links.iter().enumerate() {
        if k > 0 {
            let row = &dh[k - 1];
            let r_next = times_rot_x_rot_z(&r, twist(row.alpha_prev), q[k - 1] + row.theta_offset);
            o += r.column(0) * row.a_prev + r_next.column(2) * row.d;
            r = r_next;
        }
        parts[k] = (r, o + r * link.com_link);
    }
    let mass: f64 = links.iter().map(|l| l.mass).sum();
    let com = links.iter().zip(&parts).fold(Vector3::zeros(), |acc, (l, (_, p))| acc + p * l.mass) / mass;
    let mut inertia = Matrix3::zeros();
    for (link, (r, p)) in links.iter().zip(&parts) {
        let d = p - com;
        inertia += rotate_symmetric(r, &link.inertia_com_link)
            + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * link.mass;
    }
    Link { mass, com_link: com, inertia_com_link: inertia }
}
