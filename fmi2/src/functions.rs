//! The one list of the FMI 2.0 functions. From it come the [`Function`](crate::Function) enum
//! with its C names and calling-sequence table, the [`Api`](crate::Api) table of typed
//! pointers, the exported symbols of `export_fmus!` and the conformance suite's signature
//! checks against the official header.
//!
//! Each entry: the C name, (instance functions:) the `Function` variant and the states in which
//! it may be called, the `Api` field, the C parameters and return type, and the call into
//! [`ffi`](crate::ffi).

/// Expands the function list in one of its forms (`enum`, `api`, `export fmi2_api exported`
/// or `export fmi2_api internal` (whether the Model Exchange functions are exported symbols),
/// `callback name (args)`; see `fmi_abi`'s `functions.rs`). Three groups: the functions
/// without an instance, the common and Co-Simulation ones, the Model Exchange ones.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_functions {
    (export $api_fn:ident $model_exchange:ident) => {
        $crate::__fmi2_functions! { @list [@export $api_fn $model_exchange] }
    };
    (@list [$($form:tt)*]) => {
        $crate::__fmi2_route! { [$($form)*]
        without_instance {
            fmi2GetTypesPlatform get_types_platform() -> fmi2String {
                $crate::ffi::get_types_platform()
            }
            fmi2GetVersion get_version() -> fmi2String {
                $crate::ffi::get_version()
            }
            fmi2Instantiate instantiate(instanceName: fmi2String, fmuType: fmi2Type, fmuGUID: fmi2String, fmuResourceLocation: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, loggingOn: fmi2Boolean) -> fmi2Component {
                unsafe {
                    $crate::ffi::instantiate(
                        &FMI2_MODELS,
                        instanceName,
                        fmuType,
                        fmuGUID,
                        fmuResourceLocation,
                        functions,
                        visible,
                        loggingOn,
                    )
                }
            }
        }
        with_instance {
            fmi2SetDebugLogging SetDebugLogging set_debug_logging [ANY_BUT_FATAL] (c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status {
                unsafe { $crate::ffi::set_debug_logging(c, loggingOn, nCategories, categories) }
            }
            fmi2FreeInstance FreeInstance free_instance [EVERY_STATE] (c: fmi2Component) -> () {
                unsafe { $crate::ffi::free_instance(c) }
            }
            fmi2SetupExperiment SetupExperiment setup_experiment [StateSet::of(&[Instantiated])] (c: fmi2Component, toleranceDefined: fmi2Boolean, tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean, stopTime: fmi2Real) -> fmi2Status {
                unsafe { $crate::ffi::setup_experiment(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime) }
            }
            fmi2EnterInitializationMode EnterInitializationMode enter_initialization_mode [StateSet::of(&[Instantiated])] (c: fmi2Component) -> fmi2Status {
                unsafe { $crate::ffi::simple(c, $crate::Function::EnterInitializationMode) }
            }
            fmi2ExitInitializationMode ExitInitializationMode exit_initialization_mode [StateSet::of(&[InitializationMode])] (c: fmi2Component) -> fmi2Status {
                unsafe { $crate::ffi::simple(c, $crate::Function::ExitInitializationMode) }
            }
            fmi2Terminate Terminate terminate [SIMULATING] (c: fmi2Component) -> fmi2Status {
                unsafe { $crate::ffi::simple(c, $crate::Function::Terminate) }
            }
            fmi2Reset Reset reset [ANY_BUT_FATAL] (c: fmi2Component) -> fmi2Status {
                unsafe { $crate::ffi::simple(c, $crate::Function::Reset) }
            }
            fmi2GetReal GetReal get_real [AFTER_INITIALIZATION_STARTED] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
                unsafe { $crate::ffi::get_real(c, vr, nvr, value) }
            }
            fmi2GetInteger GetInteger get_integer [AFTER_INITIALIZATION_STARTED] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status {
                unsafe { $crate::ffi::get_integer(c, vr, nvr, value) }
            }
            fmi2GetBoolean GetBoolean get_boolean [AFTER_INITIALIZATION_STARTED] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status {
                unsafe { $crate::ffi::get_boolean(c, vr, nvr, value) }
            }
            fmi2GetString GetString get_string [AFTER_INITIALIZATION_STARTED] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
                unsafe { $crate::ffi::get_string(c, vr, nvr, value) }
            }
            fmi2SetReal SetReal set_real [SETTABLE_REAL] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
                unsafe { $crate::ffi::set_real(c, vr, nvr, value) }
            }
            fmi2SetInteger SetInteger set_integer [SETTABLE] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status {
                unsafe { $crate::ffi::set_integer(c, vr, nvr, value) }
            }
            fmi2SetBoolean SetBoolean set_boolean [SETTABLE] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status {
                unsafe { $crate::ffi::set_boolean(c, vr, nvr, value) }
            }
            fmi2SetString SetString set_string [SETTABLE] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status {
                unsafe { $crate::ffi::set_string(c, vr, nvr, value) }
            }
            fmi2GetFMUstate GetFMUstate get_fmu_state [ANY_BUT_FATAL] (c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::ffi::get_fmu_state(c, FMUstate) }
            }
            fmi2SetFMUstate SetFMUstate set_fmu_state [ANY_BUT_FATAL] (c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::ffi::set_fmu_state(c, FMUstate) }
            }
            fmi2FreeFMUstate FreeFMUstate free_fmu_state [ANY_BUT_FATAL] (c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::ffi::free_fmu_state(c, FMUstate) }
            }
            fmi2SerializedFMUstateSize SerializedFMUstateSize serialized_fmu_state_size [ANY_BUT_FATAL] (c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                unsafe { $crate::ffi::serialized_fmu_state_size(c, FMUstate, size) }
            }
            fmi2SerializeFMUstate SerializeFMUstate serialize_fmu_state [ANY_BUT_FATAL] (c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status {
                unsafe { $crate::ffi::serialize_fmu_state(c, FMUstate, serializedState, size) }
            }
            fmi2DeSerializeFMUstate DeSerializeFMUstate deserialize_fmu_state [ANY_BUT_FATAL] (c: fmi2Component, serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::ffi::deserialize_fmu_state(c, serializedState, size, FMUstate) }
            }
            fmi2GetDirectionalDerivative GetDirectionalDerivative get_directional_derivative [AFTER_INITIALIZATION_STARTED] (c: fmi2Component, vUnknown_ref: *const fmi2ValueReference, nUnknown: usize, vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real) -> fmi2Status {
                let _ = (vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown);
                unsafe {
                    $crate::ffi::unsupported(
                        c,
                        $crate::Function::GetDirectionalDerivative,
                        "directional derivatives (providesDirectionalDerivative=false)",
                    )
                }
            }
            fmi2SetRealInputDerivatives SetRealInputDerivatives set_real_input_derivatives [StateSet::of(&[Instantiated, InitializationMode, StepComplete])] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
                let _ = (vr, nvr, order, value);
                unsafe {
                    $crate::ffi::unsupported(c, $crate::Function::SetRealInputDerivatives, "input derivatives (canInterpolateInputs=false)")
                }
            }
            fmi2GetRealOutputDerivatives GetRealOutputDerivatives get_real_output_derivatives [AFTER_STEPPING_STARTED] (c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status {
                let _ = (vr, nvr, order, value);
                unsafe {
                    $crate::ffi::unsupported(
                        c,
                        $crate::Function::GetRealOutputDerivatives,
                        "output derivatives (maxOutputDerivativeOrder=0)",
                    )
                }
            }
            fmi2DoStep DoStep do_step [StateSet::of(&[StepComplete])] (c: fmi2Component, currentCommunicationPoint: fmi2Real, communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean) -> fmi2Status {
                let _ = noSetFMUStatePriorToCurrentPoint;
                unsafe { $crate::ffi::do_step(c, currentCommunicationPoint, communicationStepSize) }
            }
            fmi2CancelStep CancelStep cancel_step [NO_STATE] (c: fmi2Component) -> fmi2Status {
                unsafe { $crate::ffi::unsupported(c, $crate::Function::CancelStep, "asynchronous steps") }
            }
            fmi2GetStatus GetStatus get_status [STATUS_QUERY] (c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
                unsafe { $crate::ffi::get_other_status(c, $crate::Function::GetStatus, s, value) }
            }
            fmi2GetRealStatus GetRealStatus get_real_status [STATUS_QUERY] (c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
                unsafe { $crate::ffi::get_real_status(c, s, value) }
            }
            fmi2GetIntegerStatus GetIntegerStatus get_integer_status [STATUS_QUERY] (c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
                unsafe { $crate::ffi::get_other_status(c, $crate::Function::GetIntegerStatus, s, value) }
            }
            fmi2GetBooleanStatus GetBooleanStatus get_boolean_status [STATUS_QUERY] (c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
                unsafe { $crate::ffi::get_boolean_status(c, s, value) }
            }
            fmi2GetStringStatus GetStringStatus get_string_status [STATUS_QUERY] (c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
                unsafe { $crate::ffi::get_other_status(c, $crate::Function::GetStringStatus, s, value) }
            }
        }
        model_exchange {
            fmi2EnterEventMode EnterEventMode enter_event_mode [EVENT_OR_CONTINUOUS_TIME_MODE] (c: fmi2Component) -> fmi2Status {
                unsafe { $crate::ffi::simple(c, $crate::Function::EnterEventMode) }
            }
            fmi2NewDiscreteStates NewDiscreteStates new_discrete_states [EVENT_MODE] (c: fmi2Component, fmi2eventInfo: *mut fmi2EventInfo) -> fmi2Status {
                unsafe { $crate::ffi::new_discrete_states(c, fmi2eventInfo) }
            }
            fmi2EnterContinuousTimeMode EnterContinuousTimeMode enter_continuous_time_mode [EVENT_MODE] (c: fmi2Component) -> fmi2Status {
                unsafe { $crate::ffi::simple(c, $crate::Function::EnterContinuousTimeMode) }
            }
            fmi2CompletedIntegratorStep CompletedIntegratorStep completed_integrator_step [CONTINUOUS_TIME_MODE] (c: fmi2Component, noSetFMUStatePriorToCurrentPoint: fmi2Boolean, enterEventMode: *mut fmi2Boolean, terminateSimulation: *mut fmi2Boolean) -> fmi2Status {
                let _ = noSetFMUStatePriorToCurrentPoint;
                unsafe { $crate::ffi::completed_integrator_step(c, enterEventMode, terminateSimulation) }
            }
            fmi2SetTime SetTime set_time [EVENT_OR_CONTINUOUS_TIME_MODE] (c: fmi2Component, time: fmi2Real) -> fmi2Status {
                unsafe { $crate::ffi::set_time(c, time) }
            }
            fmi2SetContinuousStates SetContinuousStates set_continuous_states [CONTINUOUS_TIME_MODE] (c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
                unsafe { $crate::ffi::set_continuous_states(c, x, nx) }
            }
            fmi2GetDerivatives GetDerivatives get_derivatives [DERIVATIVES_READABLE] (c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
                unsafe { $crate::ffi::get_state_vector(c, $crate::Function::GetDerivatives, derivatives, nx) }
            }
            fmi2GetEventIndicators GetEventIndicators get_event_indicators [STATES_READABLE] (c: fmi2Component, eventIndicators: *mut fmi2Real, ni: usize) -> fmi2Status {
                unsafe { $crate::ffi::get_state_vector(c, $crate::Function::GetEventIndicators, eventIndicators, ni) }
            }
            fmi2GetContinuousStates GetContinuousStates get_continuous_states [STATES_READABLE] (c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
                unsafe { $crate::ffi::get_state_vector(c, $crate::Function::GetContinuousStates, x, nx) }
            }
            fmi2GetNominalsOfContinuousStates GetNominalsOfContinuousStates get_nominals_of_continuous_states [NOMINALS_READABLE] (c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize) -> fmi2Status {
                unsafe { $crate::ffi::get_state_vector(c, $crate::Function::GetNominalsOfContinuousStates, x_nominal, nx) }
            }
        }
        }
    };
    ($($form:tt)*) => {
        $crate::__fmi2_functions! { @list [$($form)*] }
    };
}

/// Routes the list's three groups: the `export` form to [`__fmi2_export!`](crate::__fmi2_export)
/// (FMI 2.0 exports the functions of the interfaces an FMU offers: the Model Exchange group
/// only for a library with Model Exchange models), every other form to `fmi_abi`'s expansion
/// with the Model Exchange functions among the instance functions.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_route {
    ([@export $api_fn:ident $model_exchange:ident] without_instance { $($free:tt)* } with_instance { $($common:tt)* } model_exchange { $($me:tt)* }) => {
        $crate::__fmi2_export! { $api_fn $model_exchange
            without_instance { $($free)* } with_instance { $($common)* } model_exchange { $($me)* }
        }
    };
    ([$($form:tt)*] without_instance { $($free:tt)* } with_instance { $($common:tt)* } model_exchange { $($me:tt)* }) => {
        $crate::__abi::__expand_functions! { $crate "FMI 2.0" [$($form)*]
            without_instance { $($free)* } with_instance { $($common)* $($me)* }
        }
    };
}
