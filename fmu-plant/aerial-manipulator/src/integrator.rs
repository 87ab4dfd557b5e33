//! Classic 4th-order Runge-Kutta (RK4) on the base state
//! `(p_world, v_world, q world_from_body, omega_body)`.
//!
//! The quaternion is integrated as a 4-vector with `qdot = 1/2 q (x) (0, omega_body)`; the
//! dynamics at each stage see the normalised stage quaternion (the ODE on R^4 is smooth and
//! keeps `|q|` constant, so this keeps 4th order), and the result is renormalised after the
//! step.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use crate::dynamics::BaseState;

/// Number of equal sub-steps for a step `h` with nominal internal step `dt`:
/// `n = ceil(h / dt)`, except that a ratio within `1e-9` relative of an integer is taken as
/// that integer (so `0.003 / 0.001 = 3.0000000000000004` gives 3, not 4). At least 1.
pub fn substeps(h: f64, dt: f64) -> usize {
    let r = h / dt;
    let nearest = r.round();
    let n = if (r - nearest).abs() <= 1e-9 * nearest.max(1.0) { nearest } else { r.ceil() };
    // `as` saturates; callers bound h/dt before.
    (n as usize).max(1)
}

#[derive(Clone, Copy)]
struct Raw {
    p: Vector3<f64>,
    v: Vector3<f64>,
    q: Quaternion<f64>,
    w: Vector3<f64>,
}

impl Raw {
    fn base(&self) -> BaseState {
        BaseState {
            position_world: self.p,
            velocity_world: self.v,
            world_from_body: UnitQuaternion::new_normalize(self.q),
            omega_body: self.w,
        }
    }
    fn plus(&self, k: &Raw, s: f64) -> Raw {
        Raw { p: self.p + k.p * s, v: self.v + k.v * s, q: self.q + k.q * s, w: self.w + k.w * s }
    }
}

/// Attitude kinematics of the raw quaternion state: `qdot = 1/2 q (x) (0, omega_body)`.
#[inline]
pub fn quaternion_rate(q: &Quaternion<f64>, omega_body: &Vector3<f64>) -> Quaternion<f64> {
    q * Quaternion::from_imag(*omega_body) * 0.5
}

/// One classic RK4 step of size `dt` from time `t`. `accel(t, base)` returns
/// `(accel_world, omega_dot_body)` at a stage.
pub fn rk4_step<F>(base: &BaseState, t: f64, dt: f64, mut accel: F) -> BaseState
where
    F: FnMut(f64, &BaseState) -> (Vector3<f64>, Vector3<f64>),
{
    let mut deriv = |t: f64, x: &Raw| {
        let (a, wd) = accel(t, &x.base());
        Raw { p: x.v, v: a, q: quaternion_rate(&x.q, &x.w), w: wd }
    };
    let x0 = Raw {
        p: base.position_world,
        v: base.velocity_world,
        q: *base.world_from_body.quaternion(),
        w: base.omega_body,
    };
    let k1 = deriv(t, &x0);
    let k2 = deriv(t + 0.5 * dt, &x0.plus(&k1, 0.5 * dt));
    let k3 = deriv(t + 0.5 * dt, &x0.plus(&k2, 0.5 * dt));
    let k4 = deriv(t + dt, &x0.plus(&k3, dt));
    let s = dt / 6.0;
    let x1 = Raw {
        p: x0.p + (k1.p + (k2.p + k3.p) * 2.0 + k4.p) * s,
        v: x0.v + (k1.v + (k2.v + k3.v) * 2.0 + k4.v) * s,
        q: x0.q + (k1.q + (k2.q + k3.q) * 2.0 + k4.q) * s,
        w: x0.w + (k1.w + (k2.w + k3.w) * 2.0 + k4.w) * s,
    };
    x1.base()
}
