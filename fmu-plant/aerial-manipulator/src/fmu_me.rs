//! Model Exchange for the plant: the importer's solver integrates the same base dynamics the
//! Co-Simulation RK4 integrates ([`dynamics_with_arm_terms`] for the accelerations,
//! [`integrator::quaternion_rate`] for the attitude), with the arm's prescribed motion (eq. 26)
//! evaluated at the time the solver sets.
//!
//! Continuous states (13, in this order; the representation [`integrator::rk4_step`] uses):
//!
//! | states | meaning | unit | nominal |
//! |---|---|---|---|
//! | `state_x, state_y, state_z` | position of `O`, world NED | m | 1 |
//! | `state_vx, state_vy, state_vz` | velocity of `O`, world NED | m/s | 1 |
//! | `state_qw, state_qx, state_qy, state_qz` | quaternion world_from_body (not renormalised: `qdot = 1/2 q (x) (0, w)` keeps its norm) | 1 | 1 |
//! | `state_p, state_q, state_r` | body rates, FRD | rad/s | 1 |
//!
//! Their derivatives are the variables `der(state_x)` and so on.
//!
//! Discontinuities are time events, no event indicators (the only one is the start of eq. (26)
//! at `arm_t0`, a known time): with `arm_start_mode` 0 (paper) the joint rates jump at `arm_t0`,
//! so the right-hand side jumps; with 1 (impulse) the base velocity and body rates jump too, by
//! [`momentum_conserving_jump`], as in Co-Simulation. The time event switches the discrete
//! state [`ModelExchangeState::arm_started`]: before it the solver sees the motion before
//! `arm_t0` (the left limit at `arm_t0` itself). With 2 (blended) `q, qd, qdd` are continuous:
//! no event. External joint inputs (`arm_source` = 1) are continuous-time inputs.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use fmi_core::{ContinuousModel, EventUpdate, ModelError, Variable};

use crate::error::PlantFmuError;
use crate::fmu::{AerialManipulatorFmu, Outputs};
use crate::{
    ArmSource, BaseState, Derivatives, JointMotion, Piece, Plant, StartMode, dynamics_with_arm_terms, integrator,
    momentum_conserving_jump,
};

/// Number of continuous states.
pub const N_STATES: usize = 13;

/// The Model Exchange part of the FMU's data (unused by Co-Simulation).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelExchangeState {
    /// True in a Model Exchange instance after initialization: the state variables read `x`.
    pub active: bool,
    /// The continuous states as the solver set them (see the module table).
    pub x: [f64; N_STATES],
    /// Their derivatives at the last evaluation (current whenever the layer lets a getter read).
    pub dx: [f64; N_STATES],
    /// Discrete state: the time event at `arm_t0` has been handled (eq. 26 is moving).
    pub arm_started: bool,
}

type V = Variable<AerialManipulatorFmu>;

/// `(name, unit, description)` of each state and `(name, unit)` of its derivative.
const STATES: [(&str, &str, &str, &str, &str); N_STATES] = [
    ("state_x", "m", "ME state: position of O, world north (NED)", "der(state_x)", "m/s"),
    ("state_y", "m", "ME state: position of O, world east (NED)", "der(state_y)", "m/s"),
    ("state_z", "m", "ME state: position of O, world down (NED)", "der(state_z)", "m/s"),
    ("state_vx", "m/s", "ME state: velocity of O, world north (NED)", "der(state_vx)", "m/s2"),
    ("state_vy", "m/s", "ME state: velocity of O, world east (NED)", "der(state_vy)", "m/s2"),
    ("state_vz", "m/s", "ME state: velocity of O, world down (NED)", "der(state_vz)", "m/s2"),
    ("state_qw", "", "ME state: quaternion world_from_body, scalar part", "der(state_qw)", "1/s"),
    ("state_qx", "", "ME state: quaternion world_from_body, x part", "der(state_qx)", "1/s"),
    ("state_qy", "", "ME state: quaternion world_from_body, y part", "der(state_qy)", "1/s"),
    ("state_qz", "", "ME state: quaternion world_from_body, z part", "der(state_qz)", "1/s"),
    ("state_p", "rad/s", "ME state: body roll rate (FRD)", "der(state_p)", "rad/s2"),
    ("state_q", "rad/s", "ME state: body pitch rate (FRD)", "der(state_q)", "rad/s2"),
    ("state_r", "rad/s", "ME state: body yaw rate (FRD)", "der(state_r)", "rad/s2"),
];

/// `(state, derivative)` variable names in state-vector order.
const STATE_VARIABLES: &[(&str, &str)] = &{
    let mut pairs = [("", ""); N_STATES];
    let mut i = 0;
    while i < N_STATES {
        pairs[i] = (STATES[i].0, STATES[i].3);
        i += 1;
    }
    pairs
};

/// The state vector of a base state (the quaternion as stored: normalised).
fn pack(base: &BaseState) -> [f64; N_STATES] {
    let (p, v, w) = (base.position_world, base.velocity_world, base.omega_body);
    let q = base.world_from_body.quaternion();
    [p.x, p.y, p.z, v.x, v.y, v.z, q.w, q.i, q.j, q.k, w.x, w.y, w.z]
}

/// The raw quaternion of a state vector.
fn raw_quaternion(x: &[f64; N_STATES]) -> Quaternion<f64> {
    Quaternion::new(x[6], x[7], x[8], x[9])
}

/// `dx` from the state vector and one dynamics evaluation: `pdot = v`, `vdot = accel_world`,
/// `qdot = 1/2 q (x) (0, w)` (of the raw quaternion, as RK4), `wdot = omega_dot_body`.
fn state_derivative(x: &[f64; N_STATES], derivatives: &Derivatives) -> [f64; N_STATES] {
    let (a, wd) = (derivatives.accel_world, derivatives.omega_dot_body);
    let qd = integrator::quaternion_rate(&raw_quaternion(x), &Vector3::new(x[10], x[11], x[12]));
    [x[3], x[4], x[5], a.x, a.y, a.z, qd.w, qd.i, qd.j, qd.k, wd.x, wd.y, wd.z]
}

/// A state variable: in Model Exchange the solver's value, else the plant's.
fn state_value(m: &AerialManipulatorFmu, i: usize) -> f64 {
    if m.me_state.active {
        return m.me_state.x[i];
    }
    m.plant.as_ref().map_or(0.0, |plant| pack(plant.base_state())[i])
}

/// A derivative variable: in Model Exchange the last evaluation (kept current by the layer),
/// else one evaluation at the plant's state with the inputs held now.
fn derivative_value(m: &AerialManipulatorFmu, i: usize) -> f64 {
    if m.me_state.active {
        return m.me_state.dx[i];
    }
    m.plant.as_ref().map_or(0.0, |plant| state_derivative(&pack(plant.base_state()), &plant.evaluate(&m.inputs))[i])
}

/// The 26 local variables of the continuous states and their derivatives, appended after the
/// Co-Simulation variables (whose value references stay).
pub fn state_variables() -> Vec<V> {
    macro_rules! pair {
        ($vars:ident, $i:literal) => {{
            let (name, unit, description, derivative, derivative_unit) = STATES[$i];
            $vars.push(V::local(name, unit, description, |m| state_value(m, $i)));
            $vars.push(V::local(derivative, derivative_unit, "Time derivative of the ME state", |m| {
                derivative_value(m, $i)
            }));
        }};
    }
    let mut vars = Vec::with_capacity(2 * N_STATES);
    pair!(vars, 0);
    pair!(vars, 1);
    pair!(vars, 2);
    pair!(vars, 3);
    pair!(vars, 4);
    pair!(vars, 5);
    pair!(vars, 6);
    pair!(vars, 7);
    pair!(vars, 8);
    pair!(vars, 9);
    pair!(vars, 10);
    pair!(vars, 11);
    pair!(vars, 12);
    vars
}

/// Tolerance of a time event's time (an importer may land a few ulps before it).
fn event_tolerance(t: f64) -> f64 {
    1e-12 * t.abs().max(1.0)
}

impl AerialManipulatorFmu {
    fn plant_mut(&mut self) -> Result<&mut Plant, ModelError> {
        self.plant.as_mut().ok_or_else(|| ModelError::from(PlantFmuError::ModelExchangeNotInitialized))
    }

    /// The prescribed joint motion at `t` with the current discrete state.
    fn joints_at(&self, plant: &Plant, t: f64) -> JointMotion {
        match &plant.params().arm {
            ArmSource::Trajectory(tr) => {
                let piece = match tr.start {
                    StartMode::Blended { .. } => tr.piece_at(t),
                    StartMode::Paper | StartMode::Impulse if self.me_state.arm_started => Piece::After,
                    StartMode::Paper | StartMode::Impulse => Piece::Before,
                };
                tr.eval_piece(t, piece)
            }
            ArmSource::External => self.joint_inputs,
        }
    }

    /// One dynamics evaluation at the current time, states and inputs: `dx`, and the outputs.
    fn evaluate_model_exchange(&mut self) -> Result<(), ModelError> {
        let inputs = self.inputs;
        let x = self.me_state.x;
        let external = matches!(self.plant.as_ref().map(|p| &p.params().arm), Some(ArmSource::External));
        if external {
            let joints = self.joint_inputs;
            self.plant_mut()?.joints = joints;
        }
        let plant = self.plant.as_mut().ok_or_else(|| ModelError::from(PlantFmuError::ModelExchangeNotInitialized))?;
        let derivatives = dynamics_with_arm_terms(
            &plant.params,
            plant.arm_cache.get(&plant.params, &plant.joints),
            &plant.base,
            &inputs,
        );
        plant.inputs = inputs;
        plant.derivatives = derivatives;
        self.me_state.dx = state_derivative(&x, &derivatives);
        self.outputs = Outputs::of(plant, &derivatives);
        Ok(())
    }

    /// Tunable eq. (26) sines set in Event Mode take effect (before `arm_t0` only).
    fn retune_arm_sines(&mut self) -> Result<(), ModelError> {
        let wanted = (self.arm.joints.map(|j| j.amplitude), self.arm.joints.map(|j| j.omega));
        let plant = self.plant_mut()?;
        if let ArmSource::Trajectory(trajectory) = &plant.params().arm
            && wanted != (trajectory.joints.map(|j| j.amplitude), trajectory.joints.map(|j| j.omega))
        {
            plant.retune_arm_sines(wanted.0, wanted.1)?;
        }
        Ok(())
    }
}

impl ContinuousModel for AerialManipulatorFmu {
    const STATE_VARIABLES: &'static [(&'static str, &'static str)] = STATE_VARIABLES;

    fn enter_model_exchange(&mut self, start_time: f64) -> Result<(), ModelError> {
        let plant = self.plant_mut()?;
        let x = pack(&plant.base);
        // As Co-Simulation: a run that starts at or after arm_t0 starts with the arm moving
        // (and no impulse).
        let arm_started = match &plant.params().arm {
            ArmSource::Trajectory(tr) => start_time >= tr.t0,
            ArmSource::External => true,
        };
        self.me_state = ModelExchangeState { active: true, x, dx: [0.0; N_STATES], arm_started };
        self.evaluate_model_exchange()
    }

    fn set_time(&mut self, time: f64) -> Result<(), ModelError> {
        let plant = self.plant.as_ref().ok_or_else(|| ModelError::from(PlantFmuError::ModelExchangeNotInitialized))?;
        let joints = self.joints_at(plant, time);
        let plant = self.plant_mut()?;
        plant.time = time;
        plant.joints = joints;
        Ok(())
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.me_state.x);
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let mut states = [0.0; N_STATES];
        states.copy_from_slice(x);
        let q = raw_quaternion(&states);
        if q.norm().is_nan() || q.norm() <= 1e-6 {
            return Err(PlantFmuError::ZeroQuaternion(q.coords).into());
        }
        let plant = self.plant_mut()?;
        plant.base = BaseState {
            position_world: Vector3::new(states[0], states[1], states[2]),
            velocity_world: Vector3::new(states[3], states[4], states[5]),
            world_from_body: UnitQuaternion::new_normalize(q),
            omega_body: Vector3::new(states[10], states[11], states[12]),
        };
        self.me_state.x = states;
        Ok(())
    }

    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        self.evaluate_model_exchange()?;
        dx.copy_from_slice(&self.me_state.dx);
        Ok(())
    }

    fn update_outputs(&mut self) -> Result<(), ModelError> {
        self.evaluate_model_exchange()
    }

    fn nominals(&self, nominals: &mut [f64]) {
        // Metres, m/s, a unit quaternion, rad/s: all of order one in flight.
        nominals.fill(1.0);
    }

    fn next_time_event(&self) -> Option<f64> {
        let plant = self.plant.as_ref()?;
        match &plant.params().arm {
            ArmSource::Trajectory(tr)
                if self.me_state.active
                    && !self.me_state.arm_started
                    && matches!(tr.start, StartMode::Paper | StartMode::Impulse) =>
            {
                Some(tr.t0)
            }
            _ => None,
        }
    }

    fn time_event(&mut self, time: f64) -> Result<EventUpdate, ModelError> {
        self.retune_arm_sines()?;
        let mut continuous_states_changed = false;
        if let Some(t0) = self.next_time_event()
            && time >= t0 - event_tolerance(t0)
        {
            self.me_state.arm_started = true;
            let plant = self.plant_mut()?;
            if let ArmSource::Trajectory(tr) = plant.params().arm
                && tr.start == StartMode::Impulse
            {
                // The momentum-consistent start of eq. (26), as the Co-Simulation step applies it.
                let before = tr.eval_piece(tr.t0, Piece::Before);
                let after = tr.eval_piece(tr.t0, Piece::After);
                let base = momentum_conserving_jump(&plant.params, &plant.base, &before, &after);
                plant.base = base;
                let jumped = pack(&base);
                for i in [3, 4, 5, 10, 11, 12] {
                    self.me_state.x[i] = jumped[i];
                }
                continuous_states_changed = true;
            }
        }
        self.set_time(time)?;
        Ok(EventUpdate { continuous_states_changed, next_event_time: self.next_time_event() })
    }
}
