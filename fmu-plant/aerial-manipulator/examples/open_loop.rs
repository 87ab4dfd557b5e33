//! The plant driven directly in Rust, open loop, for `tests/python/test_plant_open_loop.py`,
//! which runs the packaged FMU through FMPy with the same inputs and compares.
//!
//! Usage: `open_loop STOP_TIME STEP`; thrust and torques are the deterministic functions of
//! time in [`inputs_at`] (held over each step, taken at its start); the default parameters
//! (eq. (26) arm motion from 10 s). Output: one line per step after the step,
//! `t x y z vx vy vz phi theta psi p q r F_cd_x F_cd_y F_cd_z tau_cd_x tau_cd_y tau_cd_z
//! F tau_x tau_y tau_z` (the last four: the inputs held over that step, which the pytest feeds
//! the FMU), floats in shortest round-trip form.

use aerial_manipulator::{InitialState, Inputs, Params, Plant};
use nalgebra::Vector3;

/// Inputs at time `t`: hover thrust plus small oscillations.
fn inputs_at(t: f64) -> Inputs {
    Inputs {
        thrust: 32.9 + 0.3 * libm::sin(1.3 * t),
        torque_body: Vector3::new(
            0.002 * libm::sin(0.7 * t),
            -0.93 * libm::sin(0.2 * t).max(0.0) * 0.01,
            0.001 * libm::cos(0.5 * t),
        ),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        return Err("usage: open_loop STOP_TIME STEP".into());
    }
    let (stop, h): (f64, f64) = (args[1].parse()?, args[2].parse()?);
    let n = (stop / h).round() as usize;
    let mut plant = Plant::new(Params::default(), InitialState::default())?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    use std::io::Write;
    let mut t = 0.0;
    for _ in 0..n {
        let inputs = inputs_at(t);
        plant.step(t, h, &inputs, None)?;
        t += h;
        let v: Vec<f64> = [
            plant.position_world().as_slice(),
            plant.velocity_world().as_slice(),
            plant.euler_zyx().as_slice(),
            plant.omega_body().as_slice(),
            plant.f_cd_world().as_slice(),
            plant.tau_cd_body().as_slice(),
            &[inputs.thrust],
            inputs.torque_body.as_slice(),
        ]
        .concat();
        write!(out, "{t:?}")?;
        for x in v {
            write!(out, " {x:?}")?;
        }
        writeln!(out)?;
    }
    Ok(())
}
