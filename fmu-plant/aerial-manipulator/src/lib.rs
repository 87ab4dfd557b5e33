//! Aerial-manipulator plant: quadrotor (NED/FRD) + 4-DOF arm with prescribed joint motion,
//! coupled exactly through the mutable inertia parameters (Zheng et al., eqs. 1-8, 26, with
//! the corrections of docs/models.md, "The plant"). The physics is plain Rust; only [`fmu`], the
//! variable table, uses the version-neutral `fmi_core` (no FMI-version-specific crate).
//!
//! # API
//!
//! - [`Params`] (`Default` = paper values; includes the arm source [`ArmSource`] with
//!   [`ArmTrajectory`] / [`StartMode`], and the RK4 step `dt_internal`).
//! - [`InitialState`], [`BaseState`] (position/velocity world NED, quaternion
//!   `world_from_body`, `omega_body`), [`Inputs`] (thrust [N] along body -e3, body torque
//!   [N m]), [`JointMotion`] (`q, qd, qdd` of the 4 joints).
//! - [`Plant::new`]`(Params, InitialState) -> Result<Plant, PlantError>`
//! - [`Plant::step`]`(&mut self, t, h, &Inputs, Option<&JointMotion>) -> Result<(), PlantError>`
//!   advances from communication point `t` by `h` with `n = ceil(h / dt_internal)` equal
//!   classic RK4 sub-steps (split at trajectory breakpoints). `Some(joints)` exactly when
//!   the arm source is [`ArmSource::External`]. On error the plant is unchanged.
//! - Getters: [`Plant::position_world`], [`Plant::velocity_world`], [`Plant::euler_zyx`],
//!   [`Plant::omega_body`], [`Plant::joint_angles`], [`Plant::f_cd_world`],
//!   [`Plant::tau_cd_body`], [`Plant::r_oc_body`], [`Plant::momentum`], ... The
//!   dynamics-derived outputs are evaluated at the current state with the last inputs.
//! - Free functions: [`dynamics`] (the single dynamics evaluation: accelerations, `F_cd`,
//!   `tau_cd`, [`MutableInertia`]), built from [`arm_terms`] (configuration-only part,
//!   [`ArmTerms`]; [`arm_terms_reduced`] with a kept [`ReducedArm`]) and
//!   [`dynamics_with_arm_terms`] or [`stage_accelerations`] (base-state part, one RK4 stage);
//!   [`momentum`], [`momentum_conserving_jump`],
//!   [`arm_kinematics`], [`mutable_inertia`], [`euler_zyx_from_quaternion`],
//!   [`quaternion_from_euler_zyx`].
//!
//! The FMU adapter is [`fmu::AerialManipulatorFmu`] (an [`fmi_core::Model`], exported to FMI 2.0
//! and FMI 3.0 by the `fmu-plant` library).
//!
//! All types are `Clone + PartialEq + serde`: the FMU state is a clone of [`Plant`]. The
//! step path does not allocate (fixed-size nalgebra types only).
//!
//! Cost: the joint motion is a function of time only, so [`Plant::step`] computes the
//! configuration-dependent [`ArmTerms`] once per distinct stage time (RK4: `t + dt/2` and
//! `t + dt`; `t` is the previous step's end, kept in a derived-data cache that is not part of
//! the state) and each RK4 stage only the base-state-dependent right-hand side and a solve
//! with the cached factorisation. The arm terms themselves sum over a [`ReducedArm`]: the
//! links after the last moving joint (q3, q4 in eq. 26) are merged into one rigid body, kept
//! while the held joint angles do not change. Results equal the per-stage, link-by-link
//! evaluation up to round-off (same equations, regrouped sums; docs/models.md, "The plant").

#![deny(unsafe_code)]

pub mod attitude;
pub mod dynamics;
mod error;
pub mod fmu;
pub mod fmu_me;
pub mod inertia;
pub mod integrator;
pub mod joints;
pub mod kinematics;
pub mod params;
pub mod trajectory;

pub use attitude::{euler_zyx_from_quaternion, quaternion_from_euler_zyx};
pub use dynamics::{
    ArmTerms, BaseState, Derivatives, Inputs, Momentum, arm_terms, arm_terms_reduced, dynamics,
    dynamics_with_arm_terms, momentum, momentum_conserving_jump, stage_accelerations,
};
pub use error::{PlantError, PlantFmuError};
pub use inertia::{MutableInertia, mutable_inertia};
pub use joints::JointMotion;
pub use kinematics::{ArmKinematics, LinkKinematics, ReducedArm, arm_kinematics};
pub use params::{DhRow, Link, N_LINKS, Params};
pub use trajectory::{ArmSource, ArmTrajectory, JointSine, Piece, StartMode};

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Initial condition of the plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InitialState {
    /// Start time [s].
    pub time: f64,
    /// Base state at the start time.
    pub base: BaseState,
    /// Initial joint motion in [`ArmSource::External`] mode (ignored with a trajectory, whose
    /// joint motion follows from the time).
    pub external_joints: JointMotion,
}

impl Default for InitialState {
    /// `t = 0`, at rest at the origin, level; external joints at the nominal pose.
    fn default() -> Self {
        InitialState { time: 0.0, base: BaseState::default(), external_joints: JointMotion::nominal() }
    }
}

/// Largest number of RK4 sub-steps accepted in one call of [`Plant::step`].
const MAX_SUBSTEPS: f64 = 1e8;

/// The plant. All dynamic state lives in its fields; cloning it is saving the FMU state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    params: Params,
    /// Current time [s].
    time: f64,
    base: BaseState,
    /// Joint motion at `time`.
    joints: JointMotion,
    /// Inputs of the last step (zero initially).
    inputs: Inputs,
    /// Dynamics evaluated at (`base`, `joints`, `inputs`).
    derivatives: Derivatives,
    /// Arm terms of the last arm configuration the integrator used (normally `joints`, for
    /// the next step's first stage). Derived data, not state: see [`ArmCache`].
    #[serde(skip)]
    arm_cache: ArmCache,
}

/// One-entry cache of [`ArmTerms`], keyed by the bits of the [`JointMotion`] they were
/// computed from.
///
/// The arm terms are a deterministic function of `(params, joints)` and the parameters they
/// use (links, DH table, masses, `J_b`) never change after [`Plant::new`], so a hit returns
/// exactly the bits a recomputation would give. The cache is therefore not part of the state:
/// it is not serialized (a restored plant starts empty and recomputes on its first stage),
/// it compares equal regardless of content, and a clone may carry it or not without
/// changing any result; a restored state continues bit for bit.
#[derive(Clone, Default)]
struct ArmCache {
    /// False until filled (and after deserialization).
    valid: bool,
    /// The joint motion `terms` were computed from.
    key: JointMotion,
    terms: ArmTerms,
    /// The [`ReducedArm`] of the last miss: rebuilt only when the held joints change.
    reduced: Option<ReducedArm>,
}

impl PartialEq for ArmCache {
    /// Derived data: never makes two plants differ.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for ArmCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArmCache").field("valid", &self.valid).field("key", &self.key).finish_non_exhaustive()
    }
}

/// Bitwise equality (a hit must reproduce a recomputation exactly, so `-0.0 != 0.0` here).
#[inline]
fn same_bits(a: &JointMotion, b: &JointMotion) -> bool {
    let eq = |x: &[f64; N_LINKS], y: &[f64; N_LINKS]| x.iter().zip(y).all(|(u, v)| u.to_bits() == v.to_bits());
    eq(&a.q, &b.q) && eq(&a.qd, &b.qd) && eq(&a.qdd, &b.qdd)
}

impl ArmCache {
    /// Arm terms at `joints`, recomputed only when they differ (in bits) from the cached key.
    #[inline]
    fn get(&mut self, params: &Params, joints: &JointMotion) -> &ArmTerms {
        if !(self.valid && same_bits(&self.key, joints)) {
            let reduced = match &mut self.reduced {
                Some(kept) if kept.fits(joints) => kept,
                slot => slot.insert(ReducedArm::new(params, joints)),
            };
            self.terms = arm_terms_reduced(params, reduced, joints);
            self.key = *joints;
            self.valid = true;
        }
        &self.terms
    }

    /// Arm terms at `joints` if cached.
    fn peek(&self, joints: &JointMotion) -> Option<&ArmTerms> {
        (self.valid && same_bits(&self.key, joints)).then_some(&self.terms)
    }
}

impl Plant {
    /// Creates the plant after validating parameters and initial state.
    pub fn new(params: Params, init: InitialState) -> Result<Self, PlantError> {
        params.validate()?;
        if !init.time.is_finite() {
            return Err(PlantError::InitialNotFinite { quantity: "time", value: init.time.to_string() });
        }
        if !init.base.is_finite() {
            return Err(PlantError::InitialNotFinite { quantity: "base state", value: format!("{:?}", init.base) });
        }
        let joints = match &params.arm {
            ArmSource::Trajectory(tr) => tr.eval(init.time),
            ArmSource::External => {
                if !init.external_joints.is_finite() {
                    return Err(PlantError::InitialNotFinite {
                        quantity: "external joint motion",
                        value: format!("{:?}", init.external_joints),
                    });
                }
                init.external_joints
            }
        };
        let mut base = init.base;
        base.world_from_body.renormalize();
        let inputs = Inputs::default();
        let mut arm_cache = ArmCache::default();
        let derivatives = dynamics_with_arm_terms(&params, arm_cache.get(&params, &joints), &base, &inputs);
        Ok(Plant { params, time: init.time, base, joints, inputs, derivatives, arm_cache })
    }

    /// Advances the plant from communication point `t` [s] by `h` [s] > 0 with the inputs
    /// held constant over the step, using classic RK4 with `n = ceil(h / dt_internal)` equal
    /// sub-steps (see [`integrator::substeps`]); a step that crosses a trajectory breakpoint
    /// is split there. In [`StartMode::Impulse`] the momentum-conserving base velocity jump
    /// is applied when a step crosses `t0` (`t < t0 <= t + h`).
    ///
    /// `arm` must be `Some` exactly in [`ArmSource::External`] mode: the joint motion at `t`,
    /// extrapolated with constant `qdd` over the step.
    ///
    /// Errors (plant left unchanged): non-finite `t`, `h`, inputs or joint motion; `h <= 0`;
    /// mismatch between `arm` and the arm source; a state that becomes non-finite or exceeds
    /// the divergence guards of [`Params`].
    pub fn step(&mut self, t: f64, h: f64, inputs: &Inputs, arm: Option<&JointMotion>) -> Result<(), PlantError> {
        if !t.is_finite() {
            return Err(PlantError::CommunicationPointNotFinite { t });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::StepSizeNotPositive { h });
        }
        if h / self.params.dt_internal > MAX_SUBSTEPS {
            return Err(PlantError::TooManySubsteps {
                h,
                max_substeps: MAX_SUBSTEPS,
                dt_internal: self.params.dt_internal,
            });
        }
        inputs.check()?;
        let params = &self.params;
        let cache = &mut self.arm_cache;
        let t_end = t + h;
        let mut base = self.base;
        let joints_end = match (&params.arm, arm) {
            (ArmSource::Trajectory(tr), None) => {
                // Segment ends: breakpoints strictly inside (t, t_end), then t_end.
                let mut ends = [t_end; 3];
                let mut n_ends = 0;
                for bp in tr.breakpoints().into_iter().flatten() {
                    if t < bp && bp < t_end {
                        ends[n_ends] = bp;
                        n_ends += 1;
                    }
                }
                ends[..n_ends].sort_unstable_by(f64::total_cmp);
                ends[n_ends] = t_end;
                let mut ta = t;
                // (time, piece, joint motion) of the last stage, reused at t_end when it matches.
                let mut last_stage = None;
                for &tb in &ends[..=n_ends] {
                    let piece = tr.piece_at(0.5 * (ta + tb));
                    let (end_base, last) = integrate(params, cache, &base, ta, tb, inputs, |s| tr.eval_piece(s, piece));
                    base = end_base;
                    last_stage = Some((last.0, piece, last.1));
                    // eq. (26) start with a momentum-consistent impulse.
                    if tr.start == StartMode::Impulse && t < tr.t0 && tr.t0 == tb {
                        base = momentum_conserving_jump(
                            params,
                            &base,
                            &tr.eval_piece(tr.t0, Piece::Before),
                            &tr.eval_piece(tr.t0, Piece::After),
                        );
                    }
                    ta = tb;
                }
                match last_stage {
                    Some((s, piece, joints)) if s.to_bits() == t_end.to_bits() && tr.piece_at(t_end) == piece => joints,
                    _ => tr.eval(t_end),
                }
            }
            (ArmSource::External, Some(jm)) => {
                if !jm.is_finite() {
                    return Err(PlantError::JointMotionNotFinite { motion: format!("{jm:?}") });
                }
                base = integrate(params, cache, &base, t, t_end, inputs, |s| jm.extrapolate(s - t)).0;
                // `t_end - t` (not `h`): the offset the last stage used, so that its cached
                // arm terms serve the output evaluation below (they differ by round-off).
                jm.extrapolate(t_end - t)
            }
            (ArmSource::Trajectory(_), Some(_)) => {
                return Err(PlantError::UnexpectedJointMotion);
            }
            (ArmSource::External, None) => {
                return Err(PlantError::MissingJointMotion);
            }
        };
        // No renormalisation here: the last RK4 sub-step returns a normalised quaternion and
        // the impulse changes only the velocities.
        check_state(params, &base, t_end)?;
        // Output evaluation at t_end: its arm configuration is normally the last stage's, so
        // the cache hits (and keeps serving the next step's first stage).
        let derivatives = dynamics_with_arm_terms(params, cache.get(params, &joints_end), &base, inputs);
        // Straight-line `&` of the six tests (an iterator chain took about 118 instructions).
        let (a, wd) = (&derivatives.accel_world, &derivatives.omega_dot_body);
        if !(a.x.is_finite()
            & a.y.is_finite()
            & a.z.is_finite()
            & wd.x.is_finite()
            & wd.y.is_finite()
            & wd.z.is_finite())
        {
            return Err(PlantError::AccelerationsNotFinite { t: t_end });
        }
        self.time = t_end;
        self.base = base;
        self.joints = joints_end;
        self.inputs = *inputs;
        self.derivatives = derivatives;
        Ok(())
    }

    /// Dynamics at the current state with other inputs (does not change the plant).
    pub fn evaluate(&self, inputs: &Inputs) -> Derivatives {
        match self.arm_cache.peek(&self.joints) {
            Some(arm) => dynamics_with_arm_terms(&self.params, arm, &self.base, inputs),
            None => dynamics(&self.params, &self.base, &self.joints, inputs),
        }
    }

    /// Parameters.
    /// Changes the amplitudes and frequencies of the eq. (26) sines before the motion starts
    /// (`time < t0`): the past of the simulation does not depend on them, so the result equals
    /// a run that had them from the start. Anything else is an error.
    pub fn retune_arm_sines(&mut self, amplitudes: [f64; 4], omegas: [f64; 4]) -> Result<(), PlantError> {
        let ArmSource::Trajectory(trajectory) = &mut self.params.arm else {
            return Err(PlantError::RetuneWithoutTrajectory);
        };
        if self.time >= trajectory.t0 {
            return Err(PlantError::RetuneAfterStart { t0: trajectory.t0, time: self.time });
        }
        if amplitudes.iter().chain(&omegas).any(|v| !v.is_finite()) {
            return Err(PlantError::RetuneNotFinite { amplitudes, omegas });
        }
        for (joint, (a, w)) in trajectory.joints.iter_mut().zip(amplitudes.into_iter().zip(omegas)) {
            joint.amplitude = a;
            joint.omega = w;
        }
        Ok(())
    }

    pub fn params(&self) -> &Params {
        &self.params
    }
    /// Current time [s].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Base state.
    pub fn base_state(&self) -> &BaseState {
        &self.base
    }
    /// Position of `O`, world NED [m].
    pub fn position_world(&self) -> Vector3<f64> {
        self.base.position_world
    }
    /// Velocity of `O`, world NED [m/s].
    pub fn velocity_world(&self) -> Vector3<f64> {
        self.base.velocity_world
    }
    /// Attitude world_from_body.
    pub fn world_from_body(&self) -> UnitQuaternion<f64> {
        self.base.world_from_body
    }
    /// Euler ZYX `[phi, theta, psi]` (roll, pitch, yaw) [rad].
    pub fn euler_zyx(&self) -> Vector3<f64> {
        euler_zyx_from_quaternion(&self.base.world_from_body)
    }
    /// Body angular velocity `[p, q, r]`, body FRD [rad/s].
    pub fn omega_body(&self) -> Vector3<f64> {
        self.base.omega_body
    }
    /// Joint motion at the current time.
    pub fn joints(&self) -> &JointMotion {
        &self.joints
    }
    /// Joint angles `q1..q4` [rad].
    pub fn joint_angles(&self) -> [f64; N_LINKS] {
        self.joints.q
    }
    /// Inputs of the last step.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }
    /// Dynamics at the current state (last inputs).
    pub fn derivatives(&self) -> &Derivatives {
        &self.derivatives
    }
    /// Coupling force `F_cd`, world [N] (form 8).
    pub fn f_cd_world(&self) -> Vector3<f64> {
        self.derivatives.f_cd_world
    }
    /// Coupling torque `^B tau_cd`, body [N m] (form 8).
    pub fn tau_cd_body(&self) -> Vector3<f64> {
        self.derivatives.tau_cd_body
    }
    /// `^B r_oc`: `O` -> system COM, body [m].
    pub fn r_oc_body(&self) -> Vector3<f64> {
        self.derivatives.inertia.r_oc_body
    }
    /// Mutable inertia parameters at the current state.
    pub fn mutable_inertia(&self) -> &MutableInertia {
        &self.derivatives.inertia
    }
    /// Total linear momentum (world) and angular momentum about the world origin of UAV + arm.
    pub fn momentum(&self) -> Momentum {
        momentum(&self.params, &self.base, &self.joints)
    }
}

/// Integrates `[ta, tb]` with `substeps(tb - ta, dt_internal)` equal RK4 steps; `joints(s)`
/// gives the prescribed joint motion at time `s`. Returns the end state and the time and
/// joint motion of the last stage (normally `tb`, so the caller need not evaluate it again).
///
/// Arm-term cache: the joint motion depends on time only, so each stage looks its
/// [`ArmTerms`] up by stage time. RK4 evaluates at `ts`, `ts + dt/2` (k2 and k3, the same
/// bits), `ts + dt`; the next sub-step's `ts` is normally the same bits as this one's
/// `ts + dt`, and the first stage of the step normally hits the plant's cache filled by the
/// previous step's output evaluation (keyed by the joint motion itself, so a miss is only
/// slower). Per sub-step that is two [`arm_terms`] and two trajectory evaluations instead of
/// four of each; every stage still solves the exact 6x6 system (docs/models.md, "The plant") with
/// its own base state.
fn integrate(
    params: &Params,
    cache: &mut ArmCache,
    base: &BaseState,
    ta: f64,
    tb: f64,
    inputs: &Inputs,
    joints: impl Fn(f64) -> JointMotion,
) -> (BaseState, (f64, JointMotion)) {
    let n = integrator::substeps(tb - ta, params.dt_internal);
    let dt = (tb - ta) / n as f64;
    let mut x = *base;
    // The stage time whose joint motion (and arm terms, in `cache`) were computed last.
    let mut last: Option<(f64, JointMotion)> = None;
    for k in 0..n {
        let ts = ta + k as f64 * dt;
        x = integrator::rk4_step(&x, ts, dt, |s, b| {
            let arm = match &last {
                Some((time, _)) if time.to_bits() == s.to_bits() => &cache.terms,
                _ => {
                    let at_s = joints(s);
                    last = Some((s, at_s));
                    cache.get(params, &at_s)
                }
            };
            stage_accelerations(params, arm, b, inputs)
        });
    }
    // rk4_step evaluates at least once, so `last` is set.
    (x, last.unwrap_or_else(|| (ta, joints(ta))))
}

/// Finite and within the divergence guards.
fn check_state(params: &Params, base: &BaseState, t: f64) -> Result<(), PlantError> {
    let checks: [(&str, f64, f64); 3] = [
        ("|omega_body| [rad/s]", base.omega_body.norm(), params.max_rate),
        ("|velocity_world| [m/s]", base.velocity_world.norm(), params.max_speed),
        ("|position_world| [m]", base.position_world.norm(), params.max_distance),
    ];
    for (name, value, limit) in checks {
        if !value.is_finite() {
            return Err(PlantError::StateNotFinite { name, value, t });
        }
        if value > limit {
            return Err(PlantError::Diverged { name, value, limit, t });
        }
    }
    if !base.world_from_body.coords.iter().all(|x| x.is_finite()) {
        return Err(PlantError::AttitudeNotFinite { t });
    }
    Ok(())
}
