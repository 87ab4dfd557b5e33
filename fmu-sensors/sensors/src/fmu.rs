//! The FMU adapter (for both standards): [`Sensors`] implements [`fmi_core::Model`] (modelIdentifier
//! `Sensors`): its variables and the Co-Simulation step. The measurement model is in
//! [`crate::measurement`].

use fmi_core::{DefaultExperiment, Logger, Model, ModelError, ModelInfo, Variable, variables};

use crate::error::SensorsError;
use crate::noise::NormalStream;

use crate::measurement::{GROUPS, Group, GroupState, Sensors};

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
    use crate::measurement::{GroupSettings, motion_capture_imu};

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
