//! Measurement noise between the plant and a controller: the `Sensors` FMU.
//!
//! Four sensor groups, each three axes: position `x y z` [m], attitude `phi theta psi`
//! [rad], velocity `vx vy vz` [m/s] and body rates `p q r` [rad/s]. The input `NAME_true` is
//! the plant's output `NAME`; the output `NAME` is the measurement the controller reads
//! (same name as the controller's input):
//!
//! `NAME = NAME_true(t_k) + bias + sigma * n_k`   (n_k standard normal, white)
//!
//! with one standard deviation `sigma_<group>`, one bias `bias_<group>` and one sample
//! period `sample_period_<group>` per group. `t_k` are the group's sample instants
//! `start + k * sample_period` (0: every communication point); between them the output holds
//! (sample-and-hold). At a sample instant the output follows its input directly (a declared
//! direct feedthrough), so a Gauss-Seidel master that sets the inputs and then reads the
//! outputs adds no delay; with zero sigma and bias the output *is* the input, bit for bit.
//!
//! The noise comes from [`noise::NormalStream`] (Xoshiro256++, polar method, the same bits on
//! every platform): group `g` draws from stream `g` of `seed`, three numbers per sample, at
//! every sample whatever its sigma. So a group's sequence does not depend on the other
//! groups' settings nor on the communication step (common random numbers across controllers,
//! masters and step sizes). The generators are FMU state: a restored state continues the same
//! sequence.

#![deny(unsafe_code)]

pub mod error;
pub mod fmu;
pub mod measurement;
pub mod noise;

pub use error::SensorsError;
pub use measurement::{GROUPS, Group, GroupSettings, Sensors, motion_capture_imu};
pub use noise::NormalStream;
