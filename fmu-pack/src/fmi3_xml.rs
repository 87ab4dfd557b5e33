//! The FMI 3.0 modelDescription.xml from the same [`ModelDescription`] as the FMI 2.0 one,
//! written with quick-xml, valid against the FMI 3.0 XSD.
//!
//! What differs from FMI 2.0: `instantiationToken` (the FMI 2.0 GUID), typed variable elements
//! (`<Float64>`, `<Int32>`, `<Boolean>`) without `<ScalarVariable>`, units through declared
//! types (`<Float64Type name="m" unit="m"/>`, `declaredType="m"`), the independent variable
//! `time` (required by FMI 3.0; value reference [`fmi3::time_value_reference`]), display units,
//! `<ModelStructure>` by value reference, and the FMI 3.0 capability flags.

use std::io;

use fmi_core::{BaseType, ModelDescription, VariableDescription};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesStart, Event};

use crate::fmi2_xml::{GENERATION_TOOL, end, push_nonempty, real, render, start, start_with, write_base_unit};

/// The `<CoSimulation>` capability flags, true to the fmi3 layer: FMU state get/set and
/// serialization, any communication step; no Event Mode, no intermediate update, no early
/// return, no derivatives.
const CO_SIMULATION_FLAGS: [(&str, &str); 14] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("maxOutputDerivativeOrder", "0"),
    ("providesIntermediateUpdate", "false"),
    ("mightReturnEarlyFromDoStep", "false"),
    ("canReturnEarlyAfterIntermediateUpdate", "false"),
    ("hasEventMode", "false"),
    ("providesEvaluateDiscreteStates", "false"),
];

/// The `<ModelExchange>` capability flags: FMU state get/set and serialization; no
/// derivatives, no fmi3EvaluateDiscreteStates; fmi3CompletedIntegratorStep is wanted (it
/// reports a time event that a solver stepped over).
const MODEL_EXCHANGE_FLAGS: [(&str, &str); 9] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
    ("needsCompletedIntegratorStep", "true"),
    ("providesEvaluateDiscreteStates", "false"),
];

/// Display units offered with a unit: `(unit, display unit, factor)`, value in the display
/// unit = factor * value.
const DISPLAY_UNITS: [(&str, &str, &str); 2] =
    [("rad", "deg", "57.29577951308232"), ("rad/s", "deg/s", "57.29577951308232")];

/// The FMI 3.0 element name of a base type.
fn element(base_type: BaseType) -> &'static str {
    match base_type {
        BaseType::Float64 => "Float64",
        BaseType::Int32 => "Int32",
        BaseType::Boolean => "Boolean",
    }
}

/// The FMI 3.0 modelDescription.xml text of `description`.
pub fn model_description_xml(description: &ModelDescription) -> Result<String, String> {
    render(description, write_document)
}

fn write_document(w: &mut Writer<Vec<u8>>, d: &ModelDescription) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let info = &d.info;
    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", "3.0"));
    root.push_attribute(("modelName", info.model_name));
    root.push_attribute(("instantiationToken", d.guid.as_str()));
    push_nonempty(&mut root, "description", info.description);
    push_nonempty(&mut root, "author", info.author);
    push_nonempty(&mut root, "version", info.version);
    root.push_attribute(("generationTool", GENERATION_TOOL));
    root.push_attribute(("variableNamingConvention", "flat"));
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

    start(w, "UnitDefinitions")?;
    // `time` has unit s even when no model variable does.
    let time_unit = fmi_core::description::KNOWN_UNITS.iter().find(|u| u.name == "s").copied();
    let units = d.units.iter().copied().chain(time_unit.filter(|_| !d.units.iter().any(|u| u.name == "s")));
    for unit in units {
        start_with(w, "Unit", &[("name", unit.name)])?;
        write_base_unit(w, &unit)?;
        for (_, display, factor) in DISPLAY_UNITS.iter().filter(|(u, _, _)| *u == unit.name) {
            let display_unit =
                BytesStart::new("DisplayUnit").with_attributes([("name", *display), ("factor", *factor)]);
            w.write_event(Event::Empty(display_unit))?;
        }
        end(w, "Unit")?;
    }
    end(w, "UnitDefinitions")?;

    // Units go on declared types: the `fmi` crate's FMI 3.0 parser (fmi-schema 0.8) rejects a
    // `unit` attribute on <Float64> variables but reads <Float64Type unit=..>.
    start(w, "TypeDefinitions")?;
    for unit in float64_units(d) {
        w.write_event(Event::Empty(BytesStart::new("Float64Type").with_attributes([("name", unit), ("unit", unit)])))?;
    }
    end(w, "TypeDefinitions")?;

    start(w, "LogCategories")?;
    for (name, description) in d.log_categories {
        let mut category = BytesStart::new("Category");
        category.push_attribute(("name", *name));
        push_nonempty(&mut category, "description", description);
        w.write_event(Event::Empty(category))?;
    }
    end(w, "LogCategories")?;

    let e = &info.default_experiment;
    let (start_time, stop_time, step_size) = (real(e.start_time), real(e.stop_time), real(e.step_size));
    let experiment = BytesStart::new("DefaultExperiment").with_attributes([
        ("startTime", start_time.as_str()),
        ("stopTime", stop_time.as_str()),
        ("stepSize", step_size.as_str()),
    ]);
    w.write_event(Event::Empty(experiment))?;

    start(w, "ModelVariables")?;
    let time_vr = fmi3::time_value_reference(d).to_string();
    let time = BytesStart::new("Float64").with_attributes([
        ("name", "time"),
        ("valueReference", time_vr.as_str()),
        ("description", "Simulation time"),
        ("causality", "independent"),
        ("variability", "continuous"),
        ("declaredType", "s"),
    ]);
    w.write_event(Event::Empty(time))?;
    for v in &d.variables {
        // `derivative=`: the value reference of the state (FMI 2.0 uses its index).
        let state_vr = v.derivative.map(|state| d.variables[state - 1].value_reference);
        write_variable(w, v, state_vr)?;
    }
    end(w, "ModelVariables")?;

    start(w, "ModelStructure")?;
    for (index, inputs) in d.outputs.iter().zip(&d.output_dependencies) {
        // The inputs an output reads directly, by value reference (none: it changes only in
        // doStep).
        // With Model Exchange an output is a function of the states and inputs at the current
        // time: no dependencies attribute (it may depend on all).
        let vr = d.variables[index - 1].value_reference.to_string();
        let mut output = BytesStart::new("Output").with_attributes([("valueReference", vr.as_str())]);
        if d.model_exchange.is_none() {
            let dependencies =
                inputs.iter().map(|i| d.variables[i - 1].value_reference.to_string()).collect::<Vec<_>>().join(" ");
            output.push_attribute(("dependencies", dependencies.as_str()));
        }
        w.write_event(Event::Empty(output))?;
    }
    if let Some(me) = &d.model_exchange {
        // In state-vector order.
        for (_, derivative) in &me.states {
            let vr = d.variables[derivative - 1].value_reference.to_string();
            w.write_event(Event::Empty(
                BytesStart::new("ContinuousStateDerivative").with_attributes([("valueReference", vr.as_str())]),
            ))?;
        }
    }
    for index in &d.initial_unknowns {
        // No dependencies attribute: may depend on every parameter and start value.
        let vr = d.variables[index - 1].value_reference.to_string();
        w.write_event(Event::Empty(
            BytesStart::new("InitialUnknown").with_attributes([("valueReference", vr.as_str())]),
        ))?;
    }
    end(w, "ModelStructure")?;

    end(w, "fmiModelDescription")
}

/// The units of the Float64 variables and of `time`, in order of first use: one
/// `<Float64Type>` each, named after its unit.
fn float64_units(d: &ModelDescription) -> Vec<&'static str> {
    let mut units = vec!["s"];
    for v in d.variables.iter().filter(|v| v.base_type == BaseType::Float64 && !v.unit.is_empty()) {
        if !units.contains(&v.unit) {
            units.push(v.unit);
        }
    }
    units
}

fn write_variable(w: &mut Writer<Vec<u8>>, v: &VariableDescription, state_vr: Option<u32>) -> io::Result<()> {
    let value_reference = v.value_reference.to_string();
    let mut variable = BytesStart::new(element(v.base_type));
    variable.push_attribute(("name", v.name));
    variable.push_attribute(("valueReference", value_reference.as_str()));
    push_nonempty(&mut variable, "description", v.description);
    variable.push_attribute(("causality", v.causality.xml()));
    variable.push_attribute(("variability", v.variability.xml()));
    if let Some(initial) = v.initial {
        variable.push_attribute(("initial", initial.xml()));
    }
    // The declared type named after the unit carries it (see TypeDefinitions).
    push_nonempty(&mut variable, "declaredType", v.unit);
    for (key, value) in [("min", v.min), ("max", v.max), ("start", v.start)] {
        if let Some(value) = value {
            variable.push_attribute((key, value.xml().as_str()));
        }
    }
    if let Some(state_vr) = state_vr {
        variable.push_attribute(("derivative", state_vr.to_string().as_str()));
    }
    w.write_event(Event::Empty(variable))
}
