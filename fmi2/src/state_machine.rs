//! The FMI 2.0 calling sequences, Co-Simulation (standard section 4.2.4) and Model Exchange
//! (section 3.2.3), in one table: the states of both, and function -> the states in which it
//! may be called, generated from the one function list (`functions.rs`). The functions of one
//! interface are refused in an instance of the other ([`Function::interface`]).
//!
//! `StepInProgress` never occurs: `fmi2DoStep` always completes synchronously.

use fmi_core::{InstanceState, Interface};

/// States of an FMI 2.0 instance: Co-Simulation (StepComplete, StepFailed, StepCanceled) and
/// Model Exchange (EventMode, ContinuousTimeMode) with the common ones.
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
    EventMode,
    ContinuousTimeMode,
}

impl State {
    pub const ALL: [State; 10] = [
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
        Fatal,
        EventMode,
        ContinuousTimeMode,
    ];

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
            InstanceState::EventMode => EventMode,
            InstanceState::ContinuousTimeMode => ContinuousTimeMode,
        }
    }
}

fmi_abi::__state_set!(State);

use State::*;

const EVERY_STATE: StateSet = StateSet::of(&State::ALL);
const ANY_BUT_FATAL: StateSet = EVERY_STATE.without(StateSet::of(&[Fatal]));
const AFTER_INITIALIZATION_STARTED: StateSet = StateSet::of(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
]);
/// fmi2SetReal; in ContinuousTimeMode the instance accepts inputs only.
const SETTABLE_REAL: StateSet =
    StateSet::of(&[Instantiated, InitializationMode, StepComplete, EventMode, ContinuousTimeMode]);
/// fmi2SetInteger, fmi2SetBoolean, fmi2SetString (Model Exchange: discrete, so Event Mode only).
const SETTABLE: StateSet = StateSet::of(&[Instantiated, InitializationMode, StepComplete, EventMode]);
/// fmi2Terminate.
const SIMULATING: StateSet = StateSet::of(&[StepComplete, StepFailed, EventMode, ContinuousTimeMode]);
/// Model Exchange (section 3.2.3): the event and continuous-time modes.
const EVENT_MODE: StateSet = StateSet::of(&[EventMode]);
const CONTINUOUS_TIME_MODE: StateSet = StateSet::of(&[ContinuousTimeMode]);
const EVENT_OR_CONTINUOUS_TIME_MODE: StateSet = StateSet::of(&[EventMode, ContinuousTimeMode]);
/// fmi2GetEventIndicators, fmi2GetContinuousStates.
const STATES_READABLE: StateSet = StateSet::of(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]);
/// fmi2GetDerivatives.
const DERIVATIVES_READABLE: StateSet = StateSet::of(&[EventMode, ContinuousTimeMode, Terminated, Error]);
/// fmi2GetNominalsOfContinuousStates (the nominals are constants).
const NOMINALS_READABLE: StateSet = StateSet::of(&[Instantiated, EventMode, ContinuousTimeMode, Terminated, Error]);
const STATUS_QUERY: StateSet = StateSet::of(&[StepComplete, StepFailed, Terminated]);
const AFTER_STEPPING_STARTED: StateSet = StateSet::of(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
/// fmi2CancelStep: only legal in StepInProgress, which a synchronous doStep never enters.
const NO_STATE: StateSet = StateSet::of(&[]);

crate::__fmi2_functions!(enum);

impl Function {
    /// The interface a function belongs to (`None`: both). An instance of the other
    /// interface refuses it whatever its state.
    pub const fn interface(self) -> Option<Interface> {
        use Function::*;
        match self {
            DoStep
            | CancelStep
            | GetStatus
            | GetRealStatus
            | GetIntegerStatus
            | GetBooleanStatus
            | GetStringStatus
            | SetRealInputDerivatives
            | GetRealOutputDerivatives => Some(Interface::CoSimulation),
            EnterEventMode
            | NewDiscreteStates
            | EnterContinuousTimeMode
            | CompletedIntegratorStep
            | SetTime
            | SetContinuousStates
            | GetDerivatives
            | GetEventIndicators
            | GetContinuousStates
            | GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_instance_is_always_allowed_and_do_step_only_after_initialization() {
        for s in State::ALL {
            assert!(Function::FreeInstance.allowed_states().contains(s));
            assert_eq!(Function::DoStep.allowed_states().contains(s), s == StepComplete);
            assert!(!Function::CancelStep.allowed_states().contains(s));
        }
        assert!(!Function::GetReal.allowed_states().contains(Instantiated));
        assert!(Function::SetReal.allowed_states().contains(Instantiated));
        assert!(!Function::SetReal.allowed_states().contains(Terminated));
        assert!(!Function::Reset.allowed_states().contains(Fatal));
    }

    #[test]
    fn model_exchange_functions_follow_section_3_2_3() {
        assert!(Function::SetTime.allowed_states().contains(EventMode));
        assert!(Function::SetTime.allowed_states().contains(ContinuousTimeMode));
        assert!(!Function::SetTime.allowed_states().contains(InitializationMode));
        assert!(Function::SetContinuousStates.allowed_states().contains(ContinuousTimeMode));
        assert!(!Function::SetContinuousStates.allowed_states().contains(EventMode));
        assert!(Function::NewDiscreteStates.allowed_states().contains(EventMode));
        assert!(!Function::NewDiscreteStates.allowed_states().contains(ContinuousTimeMode));
        assert!(Function::CompletedIntegratorStep.allowed_states().contains(ContinuousTimeMode));
        assert!(!Function::CompletedIntegratorStep.allowed_states().contains(EventMode));
        assert!(!Function::DoStep.allowed_states().contains(EventMode));
        assert!(!Function::DoStep.allowed_states().contains(ContinuousTimeMode));
        assert!(!Function::SetInteger.allowed_states().contains(ContinuousTimeMode));
        assert_eq!(Function::DoStep.interface(), Some(Interface::CoSimulation));
        assert_eq!(Function::GetDerivatives.interface(), Some(Interface::ModelExchange));
        assert_eq!(Function::GetReal.interface(), None);
    }
}
