//! The FMI 2.0 Co-Simulation calling sequence (standard section 4.2.4) as one table:
//! function -> the states in which it may be called.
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

    const fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

/// A set of states, as a bit mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateSet(u16);

impl StateSet {
    const fn of(states: &[State]) -> Self {
        let mut mask = 0;
        let mut i = 0;
        while i < states.len() {
            mask |= states[i].bit();
            i += 1;
        }
        StateSet(mask)
    }
    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }
}

/// Every instance function of the FMI 2.0 common + Co-Simulation API (`fmi2GetTypesPlatform`,
/// `fmi2GetVersion` and `fmi2Instantiate` have no instance and are not listed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

use State::*;

const ANY_BUT_FATAL: StateSet =
    StateSet::of(&[Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
const AFTER_INITIALIZATION_STARTED: StateSet =
    StateSet::of(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
const SETTABLE: StateSet = StateSet::of(&[Instantiated, InitializationMode, StepComplete]);
const STATUS_QUERY: StateSet = StateSet::of(&[StepComplete, StepFailed, Terminated]);

impl Function {
    /// The calling-sequence table of the standard (FMI 2.0.4, section 4.2.4).
    pub const fn allowed_states(self) -> StateSet {
        use Function::*;
        match self {
            FreeInstance => StateSet::of(&[
                State::Instantiated,
                State::InitializationMode,
                State::StepComplete,
                State::StepFailed,
                State::StepCanceled,
                State::Terminated,
                State::Error,
                State::Fatal,
            ]),
            SetDebugLogging | Reset => ANY_BUT_FATAL,
            GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => ANY_BUT_FATAL,
            SetupExperiment | EnterInitializationMode => StateSet::of(&[State::Instantiated]),
            ExitInitializationMode => StateSet::of(&[State::InitializationMode]),
            Terminate => StateSet::of(&[State::StepComplete, State::StepFailed]),
            GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => AFTER_INITIALIZATION_STARTED,
            SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => SETTABLE,
            GetRealOutputDerivatives => StateSet::of(&[
                State::StepComplete,
                State::StepFailed,
                State::StepCanceled,
                State::Terminated,
                State::Error,
            ]),
            DoStep => StateSet::of(&[State::StepComplete]),
            // Only legal in StepInProgress, which a synchronous doStep never enters.
            CancelStep => StateSet::of(&[]),
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => STATUS_QUERY,
        }
    }

    /// The C name, for messages.
    pub const fn c_name(self) -> &'static str {
        use Function::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFMUstate => "fmi2GetFMUstate",
            SetFMUstate => "fmi2SetFMUstate",
            FreeFMUstate => "fmi2FreeFMUstate",
            SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            SerializeFMUstate => "fmi2SerializeFMUstate",
            DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
        }
    }
}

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
