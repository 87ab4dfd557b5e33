//! The arm's joints: their number and their motion. A leaf module (no imports from this
//! crate), so parameters, trajectories and kinematics all build on it without a cycle.

use serde::{Deserialize, Serialize};

/// Number of arm joints / links.
pub const N_LINKS: usize = 4;

/// Joint positions, velocities and accelerations of the 4 arm joints.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointMotion {
    /// Joint angles `q` [rad] (the DH angle is `theta = q + offset`).
    pub q: [f64; N_LINKS],
    /// Joint rates `qd` [rad/s].
    pub qd: [f64; N_LINKS],
    /// Joint accelerations `qdd` [rad/s^2].
    pub qdd: [f64; N_LINKS],
}

impl JointMotion {
    /// Joints at rest at angles `q`.
    pub fn at_rest(q: [f64; N_LINKS]) -> Self {
        JointMotion { q, qd: [0.0; N_LINKS], qdd: [0.0; N_LINKS] }
    }

    /// The paper's nominal pose `q = (0, 0, -pi/2, 0)` (eq. 26 for t < t0), at rest.
    pub fn nominal() -> Self {
        Self::at_rest([0.0, 0.0, -std::f64::consts::FRAC_PI_2, 0.0])
    }

    /// Constant-acceleration extrapolation by `s` seconds (keeps q, qd, qdd consistent).
    pub fn extrapolate(&self, s: f64) -> Self {
        let mut out = *self;
        for j in 0..N_LINKS {
            out.q[j] = self.q[j] + self.qd[j] * s + 0.5 * self.qdd[j] * s * s;
            out.qd[j] = self.qd[j] + self.qdd[j] * s;
        }
        out
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.q.iter().chain(&self.qd).chain(&self.qdd).all(|x| x.is_finite())
    }
}
