//! Control laws (FOFTSMC, FTSMC, PID) for the aerial manipulator and the fractional-order
//! operators they use. Plain Rust, unit-testable; only [`fmu`], the variable tables, uses the
//! version-neutral `fmi_core` (no FMI-version-specific crate).
//!
//! Frames and conventions (docs/models.md, "The plant"): world frame NED (gravity `+g e3`), body frame
//! FRD at the UAV centre of mass O, Euler angles ZYX `(phi, theta, psi)`, thrust `-F e3` in the
//! body frame.
//!
//! Layout:
//! - [`laws`]: [`laws::Foftsmc`] (paper eqs. 9-14 and 21-23; [`laws::FoftsmcParams::ftsmc`]
//!   gives its integer-order limit, the FTSMC baseline) and [`laws::Pid`] (PX4-style cascade);
//! - [`reference`]: the paper's smooth take-off scenario, or an externally supplied reference;
//! - [`allocation`]: virtual acceleration -> thrust and desired roll/pitch (tilt/thrust limits);
//! - [`command_filter`]: second-order filter giving reference angles and their derivatives;
//! - [`attitude`]: ZYX Euler kinematics and the exact torque map;
//! - [`fractional`]: Grunwald-Letnikov operators (owned by another module author).
#![deny(unsafe_code)]

pub mod allocation;
pub mod attitude;
pub mod command_filter;
pub mod error;
pub mod fmu;
pub mod fractional;
pub mod laws;
mod pow;
pub mod reference;

pub use error::{ControllerFmuError, ParameterError};
pub use laws::{ControlLaw, Foftsmc, FoftsmcParams, Pid, PidParams};

/// Standard gravity used by the controllers by default, m/s^2.
pub const GRAVITY: f64 = 9.81;
/// Nominal total mass of the aerial manipulator, kg: the UAV's 2.65 kg plus the arm's links
/// (Table 1: 0.238, 0.123, 0.118, 0.224 kg), summed in that order as the plant sums them, so
/// the hover command `M_UAM_NOMINAL g` has the bits of the plant's hover thrust start value
/// (the sum is 3.3529999999999998, one ulp below the double nearest 3.353). A master that
/// first reads after fmi2ExitInitializationMode then starts from the same plant outputs as
/// one that sets the controller's first command into the plant during initialization.
pub const M_UAM_NOMINAL: f64 = 2.65 + (((0.238 + 0.123) + 0.118) + 0.224);
/// Nominal UAV body inertia diagonal `J_b = 0.05 I`, kg m^2.
pub const J_BODY_NOMINAL: [f64; 3] = [0.05, 0.05, 0.05];

/// What the controller measures of the UAV (the plant's state outputs).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Measurement {
    /// Position of O in the world frame `(x, y, z)` NED, m.
    pub position_world: [f64; 3],
    /// Velocity of O in the world frame `(vx, vy, vz)` NED, m/s.
    pub velocity_world: [f64; 3],
    /// ZYX Euler angles `(phi, theta, psi)` of body w.r.t. world, rad.
    pub euler: [f64; 3],
    /// Body angular velocity `(p, q, r)` in the body frame (FRD), rad/s.
    pub omega_body: [f64; 3],
}

/// The plant's coupling outputs (paper eq. 5/8), used as switching gains `rho` in (13)/(23).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Disturbance {
    /// Coupling force `F_cd` in the world frame, N.
    pub f_cd_world: [f64; 3],
    /// Coupling torque `tau_cd` in the body frame, N m.
    pub tau_cd_body: [f64; 3],
}

/// Desired trajectory of O and of the yaw angle.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Reference {
    /// Desired position `p^r` in the world frame (NED), m.
    pub position: [f64; 3],
    /// Desired velocity `pdot^r` (world, NED), m/s.
    pub velocity: [f64; 3],
    /// Desired acceleration `pddot^r` (world, NED), m/s^2.
    pub acceleration: [f64; 3],
    /// Desired yaw `psi^r`, rad.
    pub yaw: f64,
    /// Desired yaw rate `psidot^r`, rad/s.
    pub yaw_rate: f64,
    /// Desired yaw acceleration `psiddot^r`, rad/s^2.
    pub yaw_acc: f64,
}

/// Values computed on the way to the command, for logging and FMU outputs.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Diagnostics {
    /// Desired Euler angles `(phi_d, theta_d, psi_d)` from the allocation (before the command
    /// filter), rad.
    pub euler_desired: [f64; 3],
    /// Reference Euler angles tracked by the attitude loop (after the command filter), rad.
    pub euler_reference: [f64; 3],
    /// Virtual acceleration `u_p` of the position loop (eq. 14), world NED, m/s^2.
    pub u_position_world: [f64; 3],
    /// Position-loop sliding variables `S_p^out` (eq. 9), x/y/z, m/s (0 for PID).
    pub s_position: [f64; 3],
    /// Attitude-loop sliding variables `S_a^in` (eq. 21), phi/theta/psi, rad/s (0 for PID).
    pub s_attitude: [f64; 3],
    /// True when the allocation clipped the tilt to the tilt limit.
    pub tilt_limited: bool,
    /// True when the allocation clipped the thrust to its limits.
    pub thrust_limited: bool,
}

impl Reference {
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        let arrays = [&self.position, &self.velocity, &self.acceleration];
        arrays.iter().flat_map(|a| a.iter()).chain(&[self.yaw, self.yaw_rate, self.yaw_acc]).all(|x| x.is_finite())
    }
}

impl Command {
    /// True when every Real value (diagnostics included) is finite.
    pub fn is_finite(&self) -> bool {
        let d = &self.diagnostics;
        let arrays = [
            &self.torque_body,
            &d.euler_desired,
            &d.euler_reference,
            &d.u_position_world,
            &d.s_position,
            &d.s_attitude,
        ];
        self.thrust.is_finite() && arrays.iter().flat_map(|a| a.iter()).all(|x| x.is_finite())
    }
}

/// What the controller sends to the plant.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Command {
    /// Collective thrust `F >= 0` (acts as `-F e3` in the body frame), N.
    pub thrust: f64,
    /// Body torque `tau` (FRD), N m.
    pub torque_body: [f64; 3],
    /// Intermediate values (not sent to the plant).
    pub diagnostics: Diagnostics,
}

/// `sign(x)`: `x/|x|`, 0 at 0 (docs/models.md, "The controllers").
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `sig^a(x) = |x|^a sign(x)` (the paper's `x^{a}` notation, Remark 3), for `a > 0` (the
/// laws' exponents are validated positive): `sig^a(0) = 0` is returned without calling pow.
#[inline]
pub fn sig(x: f64, a: f64) -> f64 {
    if x == 0.0 { 0.0 } else { libm::pow(x.abs(), a) * sign(x) }
}

/// `(sig^a(x), sig^b(x))` with the bits of two [`sig`] calls, `|x|`'s logarithm computed
/// once (`pow::pow_pair`).
#[inline]
pub fn sig_pair(x: f64, a: f64, b: f64) -> (f64, f64) {
    if x == 0.0 {
        (0.0, 0.0)
    } else {
        let (pa, pb) = pow::pow_pair(x.abs(), a, b);
        (pa * sign(x), pb * sign(x))
    }
}

/// Wraps an angle to `(-pi, pi]`, rad.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    if -std::f64::consts::PI < a && a <= std::f64::consts::PI {
        return a; // already wrapped (the usual case): no division and floor
    }
    let two_pi = 2.0 * std::f64::consts::PI;
    let w = a - two_pi * ((a + std::f64::consts::PI) / two_pi).floor();
    if w <= -std::f64::consts::PI { w + two_pi } else { w }
}

pub(crate) fn check_positive(name: &str, v: f64) -> Result<(), ParameterError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ParameterError::NotPositive { name: name.to_string(), value: v })
    }
}

pub(crate) fn check_nonnegative(name: &str, v: f64) -> Result<(), ParameterError> {
    if v.is_finite() && v >= 0.0 { Ok(()) } else { Err(ParameterError::Negative { name: name.to_string(), value: v }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig_and_sign() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-2.0), -1.0);
        assert_eq!(sig(-4.0, 0.5), -2.0);
        assert_eq!(sig(0.0, 0.7), 0.0);
        for x in [0.0, -0.0, 1e-300, -3e-5, 0.25, -1.0, 7.5, f64::NAN, f64::INFINITY, -f64::INFINITY] {
            let (a, b) = sig_pair(x, 1.5, 0.7);
            assert_eq!((a.to_bits(), b.to_bits()), (sig(x, 1.5).to_bits(), sig(x, 0.7).to_bits()), "x = {x}");
        }
    }

    #[test]
    fn wrap() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-15);
        assert!((wrap_angle(2.0 * PI + 0.1) - 0.1).abs() < 1e-12);
    }
}
