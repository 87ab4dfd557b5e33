//! PX4-style cascade PID (docs/models.md, "The controllers", paper section 4.1 gains):
//!
//! ```text
//! position P:   v_sp     = v^r + kp_pos (p^r - p)                              (world NED)
//! velocity PID: u        = a^r + kp_vel (v_sp - v) + ki_vel int(v_sp - v) - kd_vel D_f[v]
//! allocation:   F, phi_d, theta_d from u (psi_d = psi^r)
//! attitude P:   omega_sp = W(Phi) (kp_att wrap(Phi_d - Phi) + (0, 0, psidot^r))   (body)
//! rate PID:     tau      = kp_rate (omega_sp - omega) + ki_rate int(omega_sp - omega)
//!                          - kd_rate D_f[omega]                                    (N m)
//! ```
//!
//! As in PX4 the D terms act on the measurement (no derivative kick from set-point changes),
//! each through a first-order low-pass `D_f = s / (T s + 1)` ([`FilteredDerivative`], time
//! constant `d_filter_time_constant`): a raw finite difference made the loop diverge. The
//! integrators (rectangle rule, `I_k = I_{k-1} + h e_k`) are clamped so that
//! `|ki * I| <= integral_limit` (anti-windup). Torques come out in N m directly.

use crate::allocation::{AllocationParams, allocate};
use crate::attitude::{euler_rate_matrix, mat_vec};
use crate::{
    Command, Diagnostics, Disturbance, Measurement, ParameterError, Reference, check_nonnegative, check_positive,
    wrap_angle,
};

/// Parameters of [`Pid`]. Defaults: the paper's gains (docs/models.md, "The controllers").
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PidParams {
    /// Position P gains x/y/z, 1/s (paper 4.5, 4.5, 4).
    pub kp_position: [f64; 3],
    /// Velocity P gains, 1/s (paper 2, 2, 4.5).
    pub kp_velocity: [f64; 3],
    /// Velocity I gains, 1/s^2 (paper 0.03).
    pub ki_velocity: [f64; 3],
    /// Velocity D gains, dimensionless (paper 1).
    pub kd_velocity: [f64; 3],
    /// Anti-windup bound on the velocity I term, m/s^2.
    pub velocity_integral_limit: [f64; 3],
    /// Attitude P gains phi/theta/psi, 1/s (paper 4.5, 4.5, 4).
    pub kp_attitude: [f64; 3],
    /// Rate P gains p/q/r, N m s/rad (paper 1, 1, 2).
    pub kp_rate: [f64; 3],
    /// Rate I gains, N m/rad (paper 0.3).
    pub ki_rate: [f64; 3],
    /// Rate D gains, N m s^2/rad (paper 0.03).
    pub kd_rate: [f64; 3],
    /// Anti-windup bound on the rate I term, N m.
    pub rate_integral_limit: [f64; 3],
    /// Time constant T of the first-order low-pass on every D term, s (default 0.02).
    pub d_filter_time_constant: f64,
    /// Mass, gravity, tilt and thrust limits.
    pub allocation: AllocationParams,
}

impl Default for PidParams {
    fn default() -> Self {
        Self {
            kp_position: [4.5, 4.5, 4.0],
            kp_velocity: [2.0, 2.0, 4.5],
            ki_velocity: [0.03; 3],
            kd_velocity: [1.0; 3],
            velocity_integral_limit: [3.0; 3],
            kp_attitude: [4.5, 4.5, 4.0],
            kp_rate: [1.0, 1.0, 2.0],
            ki_rate: [0.3; 3],
            kd_rate: [0.03; 3],
            rate_integral_limit: [2.0; 3],
            d_filter_time_constant: 0.02,
            allocation: AllocationParams::default(),
        }
    }
}

impl PidParams {
    /// Checks every field; the error names the field and its value.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let groups: [(&str, &[f64; 3]); 10] = [
            ("kp_position", &self.kp_position),
            ("kp_velocity", &self.kp_velocity),
            ("ki_velocity", &self.ki_velocity),
            ("kd_velocity", &self.kd_velocity),
            ("velocity_integral_limit", &self.velocity_integral_limit),
            ("kp_attitude", &self.kp_attitude),
            ("kp_rate", &self.kp_rate),
            ("ki_rate", &self.ki_rate),
            ("kd_rate", &self.kd_rate),
            ("rate_integral_limit", &self.rate_integral_limit),
        ];
        for (name, v) in groups {
            for (i, x) in v.iter().enumerate() {
                check_nonnegative(&format!("{name}[{i}]"), *x)?;
            }
        }
        check_nonnegative("d_filter_time_constant", self.d_filter_time_constant)?;
        self.allocation.validate()
    }
}

/// First-order filtered derivative `s / (T s + 1)`, discretised with backward Euler:
/// `d_k = (T d_{k-1} + (x_k - x_{k-1})) / (T + h)`. T = 0 gives the raw backward difference.
/// The first sample initialises `x_{-1} = x_0` (no kick).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FilteredDerivative {
    /// Time constant T, s.
    tau: f64,
    /// Sample period h, s.
    h: f64,
    /// Previous input `x_{k-1}`.
    previous: f64,
    /// Filtered derivative `d_{k-1}`, unit/s.
    value: f64,
    initialized: bool,
}

impl FilteredDerivative {
    pub fn new(tau: f64, h: f64) -> Result<Self, ParameterError> {
        check_nonnegative("d_filter_time_constant", tau)?;
        check_positive("sample period h", h)?;
        Ok(Self { tau, h, previous: 0.0, value: 0.0, initialized: false })
    }

    /// Pushes `x_k`, returns `d_k`.
    pub fn step(&mut self, x: f64) -> f64 {
        if !self.initialized {
            self.previous = x;
            self.initialized = true;
        }
        self.value = (self.tau * self.value + (x - self.previous)) / (self.tau + self.h);
        self.previous = x;
        self.value
    }

    pub fn reset(&mut self) {
        self.previous = 0.0;
        self.value = 0.0;
        self.initialized = false;
    }
}

/// Clamped integrator state `I` with `|ki I| <= limit`.
#[inline]
fn integrate_clamped(state: &mut f64, error: f64, h: f64, ki: f64, limit: f64) -> f64 {
    *state += h * error;
    if ki > 0.0 {
        let bound = limit / ki;
        *state = state.clamp(-bound, bound);
    }
    ki * *state
}

/// The PX4-style cascade PID. All dynamic state is in fields.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Pid {
    params: PidParams,
    /// Sample period h, s.
    h: f64,
    /// Velocity-error integrators x/y/z, m.
    velocity_integral: [f64; 3],
    /// Rate-error integrators p/q/r, rad.
    rate_integral: [f64; 3],
    /// Filtered derivatives of the measured velocity (world), m/s^2.
    velocity_derivative: [FilteredDerivative; 3],
    /// Filtered derivatives of the measured body rates, rad/s^2.
    rate_derivative: [FilteredDerivative; 3],
}

impl Pid {
    pub fn new(params: PidParams, h: f64) -> Result<Self, ParameterError> {
        params.validate()?;
        check_positive("sample period h", h)?;
        let fd = || FilteredDerivative::new(params.d_filter_time_constant, h);
        Ok(Self {
            params,
            h,
            velocity_integral: [0.0; 3],
            rate_integral: [0.0; 3],
            velocity_derivative: [fd()?, fd()?, fd()?],
            rate_derivative: [fd()?, fd()?, fd()?],
        })
    }

    pub fn params(&self) -> &PidParams {
        &self.params
    }

    /// Sample period h, s.
    pub fn sample_period(&self) -> f64 {
        self.h
    }

    pub fn reset(&mut self) {
        self.velocity_integral = [0.0; 3];
        self.rate_integral = [0.0; 3];
        for d in self.velocity_derivative.iter_mut().chain(self.rate_derivative.iter_mut()) {
            d.reset();
        }
    }

    pub fn update(&mut self, _t: f64, m: &Measurement, r: &Reference, _d: &Disturbance) -> Command {
        let p = &self.params;
        let h = self.h;
        // position P -> velocity PID (world NED)
        let mut u = [0.0; 3];
        for (i, u_i) in u.iter_mut().enumerate() {
            let v_sp = r.velocity[i] + p.kp_position[i] * (r.position[i] - m.position_world[i]);
            let ev = v_sp - m.velocity_world[i];
            let i_term = integrate_clamped(
                &mut self.velocity_integral[i],
                ev,
                h,
                p.ki_velocity[i],
                p.velocity_integral_limit[i],
            );
            let d_term = -p.kd_velocity[i] * self.velocity_derivative[i].step(m.velocity_world[i]);
            *u_i = r.acceleration[i] + p.kp_velocity[i] * ev + i_term + d_term;
        }
        let alloc = allocate(&p.allocation, u, r.yaw);
        let euler_d = [alloc.phi_d, alloc.theta_d, r.yaw];
        // attitude P -> body-rate set-point
        let euler_rate_sp: [f64; 3] = std::array::from_fn(|i| {
            p.kp_attitude[i] * wrap_angle(euler_d[i] - m.euler[i]) + if i == 2 { r.yaw_rate } else { 0.0 }
        });
        let omega_sp = mat_vec(&euler_rate_matrix(m.euler), euler_rate_sp);
        // rate PID -> torque (N m)
        let mut torque_body = [0.0; 3];
        for i in 0..3 {
            let ew = omega_sp[i] - m.omega_body[i];
            let i_term = integrate_clamped(&mut self.rate_integral[i], ew, h, p.ki_rate[i], p.rate_integral_limit[i]);
            let d_term = -p.kd_rate[i] * self.rate_derivative[i].step(m.omega_body[i]);
            torque_body[i] = p.kp_rate[i] * ew + i_term + d_term;
        }
        Command {
            thrust: alloc.thrust,
            torque_body,
            diagnostics: Diagnostics {
                euler_desired: euler_d,
                euler_reference: euler_d,
                u_position_world: u,
                s_position: [0.0; 3],
                s_attitude: [0.0; 3],
                tilt_limited: alloc.tilt_limited,
                thrust_limited: alloc.thrust_limited,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d_filter_step_response() {
        // Unit step at k = 1: exact discrete response d_k = (1/(T+h)) (T/(T+h))^{k-1}, which
        // samples the continuous (1/T) e^{-t/T} to O(h/T).
        let (tau, h) = (0.02, 1e-3);
        let mut d = FilteredDerivative::new(tau, h).unwrap();
        assert_eq!(d.step(0.0), 0.0);
        let mut area = 0.0;
        for k in 1..=200 {
            let y = d.step(1.0);
            let exact = (1.0 / (tau + h)) * libm::pow(tau / (tau + h), f64::from(k - 1));
            assert!((y - exact).abs() < 1e-12 * exact.max(1.0));
            let t = (k - 1) as f64 * h;
            let continuous = libm::exp(-t / tau) / tau;
            assert!((y - continuous).abs() < 0.06 * (1.0 / tau), "k={k}: {y} vs {continuous}");
            area += y * h;
        }
        // the filtered derivative of a unit step integrates to 1 (up to the e^{-10} tail)
        assert!((area - 1.0).abs() < 1e-3, "area {area}");
        // peak is 1/(T+h), not the raw 1/h
        let mut raw = FilteredDerivative::new(0.0, h).unwrap();
        raw.step(0.0);
        assert_eq!(raw.step(1.0), 1.0 / h);
    }

    #[test]
    fn integrator_clamp() {
        let mut s = 0.0;
        for _ in 0..100_000 {
            integrate_clamped(&mut s, 1.0, 1e-3, 0.3, 2.0);
        }
        assert!((0.3 * s - 2.0).abs() < 1e-12);
    }

    #[test]
    fn hover_at_reference_gives_weight() {
        let mut pid = Pid::new(PidParams::default(), 1e-3).unwrap();
        let m = Measurement { position_world: [0.0, 0.0, -1.0], ..Default::default() };
        let r = Reference { position: [0.0, 0.0, -1.0], ..Default::default() };
        let c = pid.update(0.0, &m, &r, &Disturbance::default());
        assert!((c.thrust - crate::M_UAM_NOMINAL * crate::GRAVITY).abs() < 1e-12);
        assert_eq!(c.torque_body, [0.0; 3]);
    }
}
