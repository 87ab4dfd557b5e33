//! modelDescription.xml from a [`ModelDescription`], written with quick-xml.
//!
//! The output is deterministic (no generation date) and valid against the FMI 2.0 XSD. It
//! deliberately leaves out `canHandleMultipleSetPerTimeInstant` and ScalarVariable
//! `<Annotations>`: the parser of the Rust `fmi` crate rejects them.

use std::io;

use fmi_core::{ModelDescription, StartValue, UnitDefinition, VariableDescription};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

/// `generationTool` attribute.
pub const GENERATION_TOOL: &str = concat!("fmu-pack ", env!("CARGO_PKG_VERSION"));

/// Names of the SI base-unit exponents of `UnitDefinition::exponents`, in order.
const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// The `<CoSimulation>` capability flags, in XSD order.
const CO_SIMULATION_FLAGS: [(&str, &str); 10] = [
    ("needsExecutionTool", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("canInterpolateInputs", "false"),
    ("maxOutputDerivativeOrder", "0"),
    ("canRunAsynchronuously", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "false"),
];

/// The `<ModelExchange>` capability flags, in XSD order. `completedIntegratorStepNotNeeded`
/// is false: fmi2CompletedIntegratorStep reports a time event that a solver stepped over.
const MODEL_EXCHANGE_FLAGS: [(&str, &str); 7] = [
    ("needsExecutionTool", "false"),
    ("completedIntegratorStepNotNeeded", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "false"),
];

/// The modelDescription.xml text of `description`. Fails on content XML cannot carry
/// (control characters, non-finite numbers) or on inconsistent ModelStructure indices.
pub fn model_description_xml(description: &ModelDescription) -> Result<String, String> {
    render(description, write_document)
}

/// Checks `description` and renders it with `write_document` (2-space indent, final newline):
/// the frame both standards' writers share.
pub(crate) fn render(
    description: &ModelDescription,
    write_document: fn(&mut Writer<Vec<u8>>, &ModelDescription) -> io::Result<()>,
) -> Result<String, String> {
    check(description)?;
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_document(&mut writer, description).map_err(|e| format!("writing XML: {e}"))?;
    let mut text = String::from_utf8(writer.into_inner()).map_err(|e| format!("writing XML: {e}"))?;
    text.push('\n');
    Ok(text)
}

fn write_document(w: &mut Writer<Vec<u8>>, d: &ModelDescription) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;

    let info = &d.info;
    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", "2.0"));
    root.push_attribute(("modelName", info.model_name));
    root.push_attribute(("guid", d.guid.as_str()));
    push_nonempty(&mut root, "description", info.description);
    push_nonempty(&mut root, "author", info.author);
    push_nonempty(&mut root, "version", info.version);
    root.push_attribute(("generationTool", GENERATION_TOOL));
    root.push_attribute(("variableNamingConvention", "flat"));
    let event_indicators = d.model_exchange.as_ref().map_or(0, |me| me.number_of_event_indicators).to_string();
    root.push_attribute(("numberOfEventIndicators", event_indicators.as_str()));
    w.write_event(Event::Start(root))?;

    if d.model_exchange.is_some() {
        let mut me = BytesStart::new("ModelExchange");
        me.push_attribute(("modelIdentifier", info.model_identifier));
        me.extend_attributes(MODEL_EXCHANGE_FLAGS);
        w.write_event(Event::Empty(me))?;
    }

    let mut cs = BytesStart::new("CoSimulation");
    cs.push_attribute(("modelIdentifier", info.model_identifier));
    cs.extend_attributes(CO_SIMULATION_FLAGS);
    w.write_event(Event::Empty(cs))?;

    if !d.units.is_empty() {
        start(w, "UnitDefinitions")?;
        for unit in &d.units {
            start_with(w, "Unit", &[("name", unit.name)])?;
            write_base_unit(w, unit)?;
            end(w, "Unit")?;
        }
        end(w, "UnitDefinitions")?;
    }

    if !d.log_categories.is_empty() {
        start(w, "LogCategories")?;
        for (name, description) in d.log_categories {
            let mut category = BytesStart::new("Category");
            category.push_attribute(("name", *name));
            push_nonempty(&mut category, "description", description);
            w.write_event(Event::Empty(category))?;
        }
        end(w, "LogCategories")?;
    }

    let e = &info.default_experiment;
    let (start_time, stop_time, step_size) = (real(e.start_time), real(e.stop_time), real(e.step_size));
    let mut experiment = BytesStart::new("DefaultExperiment");
    experiment.push_attribute(("startTime", start_time.as_str()));
    experiment.push_attribute(("stopTime", stop_time.as_str()));
    experiment.push_attribute(("stepSize", step_size.as_str()));
    w.write_event(Event::Empty(experiment))?;

    start(w, "ModelVariables")?;
    for v in &d.variables {
        write_variable(w, v)?;
    }
    end(w, "ModelVariables")?;

    start(w, "ModelStructure")?;
    if !d.outputs.is_empty() {
        start(w, "Outputs")?;
        for (index, inputs) in d.outputs.iter().zip(&d.output_dependencies) {
            let index = index.to_string();
            let mut unknown = BytesStart::new("Unknown").with_attributes([("index", index.as_str())]);
            // Co-Simulation only: the inputs an output reads directly (none: it changes only
            // in doStep). With Model Exchange an output is a function of the states and the
            // inputs at the current time: no dependencies attribute (it may depend on all).
            if d.model_exchange.is_none() {
                let dependencies = inputs.iter().map(usize::to_string).collect::<Vec<_>>().join(" ");
                unknown.push_attribute(("dependencies", dependencies.as_str()));
            }
            w.write_event(Event::Empty(unknown))?;
        }
        end(w, "Outputs")?;
    }
    if let Some(me) = &d.model_exchange {
        // In state-vector order; no dependencies attribute: each may depend on every state
        // and input.
        start(w, "Derivatives")?;
        for (_, derivative) in &me.states {
            let index = derivative.to_string();
            w.write_event(Event::Empty(BytesStart::new("Unknown").with_attributes([("index", index.as_str())])))?;
        }
        end(w, "Derivatives")?;
    }
    if !d.initial_unknowns.is_empty() {
        start(w, "InitialUnknowns")?;
        for index in &d.initial_unknowns {
            // No dependencies attribute: may depend on every parameter and start value.
            let index = index.to_string();
            w.write_event(Event::Empty(BytesStart::new("Unknown").with_attributes([("index", index.as_str())])))?;
        }
        end(w, "InitialUnknowns")?;
    }
    end(w, "ModelStructure")?;

    end(w, "fmiModelDescription")
}

fn write_variable(w: &mut Writer<Vec<u8>>, v: &VariableDescription) -> io::Result<()> {
    let value_reference = v.value_reference.to_string();
    let mut scalar = BytesStart::new("ScalarVariable");
    scalar.push_attribute(("name", v.name));
    scalar.push_attribute(("valueReference", value_reference.as_str()));
    push_nonempty(&mut scalar, "description", v.description);
    scalar.push_attribute(("causality", v.causality.xml()));
    scalar.push_attribute(("variability", v.variability.xml()));
    if let Some(initial) = v.initial {
        scalar.push_attribute(("initial", initial.xml()));
    }
    w.write_event(Event::Start(scalar))?;

    let mut typed = BytesStart::new(v.base_type.xml());
    push_nonempty(&mut typed, "unit", v.unit);
    for (key, value) in [("min", v.min), ("max", v.max), ("start", v.start)] {
        if let Some(value) = value {
            typed.push_attribute((key, value.xml().as_str()));
        }
    }
    if let Some(state) = v.derivative {
        typed.push_attribute(("derivative", state.to_string().as_str()));
    }
    w.write_event(Event::Empty(typed))?;

    end(w, "ScalarVariable")
}

/// `<BaseUnit>` with the unit's non-zero SI exponents.
pub(crate) fn write_base_unit(w: &mut Writer<Vec<u8>>, unit: &UnitDefinition) -> io::Result<()> {
    let exponents: Vec<(&str, String)> = BASE_UNITS
        .iter()
        .zip(unit.exponents)
        .filter(|(_, e)| *e != 0)
        .map(|(name, e)| (*name, e.to_string()))
        .collect();
    let mut base = BytesStart::new("BaseUnit");
    base.extend_attributes(exponents.iter().map(|(k, v)| (*k, v.as_str())));
    w.write_event(Event::Empty(base))
}

pub(crate) fn real(v: f64) -> String {
    StartValue::Float64(v).xml()
}

pub(crate) fn push_nonempty(element: &mut BytesStart<'_>, key: &str, value: &str) {
    if !value.is_empty() {
        element.push_attribute((key, value));
    }
}

pub(crate) fn start(w: &mut Writer<Vec<u8>>, name: &str) -> io::Result<()> {
    w.write_event(Event::Start(BytesStart::new(name)))
}

pub(crate) fn start_with(w: &mut Writer<Vec<u8>>, name: &str, attributes: &[(&str, &str)]) -> io::Result<()> {
    w.write_event(Event::Start(BytesStart::new(name).with_attributes(attributes.iter().copied())))
}

pub(crate) fn end(w: &mut Writer<Vec<u8>>, name: &str) -> io::Result<()> {
    w.write_event(Event::End(BytesEnd::new(name)))
}

/// What the XML cannot carry, or would carry wrongly.
pub(crate) fn check(d: &ModelDescription) -> Result<(), String> {
    let info = &d.info;
    let mut texts: Vec<(String, &str)> = vec![
        ("modelIdentifier".into(), info.model_identifier),
        ("modelName".into(), info.model_name),
        ("description".into(), info.description),
        ("author".into(), info.author),
        ("version".into(), info.version),
        ("guid".into(), &d.guid),
    ];
    for unit in &d.units {
        texts.push(("unit name".into(), unit.name));
    }
    for (name, description) in d.log_categories {
        texts.push(("log category".into(), name));
        texts.push((format!("description of log category '{name}'"), description));
    }
    for v in &d.variables {
        texts.push(("variable name".into(), v.name));
        texts.push((format!("description of variable '{}'", v.name), v.description));
        texts.push((format!("unit of variable '{}'", v.name), v.unit));
    }
    for (what, text) in texts {
        if let Some(c) = text.chars().find(|c| !is_xml_char(*c)) {
            return Err(format!("{what} {text:?} contains {c:?}, which XML 1.0 cannot represent"));
        }
    }
    let e = &info.default_experiment;
    for (what, value) in [("startTime", e.start_time), ("stopTime", e.stop_time), ("stepSize", e.step_size)] {
        if !value.is_finite() {
            return Err(format!("DefaultExperiment {what} is {value}, not a finite number"));
        }
    }
    if e.step_size <= 0.0 {
        return Err(format!("DefaultExperiment stepSize must be positive but is {}", e.step_size));
    }
    for v in &d.variables {
        for (what, value) in [("min", v.min), ("max", v.max), ("start", v.start)] {
            if let Some(StartValue::Float64(x)) = value
                && !x.is_finite()
            {
                return Err(format!("{what} of variable '{}' is {x}, not a finite number", v.name));
            }
        }
    }
    for (what, indices) in [("Outputs", &d.outputs), ("InitialUnknowns", &d.initial_unknowns)] {
        if let Some(i) = indices.iter().find(|&&i| i == 0 || i > d.variables.len()) {
            return Err(format!(
                "ModelStructure/{what} index {i} is outside 1..={} (the variables)",
                d.variables.len()
            ));
        }
        if indices.windows(2).any(|w| w[0] >= w[1]) {
            return Err(format!("ModelStructure/{what} indices are not strictly increasing: {indices:?}"));
        }
    }
    Ok(())
}

/// `Char` of the XML 1.0 grammar.
fn is_xml_char(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..)
}
