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

        $crate::__fmi2_functions!(export fmi2_api);

        /// The model descriptions this library serves, for tests.
        pub fn fmi2_descriptions() -> Vec<Result<$crate::__core::ModelDescription, String>> {
            vec![$($crate::__core::describe::<$model>()),+]
        }
    };
}
