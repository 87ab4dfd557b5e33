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

/// A variable table that cannot be described: the packager reports it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum DescriptionError {
    #[error("variable '{name}' is declared twice")]
    DuplicateVariable { name: String },
    #[error("variable '{variable}' has unknown unit '{unit}'")]
    UnknownUnit { variable: String, unit: String },
    #[error("output '{output}' depends on '{dependency}', which is not an input")]
    DependencyNotAnInput { output: String, dependency: String },
    #[error("output '{output}' depends on '{dependency}', which is not a variable")]
    DependencyNotAVariable { output: String, dependency: String },
    /// A variable with a start value (a parameter or an input) that cannot be set.
    #[error("variable '{variable}' is a {causality} but has no setter")]
    StartWithoutSetter { variable: String, causality: String },
    /// `start` is the start value's XML text.
    #[error("start value {start} of '{variable}' is not finite or outside its declared range")]
    StartOutOfRange { variable: String, start: String },
    #[error("continuous state variable '{name}' is not a variable")]
    StateNotAVariable { name: String },
    #[error("continuous state or derivative '{name}' must be a continuous Real")]
    StateNotContinuousReal { name: String },
    #[error("continuous state '{state}' or derivative '{derivative}' is declared twice")]
    StateDeclaredTwice { state: String, derivative: String },
}

/// Describes model `M`. Fails when a variable is declared inconsistently (duplicate name,
/// unknown unit, start value outside its range, ...): the packager reports it.
pub fn describe<M: Model>() -> Result<ModelDescription, DescriptionError> {
    let variables_table = M::variables();
    let defaults = M::default();
    let mut variables = Vec::with_capacity(variables_table.len());
    let mut units: Vec<UnitDefinition> = Vec::new();
    for (index, variable) in variables_table.iter().enumerate() {
        if variables_table[..index].iter().any(|v| v.name == variable.name) {
            return Err(DescriptionError::DuplicateVariable { name: variable.name.to_string() });
        }
        let description = describe_variable(variable, index as u32, &defaults)?;
        if !description.unit.is_empty() && !units.iter().any(|u| u.name == description.unit) {
            let unit = KNOWN_UNITS.iter().find(|u| u.name == description.unit).ok_or_else(|| {
                DescriptionError::UnknownUnit {
                    variable: variable.name.to_string(),
                    unit: description.unit.to_string(),
                }
            })?;
            units.push(*unit);
        }
        variables.push(description);
    }
    let outputs: Vec<usize> =
        variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(i, _)| i + 1).collect();
    let output_dependencies = outputs
        .iter()
        .map(|&index| input_indices(&variables_table, &variables_table[index - 1]))
        .collect::<Result<Vec<_>, DescriptionError>>()?;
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
) -> Result<ModelExchangeDescription, DescriptionError> {
    let index_of = |variables: &[VariableDescription], name: &str| {
        variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i + 1)
            .ok_or_else(|| DescriptionError::StateNotAVariable { name: name.to_owned() })
    };
    let mut states = Vec::with_capacity(state_variables.len());
    for &(state, derivative) in state_variables {
        let (s, d) = (index_of(variables, state)?, index_of(variables, derivative)?);
        for index in [s, d] {
            let v = &variables[index - 1];
            if v.base_type != BaseType::Float64 || v.variability != Variability::Continuous {
                return Err(DescriptionError::StateNotContinuousReal { name: v.name.to_owned() });
            }
        }
        if states.iter().any(|&(other, _): &(usize, usize)| other == s) || variables[d - 1].derivative.is_some() {
            return Err(DescriptionError::StateDeclaredTwice {
                state: state.to_owned(),
                derivative: derivative.to_owned(),
            });
        }
        variables[d - 1].derivative = Some(s);
        states.push((s, d));
    }
    Ok(ModelExchangeDescription { states, number_of_event_indicators: 0 })
}

/// The 1-based indices of the inputs `output` declares it depends on.
fn input_indices<M>(table: &[Variable<M>], output: &Variable<M>) -> Result<Vec<usize>, DescriptionError> {
    output
        .depends_on
        .iter()
        .map(|name| match table.iter().position(|v| v.name == *name) {
            Some(i) if table[i].causality == Causality::Input => Ok(i + 1),
            Some(_) => Err(DescriptionError::DependencyNotAnInput {
                output: output.name.to_string(),
                dependency: name.to_string(),
            }),
            None => Err(DescriptionError::DependencyNotAVariable {
                output: output.name.to_string(),
                dependency: name.to_string(),
            }),
        })
        .collect()
}

fn describe_variable<M>(
    variable: &Variable<M>,
    value_reference: u32,
    defaults: &M,
) -> Result<VariableDescription, DescriptionError> {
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
        return Err(DescriptionError::StartWithoutSetter {
            variable: variable.name.to_string(),
            causality: variable.causality.xml().to_string(),
        });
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

fn check_start(
    name: &str,
    start: StartValue,
    min: Option<StartValue>,
    max: Option<StartValue>,
) -> Result<(), DescriptionError> {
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
        return Err(DescriptionError::StartOutOfRange { variable: name.to_string(), start: start.xml() });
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

#[cfg(test)]
mod guid_tests {
    use super::*;
    use crate::DefaultExperiment;

    fn variable(name: &'static str, value_reference: u32) -> VariableDescription {
        VariableDescription {
            name,
            value_reference,
            description: "a parameter",
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            base_type: BaseType::Float64,
            unit: "m",
            min: Some(StartValue::Float64(0.0)),
            max: Some(StartValue::Float64(2.0)),
            start: Some(StartValue::Float64(1.0)),
            derivative: None,
        }
    }

    fn description() -> ModelDescription {
        let mut output = variable("y", 2);
        (output.causality, output.variability, output.initial) =
            (Causality::Output, Variability::Continuous, Some(Initial::Calculated));
        (output.min, output.max, output.start) = (None, None, None);
        let mut d = ModelDescription {
            info: ModelInfo {
                model_identifier: "M",
                model_name: "M",
                description: "a model",
                author: "us",
                version: "1",
                default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 1e-3 },
            },
            guid: String::new(),
            variables: vec![variable("p", 1), output],
            units: vec![KNOWN_UNITS[3]],
            log_categories: &LOG_CATEGORIES,
            outputs: vec![2],
            output_dependencies: vec![vec![]],
            initial_unknowns: vec![2],
            model_exchange: None,
        };
        d.guid = interface_guid(&d);
        d
    }

    /// "The GUID changes exactly when the interface changes": every attribute of a variable
    /// that modelDescription.xml writes, and the model's own fields, change it, one at a time;
    /// what is not interface text (the GUID field itself, a rebuilt equal description) does not.
    #[test]
    fn the_guid_changes_exactly_when_the_interface_changes() {
        let base = description();
        type Edit = fn(&mut ModelDescription);
        let interface_changes: [(&str, Edit); 17] = [
            ("name", |d| d.variables[0].name = "q"),
            ("valueReference", |d| d.variables[0].value_reference = 7),
            ("description", |d| d.variables[0].description = "another"),
            ("causality", |d| d.variables[0].causality = Causality::Input),
            ("variability", |d| d.variables[0].variability = Variability::Tunable),
            ("initial", |d| d.variables[0].initial = None),
            ("type", |d| d.variables[0].base_type = BaseType::Int32),
            ("unit", |d| d.variables[0].unit = "rad"),
            ("min", |d| d.variables[0].min = Some(StartValue::Float64(-0.0))),
            ("max", |d| d.variables[0].max = Some(StartValue::Float64(2.0000000000000004))),
            ("start", |d| d.variables[0].start = Some(StartValue::Float64(1.0000000000000002))),
            ("a variable more", |d| d.variables.push(variable("r", 3))),
            ("modelIdentifier", |d| d.info.model_identifier = "N"),
            ("stepSize", |d| d.info.default_experiment.step_size = 2e-3),
            ("a feedthrough", |d| d.output_dependencies[0] = vec![1]),
            ("Model Exchange", |d| {
                d.model_exchange = Some(ModelExchangeDescription { states: vec![], number_of_event_indicators: 0 })
            }),
            ("log categories", |d| d.log_categories = &[("logAll", "everything")]),
        ];
        for (what, edit) in interface_changes {
            let mut d = base.clone();
            edit(&mut d);
            assert_ne!(interface_guid(&d), base.guid, "changing {what} left the GUID unchanged");
        }
        let mut d = base.clone();
        d.guid = "{00000000-0000-0000-0000-000000000000}".into();
        assert_eq!(interface_guid(&d), base.guid, "the GUID field is not interface text");
        assert_eq!(interface_guid(&description()), base.guid, "the same interface, rebuilt");
    }
}
