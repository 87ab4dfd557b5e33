//! The interface of a model as data: everything modelDescription.xml holds, derived from the
//! model's variable table. The packager writes it as XML; the GUID is a UUID v5 of its
//! canonical text, so it changes exactly when the interface changes.

use std::fmt::Write;

use crate::{Accessor, BaseType, Causality, Initial, LOG_CATEGORIES, Model, ModelInfo, Variability, Variable};

/// A start value as it appears in modelDescription.xml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartValue {
    Float64(f64),
    Int32(i32),
    Boolean(bool),
}

impl StartValue {
    /// The XML text: shortest representation that round-trips exactly.
    pub fn xml(&self) -> String {
        match self {
            StartValue::Float64(v) => format!("{v:?}"),
            StartValue::Int32(v) => v.to_string(),
            StartValue::Boolean(v) => v.to_string(),
        }
    }
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableDescription {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub base_type: BaseType,
    /// Empty when the variable has no unit.
    pub unit: &'static str,
    pub min: Option<StartValue>,
    pub max: Option<StartValue>,
    pub start: Option<StartValue>,
    /// Model Exchange: the 1-based index of the state this variable is the derivative of
    /// (FMI 2.0 `derivative=`; FMI 3.0 uses its value reference).
    pub derivative: Option<usize>,
}

/// A `<Unit>` with its SI base-unit exponents (kg, m, s, A, K, mol, cd, rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitDefinition {
    pub name: &'static str,
    pub exponents: [i8; 8],
}

/// Units our models may use. Exponent order: kg, m, s, A, K, mol, cd, rad.
pub const KNOWN_UNITS: &[UnitDefinition] = &[
    UnitDefinition { name: "s", exponents: [0, 0, 1, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "1/s", exponents: [0, 0, -1, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "1/s2", exponents: [0, 0, -2, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "m", exponents: [0, 1, 0, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "m/s", exponents: [0, 1, -1, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "m/s2", exponents: [0, 1, -2, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "kg", exponents: [1, 0, 0, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "kg.m2", exponents: [1, 2, 0, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "N", exponents: [1, 1, -2, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "N.m", exponents: [1, 2, -2, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "N.s", exponents: [1, 1, -1, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "N.m.s", exponents: [1, 2, -1, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "N/m", exponents: [1, 0, -2, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "N.s/m", exponents: [1, 0, -1, 0, 0, 0, 0, 0] },
    UnitDefinition { name: "rad", exponents: [0, 0, 0, 0, 0, 0, 0, 1] },
    UnitDefinition { name: "rad/s", exponents: [0, 0, -1, 0, 0, 0, 0, 1] },
    UnitDefinition { name: "rad/s2", exponents: [0, 0, -2, 0, 0, 0, 0, 1] },
];

/// Everything modelDescription.xml holds about one FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub info: ModelInfo,
    pub guid: String,
    pub variables: Vec<VariableDescription>,
    /// The units used by the variables, in order of first use.
    pub units: Vec<UnitDefinition>,
    pub log_categories: &'static [(&'static str, &'static str)],
    /// 1-based indices (into `variables`) of the outputs: `ModelStructure/Outputs`.
    pub outputs: Vec<usize>,
    /// Per output (same order as `outputs`): 1-based indices of the inputs it depends on
    /// directly; empty when it changes only in doStep.
    pub output_dependencies: Vec<Vec<usize>>,
    /// 1-based indices of `ModelStructure/InitialUnknowns`: outputs and calculated
    /// parameters with `initial="calculated"` or `"approx"`.
    pub initial_unknowns: Vec<usize>,
    /// The Model Exchange interface, when the model offers it.
    pub model_exchange: Option<ModelExchangeDescription>,
}

/// What modelDescription.xml says about the Model Exchange interface.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelExchangeDescription {
    /// Per continuous state, in state-vector order: the 1-based indices of the state variable
    /// and of its derivative (`ModelStructure/Derivatives` lists the derivatives in this order).
    pub states: Vec<(usize, usize)>,
    /// `numberOfEventIndicators` (events are time events only).
    pub number_of_event_indicators: usize,
}

/// Describes model `M`. Fails when a variable is declared inconsistently (duplicate name,
/// unknown unit, start value outside its range, ...): the packager reports it.
pub fn describe<M: Model>() -> Result<ModelDescription, String> {
    let variables_table = M::variables();
    let defaults = M::default();
    let mut variables = Vec::with_capacity(variables_table.len());
    let mut units: Vec<UnitDefinition> = Vec::new();
    for (index, variable) in variables_table.iter().enumerate() {
        if variables_table[..index].iter().any(|v| v.name == variable.name) {
            return Err(format!("variable '{}' is declared twice", variable.name));
        }
        let description = describe_variable(variable, index as u32, &defaults)?;
        if !description.unit.is_empty() && !units.iter().any(|u| u.name == description.unit) {
            let unit = KNOWN_UNITS
                .iter()
                .find(|u| u.name == description.unit)
                .ok_or_else(|| format!("variable '{}' has unknown unit '{}'", variable.name, description.unit))?;
            units.push(*unit);
        }
        variables.push(description);
    }
    let outputs: Vec<usize> =
        variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(i, _)| i + 1).collect();
    let output_dependencies = outputs
        .iter()
        .map(|&index| input_indices(&variables_table, &variables_table[index - 1]))
        .collect::<Result<Vec<_>, String>>()?;
    let model_exchange = match M::model_exchange() {
        None => None,
        Some(me) => Some(describe_model_exchange(&mut variables, me.state_variables)?),
    };
    // FMI 2.0 section 2.2.8: outputs, calculated parameters and (Model Exchange) the states
    // and derivatives, with initial "approx" or "calculated".
    let is_state_or_derivative = |index: usize| {
        model_exchange.as_ref().is_some_and(|me: &ModelExchangeDescription| {
            me.states.iter().any(|&(state, derivative)| state == index || derivative == index)
        })
    };
    let initial_unknowns: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(i, v)| {
            (matches!(v.causality, Causality::Output | Causality::CalculatedParameter) || is_state_or_derivative(i + 1))
                && matches!(v.initial, Some(Initial::Calculated | Initial::Approx))
        })
        .map(|(i, _)| i + 1)
        .collect();
    let mut description = ModelDescription {
        info: M::info(),
        guid: String::new(),
        variables,
        units,
        log_categories: &LOG_CATEGORIES,
        outputs,
        output_dependencies,
        initial_unknowns,
        model_exchange,
    };
    description.guid = interface_guid(&description);
    Ok(description)
}

/// The states and derivatives of the Model Exchange interface, by name; marks each derivative
/// variable with its state.
fn describe_model_exchange(
    variables: &mut [VariableDescription],
    state_variables: &[(&'static str, &'static str)],
) -> Result<ModelExchangeDescription, String> {
    let index_of = |variables: &[VariableDescription], name: &str| {
        variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i + 1)
            .ok_or_else(|| format!("continuous state variable '{name}' is not a variable"))
    };
    let mut states = Vec::with_capacity(state_variables.len());
    for &(state, derivative) in state_variables {
        let (s, d) = (index_of(variables, state)?, index_of(variables, derivative)?);
        for index in [s, d] {
            let v = &variables[index - 1];
            if v.base_type != BaseType::Float64 || v.variability != Variability::Continuous {
                return Err(format!("continuous state or derivative '{}' must be a continuous Real", v.name));
            }
        }
        if states.iter().any(|&(other, _): &(usize, usize)| other == s) || variables[d - 1].derivative.is_some() {
            return Err(format!("continuous state '{state}' or derivative '{derivative}' is declared twice"));
        }
        variables[d - 1].derivative = Some(s);
        states.push((s, d));
    }
    Ok(ModelExchangeDescription { states, number_of_event_indicators: 0 })
}

/// The 1-based indices of the inputs `output` declares it depends on.
fn input_indices<M>(table: &[Variable<M>], output: &Variable<M>) -> Result<Vec<usize>, String> {
    output
        .depends_on
        .iter()
        .map(|name| match table.iter().position(|v| v.name == *name) {
            Some(i) if table[i].causality == Causality::Input => Ok(i + 1),
            Some(_) => Err(format!("output '{}' depends on '{name}', which is not an input", output.name)),
            None => Err(format!("output '{}' depends on '{name}', which is not a variable", output.name)),
        })
        .collect()
}

fn describe_variable<M>(
    variable: &Variable<M>,
    value_reference: u32,
    defaults: &M,
) -> Result<VariableDescription, String> {
    let (unit, min, max, current) = match &variable.accessor {
        Accessor::Float64 { unit, min, max, get, .. } => {
            let v = get(defaults);
            (*unit, min.map(StartValue::Float64), max.map(StartValue::Float64), StartValue::Float64(v))
        }
        Accessor::Int32 { min, max, get, .. } => {
            ("", min.map(StartValue::Int32), max.map(StartValue::Int32), StartValue::Int32(get(defaults)))
        }
        Accessor::Boolean { get, .. } => ("", None, None, StartValue::Boolean(get(defaults))),
    };
    let start = variable.has_start().then_some(current);
    if let Some(start) = start {
        check_start(variable.name, start, min, max)?;
    }
    if variable.has_start() && !variable.is_settable() {
        return Err(format!("variable '{}' is a {} but has no setter", variable.name, variable.causality.xml()));
    }
    Ok(VariableDescription {
        name: variable.name,
        value_reference,
        description: variable.description,
        causality: variable.causality,
        variability: variable.variability,
        initial: variable.initial(),
        base_type: variable.base_type(),
        unit,
        min,
        max,
        start,
        derivative: None,
    })
}

fn check_start(name: &str, start: StartValue, min: Option<StartValue>, max: Option<StartValue>) -> Result<(), String> {
    let out_of_range = match (start, min, max) {
        (StartValue::Float64(v), lo, hi) => {
            !v.is_finite()
                || matches!(lo, Some(StartValue::Float64(lo)) if v < lo)
                || matches!(hi, Some(StartValue::Float64(hi)) if v > hi)
        }
        (StartValue::Int32(v), lo, hi) => {
            matches!(lo, Some(StartValue::Int32(lo)) if v < lo) || matches!(hi, Some(StartValue::Int32(hi)) if v > hi)
        }
        (StartValue::Boolean(_), _, _) => false,
    };
    if out_of_range {
        return Err(format!("start value {} of '{name}' is not finite or outside its declared range", start.xml()));
    }
    Ok(())
}

/// Namespace of our interface GUIDs (a fixed random UUID).
const GUID_NAMESPACE: uuid::Uuid = uuid::Uuid::from_u128(0x6f2c_41d3_9a8e_4c57_b1e0_3d7a_5c92_e814);

/// `{uuid-v5}` of the canonical text of everything in the description except the GUID.
///
/// The text's first field is the tag `fmi2` and its type names are FMI 2.0's (`Real`): they
/// name the text's format, not a standard, and are kept so that no GUID (which FMI 3.0 uses as
/// its instantiationToken) and no committed description changes.
fn interface_guid(description: &ModelDescription) -> String {
    let mut canonical = String::new();
    let info = &description.info;
    let e = &info.default_experiment;
    let _ = writeln!(
        canonical,
        "fmi2|{}|{}|{}|{}|{}|{:?}|{:?}|{:?}",
        info.model_identifier,
        info.model_name,
        info.description,
        info.author,
        info.version,
        e.start_time,
        e.stop_time,
        e.step_size
    );
    for v in &description.variables {
        let opt = |s: &Option<StartValue>| s.map(|s| s.xml()).unwrap_or_default();
        let _ = writeln!(
            canonical,
            "{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}",
            v.value_reference,
            v.name,
            v.base_type.xml(),
            v.causality.xml(),
            v.variability.xml(),
            v.initial.map(Initial::xml).unwrap_or(""),
            v.unit,
            opt(&v.min),
            opt(&v.max),
            opt(&v.start),
            v.description
        );
    }
    // Only declared feedthroughs add text: the GUIDs of models without any stay as they were.
    for (output, inputs) in description.outputs.iter().zip(&description.output_dependencies) {
        if !inputs.is_empty() {
            let _ = writeln!(canonical, "dependencies|{output}|{inputs:?}");
        }
    }
    // Only a Model Exchange interface adds text: the GUIDs of Co-Simulation-only models stay.
    if let Some(me) = &description.model_exchange {
        for (state, derivative) in &me.states {
            let _ = writeln!(canonical, "model-exchange|{state}|{derivative}");
        }
        let _ = writeln!(canonical, "event-indicators|{}", me.number_of_event_indicators);
    }
    for (name, _) in description.log_categories {
        let _ = writeln!(canonical, "log|{name}");
    }
    format!("{{{}}}", uuid::Uuid::new_v5(&GUID_NAMESPACE, canonical.as_bytes()))
}
