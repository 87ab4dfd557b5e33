//! The FMI 3.0 Co-Simulation calling sequence (standard section 4.3, without Event Mode, which
//! this FMU refuses at instantiation): the states, and the table function -> the states in
//! which it may be called, generated from the one function list (`functions.rs`).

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
}

impl State {
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::ConfigurationMode,
        State::InitializationMode,
        State::StepMode,
        State::StepDiscarded,
        State::ReconfigurationMode,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
}

fmi_abi::__state_set!(State);

use State::*;

const EVERY_STATE: StateSet = StateSet::of(&State::ALL);
const ANY_BUT_FATAL: StateSet = EVERY_STATE.without(StateSet::of(&[Fatal]));
const GETTABLE: StateSet = ANY_BUT_FATAL;
const SETTABLE: StateSet =
    StateSet::of(&[Instantiated, ConfigurationMode, InitializationMode, StepMode, ReconfigurationMode]);
/// Functions of interface types or capabilities this FMU does not have: callable (so the
/// message says what is missing), always answered with a logged fmi3Error.
const UNSUPPORTED: StateSet = ANY_BUT_FATAL;

crate::__fmi3_functions!(enum);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_has_an_fmi3_name_and_free_instance_is_always_allowed() {
        assert_eq!(Function::ALL.len(), 71);
        for s in State::ALL {
            assert!(Function::FreeInstance.allowed_states().contains(s));
            assert_eq!(Function::DoStep.allowed_states().contains(s), s == State::StepMode);
        }
        assert_eq!(Function::GetFloat64.c_name(), "fmi3GetFloat64");
        assert!(!Function::SetFloat64.allowed_states().contains(State::Terminated));
        assert!(!Function::Reset.allowed_states().contains(State::Fatal));
    }
}
