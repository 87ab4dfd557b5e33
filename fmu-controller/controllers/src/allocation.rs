//! From the virtual acceleration of the position loop to collective thrust and desired
//! roll/pitch (docs/models.md, "The controllers"), in the world NED frame.
//!
//! The position loop commands `pddot = u` in the model `pddot = -F R e3 / m + g e3`, so the
//! thrust vector (body z axis times F, world frame) is `f = m (g e3 - u)`, `F = |f|`, and for a
//! desired yaw psi_d
//! `phi_d = asin((f_x sin psi_d - f_y cos psi_d) / |f|)`,
//! `theta_d = atan2(f_x cos psi_d + f_y sin psi_d, f_z)`.
//!
//! Limits, applied in this order: the vertical component is kept at least
//! `min_vertical_fraction * m g` (the rotors cannot pull down); the horizontal part is scaled so
//! the tilt `acos(f_z/|f|)` stays within `tilt_max` (vertical priority, as PX4); then `F` is
//! clamped to `[thrust_min, thrust_max]`, keeping the direction.

use crate::{GRAVITY, M_UAM_NOMINAL, ParameterError, check_nonnegative, check_positive};

/// Parameters of the allocation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AllocationParams {
    /// Total mass used by the controller `m_UAM`, kg (nominal 3.353).
    pub mass: f64,
    /// Gravity `g`, m/s^2.
    pub gravity: f64,
    /// Maximum tilt of the thrust axis from the vertical, rad (default 35 deg).
    pub tilt_max: f64,
    /// Minimum collective thrust, N (default 0).
    pub thrust_min: f64,
    /// Maximum collective thrust, N (default `2 m g`).
    pub thrust_max: f64,
    /// Lower bound on the vertical thrust component as a fraction of `m g`, dimensionless
    /// (default 0.1).
    pub min_vertical_fraction: f64,
}

impl Default for AllocationParams {
    fn default() -> Self {
        Self {
            mass: M_UAM_NOMINAL,
            gravity: GRAVITY,
            tilt_max: 35f64.to_radians(),
            thrust_min: 0.0,
            thrust_max: 2.0 * M_UAM_NOMINAL * GRAVITY,
            min_vertical_fraction: 0.1,
        }
    }
}

impl AllocationParams {
    /// Checks ranges; the error names the field and its value.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check_positive("allocation.mass", self.mass)?;
        check_positive("allocation.gravity", self.gravity)?;
        if !(self.tilt_max > 0.0 && self.tilt_max < std::f64::consts::FRAC_PI_2) {
            return Err(ParameterError::TiltMax(self.tilt_max));
        }
        check_nonnegative("allocation.thrust_min", self.thrust_min)?;
        if !(self.thrust_max.is_finite() && self.thrust_max > self.thrust_min) {
            return Err(ParameterError::ThrustMax { thrust_min: self.thrust_min, thrust_max: self.thrust_max });
        }
        if !(self.min_vertical_fraction > 0.0 && self.min_vertical_fraction <= 1.0) {
            return Err(ParameterError::MinVerticalFraction(self.min_vertical_fraction));
        }
        Ok(())
    }
}

/// Result of the allocation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Allocation {
    /// Collective thrust `F`, N.
    pub thrust: f64,
    /// Desired roll `phi_d`, rad.
    pub phi_d: f64,
    /// Desired pitch `theta_d`, rad.
    pub theta_d: f64,
    /// Thrust vector `f = F R_d e3` after the limits (world NED), N.
    pub thrust_vector_world: [f64; 3],
    /// The tilt limit (or the vertical floor) was active.
    pub tilt_limited: bool,
    /// The thrust magnitude limit was active.
    pub thrust_limited: bool,
}

/// Virtual acceleration `u_world` (m/s^2, NED) and desired yaw `psi_d` (rad) -> thrust and
/// desired roll/pitch.
pub fn allocate(params: &AllocationParams, u_world: [f64; 3], psi_d: f64) -> Allocation {
    let m = params.mass;
    let g = params.gravity;
    // A non-finite component (a broken upstream computation) is treated as 0: hover thrust
    // rather than a NaN command.
    let u_world = u_world.map(|c| if c.is_finite() { c } else { 0.0 });
    // f = m (g e3 - u)
    let mut f = [-m * u_world[0], -m * u_world[1], m * (g - u_world[2])];
    let mut tilt_limited = false;
    let fz_min = params.min_vertical_fraction * m * g;
    if f[2] < fz_min {
        f[2] = fz_min;
        tilt_limited = true;
    }
    let horizontal = libm::hypot(f[0], f[1]);
    let horizontal_max = f[2] * libm::tan(params.tilt_max);
    if horizontal > horizontal_max {
        let scale = horizontal_max / horizontal;
        f[0] *= scale;
        f[1] *= scale;
        tilt_limited = true;
    }
    let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    let thrust = norm.clamp(params.thrust_min, params.thrust_max);
    let thrust_limited = thrust != norm;
    let (sp, cp) = libm::sincos(psi_d);
    let phi_d = libm::asin(((f[0] * sp - f[1] * cp) / norm).clamp(-1.0, 1.0));
    let theta_d = libm::atan2(f[0] * cp + f[1] * sp, f[2]);
    let k = thrust / norm;
    Allocation {
        thrust,
        phi_d,
        theta_d,
        thrust_vector_world: [f[0] * k, f[1] * k, f[2] * k],
        tilt_limited,
        thrust_limited,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::world_from_body;

    #[test]
    fn hover_gives_weight_and_zero_tilt() {
        let p = AllocationParams::default();
        for psi in [0.0, 0.7, -2.5] {
            let a = allocate(&p, [0.0; 3], psi);
            assert!((a.thrust - p.mass * p.gravity).abs() < 1e-12);
            assert_eq!(a.phi_d, 0.0);
            assert_eq!(a.theta_d, 0.0);
            assert!(!a.tilt_limited && !a.thrust_limited);
        }
    }

    #[test]
    fn thrust_direction_realises_the_acceleration() {
        // With R_d = R(phi_d, theta_d, psi_d): -F R_d e3 / m + g e3 == u (inside the limits).
        let p = AllocationParams::default();
        for (u, psi) in [([1.0, -0.5, -0.8], 0.3), ([-2.0, 1.5, 1.0], -1.2), ([0.3, 0.2, 0.0], 3.0)] {
            let a = allocate(&p, u, psi);
            assert!(!a.tilt_limited && !a.thrust_limited);
            let r = world_from_body([a.phi_d, a.theta_d, psi]);
            for i in 0..3 {
                let acc = -a.thrust * r[i][2] / p.mass + if i == 2 { p.gravity } else { 0.0 };
                assert!((acc - u[i]).abs() < 1e-12, "axis {i}: {acc} vs {}", u[i]);
            }
        }
        // NED sign check: accelerate north (+x) => nose down (theta < 0) at psi = 0.
        assert!(allocate(&p, [1.0, 0.0, 0.0], 0.0).theta_d < 0.0);
        // accelerate east (+y) => roll right (phi > 0).
        assert!(allocate(&p, [0.0, 1.0, 0.0], 0.0).phi_d > 0.0);
    }

    #[test]
    fn tilt_and_thrust_limits_are_respected() {
        let p = AllocationParams::default();
        for &(u, psi) in &[
            ([30.0, 0.0, 0.0], 0.0),
            ([-20.0, 25.0, -3.0], 0.5),
            ([5.0, 5.0, 30.0], 1.0),  // asks to fall faster than g
            ([0.0, 0.0, -40.0], 0.0), // asks for far more than thrust_max
            ([f64::NAN, 0.0, 0.0], 0.0),
        ] {
            let a = allocate(&p, u, psi);
            let tilt = libm::acos(libm::cos(a.phi_d) * libm::cos(a.theta_d));
            assert!(tilt <= p.tilt_max + 1e-12, "tilt {tilt} for {u:?}");
            assert!(a.thrust >= p.thrust_min && a.thrust <= p.thrust_max, "{a:?}");
            assert!(a.phi_d.is_finite() && a.theta_d.is_finite());
        }
        let a = allocate(&p, [30.0, 0.0, 0.0], 0.0);
        assert!(a.tilt_limited);
        assert!((a.theta_d + p.tilt_max).abs() < 1e-12);
        let a = allocate(&p, [0.0, 0.0, -40.0], 0.0);
        assert!(a.thrust_limited && (a.thrust - p.thrust_max).abs() < 1e-12);
    }
}
