//! `export_fmus!`: the FMI 3.0 export line of an FMU library.

/// Exports the 75 FMI 3.0 functions of `fmi3Functions.h` (the list in `functions.rs`) for one
/// or more models; the model is chosen by the instantiationToken (the GUID). Next to
/// `fmi2::export_fmus!` in the same crate:
///
/// ```ignore
/// fmi2::export_fmus!(my_models::Oscillator);
/// fmi3::export_fmus!(my_models::Oscillator);
/// ```
///
/// The functions are `pub unsafe extern "C"` items of `<crate>::fmi3_abi`, and
/// `<crate>::fmi3_abi::fmi3_api()` collects them, so Rust tests can call them in-process.
#[macro_export]
macro_rules! export_fmus {
    ($($model:ty),+ $(,)?) => {
        // An array, not a reference to one: each entry keeps its description once built
        // (interior mutability, which a promoted temporary may not have).
        static FMI3_MODELS: [$crate::__core::ModelEntry; [$(stringify!($model)),+].len()] =
            [$($crate::__core::ModelEntry::of::<$model>()),+];

        /// The model descriptions this library serves, for tests.
        pub fn fmi3_descriptions() -> Vec<Result<$crate::__core::ModelDescription, $crate::__core::DescriptionError>> {
            vec![$($crate::__core::describe::<$model>()),+]
        }

        /// The FMI 3.0 entry points (exported symbols `fmi3*`).
        pub mod fmi3_abi {
            $crate::__fmi3_functions!(export fmi3_api);
        }
    };
}
