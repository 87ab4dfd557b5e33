//! `export_fmus!`: the one export line of an FMU library.

/// Exports the 34 FMI 2.0 common + Co-Simulation functions (and, with `model_exchange:`, the 10
/// Model Exchange ones) for one or more models; the model
/// is chosen by the GUID given to `fmi2Instantiate`. Each FMU library invokes it once:
///
/// ```ignore
/// fmi2::export_fmus!(my_models::Oscillator);
/// ```
///
/// The functions are ordinary `pub unsafe extern "C"` items of the invoking crate, so Rust
/// tests can call them in-process.
///
/// A library whose models offer Model Exchange says so, and exports the 10 Model Exchange
/// functions too (FMI 2.0 exports the functions of the interfaces an FMU has):
///
/// ```ignore
/// fmi2::export_fmus!(model_exchange: my_models::Plant);
/// ```
#[macro_export]
macro_rules! export_fmus {
    (model_exchange: $($model:ty),+ $(,)?) => {
        $crate::export_fmus!(@models exported $($model),+);
    };
    (@models $model_exchange:ident $($model:ty),+) => {
        // An array, not a reference to one: each entry keeps its description once built
        // (interior mutability, which a promoted temporary may not have).
        static FMI2_MODELS: [$crate::__core::ModelEntry; [$(stringify!($model)),+].len()] =
            [$($crate::__core::ModelEntry::of::<$model>()),+];

        $crate::__fmi2_functions!(export fmi2_api $model_exchange);

        /// The model descriptions this library serves, for tests.
        pub fn fmi2_descriptions() -> Vec<Result<$crate::__core::ModelDescription, $crate::__core::DescriptionError>> {
            vec![$($crate::__core::describe::<$model>()),+]
        }
    };
    ($($model:ty),+ $(,)?) => {
        $crate::export_fmus!(@models internal $($model),+);
    };
}

/// The `export` form of the function list: the `#[no_mangle]` C functions (the Model
/// Exchange ones only when `$model_exchange` is `exported`; otherwise they are plain Rust
/// items, reachable in-process through `fmi2_api()` and refused at instantiation anyway) and
/// `fn $api_fn() -> Api`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_export {
    ($api_fn:ident $model_exchange:ident
        without_instance {
            $($free_c:ident $free_field:ident ($($free_arg:ident: $free_ty:ty),*) -> $free_ret:ty $free_body:block)*
        }
        with_instance {
            $($c:ident $function:ident $field:ident [$states:expr] ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block)*
        }
        model_exchange {
            $($me_c:ident $me_function:ident $me_field:ident [$me_states:expr] ($($me_arg:ident: $me_ty:ty),*) -> $me_ret:ty $me_body:block)*
        }
    ) => {
        #[allow(unused_imports)]
        use $crate::types::*;

        $(
            /// # Safety
            /// Pointers as the FMI 2.0 standard describes (NULL is handled).
            #[allow(unsafe_code, non_snake_case, clippy::unused_unit, clippy::too_many_arguments)]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $free_c($($free_arg: $free_ty),*) -> $free_ret $free_body
        )*
        $(
            /// # Safety
            /// Pointers as the FMI 2.0 standard describes (NULL is handled).
            #[allow(unsafe_code, non_snake_case, clippy::unused_unit, clippy::too_many_arguments)]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $c($($arg: $ty),*) -> $ret $body
        )*
        $(
            $crate::__fmi2_export_model_exchange! { $model_exchange $me_c ($($me_arg: $me_ty),*) -> $me_ret $me_body }
        )*

        /// The exported functions as typed pointers, for in-process tests of this library
        /// (a Rust item: not in the shared library's dynamic symbol table).
        pub fn $api_fn() -> $crate::Api {
            $crate::Api { $($free_field: $free_c,)* $($field: $c,)* $($me_field: $me_c,)* }
        }
    };
}

/// One Model Exchange function: an exported symbol, or an internal item.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_export_model_exchange {
    (exported $c:ident ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block) => {
        /// # Safety
        /// Pointers as the FMI 2.0 standard describes (NULL is handled).
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $c($($arg: $ty),*) -> $ret $body
    };
    (internal $c:ident ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block) => {
        /// # Safety
        /// Pointers as the FMI 2.0 standard describes (NULL is handled). Not exported: this
        /// library's models are Co-Simulation only.
        #[allow(unsafe_code, non_snake_case)]
        pub unsafe extern "C" fn $c($($arg: $ty),*) -> $ret $body
    };
}
