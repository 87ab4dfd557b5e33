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

use fmi_core::{DefaultExperiment, Logger, Model, ModelError, ModelInfo, Variable};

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

/// Three Real parameters for the components of an array field: `per_axis!(V, ["a", "b", "c"],
/// unit, description, kind.position.c1)`.
macro_rules! per_axis {
    ($v:ty, [$n0:literal, $n1:literal, $n2:literal], $unit:literal, $desc:literal, $($path:ident).+) => {
        [
            <$v>::parameter($n0, $unit, $desc, |m| m.$($path).+[0], |m, v| m.$($path).+[0] = v),
            <$v>::parameter($n1, $unit, $desc, |m| m.$($path).+[1], |m, v| m.$($path).+[1] = v),
            <$v>::parameter($n2, $unit, $desc, |m| m.$($path).+[2], |m, v| m.$($path).+[2] = v),
        ]
    };
}

/// Three Real inputs for the components of an array field.
macro_rules! input_axes {
    ($v:ty, [$n0:literal, $n1:literal, $n2:literal], $unit:literal, $desc:literal, $($path:ident).+) => {
        [
            <$v>::input($n0, $unit, $desc, |m| m.$($path).+[0], |m, v| m.$($path).+[0] = v),
            <$v>::input($n1, $unit, $desc, |m| m.$($path).+[1], |m, v| m.$($path).+[1] = v),
            <$v>::input($n2, $unit, $desc, |m| m.$($path).+[2], |m, v| m.$($path).+[2] = v),
        ]
    };
}

/// Three Real outputs for the components of an array field.
macro_rules! output_axes {
    ($v:ty, [$n0:literal, $n1:literal, $n2:literal], $unit:literal, $desc:literal, $($path:ident).+) => {
        [
            <$v>::output($n0, $unit, $desc, |m| m.$($path).+[0]),
            <$v>::output($n1, $unit, $desc, |m| m.$($path).+[1]),
            <$v>::output($n2, $unit, $desc, |m| m.$($path).+[2]),
        ]
    };
}

impl<K: ControllerKind> ControllerFmu<K> {
    /// The variables every controller FMU has.
    fn shared_variables() -> Vec<Variable<Self>> {
        type V<K> = Variable<ControllerFmu<K>>;
        let mut v: Vec<V<K>> = Vec::new();
        // Inputs, named after the plant's outputs so that they wire up by name.
        v.extend(input_axes!(
            V<K>,
            ["x", "y", "z"],
            "m",
            "Measured position of O (world NED)",
            measurement.position_world
        ));
        v.extend(input_axes!(
            V<K>,
            ["vx", "vy", "vz"],
            "m/s",
            "Measured velocity of O (world NED)",
            measurement.velocity_world
        ));
        v.extend(input_axes!(V<K>, ["phi", "theta", "psi"], "rad", "Measured ZYX Euler angles", measurement.euler));
        v.extend(input_axes!(V<K>, ["p", "q", "r"], "rad/s", "Measured body rates (FRD)", measurement.omega_body));
        v.extend(input_axes!(
            V<K>,
            ["F_cd_x", "F_cd_y", "F_cd_z"],
            "N",
            "Coupling force F_cd of the arm (world NED), for the switching gain",
            disturbance.f_cd_world
        ));
        v.extend(input_axes!(
            V<K>,
            ["tau_cd_x", "tau_cd_y", "tau_cd_z"],
            "N.m",
            "Coupling torque tau_cd of the arm (body FRD), for the switching gain",
            disturbance.tau_cd_body
        ));
        v.extend(input_axes!(
            V<K>,
            ["x_ref_in", "y_ref_in", "z_ref_in"],
            "m",
            "External reference position (world NED; reference_mode = 1)",
            external_reference.position
        ));
        v.extend(input_axes!(
            V<K>,
            ["vx_ref_in", "vy_ref_in", "vz_ref_in"],
            "m/s",
            "External reference velocity (reference_mode = 1)",
            external_reference.velocity
        ));
        v.extend(input_axes!(
            V<K>,
            ["ax_ref_in", "ay_ref_in", "az_ref_in"],
            "m/s2",
            "External reference acceleration (reference_mode = 1)",
            external_reference.acceleration
        ));
        v.push(V::<K>::input(
            "psi_ref_in",
            "rad",
            "External reference yaw (reference_mode = 1)",
            |m| m.external_reference.yaw,
            |m, x| m.external_reference.yaw = x,
        ));
        // Command outputs, named after the plant's inputs.
        v.push(V::<K>::output("F", "N", "Total thrust command", |m| m.command.thrust));
        v.extend(output_axes!(
            V<K>,
            ["tau_x", "tau_y", "tau_z"],
            "N.m",
            "Body torque command (FRD)",
            command.torque_body
        ));
        // Diagnostics.
        v.extend(output_axes!(
            V<K>,
            ["x_r", "y_r", "z_r"],
            "m",
            "Reference position tracked (world NED)",
            reference.position
        ));
        v.push(V::<K>::output("psi_r", "rad", "Reference yaw tracked", |m| m.reference.yaw));
        v.extend(output_axes!(
            V<K>,
            ["phi_d", "theta_d", "psi_d"],
            "rad",
            "Desired Euler angles from the position loop (before the command filter)",
            command.diagnostics.euler_desired
        ));
        v.extend(output_axes!(
            V<K>,
            ["u_x", "u_y", "u_z"],
            "m/s2",
            "Virtual acceleration of the position loop (eq. 14, world NED)",
            command.diagnostics.u_position_world
        ));
        v.extend(output_axes!(
            V<K>,
            ["s_x", "s_y", "s_z"],
            "m/s",
            "Position-loop sliding variables (eq. 9; 0 for PID)",
            command.diagnostics.s_position
        ));
        v.extend(output_axes!(
            V<K>,
            ["s_phi", "s_theta", "s_psi"],
            "rad/s",
            "Attitude-loop sliding variables (eq. 21; 0 for PID)",
            command.diagnostics.s_attitude
        ));
        // Shared parameters.
        v.push(
            V::<K>::parameter(
                "sample_period",
                "s",
                "Sample period of the control law and its fractional operators. Use a communication \
                 step of at most this: a longer step holds the inputs over several samples (a delay of \
                 up to one step), which destabilises the loop (README: stability limit); the FMU then \
                 logs a warning once",
                |m| m.sample_period,
                |m, x| m.sample_period = x,
            )
            .range(1e-5, 0.1),
        );
        v.push(
            V::<K>::integer_parameter(
                "reference_mode",
                "0 = built-in take-off to hover (paper 4.1), 1 = reference from the *_ref_in inputs",
                |m| m.reference_mode,
                |m, x| m.reference_mode = x,
            )
            .int_range(0, 1),
        );
        v.extend(per_axis!(
            V<K>,
            ["takeoff_x", "takeoff_y", "takeoff_z"],
            "m",
            "Hover position of the built-in reference (world NED; z = -1 is 1 m altitude)",
            takeoff.target_position_world
        ));
        v.push(V::<K>::parameter(
            "takeoff_yaw",
            "rad",
            "Hover yaw of the built-in reference",
            |m| m.takeoff.target_yaw,
            |m, x| m.takeoff.target_yaw = x,
        ));
        v.push(V::<K>::parameter(
            "takeoff_start",
            "s",
            "Start time of the take-off",
            |m| m.takeoff.start_time,
            |m, x| m.takeoff.start_time = x,
        ));
        v.push(
            V::<K>::parameter(
                "takeoff_duration",
                "s",
                "Duration of the smooth (C3) take-off from the initial pose",
                |m| m.takeoff.duration,
                |m, x| m.takeoff.duration = x,
            )
            .min(1e-3),
        );
        v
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

/// The paper's FOFTSMC (eqs. 9-14, 21-23).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct FoftsmcKind {
    pub params: FoftsmcParams,
}

/// FTSMC: the integer-order limit of FOFTSMC (gamma1 = 1, gamma2 = 0), same gains.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FtsmcKind {
    pub params: FoftsmcParams,
}

impl Default for FtsmcKind {
    fn default() -> Self {
        Self { params: FoftsmcParams::ftsmc() }
    }
}

/// PX4-style cascade PID.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct PidKind {
    pub params: PidParams,
}

/// Allocation parameters (mass, gravity, limits), shared by all three laws.
macro_rules! allocation_variables {
    ($v:ty, $($path:ident).+) => {{
        type A = $v;
        [
            A::parameter("mass", "kg", "Total mass m_UAM used by the controller", |m| m.$($path).+.mass, |m, x| m.$($path).+.mass = x).min(1e-6),
            A::parameter("gravity", "m/s2", "Gravity used by the controller", |m| m.$($path).+.gravity, |m, x| m.$($path).+.gravity = x).min(0.0),
            A::parameter("tilt_max", "rad", "Tilt limit of the thrust direction", |m| m.$($path).+.tilt_max, |m, x| m.$($path).+.tilt_max = x).range(1e-3, 1.5),
            A::parameter("thrust_min", "N", "Lower thrust limit", |m| m.$($path).+.thrust_min, |m, x| m.$($path).+.thrust_min = x).min(0.0),
            A::parameter("thrust_max", "N", "Upper thrust limit", |m| m.$($path).+.thrust_max, |m, x| m.$($path).+.thrust_max = x).min(0.0),
        ]
    }};
}

/// The gains of the sliding-mode laws as variables; `fractional` adds the four orders.
macro_rules! sliding_mode_gains {
    ($v:ty, $fractional:expr) => {{
        type V = $v;
        let mut v: Vec<V> = Vec::new();
        if $fractional {
            v.push(V::parameter("gamma_p1", "", "Position loop order gamma_p1 of D^gamma1 (eq. 11-12)", |m| m.kind.params.position.gamma1, |m, x| m.kind.params.position.gamma1 = x).range(0.0, 1.0));
            v.push(V::parameter("gamma_p2", "", "Position loop order gamma_p2 of I^gamma2 (eq. 9)", |m| m.kind.params.position.gamma2, |m, x| m.kind.params.position.gamma2 = x).range(0.0, 1.0));
            v.push(V::parameter("gamma_a1", "", "Attitude loop order gamma_a1 (eq. 21-23)", |m| m.kind.params.attitude.gamma1, |m, x| m.kind.params.attitude.gamma1 = x).range(0.0, 1.0));
            v.push(V::parameter("gamma_a2", "", "Attitude loop order gamma_a2 (eq. 21)", |m| m.kind.params.attitude.gamma2, |m, x| m.kind.params.attitude.gamma2 = x).range(0.0, 1.0));
        }
        v.extend(per_axis!(V, ["c1_x", "c1_y", "c1_z"], "", "Position surface gain c1 (eq. 9)", kind.params.position.c1));
        v.extend(per_axis!(V, ["c2_x", "c2_y", "c2_z"], "", "Position surface gain c2 (eq. 9)", kind.params.position.c2));
        v.extend(per_axis!(V, ["h1_x", "h1_y", "h1_z"], "m/s2", "Position reaching gain h1 (eq. 13)", kind.params.position.h1));
        v.extend(per_axis!(V, ["h2_x", "h2_y", "h2_z"], "1/s", "Position reaching gain h2 (eq. 13)", kind.params.position.h2));
        v.extend(per_axis!(V, ["rho0_x", "rho0_y", "rho0_z"], "m/s2", "Constant part of the position switching gain rho (eq. 13)", kind.params.position.rho_constant));
        v.push(V::parameter("D_p", "", "Position exponent D of sig^D(e) (eq. 9)", |m| m.kind.params.position.d_exp, |m, x| m.kind.params.position.d_exp = x).min(1e-6));
        v.push(V::parameter("I_p", "", "Position exponent I of |e|^I (eq. 9)", |m| m.kind.params.position.i_exp, |m, x| m.kind.params.position.i_exp = x).min(1e-6));
        v.push(V::parameter("boundary_layer_p", "m/s", "Position boundary layer of sat(S) (0 = sign, the paper)", |m| m.kind.params.position.boundary_layer, |m, x| m.kind.params.position.boundary_layer = x).min(0.0));
        v.extend(per_axis!(V, ["c1_phi", "c1_theta", "c1_psi"], "", "Attitude surface gain c1 (eq. 21)", kind.params.attitude.c1));
        v.extend(per_axis!(V, ["c2_phi", "c2_theta", "c2_psi"], "", "Attitude surface gain c2 (eq. 21)", kind.params.attitude.c2));
        v.extend(per_axis!(V, ["h1_phi", "h1_theta", "h1_psi"], "rad/s2", "Attitude reaching gain h1 (eq. 23)", kind.params.attitude.h1));
        v.extend(per_axis!(V, ["h2_phi", "h2_theta", "h2_psi"], "1/s", "Attitude reaching gain h2 (eq. 23)", kind.params.attitude.h2));
        v.extend(per_axis!(V, ["rho0_phi", "rho0_theta", "rho0_psi"], "rad/s2", "Constant part of the attitude switching gain rho (eq. 23)", kind.params.attitude.rho_constant));
        v.push(V::parameter("D_a", "", "Attitude exponent D (eq. 21)", |m| m.kind.params.attitude.d_exp, |m, x| m.kind.params.attitude.d_exp = x).min(1e-6));
        v.push(V::parameter("I_a", "", "Attitude exponent I (eq. 21)", |m| m.kind.params.attitude.i_exp, |m, x| m.kind.params.attitude.i_exp = x).min(1e-6));
        v.push(V::parameter("boundary_layer_a", "rad/s", "Attitude boundary layer of sat(S) (0 = sign, the paper)", |m| m.kind.params.attitude.boundary_layer, |m, x| m.kind.params.attitude.boundary_layer = x).min(0.0));
        v.push(V::integer_parameter("surface_reading", "Reading of eq. (9)/(21): 0 = sign(e) outside the integral (as printed), 1 = inside (default, see README)", |m| match m.kind.params.surface_reading { SurfaceReading::SignOutside => 0, SurfaceReading::SignInside => 1 }, |m, x| m.kind.params.surface_reading = if x == 0 { SurfaceReading::SignOutside } else { SurfaceReading::SignInside }).int_range(0, 1));
        v.push(V::integer_parameter("t2_reading", "Reading of T2 in eq. (12)/(23): 0 = as printed, 1 = exact derivative of the surface term (default)", |m| match m.kind.params.t2_reading { T2Reading::AsPrinted => 0, T2Reading::ExactDerivative => 1 }, |m, x| m.kind.params.t2_reading = if x == 0 { T2Reading::AsPrinted } else { T2Reading::ExactDerivative }).int_range(0, 1));
        v.push(V::integer_parameter("rho_source", "Switching gain rho: 0 = from the F_cd/tau_cd inputs (low-passed), 1 = constant rho0_*", |m| match m.kind.params.rho_source { RhoSource::Disturbance => 0, RhoSource::Constant => 1 }, |m, x| m.kind.params.rho_source = if x == 0 { RhoSource::Disturbance } else { RhoSource::Constant }).int_range(0, 1));
        v.push(V::parameter("rho_scale", "", "Factor on the measured disturbance in rho", |m| m.kind.params.rho_scale, |m, x| m.kind.params.rho_scale = x).min(0.0));
        v.push(V::parameter("disturbance_filter_tau", "s", "Low-pass time constant on F_cd/tau_cd before they become rho (0 = none)", |m| m.kind.params.disturbance_filter_time_constant, |m, x| m.kind.params.disturbance_filter_time_constant = x).min(0.0));
        v.extend(per_axis!(V, ["J_xx", "J_yy", "J_zz"], "kg.m2", "UAV inertia diagonal used by the controller", kind.params.inertia_body));
        v.push(V::parameter("command_filter_omega", "rad/s", "Natural frequency of the attitude command filter", |m| m.kind.params.command_filter.natural_frequency, |m, x| m.kind.params.command_filter.natural_frequency = x).min(1e-3));
        v.push(V::parameter("command_filter_zeta", "", "Damping ratio of the attitude command filter", |m| m.kind.params.command_filter.damping, |m, x| m.kind.params.command_filter.damping = x).min(1e-3));
        v.extend(allocation_variables!(V, kind.params.allocation));
        v
    }};
}

impl ControllerKind for FoftsmcKind {
    type Law = Foftsmc;
    const IDENTIFIER: &'static str = "Foftsmc";
    const DESCRIPTION: &'static str =
        "Fractional-order fast terminal sliding mode controller (Zheng et al., eqs. 9-23) for the aerial manipulator";
    fn build(&self, h: f64) -> Result<Foftsmc, ParameterError> {
        Foftsmc::new(self.params, h)
    }
    fn law_variables() -> Vec<Variable<ControllerFmu<Self>>> {
        sliding_mode_gains!(Variable<ControllerFmu<FoftsmcKind>>, true)
    }
    fn built_from(&self, law: &Foftsmc, h: f64) -> bool {
        law.built_from(&self.params, h)
    }
}

impl ControllerKind for FtsmcKind {
    type Law = Foftsmc;
    const IDENTIFIER: &'static str = "Ftsmc";
    const DESCRIPTION: &'static str = "Fast terminal sliding mode controller: the integer-order limit (gamma1 = 1, gamma2 = 0) of Foftsmc, same gains";
    fn build(&self, h: f64) -> Result<Foftsmc, ParameterError> {
        Foftsmc::new(self.params, h)
    }
    fn law_variables() -> Vec<Variable<ControllerFmu<Self>>> {
        sliding_mode_gains!(Variable<ControllerFmu<FtsmcKind>>, false)
    }
    fn built_from(&self, law: &Foftsmc, h: f64) -> bool {
        law.built_from(&self.params, h)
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
    fn law_variables() -> Vec<Variable<ControllerFmu<Self>>> {
        type V = Variable<ControllerFmu<PidKind>>;
        let mut v: Vec<V> = Vec::new();
        v.extend(per_axis!(V, ["kp_x", "kp_y", "kp_z"], "1/s", "Position P gain", kind.params.kp_position));
        v.extend(per_axis!(V, ["kp_vx", "kp_vy", "kp_vz"], "1/s", "Velocity P gain", kind.params.kp_velocity));
        v.extend(per_axis!(V, ["ki_vx", "ki_vy", "ki_vz"], "1/s2", "Velocity I gain", kind.params.ki_velocity));
        v.extend(per_axis!(V, ["kd_vx", "kd_vy", "kd_vz"], "", "Velocity D gain", kind.params.kd_velocity));
        v.extend(per_axis!(
            V,
            ["v_int_limit_x", "v_int_limit_y", "v_int_limit_z"],
            "m/s2",
            "Anti-windup limit of the velocity integral",
            kind.params.velocity_integral_limit
        ));
        v.extend(per_axis!(V, ["kp_phi", "kp_theta", "kp_psi"], "1/s", "Attitude P gain", kind.params.kp_attitude));
        v.extend(per_axis!(
            V,
            ["kp_p", "kp_q", "kp_r"],
            "N.m.s",
            "Rate P gain (torque per rad/s)",
            kind.params.kp_rate
        ));
        v.extend(per_axis!(V, ["ki_p", "ki_q", "ki_r"], "N.m", "Rate I gain (torque per rad)", kind.params.ki_rate));
        v.extend(per_axis!(V, ["kd_p", "kd_q", "kd_r"], "", "Rate D gain (torque per rad/s2)", kind.params.kd_rate));
        v.extend(per_axis!(
            V,
            ["rate_int_limit_p", "rate_int_limit_q", "rate_int_limit_r"],
            "N.m",
            "Anti-windup limit of the rate integral",
            kind.params.rate_integral_limit
        ));
        v.push(
            V::parameter(
                "d_filter_tau",
                "s",
                "Time constant of the low-pass on every D term",
                |m| m.kind.params.d_filter_time_constant,
                |m, x| m.kind.params.d_filter_time_constant = x,
            )
            .min(0.0),
        );
        v.extend(allocation_variables!(V, kind.params.allocation));
        v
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
