//! Reference trajectories: the paper's scenario (section 4.1: take off, then hover at 1 m
//! altitude, i.e. z = -1 m NED) or a reference supplied from outside (FMU inputs).
//!
//! The take-off is a smooth point-to-point move from the position measured at the first call
//! (so the tracking error starts at exactly zero and the fractional terms do not spike, see
//! docs/scenario.md) to `target_position_world`, along the 7th-order "minimum snap" profile
//! `s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7`, `tau = (t - start_time)/duration`,
//! whose velocity, acceleration and jerk vanish at both ends (C3 trajectory). Yaw moves the same
//! way from the measured initial yaw to `target_yaw` (along the shortest arc).

use crate::{Measurement, ParameterError, Reference, check_positive, wrap_angle};

/// Parameters of the take-off profile.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TakeoffParams {
    /// Hover position in the world frame (NED), m (default `(0, 0, -1)`: 1 m altitude).
    pub target_position_world: [f64; 3],
    /// Hover yaw, rad (default 0).
    pub target_yaw: f64,
    /// Time at which the take-off starts, s (default 0).
    pub start_time: f64,
    /// Duration of the take-off, s (default 5).
    pub duration: f64,
}

impl Default for TakeoffParams {
    fn default() -> Self {
        Self { target_position_world: [0.0, 0.0, -1.0], target_yaw: 0.0, start_time: 0.0, duration: 5.0 }
    }
}

/// `s(tau)`, `s'(tau)`, `s''(tau)` of the minimum-snap profile, clamped outside `[0, 1]`.
pub fn min_snap_profile(tau: f64) -> [f64; 3] {
    if tau <= 0.0 {
        return [0.0, 0.0, 0.0];
    }
    if tau >= 1.0 {
        return [1.0, 0.0, 0.0];
    }
    let t2 = tau * tau;
    let t3 = t2 * tau;
    let t4 = t3 * tau;
    let s = t4 * (35.0 - 84.0 * tau + 70.0 * t2 - 20.0 * t3);
    let ds = t3 * (140.0 - 420.0 * tau + 420.0 * t2 - 140.0 * t3);
    let dds = t2 * (420.0 - 1680.0 * tau + 2100.0 * t2 - 840.0 * t3);
    [s, ds, dds]
}

/// The paper's take-off-and-hover reference. State: the latched start pose.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TakeoffReference {
    params: TakeoffParams,
    /// Position and yaw measured at the first call (NED m, rad); `None` before it.
    start: Option<([f64; 3], f64)>,
}

impl TakeoffReference {
    pub fn new(params: TakeoffParams) -> Result<Self, ParameterError> {
        check_positive("takeoff.duration", params.duration)?;
        if !params.start_time.is_finite() {
            return Err(ParameterError::TakeoffStartTime(params.start_time));
        }
        if params.target_position_world.iter().any(|v| !v.is_finite()) || !params.target_yaw.is_finite() {
            return Err(ParameterError::TakeoffTarget {
                position: params.target_position_world,
                yaw: params.target_yaw,
            });
        }
        Ok(Self { params, start: None })
    }

    pub fn params(&self) -> &TakeoffParams {
        &self.params
    }

    /// Reference at time `t` (s). The first call latches the start pose from `measurement`.
    pub fn sample(&mut self, t: f64, measurement: &Measurement) -> Reference {
        let (p0, yaw0) = *self.start.get_or_insert((measurement.position_world, measurement.euler[2]));
        let d = self.params.duration;
        let [s, ds, dds] = min_snap_profile((t - self.params.start_time) / d);
        let (v, a) = (ds / d, dds / (d * d));
        let target = self.params.target_position_world;
        let delta: [f64; 3] = std::array::from_fn(|i| target[i] - p0[i]);
        let dyaw = wrap_angle(self.params.target_yaw - yaw0);
        Reference {
            position: std::array::from_fn(|i| p0[i] + s * delta[i]),
            velocity: std::array::from_fn(|i| v * delta[i]),
            acceleration: std::array::from_fn(|i| a * delta[i]),
            yaw: wrap_angle(yaw0 + s * dyaw),
            yaw_rate: v * dyaw,
            yaw_acc: a * dyaw,
        }
    }

    /// Forgets the latched start pose.
    pub fn reset(&mut self) {
        self.start = None;
    }
}

/// Where the reference comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ReferenceMode {
    /// The built-in take-off-and-hover scenario ([`TakeoffReference`]).
    Takeoff,
    /// The reference given as input (e.g. FMU inputs), used as is.
    External,
}

/// A reference source: the built-in scenario or the external input.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReferenceSource {
    pub mode: ReferenceMode,
    pub takeoff: TakeoffReference,
}

impl ReferenceSource {
    pub fn new(mode: ReferenceMode, takeoff: TakeoffParams) -> Result<Self, ParameterError> {
        Ok(Self { mode, takeoff: TakeoffReference::new(takeoff)? })
    }

    /// The reference at time `t` (s): from the scenario, or `external` unchanged.
    pub fn reference(&mut self, t: f64, measurement: &Measurement, external: &Reference) -> Reference {
        match self.mode {
            ReferenceMode::Takeoff => self.takeoff.sample(t, measurement),
            ReferenceMode::External => *external,
        }
    }

    pub fn reset(&mut self) {
        self.takeoff.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_derivatives_and_end_conditions() {
        let d = 1e-6;
        for &tau in &[0.1, 0.33, 0.5, 0.77, 0.95] {
            let [s, ds, dds] = min_snap_profile(tau);
            let [sp, dsp, _] = min_snap_profile(tau + d);
            let [sm, dsm, _] = min_snap_profile(tau - d);
            assert!(((sp - sm) / (2.0 * d) - ds).abs() < 1e-7);
            assert!(((dsp - dsm) / (2.0 * d) - dds).abs() < 1e-6);
            assert!((0.0..=1.0).contains(&s));
        }
        assert_eq!(min_snap_profile(0.0), [0.0; 3]);
        let [s1, v1, a1] = min_snap_profile(1.0 - 1e-9);
        assert!((s1 - 1.0).abs() < 1e-12 && v1.abs() < 1e-12 && a1.abs() < 1e-6);
    }

    #[test]
    fn takeoff_latches_start_and_reaches_hover() {
        let mut r = TakeoffReference::new(TakeoffParams::default()).unwrap();
        let m = Measurement { position_world: [0.1, -0.2, 0.0], euler: [0.0, 0.0, 0.2], ..Default::default() };
        let r0 = r.sample(0.0, &m);
        assert_eq!(r0.position, [0.1, -0.2, 0.0]);
        assert_eq!(r0.velocity, [0.0; 3]);
        assert_eq!(r0.yaw, 0.2);
        // a later measurement does not move the start
        let far = Measurement { position_world: [5.0, 5.0, 5.0], ..Default::default() };
        let mid = r.sample(2.5, &far);
        assert!((mid.position[2] + 0.5).abs() < 1e-12);
        assert!(mid.velocity[2] < 0.0); // climbing = negative z rate in NED
        let end = r.sample(7.0, &far);
        assert_eq!(end.position, [0.0, 0.0, -1.0]);
        assert_eq!(end.velocity, [0.0; 3]);
        assert_eq!(end.yaw, 0.0);
        r.reset();
        assert_eq!(r.sample(7.0, &far).position, [0.0, 0.0, -1.0]);
        assert_eq!(r.sample(0.0, &far).position, [5.0, 5.0, 5.0]);
    }

    #[test]
    fn external_mode_passes_input_through() {
        let mut src = ReferenceSource::new(ReferenceMode::External, TakeoffParams::default()).unwrap();
        let ext = Reference { position: [1.0, 2.0, 3.0], yaw: 0.4, ..Default::default() };
        assert_eq!(src.reference(1.0, &Measurement::default(), &ext), ext);
    }
}
