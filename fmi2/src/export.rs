//! `export_fmus!`: the one export line of an FMU library.

/// Exports the 34 FMI 2.0 common + Co-Simulation functions for one or more models; the model
/// is chosen by the GUID given to `fmi2Instantiate`. Each FMU library invokes it once:
///
/// ```ignore
/// fmi2::export_fmus!(my_models::Oscillator);
/// ```
///
/// The functions are ordinary `pub unsafe extern "C"` items of the invoking crate, so Rust
/// tests can call them in-process.
#[macro_export]
macro_rules! export_fmus {
    ($($model:ty),+ $(,)?) => {
        static FMI2_MODELS: &[$crate::__core::ModelEntry] = &[$($crate::__core::ModelEntry::of::<$model>()),+];

        $crate::__export_functions!();

        /// The exported functions as typed pointers, for in-process tests of this library
        /// (a Rust item: not in the shared library's dynamic symbol table).
        pub fn fmi2_api() -> $crate::Api {
            $crate::Api {
                get_types_platform: fmi2GetTypesPlatform,
                get_version: fmi2GetVersion,
                set_debug_logging: fmi2SetDebugLogging,
                instantiate: fmi2Instantiate,
                free_instance: fmi2FreeInstance,
                setup_experiment: fmi2SetupExperiment,
                enter_initialization_mode: fmi2EnterInitializationMode,
                exit_initialization_mode: fmi2ExitInitializationMode,
                terminate: fmi2Terminate,
                reset: fmi2Reset,
                get_real: fmi2GetReal,
                get_integer: fmi2GetInteger,
                get_boolean: fmi2GetBoolean,
                get_string: fmi2GetString,
                set_real: fmi2SetReal,
                set_integer: fmi2SetInteger,
                set_boolean: fmi2SetBoolean,
                set_string: fmi2SetString,
                get_fmu_state: fmi2GetFMUstate,
                set_fmu_state: fmi2SetFMUstate,
                free_fmu_state: fmi2FreeFMUstate,
                serialized_fmu_state_size: fmi2SerializedFMUstateSize,
                serialize_fmu_state: fmi2SerializeFMUstate,
                deserialize_fmu_state: fmi2DeSerializeFMUstate,
                get_directional_derivative: fmi2GetDirectionalDerivative,
                set_real_input_derivatives: fmi2SetRealInputDerivatives,
                get_real_output_derivatives: fmi2GetRealOutputDerivatives,
                do_step: fmi2DoStep,
                cancel_step: fmi2CancelStep,
                get_status: fmi2GetStatus,
                get_real_status: fmi2GetRealStatus,
                get_integer_status: fmi2GetIntegerStatus,
                get_boolean_status: fmi2GetBooleanStatus,
                get_string_status: fmi2GetStringStatus,
            }
        }

        /// The model descriptions this library serves, for tests.
        pub fn fmi2_descriptions() -> Vec<Result<$crate::__core::ModelDescription, String>> {
            vec![$($crate::__core::describe::<$model>()),+]
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __export_functions {
    () => {
        use $crate::Function;
        use $crate::ffi;
        #[allow(unused_imports)]
        use $crate::types::{
            fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer, fmi2Real,
            fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
        };

        /// # Safety
        /// Returns a static string.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
            ffi::get_types_platform()
        }

        /// # Safety
        /// Returns a static string.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetVersion() -> fmi2String {
            ffi::get_version()
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard describes (NULL is handled).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: fmi2Component,
            loggingOn: fmi2Boolean,
            nCategories: usize,
            categories: *const fmi2String,
        ) -> fmi2Status {
            unsafe { ffi::set_debug_logging(c, loggingOn, nCategories, categories) }
        }

        /// # Safety
        /// Pointers as the FMI 2.0 standard describes (NULL is handled).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: fmi2String,
            fmuType: fmi2Type,
            fmuGUID: fmi2String,
            fmuResourceLocation: fmi2String,
            functions: *const fmi2CallbackFunctions,
            visible: fmi2Boolean,
            loggingOn: fmi2Boolean,
        ) -> fmi2Component {
            unsafe {
                ffi::instantiate(
                    FMI2_MODELS,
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

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
            unsafe { ffi::free_instance(c) }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: fmi2Component,
            toleranceDefined: fmi2Boolean,
            tolerance: fmi2Real,
            startTime: fmi2Real,
            stopTimeDefined: fmi2Boolean,
            stopTime: fmi2Real,
        ) -> fmi2Status {
            unsafe { ffi::setup_experiment(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime) }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
            unsafe { ffi::simple(c, Function::EnterInitializationMode) }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
            unsafe { ffi::simple(c, Function::ExitInitializationMode) }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
            unsafe { ffi::simple(c, Function::Terminate) }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
            unsafe { ffi::simple(c, Function::Reset) }
        }

        /// # Safety
        /// Arrays of `nvr` elements (NULL allowed when `nvr` is 0).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { ffi::get_real(c, vr, nvr, value) }
        }

        /// # Safety
        /// Arrays of `nvr` elements (NULL allowed when `nvr` is 0).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Integer,
        ) -> fmi2Status {
            unsafe { ffi::get_integer(c, vr, nvr, value) }
        }

        /// # Safety
        /// Arrays of `nvr` elements (NULL allowed when `nvr` is 0).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2Boolean,
        ) -> fmi2Status {
            unsafe { ffi::get_boolean(c, vr, nvr, value) }
        }

        /// # Safety
        /// Arrays of `nvr` elements (NULL allowed when `nvr` is 0).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut fmi2String,
        ) -> fmi2Status {
            unsafe { ffi::get_string(c, vr, nvr, value) }
        }

        /// # Safety
        /// Arrays of `nvr` elements (NULL allowed when `nvr` is 0).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Real,
        ) -> fmi2Status {
            unsafe { ffi::set_real(c, vr, nvr, value) }
        }

        /// # Safety
        /// Arrays of `nvr` elements (NULL allowed when `nvr` is 0).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Integer,
        ) -> fmi2Status {
            unsafe { ffi::set_integer(c, vr, nvr, value) }
        }

        /// # Safety
        /// Arrays of `nvr` elements (NULL allowed when `nvr` is 0).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2Boolean,
        ) -> fmi2Status {
            unsafe { ffi::set_boolean(c, vr, nvr, value) }
        }

        /// # Safety
        /// Arrays of `nvr` elements (NULL allowed when `nvr` is 0).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const fmi2String,
        ) -> fmi2Status {
            unsafe { ffi::set_string(c, vr, nvr, value) }
        }

        /// # Safety
        /// `FMUstate` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
            unsafe { ffi::get_fmu_state(c, FMUstate) }
        }

        /// # Safety
        /// `c` is NULL or a live instance; `FMUstate` is only used as a key.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
            unsafe { ffi::set_fmu_state(c, FMUstate) }
        }

        /// # Safety
        /// `FMUstate` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
            unsafe { ffi::free_fmu_state(c, FMUstate) }
        }

        /// # Safety
        /// `size` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: fmi2Component,
            FMUstate: fmi2FMUstate,
            size: *mut usize,
        ) -> fmi2Status {
            unsafe { ffi::serialized_fmu_state_size(c, FMUstate, size) }
        }

        /// # Safety
        /// `serializedState` has `size` writable bytes.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: fmi2Component,
            FMUstate: fmi2FMUstate,
            serializedState: *mut fmi2Byte,
            size: usize,
        ) -> fmi2Status {
            unsafe { ffi::serialize_fmu_state(c, FMUstate, serializedState, size) }
        }

        /// # Safety
        /// `serializedState` has `size` readable bytes; `FMUstate` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: fmi2Component,
            serializedState: *const fmi2Byte,
            size: usize,
            FMUstate: *mut fmi2FMUstate,
        ) -> fmi2Status {
            unsafe { ffi::deserialize_fmu_state(c, serializedState, size, FMUstate) }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: fmi2Component,
            vUnknown_ref: *const fmi2ValueReference,
            nUnknown: usize,
            vKnown_ref: *const fmi2ValueReference,
            nKnown: usize,
            dvKnown: *const fmi2Real,
            dvUnknown: *mut fmi2Real,
        ) -> fmi2Status {
            let _ = (vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown);
            unsafe {
                ffi::unsupported(
                    c,
                    Function::GetDirectionalDerivative,
                    "directional derivatives (providesDirectionalDerivative=false)",
                )
            }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            order: *const fmi2Integer,
            value: *const fmi2Real,
        ) -> fmi2Status {
            let _ = (vr, nvr, order, value);
            unsafe {
                ffi::unsupported(c, Function::SetRealInputDerivatives, "input derivatives (canInterpolateInputs=false)")
            }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            order: *const fmi2Integer,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            let _ = (vr, nvr, order, value);
            unsafe {
                ffi::unsupported(
                    c,
                    Function::GetRealOutputDerivatives,
                    "output derivatives (maxOutputDerivativeOrder=0)",
                )
            }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: fmi2Component,
            currentCommunicationPoint: fmi2Real,
            communicationStepSize: fmi2Real,
            noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
        ) -> fmi2Status {
            let _ = noSetFMUStatePriorToCurrentPoint;
            unsafe { ffi::do_step(c, currentCommunicationPoint, communicationStepSize) }
        }

        /// # Safety
        /// `c` is NULL or a live instance.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
            unsafe { ffi::unsupported(c, Function::CancelStep, "asynchronous steps") }
        }

        /// # Safety
        /// `value` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Status,
        ) -> fmi2Status {
            unsafe { ffi::get_other_status(c, Function::GetStatus, s, value) }
        }

        /// # Safety
        /// `value` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { ffi::get_real_status(c, s, value) }
        }

        /// # Safety
        /// `value` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Integer,
        ) -> fmi2Status {
            unsafe { ffi::get_other_status(c, Function::GetIntegerStatus, s, value) }
        }

        /// # Safety
        /// `value` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2Boolean,
        ) -> fmi2Status {
            unsafe { ffi::get_boolean_status(c, s, value) }
        }

        /// # Safety
        /// `value` is NULL or writable.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut fmi2String,
        ) -> fmi2Status {
            unsafe { ffi::get_other_status(c, Function::GetStringStatus, s, value) }
        }
    };
}
