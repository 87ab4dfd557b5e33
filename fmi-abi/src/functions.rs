//! The expansion of a standard's one function list (`fmi2::__fmi2_functions!`,
//! `fmi3::__fmi3_functions!`), shared by both standards. A list names, for each C function:
//!
//! - without an instance (`fmi2Instantiate`, `fmi3GetVersion`, ...): the C name, the `Api`
//!   field, the C parameters and return type, and the body;
//! - with an instance: the C name, the `Function` variant, the states in which the standard
//!   allows the call (a `StateSet` expression of the standard's `state_machine.rs`), the `Api`
//!   field, the C parameters and return type, and the body (one call into the standard's `ffi`).
//!
//! Its forms:
//!
//! - `enum`: the `Function` enum with `ALL`, `c_name` and `allowed_states` (the
//!   calling-sequence table);
//! - `api`: the `Api` struct of typed function pointers;
//! - `export NAME`: the `#[no_mangle]` C functions and `fn NAME() -> Api` (a Rust item, not in
//!   the dynamic symbol table) that collects them, for in-process tests;
//! - `callback NAME (ARGS)`: `NAME! { (ARGS) cname field; ... }` over the instance functions,
//!   e.g. for the conformance suite's checks against the official header.
//!
//! Each standard's list macro passes its list here with the form it was given; a standard
//! adds a function (Model Exchange, say) by adding one entry to its list.

/// Expands `without_instance { ... } with_instance { ... }` in one form (see the module doc).
/// `$krate` is the standard crate (`$crate` of its list macro), `$standard` its name in docs.
#[doc(hidden)]
#[macro_export]
macro_rules! __expand_functions {
    (
        $krate:tt $standard:literal [$($form:tt)*]
        without_instance {
            $($free_c:ident $free_field:ident ($($free_arg:ident: $free_ty:ty),*) -> $free_ret:ty $free_body:block)*
        }
        with_instance {
            $($c:ident $function:ident $field:ident [$states:expr] ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block)*
        }
    ) => {
        $crate::__expand_functions! { @$($form)*; $krate $standard
            [$($free_c $free_field ($($free_arg: $free_ty),*) -> $free_ret $free_body)*]
            [$($c $function $field [$states] ($($arg: $ty),*) -> $ret $body)*]
        }
    };
    (@enum; $krate:tt $standard:literal
        [$($free_c:ident $free_field:ident ($($free_arg:ident: $free_ty:ty),*) -> $free_ret:ty $free_body:block)*]
        [$($c:ident $function:ident $field:ident [$states:expr] ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block)*]
    ) => {
        #[doc = concat!("Every instance function of the ", $standard, " API (",
            $(concat!("`", stringify!($free_c), "`, "),)* "which have no instance, are not listed).")]
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function { $($function),* }

        impl Function {
            pub const ALL: &[Function] = &[$(Function::$function),*];

            /// The calling-sequence table of the standard: the states in which a call is allowed.
            pub const fn allowed_states(self) -> StateSet {
                match self { $(Function::$function => $states),* }
            }

            /// The C name, for messages.
            pub const fn c_name(self) -> &'static str {
                match self { $(Function::$function => stringify!($c)),* }
            }
        }
    };
    (@api; $krate:tt $standard:literal
        [$($free_c:ident $free_field:ident ($($free_arg:ident: $free_ty:ty),*) -> $free_ret:ty $free_body:block)*]
        [$($c:ident $function:ident $field:ident [$states:expr] ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block)*]
    ) => {
        #[doc = concat!("Function pointers to the exported functions of one ", $standard,
            " library (see `export_fmus!`), for in-process tests through the C ABI.")]
        #[derive(Debug, Clone, Copy)]
        #[allow(clippy::unused_unit)]
        pub struct Api {
            $(pub $free_field: unsafe extern "C" fn($($free_ty),*) -> $free_ret,)*
            $(pub $field: unsafe extern "C" fn($($ty),*) -> $ret,)*
        }
    };
    (@export $api_fn:ident; $krate:tt $standard:literal
        [$($free_c:ident $free_field:ident ($($free_arg:ident: $free_ty:ty),*) -> $free_ret:ty $free_body:block)*]
        [$($c:ident $function:ident $field:ident [$states:expr] ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block)*]
    ) => {
        #[allow(unused_imports)]
        use $krate::types::*;

        $(
            #[doc = concat!("# Safety\nPointers as the ", $standard, " standard describes (NULL is handled).")]
            #[allow(unsafe_code, non_snake_case, clippy::unused_unit, clippy::too_many_arguments)]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $free_c($($free_arg: $free_ty),*) -> $free_ret $free_body
        )*
        $(
            #[doc = concat!("# Safety\nPointers as the ", $standard, " standard describes (NULL is handled).")]
            #[allow(unsafe_code, non_snake_case, clippy::unused_unit, clippy::too_many_arguments)]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $c($($arg: $ty),*) -> $ret $body
        )*

        /// The exported functions as typed pointers, for in-process tests of this library
        /// (a Rust item: not in the shared library's dynamic symbol table).
        pub fn $api_fn() -> $krate::Api {
            $krate::Api { $($free_field: $free_c,)* $($field: $c,)* }
        }
    };
    (@callback $callback:ident ($($args:tt)*); $krate:tt $standard:literal
        [$($free_c:ident $free_field:ident ($($free_arg:ident: $free_ty:ty),*) -> $free_ret:ty $free_body:block)*]
        [$($c:ident $function:ident $field:ident [$states:expr] ($($arg:ident: $ty:ty),*) -> $ret:ty $body:block)*]
    ) => {
        $callback! { ($($args)*) $($c $field;)* }
    };
}

/// `StateSet`: a set of the standard's `$state`s (a fieldless enum of at most 16 states) as a
/// bit mask, the type of the list's calling-sequence column.
#[doc(hidden)]
#[macro_export]
macro_rules! __state_set {
    ($state:ident) => {
        /// A set of states, as a bit mask.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub struct StateSet(u16);

        impl StateSet {
            pub const fn of(states: &[$state]) -> Self {
                let mut mask = 0;
                let mut i = 0;
                while i < states.len() {
                    mask |= 1 << (states[i] as u16);
                    i += 1;
                }
                StateSet(mask)
            }

            /// The states of `self` that are not in `other`.
            pub const fn without(self, other: StateSet) -> Self {
                StateSet(self.0 & !other.0)
            }

            pub const fn contains(self, state: $state) -> bool {
                self.0 & (1 << (state as u16)) != 0
            }
        }
    };
}
