//! Euler angles ZYX `(phi, theta, psi)` (roll, pitch, yaw) <-> unit quaternion world_from_body:
//! `^I R_B = Rz(psi) Ry(theta) Rx(phi)`.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Below this the attitude is treated as gimbal lock (`|theta| = 90 deg` within ~1e-10 rad).
const GIMBAL_LOCK: f64 = 1e-10;

/// Quaternion world_from_body from Euler ZYX `[phi, theta, psi]` [rad].
pub fn quaternion_from_euler_zyx(euler: &Vector3<f64>) -> UnitQuaternion<f64> {
    let (sr, cr) = libm::sincos(0.5 * euler[0]);
    let (sp, cp) = libm::sincos(0.5 * euler[1]);
    let (sy, cy) = libm::sincos(0.5 * euler[2]);
    UnitQuaternion::new_normalize(Quaternion::new(
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ))
}

/// Euler ZYX `[phi, theta, psi]` [rad] of a quaternion world_from_body, with
/// `theta in [-pi/2, pi/2]`, `phi, psi in [-pi, pi]`.
///
/// Direct quaternion method (Bernardes & Viollet, PLoS ONE 17(11), 2022; the one SciPy
/// uses): the half sum and half difference of `phi` and `psi` come from two `atan2` of
/// quaternion component pairs, which stays accurate arbitrarily close to `theta = +-90 deg`
/// (the rotation is reproduced to round-off). At gimbal lock `phi = 0` and `psi` carries the
/// whole rotation about the vertical.
pub fn euler_zyx_from_quaternion(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    // Extrinsic x-y-z sequence (= intrinsic Z-Y'-X''), Levi-Civita sign +1.
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let (a, b, c, d) = (w - y, x + z, y + w, z - x);
    // |(a, b)|^2 + |(c, d)|^2 = 2 |q|^2 = 2: no overflow or harmful underflow, so the plain
    // square root serves (hypot costs about as much as an atan2).
    let (ab, cd) = ((a * a + b * b).sqrt(), (c * c + d * d).sqrt());
    let theta = 2.0 * libm::atan2(cd, ab) - FRAC_PI_2;
    let half_sum = libm::atan2(b, a);
    let half_diff = libm::atan2(d, c);
    let (phi, psi) = if cd <= GIMBAL_LOCK {
        (0.0, 2.0 * half_sum) // theta = -90 deg
    } else if ab <= GIMBAL_LOCK {
        (0.0, 2.0 * half_diff) // theta = +90 deg
    } else {
        (half_sum - half_diff, half_sum + half_diff)
    };
    Vector3::new(wrap_pi(phi), theta, wrap_pi(psi))
}

/// Wraps an angle in `(-3 pi, 3 pi)` to `[-pi, pi]`.
fn wrap_pi(a: f64) -> f64 {
    if a > PI {
        a - 2.0 * PI
    } else if a < -PI {
        a + 2.0 * PI
    } else {
        a
    }
}
