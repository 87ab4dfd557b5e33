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
//! set calls timed alone, per step. A fourth replay makes all the loop's FMU calls (set,
//! doStep, get of what the loop reads), nothing subtracted: the loop of a master whose own code
//! costs nothing. Every replay must end with the loop's output bits.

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
    /// The outputs the loop reads every step: the wired ones and the recorded ones.
    read_vrs: Vec<u32>,
}

/// What a replay calls at each step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Calls {
    /// fmi2SetReal and fmi2DoStep, the set calls' time subtracted: doStep alone.
    DoStep,
    /// fmi2SetReal, fmi2DoStep and fmi2GetReal of what the loop reads: all the FMUs' work.
    All,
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
    /// The alternating replay with the loop's set and get calls, nothing subtracted: the loop
    /// of a master whose own code costs nothing.
    pub all_calls: f64,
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
            all_calls: self.all_calls.min(other.all_calls),
        }
    }
}

impl<'f> ReplayInputs<'f> {
    /// Runs plant + controller once with `config` but recording every output, and keeps each
    /// FMU's inputs at every step; the outputs the loop reads are those wired and those
    /// `config` records.
    pub fn record(plant: &'f Fmu, controller: &'f Fmu, config: &Config) -> Result<Self, Error> {
        let recorded = config.record.clone();
        let config = Config { record: None, record_every: 1, ..config.clone() };
        let rec = run(plant, Some(controller), &config)?;
        // The loop reads an output of `role` if it is wired or recorded (`role.NAME`, or a
        // bare NAME that `role` has: the master refuses a bare name both have).
        let read_by_loop = |fmu: &Fmu, role: &str, name: &str| {
            let wired = rec
                .connections
                .iter()
                .any(|l| l.split_once(" -> ").is_some_and(|(from, _)| from == format!("{role}.{name}")));
            let asked = recorded.as_ref().is_none_or(|columns| {
                columns.iter().any(|c| match c.split_once('.') {
                    Some((r, n)) if r == "plant" || r == "controller" => r == role && n == name,
                    _ => c == name && fmu.reals(Causality::Output).any(|v| v.name == *c),
                })
            });
            wired || asked
        };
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
            let read_vrs =
                outputs.iter().filter(|v| read_by_loop(fmu, role, &v.name)).map(|v| v.value_reference).collect();
            Ok(Track {
                fmu,
                role,
                in_vrs,
                inputs,
                out_vrs: outputs.iter().map(|v| v.value_reference).collect(),
                final_bits,
                read_vrs,
            })
        };
        Ok(Self {
            controller: track(controller, "controller", "plant")?,
            plant: track(plant, "plant", "controller")?,
            steps: rec.n_steps,
            step: config.step,
        })
    }

    /// One round of the four replays (isolated plant, isolated controller, alternating, and
    /// alternating with all the loop's calls).
    pub fn time(&self) -> Result<FloorNs, Error> {
        let pair = [&self.controller, &self.plant];
        Ok(FloorNs {
            plant: self.replay(&[&self.plant], Calls::DoStep)?,
            controller: self.replay(&[&self.controller], Calls::DoStep)?,
            alternating: self.replay(&pair, Calls::DoStep)?,
            all_calls: self.replay(&pair, Calls::All)?,
        })
    }

    /// `tracks` replayed in turn at each step on fresh instances, making `calls`: ns per step.
    fn replay(&self, tracks: &[&Track<'_>], calls: Calls) -> Result<f64, Error> {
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
        let mut read: Vec<Vec<f64>> = tracks.iter().map(|t| vec![0.0; t.read_vrs.len()]).collect();
        let start = Instant::now();
        for k in 0..steps {
            let t = k as f64 * h;
            for ((track, i), read) in tracks.iter().zip(stepped.iter_mut()).zip(read.iter_mut()) {
                let n = track.in_vrs.len();
                i.set_real(&track.in_vrs, &track.inputs[k * n..(k + 1) * n]).map_err(|e| fail(track, e))?;
                i.do_step(t, h).map_err(|e| fail(track, e))?;
                if calls == Calls::All {
                    i.get_real(&track.read_vrs, read).map_err(|e| fail(track, e))?;
                }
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
        if calls == Calls::All {
            return Ok(set_and_step * 1e9 / steps as f64);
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
