//! [`variables!`](crate::variables): a model's variable table as named declarations.
//!
//! ```
//! # use fmi_core::{Variable, variables};
//! #[derive(Default)]
//! struct Lag { tau: f64, u: f64, y: [f64; 2] }
//!
//! fn table() -> Vec<Variable<Lag>> {
//!     variables! { Lag;
//!         parameter tau: Float64 { unit: "s", min: 1e-9, description: "Time constant", value: tau },
//!         input u: Float64 { unit: "", description: "Input", value: u },
//!         output (y_0, y_1): [Float64; 2] { unit: "", description: "Output", value: y },
//!         for ($i, $axis) in [(0, "x"), (1, "y")] {
//!             output ["y_", $axis]: Float64 { unit: "", description: concat!("Output ", $axis), value: y[$i] },
//!         },
//!     }
//! }
//! assert_eq!(table().iter().map(|v| v.name).collect::<Vec<_>>(), ["tau", "u", "y_0", "y_1", "y_x", "y_y"]);
//! ```
//!
//! A declaration is `KIND NAME: TYPE { FIELDS }`:
//! - KIND: `parameter` (fixed, `initial="exact"`), `input`, `output` or `local`;
//! - NAME: an identifier (`m_b`), a string literal, or a template `["link", $j, "_mass"]`
//!   (the pieces are `concat!`ed);
//! - TYPE: `Float64`, `Int32` or `Boolean` (Real and Integer variables are continuous and
//!   discrete: non-parameter Float64 variables are continuous, the others discrete);
//! - FIELDS, by name, in any order, each at most once:
//!   - `description: EXPR` (required) and `unit: EXPR` (required for Float64, refused for others);
//!   - `value: PLACE`: a place on the model (`params.links[0].mass`); it gives the getter and,
//!     for parameters and inputs, the setter (`m.PLACE = v`). Or explicitly `get: |m| ..` and,
//!     for parameters and inputs, `set: |m, v| ..` (for a setter that writes two places);
//!   - `min: EXPR`, `max: EXPR`: the allowed range (Float64, Int32);
//!   - `tunable: true` or `tunable_while: GUARD` (parameters only; see
//!     [`Variable::tunable_while`](crate::Variable::tunable_while));
//!   - `depends_on: [NAMES]` (outputs only; see [`Variable::depends_on`](crate::Variable::depends_on)).
//!
//! An array `KIND (NAME0, NAME1, ..): [TYPE; N] { FIELDS }` declares N variables with the same
//! fields; its `value: PLACE` gives element i the place `PLACE[i]`.
//!
//! Mistakes are compile errors that name the variable: a missing `description:`, a Float64
//! without `unit:`, a field given twice (so a unit cannot stand in a description's place), an
//! unknown field, a setter on an output, `depends_on` off an output, `tunable` off a parameter:
//! ```compile_fail
//! # struct M { x: f64 }
//! let _ = fmi_core::variables! { M; parameter x: Float64 { description: "no unit", value: x } };
//! ```
//! ```compile_fail
//! # struct M { x: f64 }
//! let _ = fmi_core::variables! { M; parameter x: Float64 { unit: "m", unit: "Position", value: x } };
//! ```
//! ```compile_fail
//! # struct M { x: f64 }
//! let _ = fmi_core::variables! { M; output x: Float64 { unit: "m", description: "X", get: |m| m.x, set: |m, v| m.x = v } };
//! ```
//! ```compile_fail
//! # struct M { x: f64 }
//! let _ = fmi_core::variables! { M; input x: Float64 { unit: "m", description: "X", value: x, tunable: true } };
//! ```
//!
//! A family `for ($a, $b) in [(A1, B1), (A2, B2)] { DECLARATIONS }` (or `for ($j) in [1, 2]`)
//! repeats its declarations once per tuple, with `$a`, `$b` replaced by its elements; families
//! nest. Declarations are separated by commas; the table is in declaration order (the value
//! references).

/// A model's variable table, `Vec<Variable<MODEL>>`, from named declarations: see the
/// [module documentation](crate::declare).
#[macro_export]
macro_rules! variables {
    ($model:ty; $($declarations:tt)*) => {{
        let mut variables: ::std::vec::Vec<$crate::Variable<$model>> = ::std::vec::Vec::new();
        $crate::__variable_items!(variables; $model; $($declarations)*);
        variables
    }};
}

/// A list of declarations and families (each five token trees).
#[doc(hidden)]
#[macro_export]
macro_rules! __variable_items {
    ($vars:ident; $model:ty; $($a:tt $b:tt $c:tt $d:tt $e:tt),* $(,)?) => {
        $( $crate::__variable_item!($vars; $model; $a $b $c $d $e); )*
    };
    ($vars:ident; $model:ty; $($other:tt)*) => {
        ::core::compile_error!(concat!(
            "variables!: expected comma-separated `KIND NAME: TYPE { FIELDS }` or ",
            "`for ($a, ..) in [..] { .. }`, in: ",
            stringify!($($other)*)
        ));
    };
}

/// One declaration or family.
#[doc(hidden)]
#[macro_export]
macro_rules! __variable_item {
    // A family over single values: `for ($j) in [1, 2, 3]`.
    ($vars:ident; $model:ty; for ($dollar:tt $var:ident) in [$($value:tt),* $(,)?] { $($body:tt)* }) => {{
        macro_rules! __variable_family {
            ($dollar $var:tt) => { $crate::__variable_items!($vars; $model; $($body)*); };
        }
        $( { __variable_family!($value); } )*
    }};
    // A family over tuples: `for ($a, $b) in [(1, "x"), (2, "y")]`.
    ($vars:ident; $model:ty; for ($($dollar:tt $var:ident),+) in [$(($($value:tt)*)),* $(,)?] { $($body:tt)* }) => {{
        macro_rules! __variable_family {
            ($($dollar $var:tt),+) => { $crate::__variable_items!($vars; $model; $($body)*); };
        }
        $( { __variable_family!($($value)*); } )*
    }};
    ($vars:ident; $model:ty; for $($other:tt)*) => {
        ::core::compile_error!(concat!(
            "variables!: a family is `for ($a, $b) in [(A1, B1), ..] { .. }`, got: for ",
            stringify!($($other)*)
        ));
    };
    // An array: `input (x, y, z): [Float64; 3] { .., value: PLACE }`, element i reads PLACE[i].
    ($vars:ident; $model:ty; $kind:ident ($($name:tt),+ $(,)?) : [$ty:ident; $len:literal] { $($fields:tt)* }) => {{
        const _: () = assert!(
            [$(stringify!($name)),+].len() == $len,
            "variables!: an array declaration needs as many names as its length"
        );
        $crate::__variable_array!($vars; $model; $kind $ty [$($fields)*] [0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15] $($name)+);
    }};
    ($vars:ident; $model:ty; $kind:ident $name:tt : $ty:ident { $($fields:tt)* }) => {
        $vars.push($crate::__variable_fields!(
            @field [$model; $kind; $ty; $name; ()] { [] [] [] [] [] [] [] [] } $($fields)*
        ));
    };
    ($vars:ident; $model:ty; $($other:tt)*) => {
        ::core::compile_error!(concat!(
            "variables!: a declaration is `KIND NAME: TYPE { FIELDS }`, got: ",
            stringify!($($other)*)
        ));
    };
}

/// The elements of an array declaration, each with the next index.
#[doc(hidden)]
#[macro_export]
macro_rules! __variable_array {
    ($vars:ident; $model:ty; $kind:ident $ty:ident [$($fields:tt)*] [$index:tt $($indices:tt)*] $name:tt $($names:tt)*) => {
        $vars.push($crate::__variable_fields!(
            @field [$model; $kind; $ty; $name; ([$index])] { [] [] [] [] [] [] [] [] } $($fields)*
        ));
        $crate::__variable_array!($vars; $model; $kind $ty [$($fields)*] [$($indices)*] $($names)*);
    };
    ($vars:ident; $model:ty; $kind:ident $ty:ident [$($fields:tt)*] [$($indices:tt)*]) => {};
    ($vars:ident; $model:ty; $kind:ident $ty:ident [$($fields:tt)*] [] $($names:tt)+) => {
        ::core::compile_error!("variables!: an array declaration has at most 16 elements")
    };
}

/// Collects the named fields into slots `{ unit description min max get set tunable
/// depends_on }` (each `[]` until given), then builds the [`Variable`](crate::Variable).
#[doc(hidden)]
#[macro_export]
macro_rules! __variable_fields {
    (@field $h:tt { [] $d:tt $mn:tt $mx:tt $g:tt $s:tt $t:tt $dp:tt } unit: $v:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { [$v] $d $mn $mx $g $s $t $dp } $($($rest)*)?)
    };
    (@field $h:tt { $u:tt [] $mn:tt $mx:tt $g:tt $s:tt $t:tt $dp:tt } description: $v:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { $u [$v] $mn $mx $g $s $t $dp } $($($rest)*)?)
    };
    (@field $h:tt { $u:tt $d:tt [] $mx:tt $g:tt $s:tt $t:tt $dp:tt } min: $v:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { $u $d [$v] $mx $g $s $t $dp } $($($rest)*)?)
    };
    (@field $h:tt { $u:tt $d:tt $mn:tt [] $g:tt $s:tt $t:tt $dp:tt } max: $v:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { $u $d $mn [$v] $g $s $t $dp } $($($rest)*)?)
    };
    (@field $h:tt { $u:tt $d:tt $mn:tt $mx:tt [] $s:tt $t:tt $dp:tt } get: $v:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { $u $d $mn $mx [$v] $s $t $dp } $($($rest)*)?)
    };
    (@field $h:tt { $u:tt $d:tt $mn:tt $mx:tt $g:tt [] $t:tt $dp:tt } set: $v:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { $u $d $mn $mx $g [$v] $t $dp } $($($rest)*)?)
    };
    (@field $h:tt { $u:tt $d:tt $mn:tt $mx:tt $g:tt $s:tt [] $dp:tt } tunable: true $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { $u $d $mn $mx $g $s [always] $dp } $($($rest)*)?)
    };
    (@field $h:tt { $u:tt $d:tt $mn:tt $mx:tt $g:tt $s:tt [] $dp:tt } tunable_while: $v:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { $u $d $mn $mx $g $s [while $v] $dp } $($($rest)*)?)
    };
    (@field $h:tt { $u:tt $d:tt $mn:tt $mx:tt $g:tt $s:tt $t:tt [] } depends_on: $v:expr $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field $h { $u $d $mn $mx $g $s $t [$v] } $($($rest)*)?)
    };
    // `value: PLACE`: the place's tokens run to the next top-level comma.
    (@field $h:tt { $u:tt $d:tt $mn:tt $mx:tt [] [] $t:tt $dp:tt } value: $($rest:tt)*) => {
        $crate::__variable_fields!(@place $h { $u $d $mn $mx [] [] $t $dp } [] $($rest)*)
    };
    (@place [$model:ty; $kind:ident; $ty:ident; $name:tt; ($($index:tt)*)] { $u:tt $d:tt $mn:tt $mx:tt [] [] $t:tt $dp:tt }
        [$($p:tt)+] $(, $($rest:tt)*)?) => {
        $crate::__variable_fields!(@field [$model; $kind; $ty; $name; ($($index)*)]
            { $u $d $mn $mx [|m| m.$($p)+ $($index)*] [@place $($p)+ $($index)*] $t $dp } $($($rest)*)?)
    };
    (@place $h:tt $slots:tt [$($p:tt)*] $next:tt $($rest:tt)*) => {
        $crate::__variable_fields!(@place $h $slots [$($p)* $next] $($rest)*)
    };
    (@place [$model:ty; $kind:ident; $ty:ident; $name:tt; $index:tt] $slots:tt []) => {
        ::core::compile_error!(concat!("variables!: `value:` of `", stringify!($name), "` needs a place on the model"))
    };
    (@field [$model:ty; $kind:ident; $ty:ident; $name:tt; $index:tt] $slots:tt $(,)?) => {
        $crate::__variable_build!([$model; $kind; $ty; $name; $index] $slots)
    };
    (@field [$model:ty; $kind:ident; $ty:ident; $name:tt; $index:tt] $slots:tt
        $field:ident : $($rest:tt)*) => {
        ::core::compile_error!(concat!(
            "variables!: `", stringify!($name), "`: field `", stringify!($field),
            "` is unknown, given twice, or conflicts with one given (`value` with `get`/`set`, ",
            "`tunable` with `tunable_while`); the fields are description, unit, value, get, set, ",
            "min, max, tunable, tunable_while, depends_on"
        ))
    };
    (@field [$model:ty; $kind:ident; $ty:ident; $name:tt; $index:tt] $slots:tt $($rest:tt)*) => {
        ::core::compile_error!(concat!(
            "variables!: `", stringify!($name), "`: expected `FIELD: VALUE, ..`, got: ", stringify!($($rest)*)
        ))
    };
}

/// Builds one [`Variable`](crate::Variable) from its filled slots.
#[doc(hidden)]
#[macro_export]
macro_rules! __variable_build {
    ([$model:ty; $kind:ident; $ty:ident; $name:tt; $index:tt] { $u:tt [] $($rest:tt)* }) => {
        ::core::compile_error!(concat!("variables!: `", stringify!($name), "` needs a `description:`"))
    };
    ([$model:ty; $kind:ident; $ty:ident; $name:tt; $index:tt] { $u:tt $d:tt $mn:tt $mx:tt [] $($rest:tt)* }) => {
        ::core::compile_error!(concat!("variables!: `", stringify!($name), "` needs `value:` or `get:`"))
    };
    ([$model:ty; $kind:ident; $ty:ident; $name:tt; ()] $slots:tt) => {
        $crate::__variable_build!(@checked [$model; $kind; $ty; $name] $slots)
    };
    ([$model:ty; $kind:ident; $ty:ident; $name:tt; $index:tt] { $u:tt $d:tt $mn:tt $mx:tt $g:tt [@place $($p:tt)*] $t:tt $dp:tt }) => {
        $crate::__variable_build!(@checked [$model; $kind; $ty; $name] { $u $d $mn $mx $g [@place $($p)*] $t $dp })
    };
    ([$model:ty; $kind:ident; $ty:ident; $name:tt; $index:tt] $slots:tt) => {
        ::core::compile_error!(concat!(
            "variables!: `", stringify!($name), "`: an array declaration takes `value:`, not `get:`/`set:`"
        ))
    };
    (@checked [$model:ty; $kind:ident; $ty:ident; $name:tt] { $u:tt [$d:expr] $mn:tt $mx:tt $g:tt $s:tt $t:tt $dp:tt }) => {
        $crate::Variable::<$model>::declared(
            $crate::__variable_name!($name),
            $d,
            $crate::__variable_causality!($kind $name),
            $crate::__variable_variability!($kind $ty $t $name),
            $crate::__variable_accessor!($model; $kind $ty $name; $u $mn $mx $g $s),
            $crate::__variable_guard!($t),
            $crate::__variable_depends_on!($kind $name $dp),
        )
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __variable_name {
    ($name:ident) => {
        stringify!($name)
    };
    ($name:literal) => {
        $name
    };
    ([$($piece:tt)*]) => {
        concat!($($piece)*)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __variable_causality {
    (parameter $name:tt) => {
        $crate::Causality::Parameter
    };
    (input $name:tt) => {
        $crate::Causality::Input
    };
    (output $name:tt) => {
        $crate::Causality::Output
    };
    (local $name:tt) => {
        $crate::Causality::Local
    };
    ($kind:ident $name:tt) => {
        ::core::compile_error!(concat!(
            "variables!: `",
            stringify!($name),
            "`: unknown kind `",
            stringify!($kind),
            "` (parameter, input, output or local)"
        ))
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __variable_variability {
    (parameter $ty:ident [] $name:tt) => {
        $crate::Variability::Fixed
    };
    (parameter $ty:ident [$($t:tt)+] $name:tt) => {
        $crate::Variability::Tunable
    };
    ($kind:ident $ty:ident [$($t:tt)+] $name:tt) => {
        ::core::compile_error!(concat!("variables!: `", stringify!($name), "`: only a parameter can be tunable"))
    };
    ($kind:ident Float64 [] $name:tt) => {
        $crate::Variability::Continuous
    };
    ($kind:ident $ty:ident [] $name:tt) => {
        $crate::Variability::Discrete
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __variable_guard {
    ([]) => {
        None
    };
    ([always]) => {
        None
    };
    ([while $guard:expr]) => {
        Some($guard)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __variable_depends_on {
    ($kind:ident $name:tt []) => {
        &[]
    };
    (output $name:tt [$inputs:expr]) => {
        &$inputs
    };
    ($kind:ident $name:tt [$inputs:expr]) => {
        ::core::compile_error!(concat!("variables!: `", stringify!($name), "`: only an output has `depends_on`"))
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __variable_accessor {
    ($model:ty; $kind:ident Float64 $name:tt; [] $($rest:tt)*) => {
        ::core::compile_error!(concat!("variables!: `", stringify!($name), "` (Float64) needs a `unit:` (\"\" for none)"))
    };
    ($model:ty; $kind:ident Float64 $name:tt; [$unit:expr] $mn:tt $mx:tt [$get:expr] $s:tt) => {
        $crate::Accessor::<$model>::Float64 {
            unit: $unit,
            min: $crate::__variable_option!($mn),
            max: $crate::__variable_option!($mx),
            get: $get,
            set: $crate::__variable_setter!($kind $name $s),
        }
    };
    ($model:ty; $kind:ident Int32 $name:tt; [] $mn:tt $mx:tt [$get:expr] $s:tt) => {
        $crate::Accessor::<$model>::Int32 {
            min: $crate::__variable_option!($mn),
            max: $crate::__variable_option!($mx),
            get: $get,
            set: $crate::__variable_setter!($kind $name $s),
        }
    };
    ($model:ty; $kind:ident Boolean $name:tt; [] [] [] [$get:expr] $s:tt) => {
        $crate::Accessor::<$model>::Boolean { get: $get, set: $crate::__variable_setter!($kind $name $s) }
    };
    ($model:ty; $kind:ident Boolean $name:tt; $($rest:tt)*) => {
        ::core::compile_error!(concat!("variables!: `", stringify!($name), "` (Boolean) takes no unit, min or max"))
    };
    ($model:ty; $kind:ident Int32 $name:tt; $($rest:tt)*) => {
        ::core::compile_error!(concat!("variables!: `", stringify!($name), "` (Int32) takes no unit"))
    };
    ($model:ty; $kind:ident $ty:ident $name:tt; $($rest:tt)*) => {
        ::core::compile_error!(concat!(
            "variables!: `", stringify!($name), "`: unknown type `", stringify!($ty), "` (Float64, Int32 or Boolean)"
        ))
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __variable_option {
    ([]) => {
        None
    };
    ([$value:expr]) => {
        Some($value)
    };
}

/// The setter: parameters and inputs have one (from `value:` or `set:`), outputs and locals none.
#[doc(hidden)]
#[macro_export]
macro_rules! __variable_setter {
    (parameter $name:tt [@place $($p:tt)+]) => {
        Some(|m, v| m.$($p)+ = v)
    };
    (input $name:tt [@place $($p:tt)+]) => {
        Some(|m, v| m.$($p)+ = v)
    };
    (parameter $name:tt []) => {
        ::core::compile_error!(concat!("variables!: parameter `", stringify!($name), "` needs `value:` or `set:`"))
    };
    (input $name:tt []) => {
        ::core::compile_error!(concat!("variables!: input `", stringify!($name), "` needs `value:` or `set:`"))
    };
    (parameter $name:tt [$set:expr]) => {
        Some($set)
    };
    (input $name:tt [$set:expr]) => {
        Some($set)
    };
    ($kind:ident $name:tt [@place $($p:tt)+]) => {
        None
    };
    ($kind:ident $name:tt []) => {
        None
    };
    ($kind:ident $name:tt [$set:expr]) => {
        ::core::compile_error!(concat!(
            "variables!: `", stringify!($name), "`: an ", stringify!($kind), " is not settable (no `set:`)"
        ))
    };
}

#[cfg(test)]
mod tests {
    use crate::{Accessor, Causality, Variability, Variable};

    #[derive(Default)]
    struct Toy {
        gain: f64,
        matrix: [[f64; 2]; 2],
        links: [[f64; 3]; 2],
        count: i32,
        on: bool,
        u: f64,
        y: [f64; 3],
        locked: bool,
    }

    fn locked(m: &Toy) -> Option<String> {
        m.locked.then(|| "locked".to_string())
    }

    fn table() -> Vec<Variable<Toy>> {
        variables! { Toy;
            parameter gain: Float64 { unit: "1/s", min: 0.0, max: 2.0, tunable_while: locked, description: "Gain", value: gain },
            parameter "matrix_xy": Float64 {
                unit: "",
                description: "Off-diagonal entry (sets both)",
                get: |m| m.matrix[0][1],
                set: |m, v| {
                    m.matrix[0][1] = v;
                    m.matrix[1][0] = v;
                },
            },
            for ($j) in [1, 2] {
                for ($i, $x) in [(0, "x"), (1, "y"), (2, "z")] {
                    parameter ["link", $j, "_", $x]: Float64 {
                        unit: "m", description: concat!("Link ", $j, ", ", $x), value: links[$j - 1][$i],
                    },
                },
            },
            parameter count: Int32 { min: 1, description: "Count", tunable: true, value: count },
            input on: Boolean { description: "Switch", value: on },
            input u: Float64 { unit: "V", description: "Input", value: u },
            output (y_a, y_b, y_c): [Float64; 3] { unit: "V", description: "Outputs", depends_on: ["u"], value: y },
            output n: Int32 { description: "Count out", get: |m| 2 * m.count },
            local sum: Float64 { unit: "V", description: "Sum", get: |m| m.y.iter().sum() },
        }
    }

    #[test]
    fn names_order_and_kinds() {
        let vars = table();
        let names: Vec<_> = vars.iter().map(|v| v.name).collect();
        assert_eq!(
            names,
            [
                "gain",
                "matrix_xy",
                "link1_x",
                "link1_y",
                "link1_z",
                "link2_x",
                "link2_y",
                "link2_z",
                "count",
                "on",
                "u",
                "y_a",
                "y_b",
                "y_c",
                "n",
                "sum"
            ]
        );
        assert_eq!(vars[3].description, "Link 1, y");
        let kinds: Vec<_> = vars.iter().map(|v| (v.causality, v.variability)).collect();
        assert_eq!(kinds[0], (Causality::Parameter, Variability::Tunable));
        assert_eq!(kinds[1], (Causality::Parameter, Variability::Fixed));
        assert_eq!(kinds[8], (Causality::Parameter, Variability::Tunable));
        assert_eq!(kinds[9], (Causality::Input, Variability::Discrete));
        assert_eq!(kinds[10], (Causality::Input, Variability::Continuous));
        assert_eq!(kinds[11], (Causality::Output, Variability::Continuous));
        assert_eq!(kinds[14], (Causality::Output, Variability::Discrete));
        assert_eq!(kinds[15], (Causality::Local, Variability::Continuous));
        assert!(vars[0].tunable_guard.is_some() && vars[8].tunable_guard.is_none());
        assert_eq!(vars[12].depends_on, ["u"]);
        assert!(vars[10].depends_on.is_empty());
        assert!(vars.iter().map(|v| v.is_settable()).eq([true; 11].into_iter().chain([false; 5])));
    }

    #[test]
    fn accessors_read_and_write_their_places() {
        let vars = table();
        let mut toy = Toy::default();
        for (k, v) in vars.iter().enumerate() {
            match v.accessor {
                Accessor::Float64 { set: Some(set), get, .. } => {
                    set(&mut toy, k as f64);
                    assert_eq!(get(&toy), k as f64, "{}", v.name);
                }
                Accessor::Int32 { set: Some(set), get, .. } => {
                    set(&mut toy, 7);
                    assert_eq!(get(&toy), 7);
                }
                Accessor::Boolean { set: Some(set), get } => {
                    set(&mut toy, true);
                    assert!(get(&toy));
                }
                _ => {}
            }
        }
        assert_eq!(toy.matrix, [[0.0, 1.0], [1.0, 0.0]]);
        assert_eq!(toy.links, [[2.0, 3.0, 4.0], [5.0, 6.0, 7.0]]);
        toy.y = [1.0, 2.0, 4.0];
        let read: Vec<f64> = vars[11..]
            .iter()
            .filter_map(|v| match v.accessor {
                Accessor::Float64 { get, .. } => Some(get(&toy)),
                _ => None,
            })
            .collect();
        assert_eq!(read, [1.0, 2.0, 4.0, 7.0]);
        toy.locked = true;
        assert_eq!((vars[0].tunable_guard.unwrap())(&toy).as_deref(), Some("locked"));
        match vars[0].accessor {
            Accessor::Float64 { unit, min, max, .. } => assert_eq!((unit, min, max), ("1/s", Some(0.0), Some(2.0))),
            _ => unreachable!(),
        }
        match vars[8].accessor {
            Accessor::Int32 { min, max, .. } => assert_eq!((min, max), (Some(1), None)),
            _ => unreachable!(),
        }
    }
}
