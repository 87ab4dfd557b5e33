//! Reads dynamics cases from stdin and prints the base accelerations (used by
//! `tests/python/test_plant_pinocchio.py` to compare with Pinocchio).
//!
//! Input: one case per line, 27 whitespace-separated numbers:
//! `qw qx qy qz  wx wy wz  vx vy vz  q1..q4  qd1..qd4  qdd1..qdd4  F  tau_x tau_y tau_z  g`
//! (quaternion world_from_body, omega body [rad/s], velocity of O world NED [m/s], joints,
//! thrust [N], body torque [N m], gravity [m/s^2]); the position is the world origin.
//! Output: one line per case, 18 numbers:
//! `pdd_world(3) omega_dot_body(3) P_world(3) L_world_about_origin(3) F_cd_world(3) tau_cd_body(3)`.

use std::io::{BufRead, Write};

use aerial_manipulator::{BaseState, Inputs, JointMotion, Params, dynamics, momentum};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let stdin = std::io::stdin();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for (lineno, line) in stdin.lock().lines().enumerate() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let x: Vec<f64> = line
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", lineno + 1))?;
        if x.len() != 27 {
            return Err(format!("line {}: expected 27 numbers, got {}", lineno + 1, x.len()).into());
        }
        let params = Params { gravity: x[26], ..Params::default() };
        let base = BaseState {
            position_world: Vector3::zeros(),
            velocity_world: Vector3::new(x[7], x[8], x[9]),
            world_from_body: UnitQuaternion::new_normalize(Quaternion::new(x[0], x[1], x[2], x[3])),
            omega_body: Vector3::new(x[4], x[5], x[6]),
        };
        let arr = |i: usize| [x[i], x[i + 1], x[i + 2], x[i + 3]];
        let joints = JointMotion { q: arr(10), qd: arr(14), qdd: arr(18) };
        let inputs = Inputs { thrust: x[22], torque_body: Vector3::new(x[23], x[24], x[25]) };
        let d = dynamics(&params, &base, &joints, &inputs);
        let m = momentum(&params, &base, &joints);
        let fields = [d.accel_world, d.omega_dot_body, m.linear_world, m.angular_world, d.f_cd_world, d.tau_cd_body];
        let mut first = true;
        for v in fields {
            for c in v.iter() {
                if !first {
                    write!(out, " ")?;
                }
                write!(out, "{c:.17e}")?;
                first = false;
            }
        }
        writeln!(out)?;
    }
    out.flush()?;
    Ok(())
}
