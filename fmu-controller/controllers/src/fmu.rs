//! FMI adapters: the three controller FMUs `Foftsmc`, `Ftsmc` and `Pid`.
//!
//! One generic [`ControllerFmu`] holds what all three share (inputs named after the plant's
//! outputs, the built-in take-off reference or reference inputs, the sampling, the command
//! outputs and diagnostics); a [`ControllerKind`] adds its law and its own parameters, so
//! each FMU's modelDescription lists only its own variables. The `fmu-controller` library
//! exports all three; `fmi2Instantiate` picks one by GUID.
//!
//! Timing: the law runs at the sample instants `t_k = k * sample_period` inside each
//! communication step `[t, t + h)`, with the inputs held at their values at `t`; the outputs
//! hold the last command (zero-order hold). With a Gauss-Seidel master that steps the
//! controller before the plant, the plant's step `[t, t + h)` uses the command computed from
//! the plant's outputs at `t`.
//!
//! Initialization: in InitializationMode and right after it, the outputs are the reference and
//! command of the first sample computed from the current inputs, without advancing the law's
//! memory (see `exit_initialization_mode`).

use serde::{Deserialize, Serialize, de::DeserializeOwned};

use fmi_core::{DefaultExperiment, Logger, Model, ModelError, ModelInfo, Variable, variables};

use crate::allocation::AllocationParams;
use crate::error::{ControllerFmuError, ParameterError};
use crate::laws::{RhoSource, SurfaceReading, T2Reading};
use crate::reference::{ReferenceMode, ReferenceSource, TakeoffParams};
use crate::{Command, ControlLaw, Disturbance, Foftsmc, FoftsmcParams, Measurement, Pid, PidParams, Reference};

/// What distinguishes the three controller FMUs: the law, its parameters and its identity.
pub trait ControllerKind: Clone + Default + Send + Serialize + DeserializeOwned + 'static {
    type Law: ControlLaw + Clone + std::fmt::Debug + Send + Serialize + DeserializeOwned;
    const IDENTIFIER: &'static str;
    const DESCRIPTION: &'static str;
    /// Builds the law from these parameters at the sample period `h` [s].
    fn build(&self, h: f64) -> Result<Self::Law, ParameterError>;
    /// The law's own parameters (appended after the shared variables).
    fn law_variables() -> Vec<Variable<ControllerFmu<Self>>>;
    /// Whether `law` (restored from a serialized state) was built from these parameters at
    /// the sample period `h`.
    fn built_from(&self, law: &Self::Law, h: f64) -> bool;
    /// The allocation parameters (the same variables in every law).
    fn allocation(&self) -> &AllocationParams;
    fn allocation_mut(&mut self) -> &mut AllocationParams;
}

/// The most law samples one doStep may run (a communication step of 10^6 sample periods):
/// a larger step is an error, not an hour-long call.
const MAX_SAMPLES_PER_STEP: f64 = 1e6;

/// How close to a step's end a sample instant counts as the end (and so belongs to the next
/// step) [s]: the layer's tolerance on communication points, 1e-9 max(1, |t|), since importers
/// and the instance's own clock accumulate `t += h` and drift by many ulps over a run (by
/// 1e-12 s at t = 8 s with h = 1 ms), capped at 1 % of a sample period.
fn sample_instant_tolerance(end: f64, sample_period: f64) -> f64 {
    (1e-9 * end.abs().max(1.0)).min(0.01 * sample_period)
}

/// A controller FMU of kind `K`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound(serialize = "K: Serialize", deserialize = "K: DeserializeOwned"))]
pub struct ControllerFmu<K: ControllerKind> {
    /// The law's parameters.
    pub kind: K,
    /// Sample period of the law and of its fractional operators [s].
    pub sample_period: f64,
    /// 0 = the paper's take-off to hover (built in), 1 = reference from the inputs.
    pub reference_mode: i32,
    /// The built-in take-off reference.
    pub takeoff: TakeoffParams,
    /// Inputs: the plant's state outputs.
    pub measurement: Measurement,
    /// Inputs: the plant's coupling outputs.
    pub disturbance: Disturbance,
    /// Inputs: the external reference (used when `reference_mode` = 1).
    pub external_reference: Reference,
    /// Built in exitInitializationMode.
    law: Option<K::Law>,
    reference_source: Option<ReferenceSource>,
    /// Index of the next sample instant `k * sample_period`.
    next_sample: u64,
    /// The last command and the reference it tracked (outputs).
    pub command: Command,
    pub reference: Reference,
    /// Whether this instance has warned of a communication step longer than `sample_period`
    /// (once per instance: not part of the serialized state, copied with in-memory states).
    #[serde(skip)]
    long_step_warned: bool,
}

impl<K: ControllerKind> Default for ControllerFmu<K> {
    fn default() -> Self {
        Self {
            kind: K::default(),
            sample_period: 1e-3,
            reference_mode: 0,
            takeoff: TakeoffParams::default(),
            measurement: Measurement::default(),
            disturbance: Disturbance::default(),
            external_reference: Reference::default(),
            law: None,
            reference_source: None,
            next_sample: 0,
            command: Command::default(),
            reference: Reference::default(),
            long_step_warned: false,
        }
    }
}

impl<K: ControllerKind> ControllerFmu<K> {
    /// The variables every controller FMU has.
    fn shared_variables() -> Vec<Variable<Self>> {
        variables! { Self;
            // Inputs, named after the plant's outputs so that they wire up by name.
            input (x, y, z): [Float64; 3] {
                unit: "m", description: "Measured position of O (world NED)", value: measurement.position_world,
            },
            input (vx, vy, vz): [Float64; 3] {
                unit: "m/s", description: "Measured velocity of O (world NED)", value: measurement.velocity_world,
            },
            input (phi, theta, psi): [Float64; 3] {
                unit: "rad", description: "Measured ZYX Euler angles", value: measurement.euler,
            },
            input (p, q, r): [Float64; 3] {
                unit: "rad/s", description: "Measured body rates (FRD)", value: measurement.omega_body,
            },
            input (F_cd_x, F_cd_y, F_cd_z): [Float64; 3] {
                unit: "N",
                description: "Coupling force F_cd of the arm (world NED), for the switching gain",
                value: disturbance.f_cd_world,
            },
            input (tau_cd_x, tau_cd_y, tau_cd_z): [Float64; 3] {
                unit: "N.m",
                description: "Coupling torque tau_cd of the arm (body FRD), for the switching gain",
                value: disturbance.tau_cd_body,
            },
            input (x_ref_in, y_ref_in, z_ref_in): [Float64; 3] {
                unit: "m",
                description: "External reference position (world NED; reference_mode = 1)",
                value: external_reference.position,
            },
            input (vx_ref_in, vy_ref_in, vz_ref_in): [Float64; 3] {
                unit: "m/s",
                description: "External reference velocity (reference_mode = 1)",
                value: external_reference.velocity,
            },
            input (ax_ref_in, ay_ref_in, az_ref_in): [Float64; 3] {
                unit: "m/s2",
                description: "External reference acceleration (reference_mode = 1)",
                value: external_reference.acceleration,
            },
            input psi_ref_in: Float64 {
                unit: "rad", description: "External reference yaw (reference_mode = 1)", value: external_reference.yaw,
            },
            // Command outputs, named after the plant's inputs.
            output F: Float64 { unit: "N", description: "Total thrust command", value: command.thrust },
            output (tau_x, tau_y, tau_z): [Float64; 3] {
                unit: "N.m", description: "Body torque command (FRD)", value: command.torque_body,
            },
            // Diagnostics.
            output (x_r, y_r, z_r): [Float64; 3] {
                unit: "m", description: "Reference position tracked (world NED)", value: reference.position,
            },
            output psi_r: Float64 { unit: "rad", description: "Reference yaw tracked", value: reference.yaw },
            output (phi_d, theta_d, psi_d): [Float64; 3] {
                unit: "rad",
                description: "Desired Euler angles from the position loop (before the command filter)",
                value: command.diagnostics.euler_desired,
            },
            output (u_x, u_y, u_z): [Float64; 3] {
                unit: "m/s2",
                description: "Virtual acceleration of the position loop (eq. 14, world NED)",
                value: command.diagnostics.u_position_world,
            },
            output (s_x, s_y, s_z): [Float64; 3] {
                unit: "m/s",
                description: "Position-loop sliding variables (eq. 9; 0 for PID)",
                value: command.diagnostics.s_position,
            },
            output (s_phi, s_theta, s_psi): [Float64; 3] {
                unit: "rad/s",
                description: "Attitude-loop sliding variables (eq. 21; 0 for PID)",
                value: command.diagnostics.s_attitude,
            },
            // Shared parameters.
            parameter sample_period: Float64 {
                unit: "s", min: 1e-5, max: 0.1,
                description: "Sample period of the control law and its fractional operators. Use a communication \
                              step of at most this: a longer step holds the inputs over several samples (a delay of \
                              up to one step), which destabilises the loop (README: stability limit); the FMU then \
                              logs a warning once",
                value: sample_period,
            },
            parameter reference_mode: Int32 {
                min: 0, max: 1,
                description: "0 = built-in take-off to hover (paper 4.1), 1 = reference from the *_ref_in inputs",
                value: reference_mode,
            },
            parameter (takeoff_x, takeoff_y, takeoff_z): [Float64; 3] {
                unit: "m",
                description: "Hover position of the built-in reference (world NED; z = -1 is 1 m altitude)",
                value: takeoff.target_position_world,
            },
            parameter takeoff_yaw: Float64 {
                unit: "rad", description: "Hover yaw of the built-in reference", value: takeoff.target_yaw,
            },
            parameter takeoff_start: Float64 { unit: "s", description: "Start time of the take-off", value: takeoff.start_time },
            parameter takeoff_duration: Float64 {
                unit: "s", min: 1e-3,
                description: "Duration of the smooth (C3) take-off from the initial pose",
                value: takeoff.duration,
            },
        }
    }

    /// Runs the law at every sample instant in `[t, t + h)`.
    /// Runs the samples in `[t, t + h)` on the inputs held at `t`; returns how many ran.
    fn advance(&mut self, t: f64, h: f64) -> Result<u64, ModelError> {
        let (Some(law), Some(source)) = (self.law.as_mut(), self.reference_source.as_mut()) else {
            return Err(ControllerFmuError::NotInitialized.into());
        };
        let end = t + h;
        if h / self.sample_period > MAX_SAMPLES_PER_STEP {
            return Err(ControllerFmuError::TooManySamples {
                h,
                max_samples: MAX_SAMPLES_PER_STEP,
                sample_period: self.sample_period,
            }
            .into());
        }
        // The sample clock must be at this step (it is, unless a state was tampered with).
        let first = self.next_sample as f64 * self.sample_period;
        if !(self.sample_period > 0.0 && first >= t - self.sample_period && first < end + self.sample_period) {
            return Err(
                ControllerFmuError::SampleClockMismatch { first, t, end, sample_period: self.sample_period }.into()
            );
        }
        let first_sample = self.next_sample;
        loop {
            let t_k = self.next_sample as f64 * self.sample_period;
            // Sample instants within a round-off of the step's end belong to the next step.
            if t_k >= end - sample_instant_tolerance(end, self.sample_period) {
                break;
            }
            self.reference = source.reference(t_k, &self.measurement, &self.external_reference);
            self.command = law.update(t_k, &self.measurement, &self.reference, &self.disturbance);
            self.next_sample += 1;
        }
        Ok(self.next_sample - first_sample)
    }
}

impl<K: ControllerKind> Model for ControllerFmu<K> {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: K::IDENTIFIER,
            model_name: K::IDENTIFIER,
            description: K::DESCRIPTION,
            author: "aerial-manipulator-fmu project",
            version: env!("CARGO_PKG_VERSION"),
            // The intended communication step is the sample period (a longer one warns).
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 40.0,
                step_size: Self::default().sample_period,
            },
        }
    }

    fn variables() -> Vec<Variable<Self>> {
        let mut v = Self::shared_variables();
        v.extend(K::law_variables());
        v
    }

    fn exit_initialization_mode(&mut self, start_time: f64, _log: &Logger) -> Result<(), ModelError> {
        let law = self.kind.build(self.sample_period).map_err(ControllerFmuError::InvalidParameter)?;
        let mode = if self.reference_mode == 1 { ReferenceMode::External } else { ReferenceMode::Takeoff };
        let source = ReferenceSource::new(mode, self.takeoff).map_err(ControllerFmuError::InvalidParameter)?;
        self.next_sample = (start_time / self.sample_period - 1e-9).ceil().max(0.0) as u64;
        // The outputs in and right after InitializationMode: the reference and command of the
        // first sample, from the current inputs, computed on copies of the law and the
        // reference so that neither the fractional memory nor the latched start pose advances.
        // The first doStep computes that sample again from the inputs it is given, so a master
        // that exchanges values during initialization and one that first reads after
        // fmi2ExitInitializationMode see the same command when the inputs agree.
        let t_first = self.next_sample as f64 * self.sample_period;
        self.reference = source.clone().reference(t_first, &self.measurement, &self.external_reference);
        self.command = law.clone().update(t_first, &self.measurement, &self.reference, &self.disturbance);
        self.law = Some(law);
        self.reference_source = Some(source);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> Result<(), ModelError> {
        let samples = self.advance(t, h)?;
        if samples > 1 && !self.long_step_warned {
            self.long_step_warned = true;
            log.warning(&format!(
                "communicationStepSize {h} s is longer than sample_period {} s: {samples} samples of the \
                 control law ran on the inputs held at t = {t} s, so the loop sees the plant with a delay \
                 of up to {h} s and may lose stability (see the README's stability limit); use a \
                 communication step <= sample_period. Logged once per instance.",
                self.sample_period
            ));
        }
        Ok(())
    }

    /// Every Real output reads a field of `command` or `reference`; both are checked whole.
    fn outputs_finite(&self) -> Option<bool> {
        Some(self.command.is_finite() && self.reference.is_finite())
    }

    /// A restored state must be one this FMU could have reached: its parameters valid as a
    /// whole (not only each within its range), and the law built from exactly them.
    fn validate_restored_state(&self) -> Result<(), ModelError> {
        self.kind.build(self.sample_period).map_err(ControllerFmuError::InvalidRestoredParameters)?;
        match (&self.law, &self.reference_source) {
            (None, None) => Ok(()),
            (Some(law), Some(_)) if self.kind.built_from(law, self.sample_period) => Ok(()),
            (Some(_), Some(_)) => Err(ControllerFmuError::LawParametersDiffer.into()),
            _ => Err(ControllerFmuError::NotBothInitialized.into()),
        }
    }
}

/// The sliding-mode laws: the paper's FOFTSMC (eqs. 9-14, 21-23) with `FRACTIONAL`, and FTSMC,
/// its integer-order limit (gamma1 = 1, gamma2 = 0) with the same gains, without.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SlidingModeKind<const FRACTIONAL: bool> {
    pub params: FoftsmcParams,
}

/// The paper's FOFTSMC (eqs. 9-14, 21-23).
pub type FoftsmcKind = SlidingModeKind<true>;
/// FTSMC: the integer-order limit of FOFTSMC (gamma1 = 1, gamma2 = 0), same gains.
pub type FtsmcKind = SlidingModeKind<false>;

impl<const FRACTIONAL: bool> Default for SlidingModeKind<FRACTIONAL> {
    fn default() -> Self {
        Self { params: if FRACTIONAL { FoftsmcParams::default() } else { FoftsmcParams::ftsmc() } }
    }
}

/// PX4-style cascade PID.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct PidKind {
    pub params: PidParams,
}

/// Allocation parameters (mass, gravity, limits), shared by all three laws.
fn allocation_variables<K: ControllerKind>() -> Vec<Variable<ControllerFmu<K>>> {
    variables! { ControllerFmu<K>;
        parameter mass: Float64 {
            unit: "kg", min: 1e-6, description: "Total mass m_UAM used by the controller",
            get: |m| m.kind.allocation().mass, set: |m, x| m.kind.allocation_mut().mass = x,
        },
        parameter gravity: Float64 {
            unit: "m/s2", min: 0.0, description: "Gravity used by the controller",
            get: |m| m.kind.allocation().gravity, set: |m, x| m.kind.allocation_mut().gravity = x,
        },
        parameter tilt_max: Float64 {
            unit: "rad", min: 1e-3, max: 1.5, description: "Tilt limit of the thrust direction",
            get: |m| m.kind.allocation().tilt_max, set: |m, x| m.kind.allocation_mut().tilt_max = x,
        },
        parameter thrust_min: Float64 {
            unit: "N", min: 0.0, description: "Lower thrust limit",
            get: |m| m.kind.allocation().thrust_min, set: |m, x| m.kind.allocation_mut().thrust_min = x,
        },
        parameter thrust_max: Float64 {
            unit: "N", min: 0.0, description: "Upper thrust limit",
            get: |m| m.kind.allocation().thrust_max, set: |m, x| m.kind.allocation_mut().thrust_max = x,
        },
    }
}

impl<const FRACTIONAL: bool> ControllerKind for SlidingModeKind<FRACTIONAL> {
    type Law = Foftsmc;
    const IDENTIFIER: &'static str = if FRACTIONAL { "Foftsmc" } else { "Ftsmc" };
    const DESCRIPTION: &'static str = if FRACTIONAL {
        "Fractional-order fast terminal sliding mode controller (Zheng et al., eqs. 9-23) for the aerial manipulator"
    } else {
        "Fast terminal sliding mode controller: the integer-order limit (gamma1 = 1, gamma2 = 0) of Foftsmc, same gains"
    };
    fn build(&self, h: f64) -> Result<Foftsmc, ParameterError> {
        Foftsmc::new(self.params, h)
    }
    fn built_from(&self, law: &Foftsmc, h: f64) -> bool {
        law.built_from(&self.params, h)
    }
    fn allocation(&self) -> &AllocationParams {
        &self.params.allocation
    }
    fn allocation_mut(&mut self) -> &mut AllocationParams {
        &mut self.params.allocation
    }

    /// The gains; FOFTSMC adds the four fractional orders in front.
    fn law_variables() -> Vec<Variable<ControllerFmu<Self>>> {
        let orders = if !FRACTIONAL {
            Vec::new()
        } else {
            variables! { ControllerFmu<Self>;
                parameter gamma_p1: Float64 {
                    unit: "", min: 0.0, max: 1.0,
                    description: "Position loop order gamma_p1 of D^gamma1 (eq. 11-12)",
                    value: kind.params.position.gamma1,
                },
                parameter gamma_p2: Float64 {
                    unit: "", min: 0.0, max: 1.0,
                    description: "Position loop order gamma_p2 of I^gamma2 (eq. 9)",
                    value: kind.params.position.gamma2,
                },
                parameter gamma_a1: Float64 {
                    unit: "", min: 0.0, max: 1.0,
                    description: "Attitude loop order gamma_a1 (eq. 21-23)",
                    value: kind.params.attitude.gamma1,
                },
                parameter gamma_a2: Float64 {
                    unit: "", min: 0.0, max: 1.0,
                    description: "Attitude loop order gamma_a2 (eq. 21)",
                    value: kind.params.attitude.gamma2,
                },
            }
        };
        let gains = variables! { ControllerFmu<Self>;
            // The position loop (eqs. 9-13) and the attitude loop (eqs. 21-23) have the same gains.
            for ($loop, $Loop, $x, $y, $z, $p, $surface, $reaching, $gain_unit, $layer_unit, $of_d, $of_i) in [
                (position, "Position", "x", "y", "z", "p", "9", "13", "m/s2", "m/s", " of sig^D(e)", " of |e|^I"),
                (attitude, "Attitude", "phi", "theta", "psi", "a", "21", "23", "rad/s2", "rad/s", "", ""),
            ] {
                parameter (["c1_", $x], ["c1_", $y], ["c1_", $z]): [Float64; 3] {
                    unit: "", description: concat!($Loop, " surface gain c1 (eq. ", $surface, ")"), value: kind.params.$loop.c1,
                },
                parameter (["c2_", $x], ["c2_", $y], ["c2_", $z]): [Float64; 3] {
                    unit: "", description: concat!($Loop, " surface gain c2 (eq. ", $surface, ")"), value: kind.params.$loop.c2,
                },
                parameter (["h1_", $x], ["h1_", $y], ["h1_", $z]): [Float64; 3] {
                    unit: $gain_unit,
                    description: concat!($Loop, " reaching gain h1 (eq. ", $reaching, ")"),
                    value: kind.params.$loop.h1,
                },
                parameter (["h2_", $x], ["h2_", $y], ["h2_", $z]): [Float64; 3] {
                    unit: "1/s", description: concat!($Loop, " reaching gain h2 (eq. ", $reaching, ")"), value: kind.params.$loop.h2,
                },
                parameter (["rho0_", $x], ["rho0_", $y], ["rho0_", $z]): [Float64; 3] {
                    unit: $gain_unit,
                    description: concat!("Constant part of the ", stringify!($loop), " switching gain rho (eq. ", $reaching, ")"),
                    value: kind.params.$loop.rho_constant,
                },
                parameter ["D_", $p]: Float64 {
                    unit: "", min: 1e-6,
                    description: concat!($Loop, " exponent D", $of_d, " (eq. ", $surface, ")"),
                    value: kind.params.$loop.d_exp,
                },
                parameter ["I_", $p]: Float64 {
                    unit: "", min: 1e-6,
                    description: concat!($Loop, " exponent I", $of_i, " (eq. ", $surface, ")"),
                    value: kind.params.$loop.i_exp,
                },
                parameter ["boundary_layer_", $p]: Float64 {
                    unit: $layer_unit, min: 0.0,
                    description: concat!($Loop, " boundary layer of sat(S) (0 = sign, the paper)"),
                    value: kind.params.$loop.boundary_layer,
                },
            },
            parameter surface_reading: Int32 {
                min: 0, max: 1,
                description: "Reading of eq. (9)/(21): 0 = sign(e) outside the integral (as printed), 1 = inside \
                              (default, see README)",
                get: |m| match m.kind.params.surface_reading {
                    SurfaceReading::SignOutside => 0,
                    SurfaceReading::SignInside => 1,
                },
                set: |m, x| {
                    m.kind.params.surface_reading = if x == 0 { SurfaceReading::SignOutside } else { SurfaceReading::SignInside }
                },
            },
            parameter t2_reading: Int32 {
                min: 0, max: 1,
                description: "Reading of T2 in eq. (12)/(23): 0 = as printed, 1 = exact derivative of the surface \
                              term (default)",
                get: |m| match m.kind.params.t2_reading {
                    T2Reading::AsPrinted => 0,
                    T2Reading::ExactDerivative => 1,
                },
                set: |m, x| {
                    m.kind.params.t2_reading = if x == 0 { T2Reading::AsPrinted } else { T2Reading::ExactDerivative }
                },
            },
            parameter rho_source: Int32 {
                min: 0, max: 1,
                description: "Switching gain rho: 0 = from the F_cd/tau_cd inputs (low-passed), 1 = constant rho0_*",
                get: |m| match m.kind.params.rho_source {
                    RhoSource::Disturbance => 0,
                    RhoSource::Constant => 1,
                },
                set: |m, x| m.kind.params.rho_source = if x == 0 { RhoSource::Disturbance } else { RhoSource::Constant },
            },
            parameter rho_scale: Float64 {
                unit: "", min: 0.0, description: "Factor on the measured disturbance in rho", value: kind.params.rho_scale,
            },
            parameter disturbance_filter_tau: Float64 {
                unit: "s", min: 0.0,
                description: "Low-pass time constant on F_cd/tau_cd before they become rho (0 = none)",
                value: kind.params.disturbance_filter_time_constant,
            },
            parameter (J_xx, J_yy, J_zz): [Float64; 3] {
                unit: "kg.m2", description: "UAV inertia diagonal used by the controller", value: kind.params.inertia_body,
            },
            parameter command_filter_omega: Float64 {
                unit: "rad/s", min: 1e-3,
                description: "Natural frequency of the attitude command filter",
                value: kind.params.command_filter.natural_frequency,
            },
            parameter command_filter_zeta: Float64 {
                unit: "", min: 1e-3,
                description: "Damping ratio of the attitude command filter",
                value: kind.params.command_filter.damping,
            },
        };
        [orders, gains, allocation_variables()].concat()
    }
}

impl ControllerKind for PidKind {
    type Law = Pid;
    const IDENTIFIER: &'static str = "Pid";
    const DESCRIPTION: &'static str =
        "PX4-style cascade PID (position P, velocity PID, attitude P, rate PID) with the paper's gains";
    fn build(&self, h: f64) -> Result<Pid, ParameterError> {
        Pid::new(self.params, h)
    }
    fn built_from(&self, law: &Pid, h: f64) -> bool {
        *law.params() == self.params && law.sample_period() == h
    }
    fn allocation(&self) -> &AllocationParams {
        &self.params.allocation
    }
    fn allocation_mut(&mut self) -> &mut AllocationParams {
        &mut self.params.allocation
    }
    fn law_variables() -> Vec<Variable<ControllerFmu<Self>>> {
        let gains = variables! { ControllerFmu<Self>;
            parameter (kp_x, kp_y, kp_z): [Float64; 3] {
                unit: "1/s", description: "Position P gain", value: kind.params.kp_position,
            },
            parameter (kp_vx, kp_vy, kp_vz): [Float64; 3] {
                unit: "1/s", description: "Velocity P gain", value: kind.params.kp_velocity,
            },
            parameter (ki_vx, ki_vy, ki_vz): [Float64; 3] {
                unit: "1/s2", description: "Velocity I gain", value: kind.params.ki_velocity,
            },
            parameter (kd_vx, kd_vy, kd_vz): [Float64; 3] {
                unit: "", description: "Velocity D gain", value: kind.params.kd_velocity,
            },
            parameter (v_int_limit_x, v_int_limit_y, v_int_limit_z): [Float64; 3] {
                unit: "m/s2",
                description: "Anti-windup limit of the velocity integral",
                value: kind.params.velocity_integral_limit,
            },
            parameter (kp_phi, kp_theta, kp_psi): [Float64; 3] {
                unit: "1/s", description: "Attitude P gain", value: kind.params.kp_attitude,
            },
            parameter (kp_p, kp_q, kp_r): [Float64; 3] {
                unit: "N.m.s", description: "Rate P gain (torque per rad/s)", value: kind.params.kp_rate,
            },
            parameter (ki_p, ki_q, ki_r): [Float64; 3] {
                unit: "N.m", description: "Rate I gain (torque per rad)", value: kind.params.ki_rate,
            },
            parameter (kd_p, kd_q, kd_r): [Float64; 3] {
                unit: "", description: "Rate D gain (torque per rad/s2)", value: kind.params.kd_rate,
            },
            parameter (rate_int_limit_p, rate_int_limit_q, rate_int_limit_r): [Float64; 3] {
                unit: "N.m",
                description: "Anti-windup limit of the rate integral",
                value: kind.params.rate_integral_limit,
            },
            parameter d_filter_tau: Float64 {
                unit: "s", min: 0.0,
                description: "Time constant of the low-pass on every D term",
                value: kind.params.d_filter_time_constant,
            },
        };
        [gains, allocation_variables()].concat()
    }
}

/// The `Foftsmc` FMU.
pub type FoftsmcFmu = ControllerFmu<FoftsmcKind>;
/// The `Ftsmc` FMU.
pub type FtsmcFmu = ControllerFmu<FtsmcKind>;
/// The `Pid` FMU.
pub type PidFmu = ControllerFmu<PidKind>;

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::{Accessor, Causality, Model};

    /// Every Real output reads a field of `command` or `reference`, and a NaN in any of those
    /// fields makes `outputs_finite` false.
    fn outputs_finite_covers_every_output<K: ControllerKind>() {
        let getters: Vec<_> = ControllerFmu::<K>::variables()
            .into_iter()
            .filter_map(|v| match v.accessor {
                Accessor::Float64 { get, .. } if v.causality == Causality::Output => Some(get),
                _ => None,
            })
            .collect();
        type Poke<K> = fn(&mut ControllerFmu<K>, usize);
        let pokes: [(Poke<K>, usize); 13] = [
            (|m, _| m.command.thrust = f64::NAN, 1),
            (|m, i| m.command.torque_body[i] = f64::NAN, 3),
            (|m, i| m.command.diagnostics.euler_desired[i] = f64::NAN, 3),
            (|m, i| m.command.diagnostics.euler_reference[i] = f64::NAN, 3),
            (|m, i| m.command.diagnostics.u_position_world[i] = f64::NAN, 3),
            (|m, i| m.command.diagnostics.s_position[i] = f64::NAN, 3),
            (|m, i| m.command.diagnostics.s_attitude[i] = f64::NAN, 3),
            (|m, i| m.reference.position[i] = f64::NAN, 3),
            (|m, i| m.reference.velocity[i] = f64::NAN, 3),
            (|m, i| m.reference.acceleration[i] = f64::NAN, 3),
            (|m, _| m.reference.yaw = f64::NAN, 1),
            (|m, _| m.reference.yaw_rate = f64::NAN, 1),
            (|m, _| m.reference.yaw_acc = f64::NAN, 1),
        ];
        let clean = ControllerFmu::<K>::default();
        assert_eq!(clean.outputs_finite(), Some(true));
        let mut seen = vec![false; getters.len()];
        for (poke, len) in pokes {
            for i in 0..len {
                let mut m = clean.clone();
                poke(&mut m, i);
                assert_eq!(m.outputs_finite(), Some(false));
                for (seen, get) in seen.iter_mut().zip(&getters) {
                    *seen |= get(&m).is_nan();
                }
            }
        }
        assert!(seen.iter().all(|&s| s), "an output reads a field outside command and reference");
    }

    #[test]
    fn outputs_finite_covers_every_output_of_each_controller() {
        outputs_finite_covers_every_output::<FoftsmcKind>();
        outputs_finite_covers_every_output::<FtsmcKind>();
        outputs_finite_covers_every_output::<PidKind>();
    }
}
