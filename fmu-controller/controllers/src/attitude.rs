//! ZYX Euler-angle kinematics and the exact torque map of the attitude loop (docs/models.md, "The controllers").
//!
//! `omega_body = W(Phi) Phidot` with `Phi = (phi, theta, psi)` (ZYX), hence
//! `omegadot_body = W Phiddot + Wdot Phidot`. With the rigid-body law
//! `J_b omegadot = tau - omega x J_b omega` the torque that realises a commanded Euler
//! acceleration `u_Phi` is `tau = J_b (W u_Phi + Wdot Phidot) + omega x J_b omega`.

/// 3x3 matrix, row-major.
pub type Mat3 = [[f64; 3]; 3];

/// `a x b`.
#[inline]
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// `M v`.
#[inline]
pub fn mat_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// Rotation `world_from_body` `R = Rz(psi) Ry(theta) Rx(phi)` for ZYX Euler angles, rad.
pub fn world_from_body(euler: [f64; 3]) -> Mat3 {
    let (sf, cf) = libm::sincos(euler[0]);
    let (st, ct) = libm::sincos(euler[1]);
    let (sp, cp) = libm::sincos(euler[2]);
    [
        [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
        [-st, ct * sf, ct * cf],
    ]
}

/// The sines and cosines of roll and pitch, all the trigonometry of the Euler kinematics below
/// (`W` does not depend on yaw): computed once per sample by a caller that needs several of
/// these maps, instead of once per map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    pub sin_phi: f64,
    pub cos_phi: f64,
    pub sin_theta: f64,
    pub cos_theta: f64,
}

impl EulerTrig {
    /// From ZYX Euler angles `(phi, theta, psi)`, rad.
    pub fn new(euler: [f64; 3]) -> Self {
        let (sin_phi, cos_phi) = libm::sincos(euler[0]);
        let (sin_theta, cos_theta) = libm::sincos(euler[1]);
        Self { sin_phi, cos_phi, sin_theta, cos_theta }
    }

    /// `W(Phi)` with `omega_body = W Phidot` (ZYX), dimensionless.
    pub fn rate_matrix(&self) -> Mat3 {
        let (sf, cf, st, ct) = (self.sin_phi, self.cos_phi, self.sin_theta, self.cos_theta);
        [[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]]
    }

    /// `Wdot(Phi, Phidot)`, 1/s.
    pub fn rate_matrix_dot(&self, euler_rate: [f64; 3]) -> Mat3 {
        let (sf, cf, st, ct) = (self.sin_phi, self.cos_phi, self.sin_theta, self.cos_theta);
        let (fd, td) = (euler_rate[0], euler_rate[1]);
        [
            [0.0, 0.0, -ct * td],
            [0.0, -sf * fd, cf * ct * fd - sf * st * td],
            [0.0, -cf * fd, -sf * ct * fd - cf * st * td],
        ]
    }

    /// `Phidot = W^{-1}(Phi) omega_body`, rad/s (singular at theta = +-90 deg; there
    /// `cos theta` is floored at 1e-6 in magnitude so the result stays finite).
    pub fn euler_rates(&self, omega_body: [f64; 3]) -> [f64; 3] {
        let (sf, cf, st, ct0) = (self.sin_phi, self.cos_phi, self.sin_theta, self.cos_theta);
        let ct = if ct0.abs() < 1e-6 { 1e-6_f64.copysign(ct0) } else { ct0 };
        let (p, q, r) = (omega_body[0], omega_body[1], omega_body[2]);
        [p + (sf * q + cf * r) * st / ct, cf * q - sf * r, (sf * q + cf * r) / ct]
    }

    /// Exact torque for a commanded Euler acceleration `u_Phi` (rad/s^2):
    /// `tau = J_b (W u_Phi + Wdot Phidot) + omega x J_b omega`, N m, with `J_b = diag(j_body)`
    /// (kg m^2) and `Phidot = W^{-1} omega_body`.
    pub fn torque(&self, j_body: [f64; 3], omega_body: [f64; 3], u_euler_acc: [f64; 3]) -> [f64; 3] {
        let euler_rate = self.euler_rates(omega_body);
        let a = mat_vec(&self.rate_matrix(), u_euler_acc);
        let b = mat_vec(&self.rate_matrix_dot(euler_rate), euler_rate);
        let omegadot = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
        let j_omega = [j_body[0] * omega_body[0], j_body[1] * omega_body[1], j_body[2] * omega_body[2]];
        let gyro = cross(omega_body, j_omega);
        [j_body[0] * omegadot[0] + gyro[0], j_body[1] * omegadot[1] + gyro[1], j_body[2] * omegadot[2] + gyro[2]]
    }
}

/// `W(Phi)` with `omega_body = W Phidot` (ZYX), dimensionless.
pub fn euler_rate_matrix(euler: [f64; 3]) -> Mat3 {
    EulerTrig::new(euler).rate_matrix()
}

/// `Wdot(Phi, Phidot)`, 1/s.
pub fn euler_rate_matrix_dot(euler: [f64; 3], euler_rate: [f64; 3]) -> Mat3 {
    EulerTrig::new(euler).rate_matrix_dot(euler_rate)
}

/// `Phidot = W^{-1}(Phi) omega_body`, rad/s (see [`EulerTrig::euler_rates`]).
pub fn euler_rates_from_body_rates(euler: [f64; 3], omega_body: [f64; 3]) -> [f64; 3] {
    EulerTrig::new(euler).euler_rates(omega_body)
}

/// Exact torque for a commanded Euler acceleration (see [`EulerTrig::torque`]), N m.
pub fn torque_from_euler_acceleration(
    j_body: [f64; 3],
    euler: [f64; 3],
    omega_body: [f64; 3],
    u_euler_acc: [f64; 3],
) -> [f64; 3] {
    EulerTrig::new(euler).torque(j_body, omega_body, u_euler_acc)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
        let mut c = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        c
    }

    #[test]
    fn w_matches_rotation_derivative() {
        // omega_body^ = R^T Rdot: check W against a central finite difference of R.
        let euler = [0.3, -0.4, 1.1];
        let rate = [0.7, -0.2, 0.5];
        let d = 1e-6;
        let plus = world_from_body([euler[0] + rate[0] * d, euler[1] + rate[1] * d, euler[2] + rate[2] * d]);
        let minus = world_from_body([euler[0] - rate[0] * d, euler[1] - rate[1] * d, euler[2] - rate[2] * d]);
        let r = world_from_body(euler);
        let mut rdot = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                rdot[i][j] = (plus[i][j] - minus[i][j]) / (2.0 * d);
            }
        }
        let rt = [[r[0][0], r[1][0], r[2][0]], [r[0][1], r[1][1], r[2][1]], [r[0][2], r[1][2], r[2][2]]];
        let skew = mat_mul(&rt, &rdot);
        let omega_fd = [skew[2][1], skew[0][2], skew[1][0]];
        let omega = mat_vec(&euler_rate_matrix(euler), rate);
        for i in 0..3 {
            assert!((omega[i] - omega_fd[i]).abs() < 1e-8, "{omega:?} vs {omega_fd:?}");
        }
        // and W^{-1} inverts it
        let back = euler_rates_from_body_rates(euler, omega);
        for i in 0..3 {
            assert!((back[i] - rate[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn wdot_matches_finite_difference() {
        let euler = [0.3, -0.4, 1.1];
        let rate = [0.7, -0.2, 0.5];
        let d = 1e-6;
        let plus = euler_rate_matrix([euler[0] + rate[0] * d, euler[1] + rate[1] * d, euler[2]]);
        let minus = euler_rate_matrix([euler[0] - rate[0] * d, euler[1] - rate[1] * d, euler[2]]);
        let wdot = euler_rate_matrix_dot(euler, rate);
        for i in 0..3 {
            for j in 0..3 {
                let fd = (plus[i][j] - minus[i][j]) / (2.0 * d);
                assert!((wdot[i][j] - fd).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn torque_closed_form_at_level_attitude() {
        // phi = theta = 0: W = I, Wdot Phidot = (-thetad psid, phid psid, -phid thetad).
        let j = [0.05, 0.05, 0.05];
        let rate = [0.4, -0.3, 0.8];
        let u = [1.0, -2.0, 0.5];
        let omega = mat_vec(&euler_rate_matrix([0.0, 0.0, 0.7]), rate);
        let tau = torque_from_euler_acceleration(j, [0.0, 0.0, 0.7], omega, u);
        let expected =
            [0.05 * (u[0] - rate[1] * rate[2]), 0.05 * (u[1] + rate[0] * rate[2]), 0.05 * (u[2] - rate[0] * rate[1])];
        for i in 0..3 {
            assert!((tau[i] - expected[i]).abs() < 1e-15, "{tau:?} vs {expected:?}");
        }
    }

    /// Integrating the rigid body `J omegadot = tau - omega x J omega` and
    /// `Phidot = W^{-1} omega` under the exact torque must give `Phiddot = u` exactly, i.e.
    /// `Phi(t) = Phi0 + Phidot0 t + u t^2 / 2` (non-isotropic J, large angles).
    #[test]
    fn exact_torque_yields_commanded_euler_acceleration() {
        let j = [0.05, 0.07, 0.09];
        let u = [0.8, -0.5, 0.3];
        let phi0 = [0.2, -0.3, 0.5];
        let rate0 = [0.3, 0.4, -0.6];
        let mut state = [phi0[0], phi0[1], phi0[2], 0.0, 0.0, 0.0];
        let om0 = mat_vec(&euler_rate_matrix(phi0), rate0);
        state[3..].copy_from_slice(&om0);
        let f = |s: &[f64; 6]| -> [f64; 6] {
            let e = [s[0], s[1], s[2]];
            let om = [s[3], s[4], s[5]];
            let tau = torque_from_euler_acceleration(j, e, om, u);
            let jw = [j[0] * om[0], j[1] * om[1], j[2] * om[2]];
            let g = cross(om, jw);
            let ed = euler_rates_from_body_rates(e, om);
            [ed[0], ed[1], ed[2], (tau[0] - g[0]) / j[0], (tau[1] - g[1]) / j[1], (tau[2] - g[2]) / j[2]]
        };
        let h = 1e-3;
        let n = 1000;
        for _ in 0..n {
            let k1 = f(&state);
            let s2: [f64; 6] = std::array::from_fn(|i| state[i] + 0.5 * h * k1[i]);
            let k2 = f(&s2);
            let s3: [f64; 6] = std::array::from_fn(|i| state[i] + 0.5 * h * k2[i]);
            let k3 = f(&s3);
            let s4: [f64; 6] = std::array::from_fn(|i| state[i] + h * k3[i]);
            let k4 = f(&s4);
            for i in 0..6 {
                state[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        let t = h * n as f64;
        for i in 0..3 {
            let expected = phi0[i] + rate0[i] * t + 0.5 * u[i] * t * t;
            assert!((state[i] - expected).abs() < 1e-9, "axis {i}: {} vs {expected}", state[i]);
        }
    }
}
