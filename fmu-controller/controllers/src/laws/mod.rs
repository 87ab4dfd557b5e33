//! The three control laws behind one interface.
//!
//! - [`Foftsmc`] with [`FoftsmcParams::default`]: the paper's fractional-order fast terminal
//!   sliding mode controller (position loop eqs. 9-14, attitude loop eqs. 21-23);
//! - [`Foftsmc`] with [`FoftsmcParams::ftsmc`]: FTSMC, the integer-order limit of the same law
//!   (`gamma1 = 1`, `gamma2 = 0`, same gains), docs/models.md, "The controllers";
//! - [`Pid`]: PX4-style cascade with the paper's gains.
//!
//! Each is called once per sample period `h` through [`ControlLaw::update`]; all dynamic state
//! lives in fields, so a clone (or a serde round trip) is a complete FMU state.

pub mod foftsmc;
pub mod pid;

pub use foftsmc::{Foftsmc, FoftsmcParams, RhoSource, SurfaceGains, SurfaceReading, T2Reading};
pub use pid::{FilteredDerivative, Pid, PidParams};

use crate::{Command, Disturbance, Measurement, Reference};

/// Common interface of the control laws.
pub trait ControlLaw {
    /// One sample: time `t` (s), measurement, reference and coupling disturbance in, command
    /// out. Called once per sample period; performs no heap allocation of its own.
    fn update(
        &mut self,
        t: f64,
        measurement: &Measurement,
        reference: &Reference,
        disturbance: &Disturbance,
    ) -> Command;
    /// Back to the state right after construction.
    fn reset(&mut self);
}

impl ControlLaw for Foftsmc {
    fn update(&mut self, t: f64, m: &Measurement, r: &Reference, d: &Disturbance) -> Command {
        Foftsmc::update(self, t, m, r, d)
    }
    fn reset(&mut self) {
        Foftsmc::reset(self)
    }
}

impl ControlLaw for Pid {
    fn update(&mut self, t: f64, m: &Measurement, r: &Reference, d: &Disturbance) -> Command {
        Pid::update(self, t, m, r, d)
    }
    fn reset(&mut self) {
        Pid::reset(self)
    }
}
