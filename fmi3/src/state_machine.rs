//! The FMI 3.0 calling sequences of Co-Simulation (standard section 4.3, without Event Mode,
//! which this FMU refuses at instantiation) and Model Exchange (section 3.3): the states, and
//! the table function -> the states in which it may be called, generated from the one
//! function list (`functions.rs`). The functions of one interface are refused in an instance
//! of the other ([`Function::interface`]).

use fmi_core::Interface;

/// States of an FMI 3.0 Co-Simulation instance. The core keeps the FMI 2.0 state (whose
/// Instantiated, InitializationMode, StepComplete, Terminated, Error, Fatal are FMI 3.0's
/// Instantiated, Initialization Mode, Step Mode, Terminated, Error, Fatal); Configuration and
/// Reconfiguration Mode are a flag over Instantiated and Step Mode (see `ffi`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    StepMode,
    /// After a doStep that returned fmi3Discard (our models never discard).
    StepDiscarded,
    ReconfigurationMode,
    Terminated,
    Error,
    Fatal,
    /// Model Exchange.
    EventMode,
    /// Model Exchange.
    ContinuousTimeMode,
}

impl State {
    pub const ALL: [State; 11] = [
        State::Instantiated,
        State::ConfigurationMode,
        State::InitializationMode,
        State::StepMode,
        State::StepDiscarded,
        State::ReconfigurationMode,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ];
}

fmi_abi::__state_set!(State);

use State::*;

const EVERY_STATE: StateSet = StateSet::of(&State::ALL);
const ANY_BUT_FATAL: StateSet = EVERY_STATE.without(StateSet::of(&[Fatal]));
const GETTABLE: StateSet = ANY_BUT_FATAL;
const SETTABLE: StateSet =
    StateSet::of(&[Instantiated, ConfigurationMode, InitializationMode, StepMode, ReconfigurationMode, EventMode]);
/// fmi3SetFloat64: also in Continuous-Time Mode (where the instance accepts inputs only).
const SETTABLE_FLOAT64: StateSet = StateSet::of(&[
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    StepMode,
    ReconfigurationMode,
    EventMode,
    ContinuousTimeMode,
]);
/// fmi3Terminate.
const SIMULATING: StateSet = StateSet::of(&[StepMode, StepDiscarded, EventMode, ContinuousTimeMode]);
/// Model Exchange (section 3.3).
const EVENT_MODE: StateSet = StateSet::of(&[EventMode]);
const CONTINUOUS_TIME_MODE: StateSet = StateSet::of(&[ContinuousTimeMode]);
const EVENT_OR_CONTINUOUS_TIME_MODE: StateSet = StateSet::of(&[EventMode, ContinuousTimeMode]);
/// fmi3GetEventIndicators, fmi3GetContinuousStates.
const STATES_READABLE: StateSet = StateSet::of(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]);
/// fmi3GetContinuousStateDerivatives.
const DERIVATIVES_READABLE: StateSet = StateSet::of(&[EventMode, ContinuousTimeMode, Terminated, Error]);
/// fmi3GetNominalsOfContinuousStates, fmi3GetNumberOf* (constants).
const CONSTANTS_READABLE: StateSet = StateSet::of(&[
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
]);
/// Functions of interface types or capabilities this FMU does not have: callable (so the
/// message says what is missing), always answered with a logged fmi3Error.
const UNSUPPORTED: StateSet = ANY_BUT_FATAL;

crate::__fmi3_functions!(enum);

impl Function {
    /// The interface a function belongs to (`None`: both, or neither). An instance of the
    /// other interface refuses it whatever its state.
    pub const fn interface(self) -> Option<Interface> {
        use Function::*;
        match self {
            DoStep | EnterStepMode | GetOutputDerivatives => Some(Interface::CoSimulation),
            EnterContinuousTimeMode
            | CompletedIntegratorStep
            | SetTime
            | SetContinuousStates
            | GetContinuousStateDerivatives
            | GetEventIndicators
            | GetContinuousStates
            | GetNominalsOfContinuousStates
            | GetNumberOfEventIndicators
            | GetNumberOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_has_an_fmi3_name_and_free_instance_is_always_allowed() {
        assert_eq!(Function::ALL.len(), 71);
        assert_eq!(Function::SetTime.interface(), Some(Interface::ModelExchange));
        assert!(Function::SetContinuousStates.allowed_states().contains(State::ContinuousTimeMode));
        assert!(!Function::SetContinuousStates.allowed_states().contains(State::EventMode));
        for s in State::ALL {
            assert!(Function::FreeInstance.allowed_states().contains(s));
            assert_eq!(Function::DoStep.allowed_states().contains(s), s == State::StepMode);
        }
        assert_eq!(Function::GetFloat64.c_name(), "fmi3GetFloat64");
        assert!(!Function::SetFloat64.allowed_states().contains(State::Terminated));
        assert!(!Function::Reset.allowed_states().contains(State::Fatal));
    }
}
