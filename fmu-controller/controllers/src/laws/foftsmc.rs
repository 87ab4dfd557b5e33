//! Fractional-order fast terminal sliding mode control (paper section 3) and, with
//! `gamma1 = 1, gamma2 = 0`, its integer-order limit FTSMC.
//!
//! Per axis, with tracking error `e = x - x^r` and `edot = xdot - xdot^r` (10)/(22),
//! `g1 = c1 sig^D(e)` and `g2 = c2 |e|^I` (or `c2 sig^I(e)`, see [`SurfaceReading`]):
//!
//! ```text
//! S  = edot + I^{1-g1}[g1] + sign(e) I^{g2}[c2 |e|^I]          (9)/(21), SignOutside
//! S  = edot + I^{1-g1}[g1] +         I^{g2}[c2 sig^I(e)]       (9)/(21), SignInside
//! u  = xddot^r - D^{g1}[g1] - T2 - (h1 + rho + h2 |S|) sign(S)  (12)-(14)/(23)
//! T2 = edot I^{g2}[c2 I |e|^{I-1}]                              (12) AsPrinted
//! T2 = d/dt of the third term of S                              (12) ExactDerivative:
//!      sign(e) D^{1-g2}[c2 |e|^I]  or  D^{1-g2}[c2 sig^I(e)]
//! ```
//!
//! All operators are Grunwald-Letnikov at the sample period h (`D^{g}` is exactly the backward
//! difference of `I^{1-g}` in GL, so (9) and (11) agree). In the integer-order limit `I^0` is the
//! identity and `D^1` the backward difference, and S becomes the classical fast terminal surface
//! `edot + c1 sig^D(e) + c2 sig^I(e)`.
//!
//! Position loop: `u_p` (world NED, m/s^2) goes through [`crate::allocation`] to thrust and
//! `(phi_d, theta_d)`, which a [`CommandFilter`] turns into `Phi^r, Phidot^r, Phiddot^r`;
//! `psi^r` and its derivatives come from the reference. Attitude loop (21)-(23): `u_Phi` is an
//! Euler-angle acceleration (rad/s^2), mapped to torque with the exact kinematics
//! `tau = J_b (W u_Phi + Wdot Phidot) + omega x J_b omega` ([`crate::attitude`]); this is the
//! paper's `/lambda_a` in (23) done exactly.
//!
//! The singular factor `|e|^{I-1}` (I < 1) of the printed T2 is evaluated as
//! `max(|e|, singular_floor)^{I-1}`: bounded by `singular_floor^{I-1}`, identical to the
//! printed law whenever `|e| >= singular_floor`. The exact reading has no singular factor.

use crate::allocation::{AllocationParams, allocate};
use crate::attitude::EulerTrig;
use crate::command_filter::{CommandFilter, CommandFilterParams};
use crate::fractional::{BoundedGl, Kind, OperatorError};
use crate::pow::pow_pair;
use crate::{
    Command, Diagnostics, Disturbance, J_BODY_NOMINAL, Measurement, ParameterError, Reference, check_nonnegative,
    check_positive, sig_pair, sign, wrap_angle,
};

/// Reading of the third term of the surface (9)/(21): where the `e^chi = sign(e)` factor sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SurfaceReading {
    /// As printed: `sign(e) I^{gamma2}[c2 |e|^I]` (the integral has a sign-free integrand;
    /// the term jumps when e changes sign).
    SignOutside,
    /// `I^{gamma2}[c2 sig^I(e)]`: continuous in time, odd in e.
    SignInside,
}

/// Reading of `T2`, the derivative of the third term of S, in (11)-(12) and (23).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum T2Reading {
    /// As printed: `edot I^{gamma2}[c2 I |e|^{I-1}]` (exact only for gamma2 = 0).
    AsPrinted,
    /// The GL derivative of the surface term: `D^{1-gamma2}` of its integrand (times sign(e)
    /// for [`SurfaceReading::SignOutside`], whose jumps at e = 0 are not differentiated).
    ExactDerivative,
}

/// Where the switching gain `rho` of (13)/(23) comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum RhoSource {
    /// `rho = rho_scale * |coupling disturbance as acceleration| + rho_constant` per axis:
    /// `|F_cd,i| / m_UAM` (position) and `|(W^{-1} J_b^{-1} tau_cd)_i|` (attitude), where the
    /// signed disturbance inputs first pass a first-order low-pass (time constant
    /// `disturbance_filter_time_constant`).
    ///
    /// Why the low-pass: the plant's `F_cd`/`tau_cd` contain acceleration-dependent terms
    /// (`-I_m^o omegadot`, `m_m omegadot x r_oc1`, ...) evaluated with the previous command.
    /// Fed back unfiltered as the switching gain they close an algebraic loop through the
    /// sign-switching command: on the exact plant this gave +-52 N m step-to-step torque
    /// chatter and 0.26 m altitude error. The chatter alternates in sign every sample, so
    /// filtering the *signed* values (then taking |.|) removes it while keeping the slowly
    /// varying physical coupling (the arm's gravity moment).
    Disturbance,
    /// `rho = rho_constant` (a known bound; the disturbance input is ignored).
    Constant,
}

/// Gains of one loop (three axes). Units are given for the position loop (e in m); for the
/// attitude loop read rad for m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SurfaceGains {
    /// `gamma1` in [0, 1]: order of `D^{gamma1}` in (11)-(12) (the surface integrates
    /// `I^{1-gamma1}`), dimensionless. Paper: 0.4 (position), 0.2 (attitude); FTSMC: 1.
    pub gamma1: f64,
    /// `gamma2` in [0, 1]: order of `I^{gamma2}` in (9), dimensionless. Paper: 0.6 (position),
    /// 0.8 (attitude); FTSMC: 0.
    pub gamma2: f64,
    /// `c1` per axis, in `m^(1-D) s^(gamma1-2)` (so that its term of S is in m/s).
    pub c1: [f64; 3],
    /// `c2` per axis, in `m^(1-I) s^(-1-gamma2)`.
    pub c2: [f64; 3],
    /// Exponent `D` of `sig^D(e)` (paper: D in (1, 2)), dimensionless.
    pub d_exp: f64,
    /// Exponent `I` of `|e|^I` (I in (0, 1) gives the terminal behaviour), dimensionless.
    pub i_exp: f64,
    /// Constant reaching gain `h1 > 0` per axis, m/s^2.
    pub h1: [f64; 3],
    /// Proportional reaching gain `h2 > 0` per axis, 1/s.
    pub h2: [f64; 3],
    /// Constant part of the switching gain `rho` per axis, m/s^2.
    pub rho_constant: [f64; 3],
    /// Boundary-layer width `phi_b` of `sat(S/phi_b)` in place of `sign(S)` in the reaching law,
    /// m/s; 0 = the paper's `sign(S)`.
    pub boundary_layer: f64,
    /// Floor on `|e|` in the singular factor `|e|^{I-1}` of the printed T2, m.
    pub singular_floor: f64,
}

impl SurfaceGains {
    /// Position loop defaults: docs/models.md, "The controllers" starting values and the paper's orders,
    /// except `h1` (see the comment in the body).
    pub fn position_default() -> Self {
        Self {
            gamma1: 0.4,
            gamma2: 0.6,
            c1: [1.5; 3],
            c2: [1.0; 3],
            d_exp: 1.5,
            i_exp: 0.7,
            // The suggested starting value is 0.2; lowered by closed-loop evidence: with sign(S) the
            // position relay and the inner-loop lag form a limit cycle whose tilt amplitude is
            // about h1/g (0.2 -> 20 mrad square wave in theta_d). 0.02 keeps finite-time
            // reaching and cut the attitude errors 3-7x on both plants.
            h1: [0.02; 3],
            h2: [2.0; 3],
            rho_constant: [0.0; 3],
            boundary_layer: 0.0,
            singular_floor: 1e-3,
        }
    }

    /// Attitude loop starting values (docs/models.md, "The controllers", paper orders).
    pub fn attitude_default() -> Self {
        Self {
            gamma1: 0.2,
            gamma2: 0.8,
            c1: [10.0; 3],
            c2: [5.0; 3],
            d_exp: 1.5,
            i_exp: 0.7,
            h1: [1.0; 3],
            h2: [10.0; 3],
            rho_constant: [0.0; 3],
            boundary_layer: 0.0,
            singular_floor: 1e-3,
        }
    }

    fn validate(&self, name: &str) -> Result<(), ParameterError> {
        for (field, v) in [("gamma1", self.gamma1), ("gamma2", self.gamma2)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(ParameterError::OutsideUnitInterval { name: format!("{name}.{field}"), value: v });
            }
        }
        check_positive(&format!("{name}.d_exp"), self.d_exp)?;
        check_positive(&format!("{name}.i_exp"), self.i_exp)?;
        for i in 0..3 {
            check_nonnegative(&format!("{name}.c1[{i}]"), self.c1[i])?;
            check_nonnegative(&format!("{name}.c2[{i}]"), self.c2[i])?;
            check_nonnegative(&format!("{name}.h1[{i}]"), self.h1[i])?;
            check_nonnegative(&format!("{name}.h2[{i}]"), self.h2[i])?;
            check_nonnegative(&format!("{name}.rho_constant[{i}]"), self.rho_constant[i])?;
        }
        check_nonnegative(&format!("{name}.boundary_layer"), self.boundary_layer)?;
        check_positive(&format!("{name}.singular_floor"), self.singular_floor)?;
        Ok(())
    }
}

/// Parameters of [`Foftsmc`]. `Default` = the paper's FOFTSMC; [`FoftsmcParams::ftsmc`] = FTSMC.
///
/// Default readings: [`SurfaceReading::SignInside`] with [`T2Reading::ExactDerivative`].
/// Evidence (tests `paper_scenario_readings_of_eq9_and_eq12` and
/// `readings_of_eq9_and_eq12_on_minimal_plant`, 40 s paper scenario on the exact plant):
/// SignOutside/Exact is the worst (sign(e) jumps are not differentiated: 105 mrad pitch,
/// 8 mm x); SignOutside/AsPrinted has 11 mrad pitch; the two SignInside readings are close
/// (about 0.7 mrad, 0.01 mm), Exact having the lower x/z RMS. Exact is also the consistent
/// one: in GL, `D^{1-g2}` is exactly the backward difference of `I^{g2}`, so (12) is the true
/// derivative of (9); it has no singular `|e|^{I-1}` factor, and it avoids the printed T2's
/// memory `I^{g2}[|e|^{I-1}]` of a positive quantity, which grows like `t^{g2}` forever.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FoftsmcParams {
    /// Position loop (9)-(14), axes x, y, z (world NED).
    pub position: SurfaceGains,
    /// Attitude loop (21)-(23), axes phi, theta, psi.
    pub attitude: SurfaceGains,
    /// Reading of the sign factor in (9)/(21).
    pub surface_reading: SurfaceReading,
    /// Reading of T2 in (12)/(23).
    pub t2_reading: T2Reading,
    /// Source of `rho` in (13)/(23).
    pub rho_source: RhoSource,
    /// Factor on the measured disturbance in `rho` (>= 1 adds margin), dimensionless.
    pub rho_scale: f64,
    /// Time constant of the first-order low-pass on the disturbance inputs before they
    /// become `rho` ([`RhoSource::Disturbance`]), s; 0 = unfiltered.
    pub disturbance_filter_time_constant: f64,
    /// Diagonal of the UAV inertia `J_b` used by the controller, kg m^2.
    pub inertia_body: [f64; 3],
    /// Mass, gravity, tilt and thrust limits.
    pub allocation: AllocationParams,
    /// Command filter producing `Phi^r, Phidot^r, Phiddot^r` from `(phi_d, theta_d)`.
    pub command_filter: CommandFilterParams,
}

impl Default for FoftsmcParams {
    fn default() -> Self {
        Self {
            position: SurfaceGains::position_default(),
            attitude: SurfaceGains::attitude_default(),
            surface_reading: SurfaceReading::SignInside,
            t2_reading: T2Reading::ExactDerivative,
            rho_source: RhoSource::Disturbance,
            rho_scale: 1.0,
            disturbance_filter_time_constant: 0.05,
            inertia_body: J_BODY_NOMINAL,
            allocation: AllocationParams::default(),
            command_filter: CommandFilterParams::default(),
        }
    }
}

impl FoftsmcParams {
    /// The FTSMC baseline: the same law and gains with integer orders `gamma1 = 1, gamma2 = 0`.
    pub fn ftsmc() -> Self {
        Self::default().with_integer_orders()
    }

    /// These parameters with `gamma1 = 1, gamma2 = 0` in both loops (everything else kept).
    pub fn with_integer_orders(mut self) -> Self {
        for g in [&mut self.position, &mut self.attitude] {
            g.gamma1 = 1.0;
            g.gamma2 = 0.0;
        }
        self
    }

    /// Checks every field; the error names the field and its value.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.position.validate("position")?;
        self.attitude.validate("attitude")?;
        check_nonnegative("rho_scale", self.rho_scale)?;
        check_nonnegative("disturbance_filter_time_constant", self.disturbance_filter_time_constant)?;
        for i in 0..3 {
            check_positive(&format!("inertia_body[{i}]"), self.inertia_body[i])?;
        }
        self.allocation.validate()
    }
}

/// The fractional operators of one sliding surface, one operator per axis and term.
///
/// The derivatives in (12) come from the integrals of (9) without operators of their own: in
/// Grunwald-Letnikov form the binomial series compose exactly, `(1 - z^-1)^g1 =
/// (1 - z^-1) (1 - z^-1)^-(1-g1)`, so `D^{gamma1}[g1]` is the backward difference of
/// `I^{1-gamma1}[g1]` divided by h, and `D^{1-gamma2}[g2]` (exact T2) that of `I^{gamma2}[g2]`.
/// This makes (12) the exact discrete derivative of (9) and halves the cost.
///
/// When moreover `1 - gamma1 = gamma2` (the paper's orders in both loops), the sign factor is
/// inside the integral and T2 is the exact derivative, the second and third terms of (9) are
/// one integral by linearity, `I^{gamma2}[g1 + g2]`, and the fractional part of (12) is its
/// backward difference: `int_g1` then integrates `g1 + g2` and `int_g2` is `None`, which
/// halves the cost again (the result differs from two integrals only by round-off).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Surface {
    /// `I^{1-gamma1}[g1]`, the second term of S (9); `I^{gamma2}[g1 + g2]` when merged.
    int_g1: Axes,
    /// `I^{gamma2}[g2]`, the third term of S (9); `None` when merged into `int_g1`.
    int_g2: Option<Axes>,
    /// For the printed T2 (12) only: `I^{gamma2}[c2 I |e|^{I-1}]`.
    t2_as_printed: Option<Axes>,
    /// The previous outputs of `int_g1` and `int_g2` (0 before the first sample).
    previous_int_g1: [f64; 3],
    previous_int_g2: [f64; 3],
    /// Sample period h [s].
    h: f64,
}

/// One fractional integral per axis (x/y/z or phi/theta/psi), all of the same order.
type Axes = [BoundedGl; 3];

/// Pushes the samples `u` of the three axes, returns their outputs.
fn step_axes(ops: &mut Axes, u: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| ops[i].step(u[i]))
}

/// What a surface returns, per axis.
struct SurfaceOutput {
    /// Sliding variables S (9).
    s: [f64; 3],
    /// `D^{gamma1}[g1] + T2`, the fractional part of the equivalent control (12).
    fractional_terms: [f64; 3],
}

impl Surface {
    fn new(g: &SurfaceGains, surface: SurfaceReading, t2: T2Reading, h: f64) -> Result<Self, OperatorError> {
        let op = |order: f64| -> Result<Axes, OperatorError> {
            let axis = || BoundedGl::new(Kind::Integral, order, h);
            Ok([axis()?, axis()?, axis()?])
        };
        let merged =
            surface == SurfaceReading::SignInside && t2 == T2Reading::ExactDerivative && 1.0 - g.gamma1 == g.gamma2;
        Ok(Self {
            int_g1: op(1.0 - g.gamma1)?,
            int_g2: if merged { None } else { Some(op(g.gamma2)?) },
            t2_as_printed: match t2 {
                T2Reading::AsPrinted => Some(op(g.gamma2)?),
                T2Reading::ExactDerivative => None,
            },
            previous_int_g1: [0.0; 3],
            previous_int_g2: [0.0; 3],
            h,
        })
    }

    /// Whether the operators are those [`Surface::new`] builds from these parameters (for a
    /// restored state).
    fn built_from(&self, g: &SurfaceGains, surface: SurfaceReading, t2: T2Reading, h: f64) -> bool {
        let same = |a: &Axes, b: &Axes| {
            a.iter().zip(b).all(|(a, b)| {
                (a.kind(), a.order(), a.sample_period(), a.config())
                    == (b.kind(), b.order(), b.sample_period(), b.config())
            })
        };
        let same_option = |a: &Option<Axes>, b: &Option<Axes>| match (a, b) {
            (None, None) => true,
            (Some(a), Some(b)) => same(a, b),
            _ => false,
        };
        Surface::new(g, surface, t2, h).is_ok_and(|fresh| {
            fresh.h == self.h
                && same(&fresh.int_g1, &self.int_g1)
                && same_option(&fresh.int_g2, &self.int_g2)
                && same_option(&fresh.t2_as_printed, &self.t2_as_printed)
        })
    }

    fn reset(&mut self) {
        let optional = self.int_g2.iter_mut().chain(self.t2_as_printed.iter_mut());
        for op in self.int_g1.iter_mut().chain(optional.flatten()) {
            op.reset();
        }
        self.previous_int_g1 = [0.0; 3];
        self.previous_int_g2 = [0.0; 3];
    }

    /// One sample of the three axes with errors `e` and their rates `edot`.
    fn step(&mut self, g: &SurfaceGains, surface: SurfaceReading, e: [f64; 3], edot: [f64; 3]) -> SurfaceOutput {
        // sig^D(e) and |e|^I or sig^I(e): one logarithm of |e| for both powers (same bits).
        let (g1, g2): ([f64; 3], [f64; 3]) = match surface {
            SurfaceReading::SignOutside => {
                let p: [(f64, f64); 3] = std::array::from_fn(|i| {
                    let (d, i_pow) = pow_pair(e[i].abs(), g.d_exp, g.i_exp);
                    (if e[i] == 0.0 { 0.0 } else { d * sign(e[i]) }, i_pow)
                });
                (std::array::from_fn(|i| g.c1[i] * p[i].0), std::array::from_fn(|i| g.c2[i] * p[i].1))
            }
            SurfaceReading::SignInside => {
                let p: [(f64, f64); 3] = std::array::from_fn(|i| sig_pair(e[i], g.d_exp, g.i_exp));
                (std::array::from_fn(|i| g.c1[i] * p[i].0), std::array::from_fn(|i| g.c2[i] * p[i].1))
            }
        };
        let Some(op_g2) = self.int_g2.as_mut() else {
            // Merged: S = edot + I^{gamma2}[g1 + g2] (9), and (12) its backward difference.
            let int = step_axes(&mut self.int_g1, std::array::from_fn(|i| g1[i] + g2[i]));
            let output = SurfaceOutput {
                s: std::array::from_fn(|i| edot[i] + int[i]),
                fractional_terms: std::array::from_fn(|i| (int[i] - self.previous_int_g1[i]) / self.h),
            };
            self.previous_int_g1 = int;
            return output;
        };
        let sign_factor: [f64; 3] = std::array::from_fn(|i| match surface {
            SurfaceReading::SignOutside => sign(e[i]),
            SurfaceReading::SignInside => 1.0,
        });
        let int_g1 = step_axes(&mut self.int_g1, g1);
        let int_g2 = step_axes(op_g2, g2);
        let printed_t2 = self.t2_as_printed.as_mut().map(|op| {
            let singular = e.map(|e| libm::pow(e.abs().max(g.singular_floor), g.i_exp - 1.0));
            step_axes(op, std::array::from_fn(|i| g.c2[i] * g.i_exp * singular[i]))
        });
        let output = SurfaceOutput {
            // (9): S = edot + I^{1-gamma1}[g1] + (sign(e)) I^{gamma2}[g2]
            s: std::array::from_fn(|i| edot[i] + int_g1[i] + sign_factor[i] * int_g2[i]),
            // (12): D^{gamma1}[g1] + T2, the derivatives as backward differences of the integrals.
            fractional_terms: std::array::from_fn(|i| {
                let d_g1 = (int_g1[i] - self.previous_int_g1[i]) / self.h;
                let t2_value = match printed_t2 {
                    Some(int_t2) => edot[i] * int_t2[i],
                    None => sign_factor[i] * (int_g2[i] - self.previous_int_g2[i]) / self.h,
                };
                d_g1 + t2_value
            }),
        };
        self.previous_int_g1 = int_g1;
        self.previous_int_g2 = int_g2;
        output
    }
}

/// Reaching law (13)/(23): `-(h1 + rho + h2 |S|) sign(S)`, or `sat(S / boundary_layer)`.
#[inline]
fn reaching(g: &SurfaceGains, i: usize, s: f64, rho: f64) -> f64 {
    let switch = if g.boundary_layer > 0.0 { (s / g.boundary_layer).clamp(-1.0, 1.0) } else { sign(s) };
    -(g.h1[i] + rho + g.h2[i] * s.abs()) * switch
}

/// The FOFTSMC / FTSMC controller. All dynamic state is in fields (fractional memories and
/// command filters), so a clone or a serde round trip is a complete snapshot.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Foftsmc {
    params: FoftsmcParams,
    /// Sample period h, s.
    h: f64,
    /// Position surface, axes x/y/z (world NED).
    position: Surface,
    /// Attitude surface, axes phi/theta/psi.
    attitude: Surface,
    /// Command filters for `phi_d` and `theta_d`.
    filter_roll: CommandFilter,
    filter_pitch: CommandFilter,
    /// Low-passed disturbance inputs used for `rho`.
    disturbance_filter: DisturbanceFilter,
}

/// First-order low-pass `y_k = y_{k-1} + a (x_k - y_{k-1})`, `a = h / (T + h)` (backward
/// Euler), on the six signed disturbance components; the first sample initialises `y = x`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct DisturbanceFilter {
    /// `a = h / (T + h)`, dimensionless.
    gain: f64,
    /// Filtered `F_cd` (world), N.
    f_cd_world: [f64; 3],
    /// Filtered `tau_cd` (body), N m.
    tau_cd_body: [f64; 3],
    initialized: bool,
}

impl DisturbanceFilter {
    fn new(time_constant: f64, h: f64) -> Self {
        Self { gain: h / (time_constant + h), f_cd_world: [0.0; 3], tau_cd_body: [0.0; 3], initialized: false }
    }

    fn step(&mut self, d: &Disturbance) -> Disturbance {
        if !self.initialized {
            self.f_cd_world = d.f_cd_world;
            self.tau_cd_body = d.tau_cd_body;
            self.initialized = true;
        } else {
            for i in 0..3 {
                self.f_cd_world[i] += self.gain * (d.f_cd_world[i] - self.f_cd_world[i]);
                self.tau_cd_body[i] += self.gain * (d.tau_cd_body[i] - self.tau_cd_body[i]);
            }
        }
        Disturbance { f_cd_world: self.f_cd_world, tau_cd_body: self.tau_cd_body }
    }

    fn reset(&mut self) {
        self.f_cd_world = [0.0; 3];
        self.tau_cd_body = [0.0; 3];
        self.initialized = false;
    }
}

impl Foftsmc {
    /// Builds the controller for sample period `h` (s); `update` must then be called every h.
    pub fn new(params: FoftsmcParams, h: f64) -> Result<Self, ParameterError> {
        params.validate()?;
        check_positive("sample period h", h)?;
        let surface = |g: &SurfaceGains| Surface::new(g, params.surface_reading, params.t2_reading, h);
        Ok(Self {
            position: surface(&params.position)?,
            attitude: surface(&params.attitude)?,
            filter_roll: CommandFilter::new(params.command_filter, h)?,
            filter_pitch: CommandFilter::new(params.command_filter, h)?,
            disturbance_filter: DisturbanceFilter::new(params.disturbance_filter_time_constant, h),
            params,
            h,
        })
    }

    pub fn params(&self) -> &FoftsmcParams {
        &self.params
    }

    /// Sample period h, s.
    pub fn sample_period(&self) -> f64 {
        self.h
    }

    /// Whether this controller (restored from a serialized state) was built by `new` from
    /// `params` at the sample period `h`, its fractional operators included.
    pub fn built_from(&self, params: &FoftsmcParams, h: f64) -> bool {
        let (reading, t2) = (params.surface_reading, params.t2_reading);
        self.params == *params
            && self.h == h
            && self.position.built_from(&params.position, reading, t2, h)
            && self.attitude.built_from(&params.attitude, reading, t2, h)
    }

    /// Back to the state right after `new`.
    pub fn reset(&mut self) {
        self.position.reset();
        self.attitude.reset();
        self.filter_roll.reset();
        self.filter_pitch.reset();
        self.disturbance_filter.reset();
    }

    /// One control sample at time `t` (s).
    pub fn update(&mut self, _t: f64, m: &Measurement, r: &Reference, d: &Disturbance) -> Command {
        let d = &self.disturbance_filter.step(d);
        let p = &self.params;
        let mass = p.allocation.mass;
        let j = p.inertia_body;
        let disturbance_on = p.rho_source == RhoSource::Disturbance;

        // ---- position loop, eqs. (9)-(14), world NED ----
        let e: [f64; 3] = std::array::from_fn(|i| m.position_world[i] - r.position[i]); // (10)
        let edot: [f64; 3] = std::array::from_fn(|i| m.velocity_world[i] - r.velocity[i]);
        let out = self.position.step(&p.position, p.surface_reading, e, edot);
        let u_p: [f64; 3] = std::array::from_fn(|i| {
            let rho = p.position.rho_constant[i]
                + if disturbance_on { p.rho_scale * d.f_cd_world[i].abs() / mass } else { 0.0 };
            let u_c = r.acceleration[i] - out.fractional_terms[i]; // (12)
            let u_r = reaching(&p.position, i, out.s[i], rho); // (13)
            u_c + u_r // (14)
        });
        let s_p = out.s;

        // ---- allocation and command filter ----
        let alloc = allocate(&p.allocation, u_p, r.yaw);
        let roll = self.filter_roll.step(alloc.phi_d);
        let pitch = self.filter_pitch.step(alloc.theta_d);
        let euler_r = [roll.value, pitch.value, r.yaw];
        let euler_rate_r = [roll.rate, pitch.rate, r.yaw_rate];
        let euler_acc_r = [roll.acc, pitch.acc, r.yaw_acc];

        // ---- attitude loop, eqs. (21)-(23) ----
        let trig = EulerTrig::new(m.euler); // shared by the kinematic maps below
        let euler_rate = trig.euler_rates(m.omega_body);
        let rho_a = if disturbance_on {
            // Euler-acceleration disturbance W^{-1} J_b^{-1} tau_cd
            let body_acc = [d.tau_cd_body[0] / j[0], d.tau_cd_body[1] / j[1], d.tau_cd_body[2] / j[2]];
            trig.euler_rates(body_acc).map(|v| p.rho_scale * v.abs())
        } else {
            [0.0; 3]
        };
        let e: [f64; 3] = std::array::from_fn(|i| wrap_angle(m.euler[i] - euler_r[i])); // (22)
        let edot: [f64; 3] = std::array::from_fn(|i| euler_rate[i] - euler_rate_r[i]);
        let out = self.attitude.step(&p.attitude, p.surface_reading, e, edot);
        let u_a: [f64; 3] = std::array::from_fn(|i| {
            let rho = p.attitude.rho_constant[i] + rho_a[i];
            euler_acc_r[i] - out.fractional_terms[i] + reaching(&p.attitude, i, out.s[i], rho) // (23)
        });
        let s_a = out.s;
        // (23) divided by lambda_a, done exactly: tau = J_b (W u + Wdot Phidot) + w x J_b w
        let torque_body = trig.torque(j, m.omega_body, u_a);

        Command {
            thrust: alloc.thrust,
            torque_body,
            diagnostics: Diagnostics {
                euler_desired: [alloc.phi_d, alloc.theta_d, r.yaw],
                euler_reference: euler_r,
                u_position_world: u_p,
                s_position: s_p,
                s_attitude: s_a,
                tilt_limited: alloc.tilt_limited,
                thrust_limited: alloc.thrust_limited,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The merged surface (one integral of `g1 + g2`) equals the two integrals it replaces, up
    /// to round-off, on an error signal that crosses zero.
    #[test]
    fn merged_surface_equals_two_integrals() {
        let h = 1e-3;
        for g in [SurfaceGains::position_default(), SurfaceGains::attitude_default()] {
            let mut merged = Surface::new(&g, SurfaceReading::SignInside, T2Reading::ExactDerivative, h).unwrap();
            assert!(merged.int_g2.is_none(), "the paper's orders satisfy 1 - gamma1 = gamma2");
            let mut separate = merged.clone();
            separate.int_g2 = Some(std::array::from_fn(|_| BoundedGl::new(Kind::Integral, g.gamma2, h).unwrap()));
            let (mut max_s, mut max_f) = (0.0f64, 0.0f64);
            for k in 0..20_000 {
                let t = k as f64 * h;
                let e = [0.1 * libm::sin(1.3 * t), 0.05 * libm::cos(0.7 * t), 0.02 * libm::sin(2.1 * t) + 0.01];
                let edot = [0.13 * libm::cos(1.3 * t), -0.035 * libm::sin(0.7 * t), 0.042 * libm::cos(2.1 * t)];
                let a = merged.step(&g, SurfaceReading::SignInside, e, edot);
                let b = separate.step(&g, SurfaceReading::SignInside, e, edot);
                for i in 0..3 {
                    max_s = max_s.max((a.s[i] - b.s[i]).abs() / b.s[i].abs().max(1.0));
                    max_f = max_f.max((a.fractional_terms[i] - b.fractional_terms[i]).abs());
                }
            }
            // S is O(1); the fractional terms are backward differences (/h) of O(1) integrals.
            assert!(max_s < 1e-13, "S differs by {max_s:e}");
            assert!(max_f < 1e-10, "fractional terms differ by {max_f:e}");
        }
    }

    /// A restored controller is checked against its parameters, operators included.
    #[test]
    fn built_from_checks_the_operators() {
        let params = FoftsmcParams::default();
        let law = Foftsmc::new(params, 1e-3).unwrap();
        assert!(law.built_from(&params, 1e-3));
        assert!(!law.built_from(&params, 2e-3));
        let mut other = law.clone();
        let op = || BoundedGl::new(Kind::Integral, params.attitude.gamma2, 1e-3).unwrap();
        other.attitude.int_g2 = Some([op(), op(), op()]);
        assert!(!other.built_from(&params, 1e-3), "an unmerged surface where new() merges");
        let mut other = law.clone();
        other.position.int_g1[1] = BoundedGl::new(Kind::Integral, 0.5, 1e-3).unwrap();
        assert!(!other.built_from(&params, 1e-3), "a different order");
    }
}
