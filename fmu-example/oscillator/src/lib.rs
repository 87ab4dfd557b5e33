//! A small example model that exercises every feature of the layer: a driven, damped
//! mass-spring oscillator `m x'' + c x' + k x = F(t)`, integrated with classic RK4 at a
//! fixed internal step. It also has a fault-injection parameter, so tests can check that a
//! panic or a non-finite state inside model code is contained by the layer.

use serde::{Deserialize, Serialize};

use fmi_core::{DefaultExperiment, Logger, Model, ModelError, ModelInfo, Variable, variables};

/// The most internal RK4 steps one doStep may take (about 0.5 s of work): a longer step is
/// refused, so that every call does bounded work.
pub const MAX_INTERNAL_STEPS: f64 = 1e7;

pub mod substeps;

/// What the oscillator does wrong on purpose, from `fault_time` on (a test hook).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FaultInjection {
    None = 0,
    /// Panics inside `do_step`.
    Panic = 1,
    /// Makes the state NaN.
    NotFinite = 2,
    /// Returns a model error.
    Error = 3,
}

/// Error of the oscillator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OscillatorError {
    /// [`FaultInjection::Error`].
    #[error("injected model error at t = {t}")]
    Injected { t: f64 },
    #[error(
        "communicationStepSize {h:e} s needs more than {max_steps:e} internal steps of max_internal_step {max_internal_step:e} s"
    )]
    TooManyInternalSteps { h: f64, max_steps: f64, max_internal_step: f64 },
}

impl From<OscillatorError> for ModelError {
    fn from(e: OscillatorError) -> Self {
        ModelError::model(e)
    }
}

/// The oscillator: parameters, input, state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Oscillator {
    /// Mass [kg].
    pub mass: f64,
    /// Spring stiffness [N/m].
    pub stiffness: f64,
    /// Damping [N.s/m].
    pub damping: f64,
    /// Initial position [m].
    pub x0: f64,
    /// Initial velocity [m/s].
    pub v0: f64,
    /// Internal RK4 step [s].
    pub max_internal_step: f64,
    /// External force [N] (input).
    pub force: f64,
    /// When true, the damping doubles (Boolean input).
    pub brake: bool,
    pub fault: FaultInjection,
    /// Time from which the fault is injected [s].
    pub fault_time: f64,
    /// Position [m].
    pub x: f64,
    /// Velocity [m/s].
    pub v: f64,
    /// Acceleration at the end of the last step [m/s^2] (an output: it changes only in
    /// doStep, not when an input is set).
    pub a: f64,
    /// Number of internal RK4 steps taken.
    pub internal_steps: i32,
}

impl Default for Oscillator {
    fn default() -> Self {
        Self {
            mass: 1.0,
            stiffness: 4.0,
            damping: 0.0,
            x0: 1.0,
            v0: 0.0,
            max_internal_step: 1e-3,
            force: 0.0,
            brake: false,
            fault: FaultInjection::None,
            fault_time: 0.0,
            x: 0.0,
            v: 0.0,
            a: 0.0,
            internal_steps: 0,
        }
    }
}

impl Oscillator {
    fn effective_damping(&self) -> f64 {
        if self.brake { 2.0 * self.damping } else { self.damping }
    }

    /// Acceleration [m/s^2] at position `x`, velocity `v`.
    pub fn acceleration(&self, x: f64, v: f64) -> f64 {
        (self.force - self.effective_damping() * v - self.stiffness * x) / self.mass
    }

    /// One classic RK4 step of length `dt` on (x, v).
    fn rk4_step(&mut self, dt: f64) {
        let (x, v) = (self.x, self.v);
        let (k1x, k1v) = (v, self.acceleration(x, v));
        let (k2x, k2v) = (v + 0.5 * dt * k1v, self.acceleration(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v));
        let (k3x, k3v) = (v + 0.5 * dt * k2v, self.acceleration(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v));
        let (k4x, k4v) = (v + dt * k3v, self.acceleration(x + dt * k3x, v + dt * k3v));
        self.x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        self.v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        self.internal_steps = self.internal_steps.wrapping_add(1);
    }
}

impl Model for Oscillator {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Oscillator",
            model_name: "Oscillator",
            description: "Driven damped mass-spring oscillator (example model of the fmi2 export layer)",
            author: "aerial-manipulator-fmu project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 1e-2 },
        }
    }

    fn variables() -> Vec<Variable<Self>> {
        variables! { Oscillator;
            parameter mass: Float64 { unit: "kg", min: 1e-9, description: "Mass", value: mass },
            parameter stiffness: Float64 { unit: "N/m", min: 0.0, description: "Spring stiffness", value: stiffness },
            parameter damping: Float64 {
                unit: "N.s/m", min: 0.0, tunable: true, description: "Damping coefficient", value: damping,
            },
            parameter x0: Float64 { unit: "m", description: "Initial position", value: x0 },
            parameter v0: Float64 { unit: "m/s", description: "Initial velocity", value: v0 },
            parameter max_internal_step: Float64 {
                unit: "s", min: 1e-6, max: 1.0, description: "Longest internal RK4 step", value: max_internal_step,
            },
            parameter fault_injection: Int32 {
                min: 0, max: 3,
                description: "Test hook: 0 none, 1 panic in doStep, 2 non-finite state, 3 model error (from fault_time on)",
                get: |m| m.fault as i32,
                set: |m, v| {
                    m.fault = match v {
                        1 => FaultInjection::Panic,
                        2 => FaultInjection::NotFinite,
                        3 => FaultInjection::Error,
                        _ => FaultInjection::None,
                    }
                },
            },
            parameter fault_time: Float64 { unit: "s", description: "Time from which the fault is injected", value: fault_time },
            input force: Float64 { unit: "N", description: "External force", value: force },
            input brake: Boolean { description: "Doubles the damping while true", value: brake },
            output x: Float64 { unit: "m", description: "Position", value: x },
            output v: Float64 { unit: "m/s", description: "Velocity", value: v },
            output a: Float64 { unit: "m/s2", description: "Acceleration at the end of the last step", value: a },
            output internal_steps: Int32 { description: "Number of internal RK4 steps taken", value: internal_steps },
            local energy: Float64 {
                unit: "N.m", description: "Mechanical energy",
                get: |m| 0.5 * m.mass * m.v * m.v + 0.5 * m.stiffness * m.x * m.x,
            },
        }
    }

    fn exit_initialization_mode(&mut self, _start_time: f64, _log: &Logger) -> Result<(), ModelError> {
        self.x = self.x0;
        self.v = self.v0;
        self.a = self.acceleration(self.x, self.v);
        self.internal_steps = 0;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> Result<(), ModelError> {
        if t + h > self.fault_time {
            match self.fault {
                FaultInjection::None => {}
                FaultInjection::Panic => panic!("injected panic at t = {t}"),
                FaultInjection::NotFinite => self.v = f64::NAN,
                FaultInjection::Error => return Err(OscillatorError::Injected { t }.into()),
            }
        }
        // NaN steps are refused by the layer before they get here.
        if h / self.max_internal_step > MAX_INTERNAL_STEPS {
            return Err(OscillatorError::TooManyInternalSteps {
                h,
                max_steps: MAX_INTERNAL_STEPS,
                max_internal_step: self.max_internal_step,
            }
            .into());
        }
        let (n, dt) = substeps::split(h, self.max_internal_step);
        for _ in 0..n {
            self.rk4_step(dt);
        }
        self.a = self.acceleration(self.x, self.v);
        log.log(fmi_core::Status::Ok, fmi_core::LogCategory::Model, &format!("t = {}: x = {}", t + h, self.x));
        Ok(())
    }
}
