//! The FMU adapter (for both standards): [`Sensors`] implements [`fmi_core::Model`] (modelIdentifier
//! `Sensors`). See the crate documentation for the measurement model.

use serde::{Deserialize, Serialize};

use fmi_core::{DefaultExperiment, Logger, Model, ModelError, ModelInfo, Variable, variables};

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
struct GroupState {
    stream: NormalStream,
    /// Standard normal numbers of the latest sample, one per axis.
    noise: [f64; 3],
    /// The true values of the latest sample (used when it is not `live`).
    held: [f64; 3],
    /// The latest sample is at the current communication point: the output follows the
    /// input (direct feedthrough) until the next doStep freezes it into `held`.
    live: bool,
    /// Index of the next sample instant `start + k * sample_period`.
    next_sample: u64,
}

impl GroupState {
    fn draw(&mut self) -> Result<(), ModelError> {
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
    start_time: f64,
    /// Built in fmi2ExitInitializationMode (until then the outputs are the inputs plus bias).
    groups: Option<[GroupState; GROUPS]>,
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
    fn advance_group(&mut self, g: usize, t: f64, h: f64) -> Result<(), ModelError> {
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

fn not_initialized() -> ModelError {
    SensorsError::NotInitialized.into()
}

impl Model for Sensors {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Sensors",
            model_name: "Sensors",
            description: "Seeded Gaussian measurement noise, bias and sample-and-hold on position, attitude, \
                          velocity and body rates (motion capture + IMU), between plant and controller",
            author: "aerial-manipulator-fmu project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 40.0, step_size: 1e-3 },
        }
    }

    fn variables() -> Vec<Variable<Self>> {
        variables! { Sensors;
            // Per axis: the input `NAME_true` and the output `NAME`.
            for ($group, $axis, $name, $unit, $what) in [
                (Position, 0, "x", "m", "position of O, world north (NED)"),
                (Position, 1, "y", "m", "position of O, world east (NED)"),
                (Position, 2, "z", "m", "position of O, world down (NED)"),
                (Attitude, 0, "phi", "rad", "roll (ZYX Euler)"),
                (Attitude, 1, "theta", "rad", "pitch (ZYX Euler)"),
                (Attitude, 2, "psi", "rad", "yaw (ZYX Euler)"),
                (Velocity, 0, "vx", "m/s", "velocity of O, world north (NED)"),
                (Velocity, 1, "vy", "m/s", "velocity of O, world east (NED)"),
                (Velocity, 2, "vz", "m/s", "velocity of O, world down (NED)"),
                (BodyRate, 0, "p", "rad/s", "body roll rate (FRD)"),
                (BodyRate, 1, "q", "rad/s", "body pitch rate (FRD)"),
                (BodyRate, 2, "r", "rad/s", "body yaw rate (FRD)"),
            ] {
                input [$name, "_true"]: Float64 {
                    unit: $unit,
                    description: concat!("True ", $what, " (the plant's output ", $name, ")"),
                    value: truth[Group::$group as usize][$axis],
                },
                output [$name]: Float64 {
                    unit: $unit,
                    description: concat!("Measured ", $what, " (", $name, "_true + bias + noise, sampled and held)"),
                    depends_on: [concat!($name, "_true")],
                    get: |m| m.measured(Group::$group, $axis),
                },
            },
            parameter seed: Int32 {
                min: 0, max: i32::MAX,
                description: "Seed of the noise generator (Xoshiro256++ seeded by SplitMix64; group g uses stream g)",
                value: seed,
            },
            // Per group: `sigma_<group>`, `bias_<group>`, `sample_period_<group>`.
            for ($group, $suffix, $unit) in
                [(Position, "position", "m"), (Attitude, "attitude", "rad"), (Velocity, "velocity", "m/s"), (BodyRate, "rate", "rad/s")]
            {
                parameter ["sigma_", $suffix]: Float64 {
                    unit: $unit, min: 0.0,
                    description: concat!("Standard deviation of the white noise on the ", $suffix, " (0: none)"),
                    value: settings[Group::$group as usize].sigma,
                },
                parameter ["bias_", $suffix]: Float64 {
                    unit: $unit,
                    description: concat!("Constant bias on every axis of the ", $suffix),
                    value: settings[Group::$group as usize].bias,
                },
                parameter ["sample_period_", $suffix]: Float64 {
                    unit: "s", min: 0.0, max: 10.0,
                    description: concat!("Sample period of the ", $suffix, " sensor, held in between (0: every communication point)"),
                    value: settings[Group::$group as usize].sample_period,
                },
            },
        }
    }

    /// Starts the noise streams and takes the first sample (at the start time) of each group.
    fn exit_initialization_mode(&mut self, start_time: f64, _log: &Logger) -> Result<(), ModelError> {
        self.start_time = start_time;
        let seed = u64::try_from(self.seed).map_err(|_| SensorsError::NegativeSeed(self.seed))?;
        let mut groups: [GroupState; GROUPS] = std::array::from_fn(|g| GroupState {
            stream: NormalStream::new(seed, g as u32),
            noise: [0.0; 3],
            held: self.truth[g],
            live: true,
            next_sample: 1,
        });
        for group in &mut groups {
            group.draw()?;
        }
        self.groups = Some(groups);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &Logger) -> Result<(), ModelError> {
        for g in 0..GROUPS {
            self.advance_group(g, t, h)?;
        }
        Ok(())
    }

    /// A restored state must have usable generators and finite held values (the layer checks
    /// the parameters' ranges).
    fn validate_restored_state(&self) -> Result<(), ModelError> {
        let finite = |values: &[f64]| values.iter().all(|v| v.is_finite());
        if !finite(self.truth.as_flattened()) || !self.start_time.is_finite() {
            return Err(SensorsError::RestoredInputsNotFinite.into());
        }
        for (g, state) in self.groups.iter().flatten().enumerate() {
            if !finite(&state.noise) || !finite(&state.held) {
                return Err(SensorsError::RestoredGroupNotFinite { group: g }.into());
            }
            if !state.stream.is_usable() {
                return Err(SensorsError::RestoredGeneratorDegenerate { group: g }.into());
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log() -> Logger {
        Logger::silent()
    }

    fn initialized(settings: [GroupSettings; GROUPS], seed: i32) -> Sensors {
        let mut sensors = Sensors { seed, settings, ..Sensors::default() };
        sensors.exit_initialization_mode(0.0, &log()).unwrap();
        sensors
    }

    fn all_outputs(s: &Sensors) -> Vec<u64> {
        let groups = [Group::Position, Group::Attitude, Group::Velocity, Group::BodyRate];
        groups.iter().flat_map(|&g| (0..3).map(move |a| s.measured(g, a).to_bits())).collect()
    }

    #[test]
    fn zero_noise_is_the_input_bit_for_bit() {
        let mut s = initialized([GroupSettings { sample_period: 0.0, ..Default::default() }; GROUPS], 3);
        for (i, value) in [-0.0, 1e-300, -7.25, f64::MIN_POSITIVE].into_iter().enumerate() {
            s.truth = [[value; 3]; GROUPS];
            assert!(all_outputs(&s).iter().all(|&b| b == value.to_bits()), "{value}");
            s.do_step(i as f64 * 1e-3, 1e-3, &log()).unwrap();
        }
    }

    #[test]
    fn sample_and_hold_at_the_sensor_rate() {
        let settings = GroupSettings { sigma: 0.0, bias: 0.5, sample_period: 3e-3 };
        let mut s = initialized([settings; GROUPS], 1);
        let h = 1e-3;
        let mut seen = Vec::new();
        for k in 0..7 {
            s.truth[0][0] = k as f64; // the input at t = k h
            seen.push(s.measured(Group::Position, 0));
            s.do_step(k as f64 * h, h, &log()).unwrap();
        }
        // Samples at 0, 3 ms, 6 ms follow the input live; in between the output holds.
        assert_eq!(seen, [0.5, 0.5, 0.5, 3.5, 3.5, 3.5, 6.5]);
    }

    /// A group's noise depends on its sample instants only, not on the communication step.
    #[test]
    fn noise_sequence_independent_of_the_communication_step() {
        let settings = GroupSettings { sigma: 1.0, bias: 0.0, sample_period: 2e-3 };
        let run = |h: f64, n: usize| {
            let mut s = initialized([settings; GROUPS], 11);
            let mut out = Vec::new();
            for k in 0..n {
                let t = k as f64 * h;
                if (t / 2e-3 - (t / 2e-3).round()).abs() < 1e-9 {
                    out.push(all_outputs(&s));
                }
                s.do_step(t, h, &log()).unwrap();
            }
            out
        };
        let fine = run(5e-4, 40);
        let coarse = run(2e-3, 10);
        assert_eq!(fine, coarse);
        assert_ne!(fine[0], fine[1]);
    }

    #[test]
    fn seeds_groups_and_sigma() {
        let noisy = [GroupSettings { sigma: 1.0, ..Default::default() }; GROUPS];
        let a = all_outputs(&initialized(noisy, 5));
        assert_eq!(a, all_outputs(&initialized(noisy, 5)));
        assert_ne!(a, all_outputs(&initialized(noisy, 6)));
        // Each group draws from its own stream, whatever the others' settings.
        let mut position_only = noisy;
        for settings in &mut position_only[1..] {
            settings.sigma = 0.0;
        }
        assert_eq!(a[..3], all_outputs(&initialized(position_only, 5))[..3]);
        // Scaling: sigma 2 doubles the noise exactly.
        let doubled = all_outputs(&initialized([GroupSettings { sigma: 2.0, ..Default::default() }; GROUPS], 5));
        for (one, two) in a.iter().zip(&doubled) {
            assert_eq!(2.0 * f64::from_bits(*one), f64::from_bits(*two));
        }
    }

    #[test]
    fn serde_round_trip_continues_the_sequence() {
        let mut s = initialized(motion_capture_imu(), 9);
        s.do_step(0.0, 1e-3, &log()).unwrap();
        let mut restored: Sensors = postcard::from_bytes(&postcard::to_allocvec(&s).unwrap()).unwrap();
        restored.validate_restored_state().unwrap();
        for k in 1..20 {
            let t = k as f64 * 1e-3;
            s.do_step(t, 1e-3, &log()).unwrap();
            restored.do_step(t, 1e-3, &log()).unwrap();
            assert_eq!(all_outputs(&s), all_outputs(&restored));
        }
    }

    #[test]
    fn too_many_samples_per_step_is_an_error() {
        let mut s = initialized([GroupSettings { sample_period: 1e-9, ..Default::default() }; GROUPS], 1);
        let err = s.do_step(0.0, 1.0, &log()).unwrap_err();
        assert!(err.to_string().contains("samples of sample_period"), "{err}");
    }
}
