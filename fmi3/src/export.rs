//! `export_fmus!`: the FMI 3.0 export line of an FMU library. It defines all 75 functions of
//! `fmi3Functions.h` (FMI 3.0.1 requires every one, FMPy loads every one) in a module
//! `fmi3_abi` of the invoking crate; the typed get/set of types without variables and the
//! functions of other interface types come from two small generators below.

/// Exports the FMI 3.0 Co-Simulation functions for one or more models; the model is chosen by
/// the instantiationToken (the GUID). Next to `fmi2::export_fmus!` in the same crate:
///
/// ```ignore
/// fmi2::export_fmus!(my_models::Oscillator);
/// fmi3::export_fmus!(my_models::Oscillator);
/// ```
///
/// The functions are `pub unsafe extern "C"` items of `<crate>::fmi3_abi`, so Rust tests can
/// call them in-process.
#[macro_export]
macro_rules! export_fmus {
    ($($model:ty),+ $(,)?) => {
        static FMI3_MODELS: &[$crate::__core::ModelEntry] = &[$($crate::__core::ModelEntry::of::<$model>()),+];

        /// The model descriptions this library serves, for tests.
        pub fn fmi3_descriptions() -> Vec<Result<$crate::__core::ModelDescription, $crate::__core::DescriptionError>> {
            vec![$($crate::__core::describe::<$model>()),+]
        }

        /// The FMI 3.0 entry points (exported symbols `fmi3*`).
        #[allow(unsafe_code, non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        pub mod fmi3_abi {
            use $crate::types::*;
            use $crate::{Function, ffi};

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
                ffi::get_version()
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: fmi3Instance,
                loggingOn: fmi3Boolean,
                nCategories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                unsafe { ffi::set_debug_logging(instance, loggingOn, nCategories, categories) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                let _ = (instantiationToken, resourcePath, visible, loggingOn);
                let function = "fmi3InstantiateModelExchange";
                unsafe { ffi::instantiate_unsupported(function, instanceName, instanceEnvironment, logMessage) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                eventModeUsed: fmi3Boolean,
                earlyReturnAllowed: fmi3Boolean,
                requiredIntermediateVariables: *const fmi3ValueReference,
                nRequiredIntermediateVariables: usize,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                intermediateUpdate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // Never called back (no intermediate update); early return is never taken.
                let _ = (visible, earlyReturnAllowed, requiredIntermediateVariables, intermediateUpdate);
                unsafe {
                    ffi::instantiate_co_simulation(
                        super::FMI3_MODELS,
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

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                clockUpdate: fmi3ClockUpdateCallback,
                lockPreemption: fmi3LockPreemptionCallback,
                unlockPreemption: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                let _ = (instantiationToken, resourcePath, visible, loggingOn, clockUpdate, lockPreemption);
                let _ = unlockPreemption;
                let function = "fmi3InstantiateScheduledExecution";
                unsafe { ffi::instantiate_unsupported(function, instanceName, instanceEnvironment, logMessage) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
                unsafe { ffi::free_instance(instance) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: fmi3Instance,
                toleranceDefined: fmi3Boolean,
                tolerance: fmi3Float64,
                startTime: fmi3Float64,
                stopTimeDefined: fmi3Boolean,
                stopTime: fmi3Float64,
            ) -> fmi3Status {
                unsafe {
                    ffi::enter_initialization_mode(instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)
                }
            }

            $crate::__fmi3_simple! {
                fmi3ExitInitializationMode => ExitInitializationMode,
                fmi3Terminate => Terminate,
                fmi3Reset => Reset,
                fmi3EnterConfigurationMode => EnterConfigurationMode,
                fmi3ExitConfigurationMode => ExitConfigurationMode,
            }

            $crate::__fmi3_get_set! {
                fmi3GetFloat64(*mut fmi3Float64) => get_float64,
                fmi3SetFloat64(*const fmi3Float64) => set_float64,
                fmi3GetInt32(*mut fmi3Int32) => get_int32,
                fmi3SetInt32(*const fmi3Int32) => set_int32,
                fmi3GetBoolean(*mut fmi3Boolean) => get_boolean,
                fmi3SetBoolean(*const fmi3Boolean) => set_boolean,
            }

            $crate::__fmi3_no_variables! {
                fmi3GetFloat32(*mut fmi3Float32) => GetFloat32,
                fmi3GetInt8(*mut fmi3Int8) => GetInt8,
                fmi3GetUInt8(*mut fmi3UInt8) => GetUInt8,
                fmi3GetInt16(*mut fmi3Int16) => GetInt16,
                fmi3GetUInt16(*mut fmi3UInt16) => GetUInt16,
                fmi3GetUInt32(*mut fmi3UInt32) => GetUInt32,
                fmi3GetInt64(*mut fmi3Int64) => GetInt64,
                fmi3GetUInt64(*mut fmi3UInt64) => GetUInt64,
                fmi3GetString(*mut fmi3String) => GetString,
                fmi3SetFloat32(*const fmi3Float32) => SetFloat32,
                fmi3SetInt8(*const fmi3Int8) => SetInt8,
                fmi3SetUInt8(*const fmi3UInt8) => SetUInt8,
                fmi3SetInt16(*const fmi3Int16) => SetInt16,
                fmi3SetUInt16(*const fmi3UInt16) => SetUInt16,
                fmi3SetUInt32(*const fmi3UInt32) => SetUInt32,
                fmi3SetInt64(*const fmi3Int64) => SetInt64,
                fmi3SetUInt64(*const fmi3UInt64) => SetUInt64,
                fmi3SetString(*const fmi3String) => SetString,
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *mut usize,
                values: *mut fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                let present = !values.is_null() && !valueSizes.is_null();
                let function = Function::GetBinary;
                unsafe { ffi::no_variables_of_type(instance, function, valueReferences, nValueReferences, present, nValues) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *const usize,
                values: *const fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                let present = !values.is_null() && !valueSizes.is_null();
                let function = Function::SetBinary;
                unsafe { ffi::no_variables_of_type(instance, function, valueReferences, nValueReferences, present, nValues) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
                unsafe { ffi::get_fmu_state(instance, FMUState) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
                unsafe { ffi::set_fmu_state(instance, FMUState) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status {
                unsafe { ffi::free_fmu_state(instance, FMUState) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                unsafe { ffi::serialized_fmu_state_size(instance, FMUState, size) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                serializedState: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                unsafe { ffi::serialize_fmu_state(instance, FMUState, serializedState, size) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: fmi3Instance,
                serializedState: *const fmi3Byte,
                size: usize,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { ffi::deserialize_fmu_state(instance, serializedState, size, FMUState) }
            }

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: fmi3Instance,
                currentCommunicationPoint: fmi3Float64,
                communicationStepSize: fmi3Float64,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                eventHandlingNeeded: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                earlyReturn: *mut fmi3Boolean,
                lastSuccessfulTime: *mut fmi3Float64,
            ) -> fmi3Status {
                let _ = noSetFMUStatePriorToCurrentPoint; // FMU states are kept until freed either way
                unsafe {
                    ffi::do_step(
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

            $crate::__fmi3_unsupported! {
                "Event Mode (hasEventMode=false)" => {
                    fmi3EnterEventMode() => EnterEventMode;
                    fmi3EvaluateDiscreteStates() => EvaluateDiscreteStates;
                    fmi3UpdateDiscreteStates(a: *mut fmi3Boolean, b: *mut fmi3Boolean, c: *mut fmi3Boolean,
                        d: *mut fmi3Boolean, e: *mut fmi3Boolean, f: *mut fmi3Float64) => UpdateDiscreteStates;
                    fmi3EnterStepMode() => EnterStepMode;
                }
                "clocks (this FMU has no Clock variables)" => {
                    fmi3GetClock(vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Clock) => GetClock;
                    fmi3SetClock(vr: *const fmi3ValueReference, n: usize, v: *const fmi3Clock) => SetClock;
                    fmi3GetIntervalDecimal(vr: *const fmi3ValueReference, n: usize, i: *mut fmi3Float64,
                        q: *mut fmi3IntervalQualifier) => GetIntervalDecimal;
                    fmi3GetIntervalFraction(vr: *const fmi3ValueReference, n: usize, c: *mut fmi3UInt64,
                        r: *mut fmi3UInt64, q: *mut fmi3IntervalQualifier) => GetIntervalFraction;
                    fmi3GetShiftDecimal(vr: *const fmi3ValueReference, n: usize, s: *mut fmi3Float64) => GetShiftDecimal;
                    fmi3GetShiftFraction(vr: *const fmi3ValueReference, n: usize, c: *mut fmi3UInt64,
                        r: *mut fmi3UInt64) => GetShiftFraction;
                    fmi3SetIntervalDecimal(vr: *const fmi3ValueReference, n: usize, i: *const fmi3Float64)
                        => SetIntervalDecimal;
                    fmi3SetIntervalFraction(vr: *const fmi3ValueReference, n: usize, c: *const fmi3UInt64,
                        r: *const fmi3UInt64) => SetIntervalFraction;
                    fmi3SetShiftDecimal(vr: *const fmi3ValueReference, n: usize, s: *const fmi3Float64) => SetShiftDecimal;
                    fmi3SetShiftFraction(vr: *const fmi3ValueReference, n: usize, c: *const fmi3UInt64,
                        r: *const fmi3UInt64) => SetShiftFraction;
                }
                "variable dependencies (no providesPerElementDependencies)" => {
                    fmi3GetNumberOfVariableDependencies(vr: fmi3ValueReference, n: *mut usize)
                        => GetNumberOfVariableDependencies;
                    fmi3GetVariableDependencies(vr: fmi3ValueReference, e: *mut usize, i: *mut fmi3ValueReference,
                        ei: *mut usize, k: *mut fmi3DependencyKind, n: usize) => GetVariableDependencies;
                }
                "derivatives (providesDirectionalDerivatives=false, providesAdjointDerivatives=false, maxOutputDerivativeOrder=0)" => {
                    fmi3GetDirectionalDerivative(u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference,
                        nk: usize, s: *const fmi3Float64, ns: usize, v: *mut fmi3Float64, nv: usize)
                        => GetDirectionalDerivative;
                    fmi3GetAdjointDerivative(u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference,
                        nk: usize, s: *const fmi3Float64, ns: usize, v: *mut fmi3Float64, nv: usize)
                        => GetAdjointDerivative;
                    fmi3GetOutputDerivatives(vr: *const fmi3ValueReference, n: usize, o: *const fmi3Int32,
                        v: *mut fmi3Float64, nv: usize) => GetOutputDerivatives;
                }
                "Model Exchange (this FMU implements only Co-Simulation)" => {
                    fmi3EnterContinuousTimeMode() => EnterContinuousTimeMode;
                    fmi3CompletedIntegratorStep(n: fmi3Boolean, e: *mut fmi3Boolean, t: *mut fmi3Boolean)
                        => CompletedIntegratorStep;
                    fmi3SetTime(t: fmi3Float64) => SetTime;
                    fmi3SetContinuousStates(x: *const fmi3Float64, n: usize) => SetContinuousStates;
                    fmi3GetContinuousStateDerivatives(d: *mut fmi3Float64, n: usize) => GetContinuousStateDerivatives;
                    fmi3GetEventIndicators(e: *mut fmi3Float64, n: usize) => GetEventIndicators;
                    fmi3GetContinuousStates(x: *mut fmi3Float64, n: usize) => GetContinuousStates;
                    fmi3GetNominalsOfContinuousStates(x: *mut fmi3Float64, n: usize) => GetNominalsOfContinuousStates;
                    fmi3GetNumberOfEventIndicators(n: *mut usize) => GetNumberOfEventIndicators;
                    fmi3GetNumberOfContinuousStates(n: *mut usize) => GetNumberOfContinuousStates;
                }
                "Scheduled Execution (this FMU implements only Co-Simulation)" => {
                    fmi3ActivateModelPartition(clock: fmi3ValueReference, t: fmi3Float64) => ActivateModelPartition;
                }
            }
        }
    };
}

/// The functions that take only the instance.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_simple {
    ($($name:ident => $function:ident,)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance) -> fmi3Status {
            unsafe { ffi::simple(instance, Function::$function) }
        }
    )*};
}

/// Typed get/set of the types this FMU has (Float64, Int32, Boolean), forwarded to `ffi`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_get_set {
    ($($name:ident($values:ty) => $forward:ident,)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: $values,
            nValues: usize,
        ) -> fmi3Status {
            unsafe { ffi::$forward(instance, valueReferences, nValueReferences, values, nValues) }
        }
    )*};
}

/// Typed get/set of the types this FMU has no variables of.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_variables {
    ($($name:ident($values:ty) => $function:ident,)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: $values,
            nValues: usize,
        ) -> fmi3Status {
            let (function, present) = (Function::$function, !values.is_null());
            unsafe { ffi::no_variables_of_type(instance, function, valueReferences, nValueReferences, present, nValues) }
        }
    )*};
}

/// Functions of capabilities this FMU does not have: a logged fmi3Error naming the capability.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_unsupported {
    ($($capability:literal => { $($name:ident($($arg:ident: $type:ty),* $(,)?) => $function:ident;)* })*) => {$($(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, $($arg: $type),*) -> fmi3Status {
            let _ = ($($arg,)*);
            unsafe { ffi::unsupported(instance, Function::$function, $capability) }
        }
    )*)*};
}
