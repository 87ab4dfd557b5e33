//! Each model variable is declared once, as a [`Variable`]: name, causality, variability,
//! initial, unit, range, description and accessors. Value references (the table index),
//! get/set dispatch, the modelDescription.xml entries, ModelStructure and the GUID all derive
//! from that one declaration. Start values are the accessor applied to `M::default()`.
//!
//! Models declare their tables with [`variables!`](crate::variables) (named fields); the
//! builders below (`Variable::parameter(name, unit, description, get, set)`, ...) are the
//! positional form, kept for small tables in tests.

/// `causality` of the standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

/// `variability` of the standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// `initial` of the standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Causality {
    pub const fn xml(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

impl Variability {
    pub const fn xml(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

impl Initial {
    pub const fn xml(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// The typed accessors of a variable.
#[derive(Debug)]
pub enum Accessor<M> {
    Float64 { unit: &'static str, min: Option<f64>, max: Option<f64>, get: fn(&M) -> f64, set: Option<fn(&mut M, f64)> },
    Int32 { min: Option<i32>, max: Option<i32>, get: fn(&M) -> i32, set: Option<fn(&mut M, i32)> },
    Boolean { get: fn(&M) -> bool, set: Option<fn(&mut M, bool)> },
}

impl<M> Clone for Accessor<M> {
    fn clone(&self) -> Self {
        match *self {
            Accessor::Float64 { unit, min, max, get, set } => Accessor::Float64 { unit, min, max, get, set },
            Accessor::Int32 { min, max, get, set } => Accessor::Int32 { min, max, get, set },
            Accessor::Boolean { get, set } => Accessor::Boolean { get, set },
        }
    }
}

/// The base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    Float64,
    Int32,
    Boolean,
}

impl BaseType {
    /// The FMI 2.0 spelling (`Real`, `Integer`, `Boolean`): the name in messages, in the GUID's
    /// canonical text and in FMI 2.0's modelDescription.xml (FMI 3.0's writer spells its own).
    pub const fn xml(self) -> &'static str {
        match self {
            BaseType::Float64 => "Real",
            BaseType::Int32 => "Integer",
            BaseType::Boolean => "Boolean",
        }
    }
}

/// One model variable, declared once.
#[derive(Debug)]
pub struct Variable<M> {
    pub name: &'static str,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub accessor: Accessor<M>,
    /// For a tunable parameter that can only change while the model allows it: the reason it
    /// cannot change now, if so (checked when it is set in StepComplete; the set is refused).
    pub tunable_guard: Option<fn(&M) -> Option<String>>,
    /// For an output: the inputs it depends on directly (its getter reads them, so it changes
    /// when they are set, without a doStep). Empty: it changes only in doStep.
    pub depends_on: &'static [&'static str],
}

impl<M> Clone for Variable<M> {
    fn clone(&self) -> Self {
        Self {
            name: self.name,
            description: self.description,
            causality: self.causality,
            variability: self.variability,
            accessor: self.accessor.clone(),
            tunable_guard: self.tunable_guard,
            depends_on: self.depends_on,
        }
    }
}

impl<M> Variable<M> {
    /// The one constructor behind the builders below.
    fn new(
        name: &'static str,
        description: &'static str,
        causality: Causality,
        variability: Variability,
        accessor: Accessor<M>,
    ) -> Self {
        Self { name, description, causality, variability, accessor, tunable_guard: None, depends_on: &[] }
    }

    /// The constructor behind [`variables!`](crate::variables), which names every argument.
    #[doc(hidden)]
    pub fn declared(
        name: &'static str,
        description: &'static str,
        causality: Causality,
        variability: Variability,
        accessor: Accessor<M>,
        tunable_guard: Option<fn(&M) -> Option<String>>,
        depends_on: &'static [&'static str],
    ) -> Self {
        Self { tunable_guard, depends_on, ..Self::new(name, description, causality, variability, accessor) }
    }

    /// A fixed Real parameter (`initial="exact"`): set before initialization.
    pub fn parameter(
        name: &'static str,
        unit: &'static str,
        description: &'static str,
        get: fn(&M) -> f64,
        set: fn(&mut M, f64),
    ) -> Self {
        Self::real(name, unit, description, Causality::Parameter, Variability::Fixed, get, Some(set))
    }

    /// A continuous Real input.
    pub fn input(
        name: &'static str,
        unit: &'static str,
        description: &'static str,
        get: fn(&M) -> f64,
        set: fn(&mut M, f64),
    ) -> Self {
        Self::real(name, unit, description, Causality::Input, Variability::Continuous, get, Some(set))
    }

    /// A continuous Real output (`initial="calculated"`).
    pub fn output(name: &'static str, unit: &'static str, description: &'static str, get: fn(&M) -> f64) -> Self {
        Self::real(name, unit, description, Causality::Output, Variability::Continuous, get, None)
    }

    /// A continuous Real local variable (readable, not settable).
    pub fn local(name: &'static str, unit: &'static str, description: &'static str, get: fn(&M) -> f64) -> Self {
        Self::real(name, unit, description, Causality::Local, Variability::Continuous, get, None)
    }

    /// A fixed Integer parameter (enumerations are Integer parameters with a range).
    pub fn integer_parameter(
        name: &'static str,
        description: &'static str,
        get: fn(&M) -> i32,
        set: fn(&mut M, i32),
    ) -> Self {
        Self::new(
            name,
            description,
            Causality::Parameter,
            Variability::Fixed,
            Accessor::Int32 { min: None, max: None, get, set: Some(set) },
        )
    }

    /// A discrete Integer output.
    pub fn integer_output(name: &'static str, description: &'static str, get: fn(&M) -> i32) -> Self {
        Self::new(
            name,
            description,
            Causality::Output,
            Variability::Discrete,
            Accessor::Int32 { min: None, max: None, get, set: None },
        )
    }

    /// A fixed Boolean parameter.
    pub fn boolean_parameter(
        name: &'static str,
        description: &'static str,
        get: fn(&M) -> bool,
        set: fn(&mut M, bool),
    ) -> Self {
        Self::new(
            name,
            description,
            Causality::Parameter,
            Variability::Fixed,
            Accessor::Boolean { get, set: Some(set) },
        )
    }

    /// A discrete Boolean input.
    pub fn boolean_input(
        name: &'static str,
        description: &'static str,
        get: fn(&M) -> bool,
        set: fn(&mut M, bool),
    ) -> Self {
        Self::new(name, description, Causality::Input, Variability::Discrete, Accessor::Boolean { get, set: Some(set) })
    }

    fn real(
        name: &'static str,
        unit: &'static str,
        description: &'static str,
        causality: Causality,
        variability: Variability,
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
    ) -> Self {
        Self::new(name, description, causality, variability, Accessor::Float64 { unit, min: None, max: None, get, set })
    }

    /// Makes a parameter tunable: settable between communication steps.
    pub fn tunable(mut self) -> Self {
        debug_assert_eq!(self.causality, Causality::Parameter);
        self.variability = Variability::Tunable;
        self
    }

    /// Makes a parameter tunable while `guard` returns `None`; otherwise setting it between
    /// communication steps is refused with the reason `guard` returns.
    pub fn tunable_while(mut self, guard: fn(&M) -> Option<String>) -> Self {
        self = self.tunable();
        self.tunable_guard = Some(guard);
        self
    }

    /// Declares the inputs an output depends on directly (direct feedthrough):
    /// `ModelStructure/Outputs` lists them as its dependencies.
    pub fn depends_on(mut self, inputs: &'static [&'static str]) -> Self {
        debug_assert_eq!(self.causality, Causality::Output);
        self.depends_on = inputs;
        self
    }

    /// Declares the allowed range `[min, max]` of a Real variable (checked on every set).
    pub fn range(mut self, lower: f64, upper: f64) -> Self {
        if let Accessor::Float64 { min, max, .. } = &mut self.accessor {
            *min = Some(lower);
            *max = Some(upper);
        }
        self
    }

    /// Declares a lower bound of a Real variable.
    pub fn min(mut self, lower: f64) -> Self {
        if let Accessor::Float64 { min, .. } = &mut self.accessor {
            *min = Some(lower);
        }
        self
    }

    /// Declares the allowed range of an Integer variable.
    pub fn int_range(mut self, lower: i32, upper: i32) -> Self {
        if let Accessor::Int32 { min, max, .. } = &mut self.accessor {
            *min = Some(lower);
            *max = Some(upper);
        }
        self
    }

    pub fn base_type(&self) -> BaseType {
        match self.accessor {
            Accessor::Float64 { .. } => BaseType::Float64,
            Accessor::Int32 { .. } => BaseType::Int32,
            Accessor::Boolean { .. } => BaseType::Boolean,
        }
    }

    /// `initial` as the standard's table of allowed combinations defines it for our variables:
    /// parameters and inputs are exact, outputs and locals calculated.
    pub fn initial(&self) -> Option<Initial> {
        match self.causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::Input => None,
            Causality::CalculatedParameter | Causality::Output | Causality::Local => Some(Initial::Calculated),
        }
    }

    /// Whether the variable carries a start value in modelDescription.xml.
    pub fn has_start(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }

    pub fn is_settable(&self) -> bool {
        match self.accessor {
            Accessor::Float64 { set, .. } => set.is_some(),
            Accessor::Int32 { set, .. } => set.is_some(),
            Accessor::Boolean { set, .. } => set.is_some(),
        }
    }

    /// Whether the variable may be set in StepComplete (inputs and tunable parameters).
    pub fn settable_during_simulation(&self) -> bool {
        self.causality == Causality::Input || self.variability == Variability::Tunable
    }
}
