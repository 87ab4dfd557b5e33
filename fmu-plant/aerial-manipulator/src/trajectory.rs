//! Prescribed arm motion: the paper's eq. (26) with a choice of start, or external inputs.
//!
//! Eq. (26): `q1 = (pi/5) sin(pi/15 (t - t0))`, `q2 = (pi/3) sin(pi/10 (t - t0))` for
//! `t >= t0` (t0 = 10 s), 0 before; `q3 = -pi/2`, `q4 = 0`. Generalised per joint as
//! `q = bias + s(t) A sin(omega (t - t0))` with analytic `qd`, `qdd`.
//!
//! The joint velocity of (26) jumps at `t0`. [`StartMode`] says what the base does then.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::PlantError;
use crate::joints::{JointMotion, N_LINKS};

/// What happens at the start `t0` of the eq. (26) motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum StartMode {
    /// As the paper: the joint velocity jumps and the base state is continuous (no impulse;
    /// total momentum jumps at `t0`).
    Paper,
    /// Momentum-consistent: at `t0` the base velocity and angular velocity jump so that total
    /// linear and angular momentum are conserved (the reaction impulse of the arm start).
    Impulse,
    /// The amplitude is ramped in with a quintic smoothstep over `duration` [s]
    /// (`s, s', s''` continuous), so `q, qd, qdd` are continuous and nothing jumps.
    Blended {
        /// Ramp duration [s], > 0.
        duration: f64,
    },
}

/// One joint of the sinusoidal trajectory: `q = bias + s(t) amplitude sin(omega (t - t0))`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointSine {
    /// Constant angle, also the angle before `t0` [rad].
    pub bias: f64,
    /// Amplitude `A` [rad].
    pub amplitude: f64,
    /// Angular frequency `omega` [rad/s].
    pub omega: f64,
}

/// The eq. (26) trajectory family.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArmTrajectory {
    /// Start time `t0` [s] (paper: 10 s).
    pub t0: f64,
    /// Joints 1..4.
    pub joints: [JointSine; N_LINKS],
    /// Start behaviour.
    pub start: StartMode,
}

/// Source of the joint motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ArmSource {
    /// Eq. (26) (or a variant), evaluated analytically.
    Trajectory(ArmTrajectory),
    /// `q, qd, qdd` are inputs at each communication point; within a step they are
    /// extrapolated with constant `qdd` (so they stay mutually consistent). The base state is
    /// continuous (no impulse).
    External,
}

impl Default for ArmSource {
    fn default() -> Self {
        ArmSource::Trajectory(ArmTrajectory::default())
    }
}

/// Smooth piece of the piecewise trajectory. A time step that lies inside one piece is
/// integrated with that piece's analytic formula (extended beyond its ends if round-off puts
/// a stage time just outside), so no RK4 step straddles a kink.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Piece {
    /// `t < t0`: at rest at the bias pose.
    Before,
    /// `t0 <= t < t0 + duration` in [`StartMode::Blended`].
    Ramp,
    /// The plain sinusoid.
    After,
}

impl Default for ArmTrajectory {
    /// Eq. (26) with `t0 = 10 s` and [`StartMode::Paper`].
    fn default() -> Self {
        let still = |bias| JointSine { bias, amplitude: 0.0, omega: 0.0 };
        ArmTrajectory {
            t0: 10.0,
            joints: [
                JointSine { bias: 0.0, amplitude: PI / 5.0, omega: PI / 15.0 },
                JointSine { bias: 0.0, amplitude: PI / 3.0, omega: PI / 10.0 },
                still(-PI / 2.0),
                still(0.0),
            ],
            start: StartMode::Paper,
        }
    }
}

/// Quintic smoothstep `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5` and its first two
/// derivatives with respect to time for a ramp of `duration`.
fn smoothstep(tau: f64, duration: f64) -> (f64, f64, f64) {
    let t2 = tau * tau;
    let s = t2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    let sd = t2 * (30.0 + tau * (-60.0 + 30.0 * tau)) / duration;
    let sdd = tau * (60.0 + tau * (-180.0 + 120.0 * tau)) / (duration * duration);
    (s, sd, sdd)
}

impl ArmTrajectory {
    /// Eq. (26) with the given start time and mode.
    pub fn paper(t0: f64, start: StartMode) -> Self {
        ArmTrajectory { t0, start, ..Self::default() }
    }

    /// Times where the trajectory is not smooth (the integrator splits steps there).
    pub fn breakpoints(&self) -> [Option<f64>; 2] {
        let ramp_end = match self.start {
            StartMode::Blended { duration } => Some(self.t0 + duration),
            _ => None,
        };
        [Some(self.t0), ramp_end]
    }

    /// The piece that contains `t` (pieces are closed on the left).
    pub fn piece_at(&self, t: f64) -> Piece {
        if t < self.t0 {
            Piece::Before
        } else {
            match self.start {
                StartMode::Blended { duration } if t < self.t0 + duration => Piece::Ramp,
                _ => Piece::After,
            }
        }
    }

    /// Joint motion at `t` (right-continuous: at `t0` it is the motion just after the start).
    pub fn eval(&self, t: f64) -> JointMotion {
        self.eval_piece(t, self.piece_at(t))
    }

    /// Joint motion at `t` from the analytic formula of `piece` (eq. 26).
    #[inline]
    pub fn eval_piece(&self, t: f64, piece: Piece) -> JointMotion {
        let mut out = JointMotion::default();
        let tau = t - self.t0;
        let (s, sd, sdd) = match (piece, self.start) {
            (Piece::Before, _) => (0.0, 0.0, 0.0),
            (Piece::Ramp, StartMode::Blended { duration }) => smoothstep(tau / duration, duration),
            _ => (1.0, 0.0, 0.0),
        };
        let still = s == 0.0 && sd == 0.0 && sdd == 0.0;
        for (j, js) in self.joints.iter().enumerate() {
            // A joint that does not move (no amplitude, e.g. q3, q4 of eq. 26) skips its
            // sin_cos: the formula below would give `bias + 0`, `0`, `0` up to the sign of zero.
            if still || js.amplitude == 0.0 {
                out.q[j] = js.bias;
                continue;
            }
            let (sn, cs) = libm::sincos(js.omega * tau);
            let f = js.amplitude * sn;
            let fd = js.amplitude * js.omega * cs;
            let fdd = -js.omega * js.omega * f;
            out.q[j] = js.bias + s * f;
            out.qd[j] = sd * f + s * fd;
            out.qdd[j] = sdd * f + 2.0 * sd * fd + s * fdd;
        }
        out
    }

    fn validate(&self) -> Result<(), PlantError> {
        if !self.t0.is_finite() {
            return Err(PlantError::ParameterNotFinite { name: "arm t0".to_string(), value: self.t0 });
        }
        if let StartMode::Blended { duration } = self.start
            && !(duration.is_finite() && duration > 0.0)
        {
            return Err(PlantError::ParameterNotPositive { name: "arm blend duration".to_string(), value: duration });
        }
        for (j, js) in self.joints.iter().enumerate() {
            if ![js.bias, js.amplitude, js.omega].iter().all(|x| x.is_finite()) {
                return Err(PlantError::ParameterComponentNotFinite { name: format!("arm joints[{j}]") });
            }
        }
        Ok(())
    }
}

impl ArmSource {
    pub(crate) fn validate(&self) -> Result<(), PlantError> {
        match self {
            ArmSource::Trajectory(tr) => tr.validate(),
            ArmSource::External => Ok(()),
        }
    }
}
