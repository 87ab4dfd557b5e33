//! The measurement model: sensor groups, their noise settings and the sample-and-hold state
//! (the crate documentation gives the equation). The FMU adapter ([`crate::fmu`]) maps it to
//! variables.

use serde::{Deserialize, Serialize};

use fmi_core::ModelError;

use crate::error::SensorsError;
use crate::noise::NormalStream;

/// The sensor groups, in the order of the variable table and of the noise streams.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// `x y z` [m], world NED (motion capture).
    Position = 0,
    /// `phi theta psi` [rad], ZYX Euler (motion capture).
    Attitude = 1,
    /// `vx vy vz` [m/s], world NED (motion capture, differentiated and filtered).
    Velocity = 2,
    /// `p q r` [rad/s], body FRD (IMU gyroscope).
    BodyRate = 3,
}

pub const GROUPS: usize = 4;

/// The most samples of one group in one doStep: a longer step is an error, not an
/// hour-long call.
const MAX_SAMPLES_PER_STEP: f64 = 1e6;

/// The noise of one group.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct GroupSettings {
    /// Standard deviation of the white noise (0: none) [group unit].
    pub sigma: f64,
    /// Constant bias added to each axis [group unit].
    pub bias: f64,
    /// Sensor sample period (0: sample at every communication point) [s].
    pub sample_period: f64,
}

/// Noise levels typical of a motion-capture system (position, attitude, velocity at 200 Hz)
/// and a MEMS IMU gyroscope (body rates at 1 kHz); the README states the sources.
pub fn motion_capture_imu() -> [GroupSettings; GROUPS] {
    let mocap = |sigma| GroupSettings { sigma, bias: 0.0, sample_period: 5e-3 };
    [
        mocap(5e-4), // position: Vicon static error 0.15 mm, dynamic < 2 mm (Merriaux et al. 2017)
        mocap(1e-3), // attitude: 0.25 mm of marker noise across a 0.25 m marker baseline
        mocap(1e-2), // velocity: filtered derivative of the position (assumption)
        // body rates: 0.014 deg/s/sqrt(Hz) (Bosch BMI088) over a 116 Hz bandwidth = 0.15 deg/s
        GroupSettings { sigma: 2.6e-3, bias: 0.0, sample_period: 1e-3 },
    ]
}

/// The sampling and noise state of one group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct GroupState {
    pub(crate) stream: NormalStream,
    /// Standard normal numbers of the latest sample, one per axis.
    pub(crate) noise: [f64; 3],
    /// The true values of the latest sample (used when it is not `live`).
    pub(crate) held: [f64; 3],
    /// The latest sample is at the current communication point: the output follows the
    /// input (direct feedthrough) until the next doStep freezes it into `held`.
    pub(crate) live: bool,
    /// Index of the next sample instant `start + k * sample_period`.
    pub(crate) next_sample: u64,
}

impl GroupState {
    pub(crate) fn draw(&mut self) -> Result<(), ModelError> {
        self.noise = self.stream.normals().map_err(SensorsError::from)?;
        Ok(())
    }
}

/// The Sensors FMU: parameters, inputs (true values) and the noise state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Sensors {
    /// Seed of the noise streams (stream g for group g).
    pub seed: i32,
    pub settings: [GroupSettings; GROUPS],
    /// Inputs: the plant's true outputs, per group and axis.
    pub truth: [[f64; 3]; GROUPS],
    /// The experiment's start time (the first sample instant) [s].
    pub(crate) start_time: f64,
    /// Built in fmi2ExitInitializationMode (until then the outputs are the inputs plus bias).
    pub(crate) groups: Option<[GroupState; GROUPS]>,
}

impl Default for Sensors {
    fn default() -> Self {
        Self {
            seed: 1,
            settings: [GroupSettings::default(); GROUPS],
            truth: [[0.0; 3]; GROUPS],
            start_time: 0.0,
            groups: None,
        }
    }
}

impl Sensors {
    /// The measurement of `group`, axis `axis` (the output's getter).
    pub fn measured(&self, group: Group, axis: usize) -> f64 {
        let g = group as usize;
        let settings = &self.settings[g];
        let (value, noise) = match &self.groups {
            Some(groups) if !groups[g].live => (groups[g].held[axis], groups[g].noise[axis]),
            Some(groups) => (self.truth[g][axis], groups[g].noise[axis]),
            None => (self.truth[g][axis], 0.0),
        };
        let offset = settings.bias + settings.sigma * noise;
        // Without noise and bias the measurement is the input, bit for bit (also -0.0).
        if offset == 0.0 { value } else { value + offset }
    }

    /// Takes every sample of group `g` in `(t, t + h]`: inside the step on the inputs held
    /// at `t`; at `t + h` live.
    pub(crate) fn advance_group(&mut self, g: usize, t: f64, h: f64) -> Result<(), ModelError> {
        let period = self.settings[g].sample_period;
        let (start, truth) = (self.start_time, self.truth[g]);
        let state = self.groups.as_mut().map(|groups| &mut groups[g]).ok_or_else(not_initialized)?;
        if state.live {
            state.held = truth;
            state.live = false;
        }
        if period == 0.0 {
            state.draw()?;
            state.live = true;
            return Ok(());
        }
        let end = t + h;
        // Sample instants within a round-off of the step's end belong to this step (live).
        let tolerance = 1e-9 * period;
        let last = ((end - start + tolerance) / period).floor();
        let due = last - state.next_sample as f64 + 1.0;
        if !due.is_finite() || due > MAX_SAMPLES_PER_STEP {
            return Err(SensorsError::TooManySamples { h, t, due, period, max_samples: MAX_SAMPLES_PER_STEP }.into());
        }
        while state.next_sample as f64 <= last {
            let t_k = start + state.next_sample as f64 * period;
            state.draw()?;
            state.held = truth;
            state.live = (t_k - end).abs() <= tolerance;
            state.next_sample += 1;
        }
        Ok(())
    }
}

pub(crate) fn not_initialized() -> ModelError {
    SensorsError::NotInitialized.into()
}
