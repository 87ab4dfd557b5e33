//! Model Exchange: what a model adds to [`Model`] so that the importer's own solver integrates
//! it. A model without it is Co-Simulation only and unaffected.
//!
//! The model implements [`ContinuousModel`] and returns
//! `Some(ModelExchange::of::<Self>())` from [`Model::model_exchange`]; the layer then declares
//! `<ModelExchange>` beside `<CoSimulation>` and serves the ME calling sequence (both FMI
//! standards' names: EventMode, ContinuousTimeMode).

use crate::{Model, ModelError};

/// What `fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates` report after one event iteration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EventUpdate {
    /// The continuous states jumped (the solver must read them again and restart).
    pub continuous_states_changed: bool,
    /// The next time event after this one, if any.
    pub next_event_time: Option<f64>,
}

/// A model whose continuous states an external solver integrates.
///
/// The state vector has [`Self::STATE_VARIABLES`]`.len()` elements in that order. Between
/// events the model is a pure function of (time, states, inputs): `set_time` and
/// `set_continuous_states` only store, `derivatives` evaluates. Discontinuities are time
/// events only (no event indicators): the model names the next one in
/// [`Self::next_time_event`] and applies it in [`Self::time_event`].
pub trait ContinuousModel: Model {
    /// `(state variable, its derivative variable)` names, in state-vector order. Both are
    /// variables of [`Model::variables`]; the description derives `derivative=`,
    /// `<Derivatives>` and the InitialUnknowns from them.
    const STATE_VARIABLES: &'static [(&'static str, &'static str)];

    /// Called after [`Model::exit_initialization_mode`] when the instance is a Model
    /// Exchange one: set up the continuous states from the initialized model.
    fn enter_model_exchange(&mut self, start_time: f64) -> Result<(), ModelError>;

    /// The independent variable, as the solver sets it.
    fn set_time(&mut self, time: f64) -> Result<(), ModelError>;

    /// Writes the continuous states into `x` (`x.len()` is the number of states).
    fn continuous_states(&self, x: &mut [f64]);

    /// Stores the continuous states (`x.len()` is the number of states; finite, checked by
    /// the layer).
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError>;

    /// The state derivatives at the current time, states and inputs into `dx`. Also brings
    /// the outputs up to date (the same evaluation gives both). Must not allocate.
    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError>;

    /// Recomputes the outputs from the current time, states and inputs (the layer calls it
    /// before a read that follows a change, unless [`Self::derivatives`] ran in between).
    fn update_outputs(&mut self) -> Result<(), ModelError>;

    /// Nominal magnitudes of the states (the solver scales its error control with them).
    fn nominals(&self, nominals: &mut [f64]);

    /// The next time event strictly ahead of the discrete state (`None`: none).
    fn next_time_event(&self) -> Option<f64> {
        None
    }

    /// Event iteration at `time`: applies the time events that are due.
    fn time_event(&mut self, time: f64) -> Result<EventUpdate, ModelError> {
        let _ = time;
        Ok(EventUpdate { continuous_states_changed: false, next_event_time: self.next_time_event() })
    }
}

/// The [`ContinuousModel`] functions of `M` as plain pointers, so a [`Model`] can offer them
/// from [`Model::model_exchange`] without a trait bound on every user of `Model`.
pub struct ModelExchange<M> {
    pub state_variables: &'static [(&'static str, &'static str)],
    pub enter_model_exchange: fn(&mut M, f64) -> Result<(), ModelError>,
    pub set_time: fn(&mut M, f64) -> Result<(), ModelError>,
    pub continuous_states: fn(&M, &mut [f64]),
    pub set_continuous_states: fn(&mut M, &[f64]) -> Result<(), ModelError>,
    pub derivatives: fn(&mut M, &mut [f64]) -> Result<(), ModelError>,
    pub update_outputs: fn(&mut M) -> Result<(), ModelError>,
    pub nominals: fn(&M, &mut [f64]),
    pub next_time_event: fn(&M) -> Option<f64>,
    pub time_event: fn(&mut M, f64) -> Result<EventUpdate, ModelError>,
}

impl<M> Clone for ModelExchange<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for ModelExchange<M> {}

impl<M> std::fmt::Debug for ModelExchange<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ModelExchange").field("states", &self.state_variables.len()).finish_non_exhaustive()
    }
}

impl<M: ContinuousModel> ModelExchange<M> {
    pub const fn of() -> Self {
        ModelExchange {
            state_variables: M::STATE_VARIABLES,
            enter_model_exchange: M::enter_model_exchange,
            set_time: M::set_time,
            continuous_states: M::continuous_states,
            set_continuous_states: M::set_continuous_states,
            derivatives: M::derivatives,
            update_outputs: M::update_outputs,
            nominals: M::nominals,
            next_time_event: M::next_time_event,
            time_event: M::time_event,
        }
    }
}

impl<M> ModelExchange<M> {
    /// Number of continuous states.
    pub const fn number_of_states(&self) -> usize {
        self.state_variables.len()
    }
}
