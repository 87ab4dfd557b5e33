//! Test harness: a minimal rigid-body quadrotor with an arm-like disturbance, the scenario
//! runner and the error metrics (docs/scenario.md).
#![allow(dead_code)]

pub mod plant;

use controllers::attitude::{cross, euler_rates_from_body_rates, world_from_body};
use controllers::reference::{TakeoffParams, TakeoffReference};
use controllers::{Command, ControlLaw, Disturbance, GRAVITY, M_UAM_NOMINAL, Measurement, Reference};

/// Something the scenario runner can fly.
pub trait TestPlant {
    fn measurement(&self) -> Measurement;
    fn disturbance(&self) -> Disturbance;
    /// Advance from `t` by `h` with the command held.
    fn step(&mut self, t: f64, h: f64, cmd: &Command);
}

/// Minimal quadrotor: rigid body (Euler ZYX, RK4), mass 3.353 kg, inertia slightly different
/// from the controller's 0.05 I (honest mismatch), plus an arm-like coupling: a COM offset
/// `r_oc = (x_c(t), 0, 0.049)` m whose gravity moment `m r_oc x R^T g e3` (about -0.93 N m peak
/// in pitch) varies slowly from t = 10 s, and the reaction force of the moving COM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MiniQuad {
    pub p: [f64; 3],
    pub v: [f64; 3],
    pub euler: [f64; 3],
    pub omega: [f64; 3],
    pub t: f64,
    /// Plant inertia, kg m^2.
    pub j: [f64; 3],
    /// Amplitude of the COM x offset, m.
    pub com_amplitude: f64,
}

impl Default for MiniQuad {
    fn default() -> Self {
        Self {
            p: [0.0; 3],
            v: [0.0; 3],
            euler: [0.0; 3],
            omega: [0.0; 3],
            t: 0.0,
            j: [0.055, 0.057, 0.06],
            com_amplitude: 0.93 / (M_UAM_NOMINAL * GRAVITY),
        }
    }
}

impl MiniQuad {
    /// COM offset (body) and its second time derivative, m and m/s^2.
    fn com(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let w = std::f64::consts::PI / 10.0;
        if t < 10.0 {
            return ([0.0, 0.0, 0.049], [0.0; 3]);
        }
        let s = libm::sin(w * (t - 10.0));
        ([self.com_amplitude * s, 0.0, 0.049], [-self.com_amplitude * w * w * s, 0.0, 0.0])
    }

    fn coupling(&self, t: f64, euler: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        let r = world_from_body(euler);
        let (r_oc, r_oc_dd) = self.com(t);
        // gravity in body axes: R^T g e3
        let g_body = [GRAVITY * r[2][0], GRAVITY * r[2][1], GRAVITY * r[2][2]];
        let tau = cross(r_oc, g_body).map(|c| M_UAM_NOMINAL * c);
        let f_body = r_oc_dd.map(|c| -M_UAM_NOMINAL * c);
        let f_world: [f64; 3] = std::array::from_fn(|i| (0..3).map(|k| r[i][k] * f_body[k]).sum());
        (f_world, tau)
    }

    fn deriv(&self, t: f64, s: &[f64; 12], cmd: &Command) -> [f64; 12] {
        let euler = [s[6], s[7], s[8]];
        let om = [s[9], s[10], s[11]];
        let r = world_from_body(euler);
        let (f_cd, tau_cd) = self.coupling(t, euler);
        let mut d = [0.0; 12];
        for i in 0..3 {
            d[i] = s[3 + i];
            d[3 + i] = (-cmd.thrust * r[i][2] + f_cd[i]) / M_UAM_NOMINAL + if i == 2 { GRAVITY } else { 0.0 };
        }
        let ed = euler_rates_from_body_rates(euler, om);
        let jw = [self.j[0] * om[0], self.j[1] * om[1], self.j[2] * om[2]];
        let gyro = cross(om, jw);
        for i in 0..3 {
            d[6 + i] = ed[i];
            d[9 + i] = (cmd.torque_body[i] - gyro[i] + tau_cd[i]) / self.j[i];
        }
        d
    }
}

impl TestPlant for MiniQuad {
    fn measurement(&self) -> Measurement {
        Measurement { position_world: self.p, velocity_world: self.v, euler: self.euler, omega_body: self.omega }
    }
    fn disturbance(&self) -> Disturbance {
        let (f, tau) = self.coupling(self.t, self.euler);
        Disturbance { f_cd_world: f, tau_cd_body: tau }
    }
    fn step(&mut self, t: f64, h: f64, cmd: &Command) {
        let mut s = [0.0; 12];
        s[..3].copy_from_slice(&self.p);
        s[3..6].copy_from_slice(&self.v);
        s[6..9].copy_from_slice(&self.euler);
        s[9..].copy_from_slice(&self.omega);
        let k1 = self.deriv(t, &s, cmd);
        let s2: [f64; 12] = std::array::from_fn(|i| s[i] + 0.5 * h * k1[i]);
        let k2 = self.deriv(t + 0.5 * h, &s2, cmd);
        let s3: [f64; 12] = std::array::from_fn(|i| s[i] + 0.5 * h * k2[i]);
        let k3 = self.deriv(t + 0.5 * h, &s3, cmd);
        let s4: [f64; 12] = std::array::from_fn(|i| s[i] + h * k3[i]);
        let k4 = self.deriv(t + h, &s4, cmd);
        for i in 0..12 {
            s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        self.p.copy_from_slice(&s[..3]);
        self.v.copy_from_slice(&s[3..6]);
        self.euler.copy_from_slice(&s[6..9]);
        self.omega.copy_from_slice(&s[9..]);
        self.t = t + h;
    }
}

/// Errors per axis and sample: `(x, y, z)` position error w.r.t. the reference (m) and
/// `(phi, theta, psi)` w.r.t. the hover attitude 0 (rad).
#[derive(Debug, Clone, Default)]
pub struct Trace {
    pub h: f64,
    pub t: Vec<f64>,
    pub err: Vec<[f64; 6]>,
    pub commands: Vec<Command>,
    pub final_measurement: Measurement,
}

/// Flies `law` on `plant` with the paper's take-off reference for `t_end` seconds at sample
/// period `h`. Stops early (and returns what it has) if the state leaves a sane envelope.
pub fn fly(law: &mut dyn ControlLaw, plant: &mut dyn TestPlant, h: f64, t_end: f64) -> Trace {
    let mut takeoff = TakeoffReference::new(TakeoffParams::default()).unwrap();
    let n = (t_end / h).round() as usize;
    let mut trace = Trace { h, ..Default::default() };
    for k in 0..n {
        let t = k as f64 * h;
        let m = plant.measurement();
        let r: Reference = takeoff.sample(t, &m);
        let e = [
            m.position_world[0] - r.position[0],
            m.position_world[1] - r.position[1],
            m.position_world[2] - r.position[2],
            m.euler[0],
            m.euler[1],
            controllers::wrap_angle(m.euler[2] - r.yaw),
        ];
        let cmd = law.update(t, &m, &r, &plant.disturbance());
        trace.t.push(t);
        trace.err.push(e);
        trace.commands.push(cmd);
        if e.iter().any(|v| !v.is_finite() || v.abs() > 20.0) {
            break;
        }
        plant.step(t, h, &cmd);
    }
    trace.final_measurement = plant.measurement();
    trace
}

/// Per-axis statistics of a trace over `[t0, end]`.
#[derive(Debug, Clone, Copy)]
pub struct Stats {
    /// Signed value of the largest |error|.
    pub signed_max: [f64; 6],
    /// Root mean square.
    pub rms: [f64; 6],
    /// `sqrt(int e^2 dt)`.
    pub root_integral: [f64; 6],
}

pub fn stats(trace: &Trace, t0: f64) -> Stats {
    let mut signed_max = [0.0_f64; 6];
    let mut sum = [0.0_f64; 6];
    let mut count = 0usize;
    for (t, e) in trace.t.iter().zip(&trace.err) {
        if *t < t0 - 1e-12 {
            continue;
        }
        count += 1;
        for i in 0..6 {
            if e[i].abs() > signed_max[i].abs() {
                signed_max[i] = e[i];
            }
            sum[i] += e[i] * e[i];
        }
    }
    let n = count.max(1) as f64;
    Stats { signed_max, rms: sum.map(|s| (s / n).sqrt()), root_integral: sum.map(|s| (s * trace.h).sqrt()) }
}

pub const AXES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];

/// One line per statistic, in mm for positions and mrad for angles.
pub fn format_stats(name: &str, full: &Stats, late: &Stats) -> String {
    let mut s = String::new();
    for (label, v) in
        [("max[0,T]", full.signed_max), ("rms[0,T]", full.rms), ("max[10,T]", late.signed_max), ("rms[10,T]", late.rms)]
    {
        s.push_str(&format!("{name:<8} {label:<10}"));
        for x in v.iter() {
            s.push_str(&format!(" {:>10.4}", x * 1e3));
        }
        s.push('\n');
    }
    s
}
