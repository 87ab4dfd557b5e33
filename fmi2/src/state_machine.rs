//! The FMI 2.0 Co-Simulation calling sequence (standard section 4.2.4): the states, and the
//! table function -> the states in which it may be called, generated from the one function
//! list (`functions.rs`).
//!
//! `StepInProgress` never occurs: `fmi2DoStep` always completes synchronously.

use fmi_core::InstanceState;

/// States of an FMI 2.0 Co-Simulation instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl State {
    pub const ALL: [State; 8] =
        [Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error, Fatal];

    /// The FMI 2.0 name of the core's state.
    pub const fn of(state: InstanceState) -> Self {
        match state {
            InstanceState::Instantiated => Instantiated,
            InstanceState::InitializationMode => InitializationMode,
            InstanceState::StepMode => StepComplete,
            InstanceState::StepDiscarded => StepFailed,
            InstanceState::StepCanceled => StepCanceled,
            InstanceState::Terminated => Terminated,
            InstanceState::Error => Error,
            InstanceState::Fatal => Fatal,
        }
    }
}

fmi_abi::__state_set!(State);

use State::*;

const EVERY_STATE: StateSet = StateSet::of(&State::ALL);
const ANY_BUT_FATAL: StateSet = EVERY_STATE.without(StateSet::of(&[Fatal]));
const AFTER_INITIALIZATION_STARTED: StateSet =
    StateSet::of(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
const SETTABLE: StateSet = StateSet::of(&[Instantiated, InitializationMode, StepComplete]);
const STATUS_QUERY: StateSet = StateSet::of(&[StepComplete, StepFailed, Terminated]);
const AFTER_STEPPING_STARTED: StateSet = StateSet::of(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
/// fmi2CancelStep: only legal in StepInProgress, which a synchronous doStep never enters.
const NO_STATE: StateSet = StateSet::of(&[]);

crate::__fmi2_functions!(enum);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_instance_is_always_allowed_and_do_step_only_after_initialization() {
        for s in [Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error, Fatal] {
            assert!(Function::FreeInstance.allowed_states().contains(s));
            assert_eq!(Function::DoStep.allowed_states().contains(s), s == StepComplete);
            assert!(!Function::CancelStep.allowed_states().contains(s));
        }
        assert!(!Function::GetReal.allowed_states().contains(Instantiated));
        assert!(Function::SetReal.allowed_states().contains(Instantiated));
        assert!(!Function::SetReal.allowed_states().contains(Terminated));
        assert!(!Function::Reset.allowed_states().contains(Fatal));
    }
}
