//! The one list of the FMI 3.0 functions (all 75 of `fmi3Functions.h`: FMI 3.0.1 requires
//! every one, FMPy loads every one). From it come the [`Function`](crate::Function) enum with
//! its C names and calling-sequence table, the [`Api`](crate::Api) table of typed pointers,
//! the exported symbols of `export_fmus!` and the conformance suite's signature checks
//! against the official header. The expansion is `fmi_abi`'s, shared with FMI 2.0.
//!
//! Each entry: the C name, (instance functions:) the `Function` variant and the states in which
//! it may be called, the `Api` field, the C parameters and return type, and the call into
//! [`ffi`](crate::ffi). A function of a capability this FMU lacks is callable (so the message
//! says what is missing) and answers a logged fmi3Error ([`ffi::unsupported`](crate::ffi::unsupported));
//! implementing it means replacing its states and body here.

/// Expands the function list in one of its forms (`enum`, `api`, `export fmi3_api`,
/// `callback name (args)`; see `fmi_abi`'s `functions.rs`).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_functions {
    ($($form:tt)*) => {
        $crate::__abi::__expand_functions! { $crate "FMI 3.0" [$($form)*]
        without_instance {
            fmi3GetVersion get_version() -> *const ::std::ffi::c_char {
                $crate::ffi::get_version()
            }
            fmi3InstantiateModelExchange instantiate_model_exchange(instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String, visible: fmi3Boolean, loggingOn: fmi3Boolean, instanceEnvironment: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback) -> fmi3Instance {
                let _ = visible;
                unsafe {
                    $crate::ffi::instantiate_model_exchange(
                        &super::FMI3_MODELS,
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        loggingOn,
                        instanceEnvironment,
                        logMessage,
                    )
                }
            }
            fmi3InstantiateCoSimulation instantiate_co_simulation(instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String, visible: fmi3Boolean, loggingOn: fmi3Boolean, eventModeUsed: fmi3Boolean, earlyReturnAllowed: fmi3Boolean, requiredIntermediateVariables: *const fmi3ValueReference, nRequiredIntermediateVariables: usize, instanceEnvironment: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback, intermediateUpdate: fmi3IntermediateUpdateCallback) -> fmi3Instance {
                // Never called back (no intermediate update); early return is never taken.
                let _ = (visible, earlyReturnAllowed, requiredIntermediateVariables, intermediateUpdate);
                unsafe {
                    $crate::ffi::instantiate_co_simulation(
                        &super::FMI3_MODELS,
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        loggingOn,
                        eventModeUsed,
                        nRequiredIntermediateVariables,
                        instanceEnvironment,
                        logMessage,
                    )
                }
            }
            fmi3InstantiateScheduledExecution instantiate_scheduled_execution(instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String, visible: fmi3Boolean, loggingOn: fmi3Boolean, instanceEnvironment: fmi3InstanceEnvironment, logMessage: fmi3LogMessageCallback, clockUpdate: fmi3ClockUpdateCallback, lockPreemption: fmi3LockPreemptionCallback, unlockPreemption: fmi3UnlockPreemptionCallback) -> fmi3Instance {
                let _ = (instantiationToken, resourcePath, visible, loggingOn, clockUpdate, lockPreemption, unlockPreemption);
                unsafe { $crate::ffi::instantiate_unsupported("fmi3InstantiateScheduledExecution", instanceName, instanceEnvironment, logMessage) }
            }
        }
        with_instance {
            fmi3SetDebugLogging SetDebugLogging set_debug_logging [ANY_BUT_FATAL] (instance: fmi3Instance, loggingOn: fmi3Boolean, nCategories: usize, categories: *const fmi3String) -> fmi3Status {
                unsafe { $crate::ffi::set_debug_logging(instance, loggingOn, nCategories, categories) }
            }
            fmi3FreeInstance FreeInstance free_instance [EVERY_STATE] (instance: fmi3Instance) -> () {
                unsafe { $crate::ffi::free_instance(instance) }
            }
            fmi3EnterInitializationMode EnterInitializationMode enter_initialization_mode [StateSet::of(&[Instantiated])] (instance: fmi3Instance, toleranceDefined: fmi3Boolean, tolerance: fmi3Float64, startTime: fmi3Float64, stopTimeDefined: fmi3Boolean, stopTime: fmi3Float64) -> fmi3Status {
                unsafe { $crate::ffi::enter_initialization_mode(instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime) }
            }
            fmi3ExitInitializationMode ExitInitializationMode exit_initialization_mode [StateSet::of(&[InitializationMode])] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::simple(instance, $crate::Function::ExitInitializationMode) }
            }
            fmi3EnterEventMode EnterEventMode enter_event_mode [CONTINUOUS_TIME_MODE] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::simple(instance, $crate::Function::EnterEventMode) }
            }
            fmi3Terminate Terminate terminate [SIMULATING] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::simple(instance, $crate::Function::Terminate) }
            }
            fmi3Reset Reset reset [ANY_BUT_FATAL] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::simple(instance, $crate::Function::Reset) }
            }
            fmi3GetFloat32 GetFloat32 get_float32 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Float32, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetFloat32, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetFloat64 GetFloat64 get_float64 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Float64, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::get_float64(instance, valueReferences, nValueReferences, values, nValues) }
            }
            fmi3GetInt8 GetInt8 get_int8 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Int8, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetInt8, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetUInt8 GetUInt8 get_uint8 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3UInt8, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetUInt8, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetInt16 GetInt16 get_int16 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Int16, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetInt16, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetUInt16 GetUInt16 get_uint16 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3UInt16, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetUInt16, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetInt32 GetInt32 get_int32 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Int32, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::get_int32(instance, valueReferences, nValueReferences, values, nValues) }
            }
            fmi3GetUInt32 GetUInt32 get_uint32 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3UInt32, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetUInt32, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetInt64 GetInt64 get_int64 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Int64, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetInt64, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetUInt64 GetUInt64 get_uint64 [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3UInt64, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetUInt64, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetBoolean GetBoolean get_boolean [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Boolean, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::get_boolean(instance, valueReferences, nValueReferences, values, nValues) }
            }
            fmi3GetString GetString get_string [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3String, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetString, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3GetBinary GetBinary get_binary [GETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, valueSizes: *mut usize, values: *mut fmi3Binary, nValues: usize) -> fmi3Status {
                let present = !values.is_null() && !valueSizes.is_null();
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::GetBinary, valueReferences, nValueReferences, present, nValues) }
            }
            fmi3GetClock GetClock get_clock [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut fmi3Clock) -> fmi3Status {
                let _ = (valueReferences, values);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetClock, $crate::ffi::missing::CLOCKS) }
            }
            fmi3SetFloat32 SetFloat32 set_float32 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Float32, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetFloat32, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3SetFloat64 SetFloat64 set_float64 [SETTABLE_FLOAT64] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Float64, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::set_float64(instance, valueReferences, nValueReferences, values, nValues) }
            }
            fmi3SetInt8 SetInt8 set_int8 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Int8, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetInt8, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3SetUInt8 SetUInt8 set_uint8 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3UInt8, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetUInt8, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3SetInt16 SetInt16 set_int16 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Int16, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetInt16, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3SetUInt16 SetUInt16 set_uint16 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3UInt16, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetUInt16, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3SetInt32 SetInt32 set_int32 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Int32, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::set_int32(instance, valueReferences, nValueReferences, values, nValues) }
            }
            fmi3SetUInt32 SetUInt32 set_uint32 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3UInt32, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetUInt32, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3SetInt64 SetInt64 set_int64 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Int64, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetInt64, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3SetUInt64 SetUInt64 set_uint64 [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3UInt64, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetUInt64, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }
            fmi3SetBoolean SetBoolean set_boolean [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Boolean, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::set_boolean(instance, valueReferences, nValueReferences, values, nValues) }
            }
            fmi3SetString SetString set_string [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3String, nValues: usize) -> fmi3Status {
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetString, valueReferences, nValueReferences, !values.is_null(), nValues) }
            }

            fmi3SetBinary SetBinary set_binary [SETTABLE] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, valueSizes: *const usize, values: *const fmi3Binary, nValues: usize) -> fmi3Status {
                let present = !values.is_null() && !valueSizes.is_null();
                unsafe { $crate::ffi::no_variables_of_type(instance, $crate::Function::SetBinary, valueReferences, nValueReferences, present, nValues) }
            }
            fmi3SetClock SetClock set_clock [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const fmi3Clock) -> fmi3Status {
                let _ = (valueReferences, values);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::SetClock, $crate::ffi::missing::CLOCKS) }
            }
            fmi3GetNumberOfVariableDependencies GetNumberOfVariableDependencies get_number_of_variable_dependencies [UNSUPPORTED] (instance: fmi3Instance, valueReference: fmi3ValueReference, nDependencies: *mut usize) -> fmi3Status {
                let _ = (valueReference, nDependencies);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetNumberOfVariableDependencies, $crate::ffi::missing::DEPENDENCIES) }
            }
            fmi3GetVariableDependencies GetVariableDependencies get_variable_dependencies [UNSUPPORTED] (instance: fmi3Instance, dependent: fmi3ValueReference, elementIndicesOfDependent: *mut usize, independents: *mut fmi3ValueReference, elementIndicesOfIndependents: *mut usize, dependencyKinds: *mut fmi3DependencyKind, nDependencies: usize) -> fmi3Status {
                let _ = (dependent, elementIndicesOfDependent, independents, elementIndicesOfIndependents, dependencyKinds, nDependencies);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetVariableDependencies, $crate::ffi::missing::DEPENDENCIES) }
            }
            fmi3GetFMUState GetFMUState get_fmu_state [ANY_BUT_FATAL] (instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
                unsafe { $crate::ffi::get_fmu_state(instance, FMUState) }
            }
            fmi3SetFMUState SetFMUState set_fmu_state [ANY_BUT_FATAL] (instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
                unsafe { $crate::ffi::set_fmu_state(instance, FMUState) }
            }
            fmi3FreeFMUState FreeFMUState free_fmu_state [ANY_BUT_FATAL] (instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
                unsafe { $crate::ffi::free_fmu_state(instance, FMUState) }
            }
            fmi3SerializedFMUStateSize SerializedFMUStateSize serialized_fmu_state_size [ANY_BUT_FATAL] (instance: fmi3Instance, FMUState: fmi3FMUState, size: *mut usize) -> fmi3Status {
                unsafe { $crate::ffi::serialized_fmu_state_size(instance, FMUState, size) }
            }
            fmi3SerializeFMUState SerializeFMUState serialize_fmu_state [ANY_BUT_FATAL] (instance: fmi3Instance, FMUState: fmi3FMUState, serializedState: *mut fmi3Byte, size: usize) -> fmi3Status {
                unsafe { $crate::ffi::serialize_fmu_state(instance, FMUState, serializedState, size) }
            }
            fmi3DeserializeFMUState DeserializeFMUState deserialize_fmu_state [ANY_BUT_FATAL] (instance: fmi3Instance, serializedState: *const fmi3Byte, size: usize, FMUState: *mut fmi3FMUState) -> fmi3Status {
                unsafe { $crate::ffi::deserialize_fmu_state(instance, serializedState, size, FMUState) }
            }
            fmi3GetDirectionalDerivative GetDirectionalDerivative get_directional_derivative [UNSUPPORTED] (instance: fmi3Instance, unknowns: *const fmi3ValueReference, nUnknowns: usize, knowns: *const fmi3ValueReference, nKnowns: usize, seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64, nSensitivity: usize) -> fmi3Status {
                let _ = (unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetDirectionalDerivative, $crate::ffi::missing::DERIVATIVES) }
            }
            fmi3GetAdjointDerivative GetAdjointDerivative get_adjoint_derivative [UNSUPPORTED] (instance: fmi3Instance, unknowns: *const fmi3ValueReference, nUnknowns: usize, knowns: *const fmi3ValueReference, nKnowns: usize, seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64, nSensitivity: usize) -> fmi3Status {
                let _ = (unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetAdjointDerivative, $crate::ffi::missing::DERIVATIVES) }
            }
            fmi3EnterConfigurationMode EnterConfigurationMode enter_configuration_mode [StateSet::of(&[Instantiated, StepMode])] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::simple(instance, $crate::Function::EnterConfigurationMode) }
            }
            fmi3ExitConfigurationMode ExitConfigurationMode exit_configuration_mode [StateSet::of(&[ConfigurationMode, ReconfigurationMode])] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::simple(instance, $crate::Function::ExitConfigurationMode) }
            }
            fmi3GetIntervalDecimal GetIntervalDecimal get_interval_decimal [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status {
                let _ = (valueReferences, intervals, qualifiers);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetIntervalDecimal, $crate::ffi::missing::CLOCKS) }
            }
            fmi3GetIntervalFraction GetIntervalFraction get_interval_fraction [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status {
                let _ = (valueReferences, counters, resolutions, qualifiers);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetIntervalFraction, $crate::ffi::missing::CLOCKS) }
            }
            fmi3GetShiftDecimal GetShiftDecimal get_shift_decimal [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, shifts: *mut fmi3Float64) -> fmi3Status {
                let _ = (valueReferences, shifts);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetShiftDecimal, $crate::ffi::missing::CLOCKS) }
            }
            fmi3GetShiftFraction GetShiftFraction get_shift_fraction [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) -> fmi3Status {
                let _ = (valueReferences, counters, resolutions);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetShiftFraction, $crate::ffi::missing::CLOCKS) }
            }
            fmi3SetIntervalDecimal SetIntervalDecimal set_interval_decimal [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, intervals: *const fmi3Float64) -> fmi3Status {
                let _ = (valueReferences, intervals);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::SetIntervalDecimal, $crate::ffi::missing::CLOCKS) }
            }
            fmi3SetIntervalFraction SetIntervalFraction set_interval_fraction [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status {
                let _ = (valueReferences, counters, resolutions);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::SetIntervalFraction, $crate::ffi::missing::CLOCKS) }
            }
            fmi3SetShiftDecimal SetShiftDecimal set_shift_decimal [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, shifts: *const fmi3Float64) -> fmi3Status {
                let _ = (valueReferences, shifts);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::SetShiftDecimal, $crate::ffi::missing::CLOCKS) }
            }
            fmi3SetShiftFraction SetShiftFraction set_shift_fraction [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status {
                let _ = (valueReferences, counters, resolutions);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::SetShiftFraction, $crate::ffi::missing::CLOCKS) }
            }
            fmi3EvaluateDiscreteStates EvaluateDiscreteStates evaluate_discrete_states [UNSUPPORTED] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::EvaluateDiscreteStates, $crate::ffi::missing::EVENT_MODE) }
            }
            fmi3UpdateDiscreteStates UpdateDiscreteStates update_discrete_states [EVENT_MODE] (instance: fmi3Instance, discreteStatesNeedUpdate: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean, nominalsOfContinuousStatesChanged: *mut fmi3Boolean, valuesOfContinuousStatesChanged: *mut fmi3Boolean, nextEventTimeDefined: *mut fmi3Boolean, nextEventTime: *mut fmi3Float64) -> fmi3Status {
                unsafe { $crate::ffi::update_discrete_states(instance, discreteStatesNeedUpdate, terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined, nextEventTime) }
            }
            fmi3EnterContinuousTimeMode EnterContinuousTimeMode enter_continuous_time_mode [EVENT_MODE] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::simple(instance, $crate::Function::EnterContinuousTimeMode) }
            }
            fmi3CompletedIntegratorStep CompletedIntegratorStep completed_integrator_step [CONTINUOUS_TIME_MODE] (instance: fmi3Instance, noSetFMUStatePriorToCurrentPoint: fmi3Boolean, enterEventMode: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean) -> fmi3Status {
                let _ = noSetFMUStatePriorToCurrentPoint;
                unsafe { $crate::ffi::completed_integrator_step(instance, enterEventMode, terminateSimulation) }
            }
            fmi3SetTime SetTime set_time [EVENT_OR_CONTINUOUS_TIME_MODE] (instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
                unsafe { $crate::ffi::set_time(instance, time) }
            }
            fmi3SetContinuousStates SetContinuousStates set_continuous_states [CONTINUOUS_TIME_MODE] (instance: fmi3Instance, continuousStates: *const fmi3Float64, nContinuousStates: usize) -> fmi3Status {
                unsafe { $crate::ffi::set_continuous_states(instance, continuousStates, nContinuousStates) }
            }
            fmi3GetContinuousStateDerivatives GetContinuousStateDerivatives get_continuous_state_derivatives [DERIVATIVES_READABLE] (instance: fmi3Instance, derivatives: *mut fmi3Float64, nContinuousStates: usize) -> fmi3Status {
                unsafe { $crate::ffi::get_state_vector(instance, $crate::Function::GetContinuousStateDerivatives, derivatives, nContinuousStates) }
            }
            fmi3GetEventIndicators GetEventIndicators get_event_indicators [STATES_READABLE] (instance: fmi3Instance, eventIndicators: *mut fmi3Float64, nEventIndicators: usize) -> fmi3Status {
                unsafe { $crate::ffi::get_state_vector(instance, $crate::Function::GetEventIndicators, eventIndicators, nEventIndicators) }
            }
            fmi3GetContinuousStates GetContinuousStates get_continuous_states [STATES_READABLE] (instance: fmi3Instance, continuousStates: *mut fmi3Float64, nContinuousStates: usize) -> fmi3Status {
                unsafe { $crate::ffi::get_state_vector(instance, $crate::Function::GetContinuousStates, continuousStates, nContinuousStates) }
            }
            fmi3GetNominalsOfContinuousStates GetNominalsOfContinuousStates get_nominals_of_continuous_states [CONSTANTS_READABLE] (instance: fmi3Instance, nominals: *mut fmi3Float64, nContinuousStates: usize) -> fmi3Status {
                unsafe { $crate::ffi::get_state_vector(instance, $crate::Function::GetNominalsOfContinuousStates, nominals, nContinuousStates) }
            }
            fmi3GetNumberOfEventIndicators GetNumberOfEventIndicators get_number_of_event_indicators [CONSTANTS_READABLE] (instance: fmi3Instance, nEventIndicators: *mut usize) -> fmi3Status {
                unsafe { $crate::ffi::get_number(instance, $crate::Function::GetNumberOfEventIndicators, nEventIndicators) }
            }
            fmi3GetNumberOfContinuousStates GetNumberOfContinuousStates get_number_of_continuous_states [CONSTANTS_READABLE] (instance: fmi3Instance, nContinuousStates: *mut usize) -> fmi3Status {
                unsafe { $crate::ffi::get_number(instance, $crate::Function::GetNumberOfContinuousStates, nContinuousStates) }
            }
            fmi3EnterStepMode EnterStepMode enter_step_mode [UNSUPPORTED] (instance: fmi3Instance) -> fmi3Status {
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::EnterStepMode, $crate::ffi::missing::EVENT_MODE) }
            }
            fmi3GetOutputDerivatives GetOutputDerivatives get_output_derivatives [UNSUPPORTED] (instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, orders: *const fmi3Int32, values: *mut fmi3Float64, nValues: usize) -> fmi3Status {
                let _ = (valueReferences, orders, values, nValues);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::GetOutputDerivatives, $crate::ffi::missing::DERIVATIVES) }
            }
            fmi3DoStep DoStep do_step [StateSet::of(&[StepMode])] (instance: fmi3Instance, currentCommunicationPoint: fmi3Float64, communicationStepSize: fmi3Float64, noSetFMUStatePriorToCurrentPoint: fmi3Boolean, eventHandlingNeeded: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean, earlyReturn: *mut fmi3Boolean, lastSuccessfulTime: *mut fmi3Float64) -> fmi3Status {
                let _ = noSetFMUStatePriorToCurrentPoint; // FMU states are kept until freed either way
                unsafe {
                    $crate::ffi::do_step(
                        instance,
                        currentCommunicationPoint,
                        communicationStepSize,
                        eventHandlingNeeded,
                        terminateSimulation,
                        earlyReturn,
                        lastSuccessfulTime,
                    )
                }
            }
            fmi3ActivateModelPartition ActivateModelPartition activate_model_partition [UNSUPPORTED] (instance: fmi3Instance, clockReference: fmi3ValueReference, activationTime: fmi3Float64) -> fmi3Status {
                let _ = (clockReference, activationTime);
                unsafe { $crate::ffi::unsupported(instance, $crate::Function::ActivateModelPartition, $crate::ffi::missing::SCHEDULED_EXECUTION) }
            }
        }
        }
    };
}
