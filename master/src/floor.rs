//! The FMU-compute floor of a closed loop (issue 23), measured in the master's own process
//! with its own calls, so that `fmu-master bench --floor` can interleave it with the loops it
//! is compared with (this VM's speed changes by up to 2x from one second to the next).
//!
//! [`ReplayInputs::record`] flies the closed loop once, recording every output: the row at
//! step k holds the inputs both FMUs get at step k (the plant's outputs of step k - 1, the
//! controller's of step k). [`ReplayInputs::time`] replays them on fresh instances: each FMU
//! alone (*isolated*, from its own warm caches, which no master can give it) and both in
//! turn, controller then plant at each step (*alternating*, as in the loop: the floor of a
//! master whose data exchange costs nothing). A figure is the replay's time less the same
//! set calls timed alone, per step. Every replay must end with the loop's output bits.

use std::time::Instant;

use crate::error::Error;
use crate::fmu::{Causality, Fmu};
use crate::instance::Instance;
use crate::master::{Config, Recording, run};

/// One FMU's replay: its wired inputs' value references and their values at every step.
#[derive(Debug)]
struct Track<'f> {
    fmu: &'f Fmu,
    role: &'static str,
    in_vrs: Vec<u32>,
    /// `steps x in_vrs.len()` values, step after step.
    inputs: Vec<f64>,
    /// The loop's Real outputs (value references) and their bits at the stop time.
    out_vrs: Vec<u32>,
    final_bits: Vec<u64>,
}

/// What two FMUs of a closed loop were given at every step of one run.
#[derive(Debug)]
pub struct ReplayInputs<'f> {
    controller: Track<'f>,
    plant: Track<'f>,
    steps: usize,
    step: f64,
}

/// The floor's figures, ns per step: the fastest replay's time less the fastest set-only time.
#[derive(Debug, Clone, Copy)]
pub struct FloorNs {
    pub plant: f64,
    pub controller: f64,
    pub alternating: f64,
}

impl FloorNs {
    /// The sum of the isolated replays.
    pub fn isolated(&self) -> f64 {
        self.plant + self.controller
    }

    /// The fastest of each figure.
    pub fn min(self, other: FloorNs) -> FloorNs {
        FloorNs {
            plant: self.plant.min(other.plant),
            controller: self.controller.min(other.controller),
            alternating: self.alternating.min(other.alternating),
        }
    }
}

impl<'f> ReplayInputs<'f> {
    /// Runs plant + controller once with `config` (recording every output) and keeps each
    /// FMU's inputs at every step.
    pub fn record(plant: &'f Fmu, controller: &'f Fmu, config: &Config) -> Result<Self, Error> {
        let config = Config { record: None, record_every: 1, ..config.clone() };
        let rec = run(plant, Some(controller), &config)?;
        let track = |fmu: &'f Fmu, role: &'static str, source: &str| -> Result<Track<'f>, Error> {
            let (mut in_vrs, mut columns) = (Vec::new(), Vec::new());
            for label in &rec.connections {
                let (from, to) = label.split_once(" -> ").expect("connection label 'a.x -> b.y'");
                let (Some((src, src_var)), Some((dst, dst_var))) = (from.split_once('.'), to.split_once('.')) else {
                    continue;
                };
                if src != source || dst != role {
                    continue;
                }
                let input = fmu.variable(dst_var).expect("wired input");
                in_vrs.push(input.value_reference);
                columns.push(column(&rec, src, src_var)?);
            }
            let mut inputs = Vec::with_capacity(rec.n_steps * columns.len());
            for k in 0..rec.n_steps {
                let row = rec.row(k);
                inputs.extend(columns.iter().map(|&c| row[c]));
            }
            let outputs: Vec<_> = fmu.reals(Causality::Output).collect();
            let last = rec.row(rec.n_steps);
            let final_bits = outputs
                .iter()
                .map(|v| column(&rec, role, &v.name).map(|c| last[c].to_bits()))
                .collect::<Result<_, _>>()?;
            Ok(Track {
                fmu,
                role,
                in_vrs,
                inputs,
                out_vrs: outputs.iter().map(|v| v.value_reference).collect(),
                final_bits,
            })
        };
        Ok(Self {
            controller: track(controller, "controller", "plant")?,
            plant: track(plant, "plant", "controller")?,
            steps: rec.n_steps,
            step: config.step,
        })
    }

    /// One round of the three replays (isolated plant, isolated controller, alternating).
    pub fn time(&self) -> Result<FloorNs, Error> {
        Ok(FloorNs {
            plant: self.replay(&[&self.plant])?,
            controller: self.replay(&[&self.controller])?,
            alternating: self.replay(&[&self.controller, &self.plant])?,
        })
    }

    /// `tracks` replayed in turn at each step on fresh instances, less their set calls alone
    /// on other fresh instances: ns per step.
    fn replay(&self, tracks: &[&Track<'_>]) -> Result<f64, Error> {
        let (steps, h) = (self.steps, self.step);
        let fail = |t: &Track<'_>, (call, e): (&str, String)| {
            Error::runtime(format!("floor replay of the {} ({}): {call} returned {e}", t.role, t.fmu.model_name()))
        };
        let fresh = || -> Result<Vec<Instance>, Error> {
            tracks
                .iter()
                .map(|t| {
                    let mut i = t.fmu.instantiate(t.role)?;
                    i.setup_experiment(0.0).map_err(|e| fail(t, e))?;
                    i.enter_initialization_mode(0.0).map_err(|e| fail(t, e))?;
                    i.exit_initialization_mode().map_err(|e| fail(t, e))?;
                    Ok(i)
                })
                .collect()
        };
        let mut stepped = fresh()?;
        let start = Instant::now();
        for k in 0..steps {
            let t = k as f64 * h;
            for (track, i) in tracks.iter().zip(stepped.iter_mut()) {
                let n = track.in_vrs.len();
                i.set_real(&track.in_vrs, &track.inputs[k * n..(k + 1) * n]).map_err(|e| fail(track, e))?;
                i.do_step(t, h).map_err(|e| fail(track, e))?;
            }
        }
        let set_and_step = start.elapsed().as_secs_f64();
        for (track, i) in tracks.iter().zip(stepped.iter_mut()) {
            let mut values = vec![0.0; track.out_vrs.len()];
            i.get_real(&track.out_vrs, &mut values).map_err(|e| fail(track, e))?;
            if values.iter().map(|v| v.to_bits()).ne(track.final_bits.iter().copied()) {
                return Err(Error::runtime(format!(
                    "floor replay of the {} ({}) did not reproduce the loop's outputs",
                    track.role,
                    track.fmu.model_name()
                )));
            }
        }
        let mut set_only = fresh()?;
        let start = Instant::now();
        for k in 0..steps {
            for (track, i) in tracks.iter().zip(set_only.iter_mut()) {
                let n = track.in_vrs.len();
                let values = std::hint::black_box(&track.inputs[k * n..(k + 1) * n]);
                i.set_real(&track.in_vrs, values).map_err(|e| fail(track, e))?;
            }
        }
        let set = start.elapsed().as_secs_f64();
        Ok((set_and_step - set) * 1e9 / steps as f64)
    }
}

/// The index of `role.name`'s column in a recording of every output (a name two FMUs share is
/// prefixed by the role).
fn column(rec: &Recording, role: &str, name: &str) -> Result<usize, Error> {
    let prefixed = format!("{role}.{name}");
    rec.names
        .iter()
        .position(|n| *n == prefixed)
        .or_else(|| rec.names.iter().position(|n| n == name))
        .ok_or_else(|| Error::runtime(format!("floor: no column for {prefixed}")))
}
