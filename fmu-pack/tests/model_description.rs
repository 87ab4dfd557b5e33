//! modelDescription.xml of the example FMU, parsed back and checked structurally against
//! `fmi_core::describe`, and loaded with the parser of the Rust `fmi` crate.

use std::collections::BTreeMap;

use fmi_core::{ModelDescription, StartValue};
use fmu_pack::fmi2_xml::{GENERATION_TOOL, model_description_xml};
use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

/// A minimal DOM: enough to check the document's structure.
#[derive(Debug)]
struct Element {
    name: String,
    attributes: BTreeMap<String, String>,
    children: Vec<Element>,
}

impl Element {
    fn children(&self, name: &str) -> Vec<&Element> {
        self.children.iter().filter(|c| c.name == name).collect()
    }

    fn child(&self, name: &str) -> &Element {
        let found = self.children(name);
        assert_eq!(found.len(), 1, "<{}> must have exactly one <{name}>", self.name);
        found[0]
    }

    fn attr(&self, key: &str) -> Option<&str> {
        self.attributes.get(key).map(String::as_str)
    }

    fn keys(&self) -> Vec<&str> {
        self.attributes.keys().map(String::as_str).collect()
    }
}

fn element(start: &BytesStart<'_>) -> Element {
    let mut attributes = BTreeMap::new();
    for attribute in start.attributes() {
        let attribute = attribute.unwrap();
        let key = attribute.key.as_ref().to_string();
        let value = attribute.normalized_value(XmlVersion::Explicit1_0).unwrap().into_owned();
        assert!(attributes.insert(key.clone(), value).is_none(), "duplicate attribute {key}");
    }
    Element { name: start.name().as_ref().to_string(), attributes, children: Vec::new() }
}

fn parse(xml: &str) -> Element {
    let mut reader = Reader::from_str(xml);
    let mut stack: Vec<Element> = Vec::new();
    let mut root = None;
    let mut saw_declaration = false;
    loop {
        match reader.read_event().unwrap() {
            Event::Decl(decl) => {
                assert_eq!(decl.version().unwrap().as_ref(), "1.0");
                assert_eq!(decl.encoding().unwrap().unwrap().as_ref(), "UTF-8");
                saw_declaration = true;
            }
            Event::Start(start) => stack.push(element(&start)),
            Event::Empty(start) => {
                let e = element(&start);
                match stack.last_mut() {
                    Some(parent) => parent.children.push(e),
                    None => root = Some(e),
                }
            }
            Event::End(end) => {
                let e = stack.pop().unwrap();
                assert_eq!(end.name().as_ref(), e.name);
                match stack.last_mut() {
                    Some(parent) => parent.children.push(e),
                    None => root = Some(e),
                }
            }
            Event::Text(text) => assert!(text.chars().all(|c| c.is_ascii_whitespace()), "unexpected text {text:?}"),
            Event::Eof => break,
            other => panic!("unexpected event {other:?}"),
        }
    }
    assert!(saw_declaration && stack.is_empty());
    root.expect("a root element")
}

fn example() -> (ModelDescription, String) {
    let description = fmi_core::describe::<oscillator::Oscillator>().unwrap();
    let xml = model_description_xml(&description).unwrap();
    (description, xml)
}

#[test]
fn root_and_co_simulation_attributes() {
    let (d, xml) = example();
    let root = parse(&xml);
    assert_eq!(root.name, "fmiModelDescription");
    assert_eq!(root.attr("fmiVersion"), Some("2.0"));
    assert_eq!(root.attr("modelName"), Some(d.info.model_name));
    assert_eq!(root.attr("guid"), Some(d.guid.as_str()));
    assert_eq!(root.attr("description"), Some(d.info.description));
    assert_eq!(root.attr("author"), Some(d.info.author));
    assert_eq!(root.attr("version"), Some(d.info.version));
    assert_eq!(root.attr("generationTool"), Some(GENERATION_TOOL));
    assert!(GENERATION_TOOL.starts_with("fmu-pack "));
    assert_eq!(root.attr("variableNamingConvention"), Some("flat"));
    assert_eq!(root.attr("numberOfEventIndicators"), Some("0"));
    assert_eq!(root.attr("generationDateAndTime"), None, "no date: the output must be deterministic");

    let order: Vec<&str> = root.children.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        order,
        ["CoSimulation", "UnitDefinitions", "LogCategories", "DefaultExperiment", "ModelVariables", "ModelStructure"],
        "XSD order of the children"
    );

    let cs = root.child("CoSimulation");
    let expected = [
        ("modelIdentifier", "Oscillator"),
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
    assert_eq!(cs.attributes, expected.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect());
    assert!(cs.children.is_empty());

    let experiment = root.child("DefaultExperiment");
    let e = d.info.default_experiment;
    assert_eq!(experiment.attr("startTime"), Some(StartValue::Float64(e.start_time).xml().as_str()));
    assert_eq!(experiment.attr("stopTime"), Some(StartValue::Float64(e.stop_time).xml().as_str()));
    assert_eq!(experiment.attr("stepSize"), Some(StartValue::Float64(e.step_size).xml().as_str()));
    assert_eq!(experiment.keys(), ["startTime", "stepSize", "stopTime"]);
}

#[test]
fn every_variable_with_its_attributes() {
    let (d, xml) = example();
    let root = parse(&xml);
    let scalars = root.child("ModelVariables").children("ScalarVariable");
    assert_eq!(scalars.len(), d.variables.len());
    assert_eq!(root.child("ModelVariables").children.len(), d.variables.len());
    for (scalar, v) in scalars.iter().zip(&d.variables) {
        assert_eq!(scalar.attr("name"), Some(v.name));
        assert_eq!(scalar.attr("valueReference"), Some(v.value_reference.to_string().as_str()));
        assert_eq!(scalar.attr("description"), Some(v.description), "{}", v.name);
        assert_eq!(scalar.attr("causality"), Some(v.causality.xml()));
        assert_eq!(scalar.attr("variability"), Some(v.variability.xml()));
        assert_eq!(scalar.attr("initial"), v.initial.map(|i| i.xml()), "{}", v.name);
        for forbidden in ["canHandleMultipleSetPerTimeInstant", "declaredType"] {
            assert_eq!(scalar.attr(forbidden), None);
        }
        assert_eq!(scalar.children.len(), 1, "{}: exactly one type element, no <Annotations>", v.name);
        let typed = &scalar.children[0];
        assert_eq!(typed.name, v.base_type.xml());
        assert_eq!(typed.attr("unit"), (!v.unit.is_empty()).then_some(v.unit));
        assert_eq!(typed.attr("min"), v.min.map(|x| x.xml()).as_deref());
        assert_eq!(typed.attr("max"), v.max.map(|x| x.xml()).as_deref());
        assert_eq!(typed.attr("start"), v.start.map(|x| x.xml()).as_deref(), "{}", v.name);
        for key in typed.keys() {
            assert!(["unit", "min", "max", "start"].contains(&key), "{}: unexpected {key}", v.name);
        }
        assert!(typed.children.is_empty());
    }
    // Spot checks against the example's table, independent of `describe`.
    let by_name = |n: &str| scalars.iter().find(|s| s.attr("name") == Some(n)).unwrap();
    assert_eq!(by_name("mass").child("Real").attr("min"), Some("1e-9"));
    assert_eq!(by_name("max_internal_step").child("Real").attr("start"), Some("0.001"));
    assert_eq!(by_name("brake").child("Boolean").attr("start"), Some("false"));
    assert_eq!(by_name("fault_injection").child("Integer").attr("max"), Some("3"));
    assert_eq!(by_name("x").attr("initial"), Some("calculated"));
    assert_eq!(by_name("x").child("Real").attr("start"), None, "calculated outputs have no start");
    assert_eq!(by_name("force").attr("initial"), None);
}

#[test]
fn model_structure_matches_outputs() {
    let (d, xml) = example();
    let root = parse(&xml);
    let scalars = root.child("ModelVariables").children("ScalarVariable");
    let structure = root.child("ModelStructure");
    let outputs: Vec<usize> = structure
        .child("Outputs")
        .children("Unknown")
        .iter()
        .map(|u| {
            assert_eq!(u.attr("dependencies"), Some(""), "outputs change only in doStep");
            assert_eq!(u.keys(), ["dependencies", "index"]);
            u.attr("index").unwrap().parse().unwrap()
        })
        .collect();
    let expected: Vec<usize> =
        scalars.iter().enumerate().filter(|(_, s)| s.attr("causality") == Some("output")).map(|(i, _)| i + 1).collect();
    assert_eq!(outputs, expected);
    assert_eq!(outputs, d.outputs);
    assert!(!outputs.is_empty());

    let initial: Vec<usize> = structure
        .child("InitialUnknowns")
        .children("Unknown")
        .iter()
        .map(|u| {
            assert_eq!(u.keys(), ["index"], "InitialUnknowns carry no dependencies attribute");
            u.attr("index").unwrap().parse().unwrap()
        })
        .collect();
    let expected: Vec<usize> = scalars
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            matches!(s.attr("causality"), Some("output" | "calculatedParameter"))
                && matches!(s.attr("initial"), Some("calculated" | "approx"))
        })
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(initial, expected);
    assert_eq!(initial, d.initial_unknowns);
    assert!(structure.children("Derivatives").is_empty());
}

#[test]
fn units_declared_for_every_used_unit() {
    let (d, xml) = example();
    let root = parse(&xml);
    let units = root.child("UnitDefinitions").children("Unit");
    let declared: Vec<&str> = units.iter().map(|u| u.attr("name").unwrap()).collect();
    let mut unique = declared.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), declared.len(), "each unit declared once");
    for scalar in root.child("ModelVariables").children("ScalarVariable") {
        if let Some(unit) = scalar.children[0].attr("unit") {
            assert!(declared.contains(&unit), "unit {unit} of {:?} is not declared", scalar.attr("name"));
        }
    }
    let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    for (unit, definition) in units.iter().zip(&d.units) {
        let base = unit.child("BaseUnit");
        for (name, exponent) in names.iter().zip(definition.exponents) {
            let expected = (exponent != 0).then(|| exponent.to_string());
            assert_eq!(base.attr(name), expected.as_deref(), "{} {name}", definition.name);
        }
        assert_eq!(base.attributes.len(), definition.exponents.iter().filter(|e| **e != 0).count());
    }
    let newton_per_metre = units.iter().find(|u| u.attr("name") == Some("N/m")).unwrap().child("BaseUnit");
    assert_eq!(newton_per_metre.keys(), ["kg", "s"]);
    assert_eq!(newton_per_metre.attr("s"), Some("-2"));
}

#[test]
fn log_categories() {
    let (d, xml) = example();
    let root = parse(&xml);
    let categories: Vec<(&str, &str)> = root
        .child("LogCategories")
        .children("Category")
        .iter()
        .map(|c| (c.attr("name").unwrap(), c.attr("description").unwrap()))
        .collect();
    assert_eq!(categories, d.log_categories.to_vec());
    for name in ["logStatusWarning", "logStatusError", "logCalls", "logModel"] {
        assert!(categories.iter().any(|(n, _)| *n == name), "{name}");
    }
}

#[test]
fn deterministic() {
    let (_, first) = example();
    let (_, second) = example();
    assert_eq!(first.as_bytes(), second.as_bytes());
    assert!(first.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
    assert!(first.ends_with("</fmiModelDescription>\n"));
    assert!(!first.contains('\r') && !first.contains('\t'));
}

#[test]
fn descriptions_are_escaped() {
    let (mut d, _) = example();
    d.info.description = "a < b & \"c\" > 'd'\nnext line";
    d.variables[0].description = "x<y&z";
    let xml = model_description_xml(&d).unwrap();
    assert!(xml.contains("a &lt; b &amp; &quot;c&quot; &gt; &apos;d&apos;&#10;next line"), "{xml}");
    let root = parse(&xml);
    assert_eq!(root.attr("description"), Some(d.info.description));
    assert_eq!(root.child("ModelVariables").children[0].attr("description"), Some("x<y&z"));
}

#[test]
fn content_xml_cannot_carry_is_rejected() {
    let (mut d, _) = example();
    d.variables[1].description = "bell\u{7}";
    let err = model_description_xml(&d).unwrap_err();
    assert!(err.contains("stiffness") && err.contains("XML 1.0"), "{err}");

    let (mut d, _) = example();
    d.variables[0].max = Some(StartValue::Float64(f64::INFINITY));
    let err = model_description_xml(&d).unwrap_err();
    assert!(err.contains("max of variable 'mass'"), "{err}");

    let (mut d, _) = example();
    d.outputs.push(99);
    let err = model_description_xml(&d).unwrap_err();
    assert!(err.contains("Outputs index 99"), "{err}");
}

/// The Rust `fmi` crate (fmi-sim) parses with fmi-schema, strict about unknown attributes
/// and elements: our XML must load there.
#[test]
fn loads_with_the_fmi_crate_parser() {
    use std::str::FromStr;
    let (d, xml) = example();
    let parsed = fmi_schema::fmi2::Fmi2ModelDescription::from_str(&xml).expect("fmi-schema parses our XML");
    assert_eq!(parsed.guid, d.guid);
    assert_eq!(parsed.model_name, d.info.model_name);
    assert_eq!(parsed.co_simulation.as_ref().unwrap().model_identifier, "Oscillator");
    assert_eq!(parsed.model_variables.variables.len(), d.variables.len());
    let outputs = parsed.model_structure.outputs.unknowns.len();
    assert_eq!(outputs, d.outputs.len());
}

/// The FMI 3.0 description loads with the `fmi` crate's parser (the Rust master uses it):
/// the token is the FMI 2.0 GUID; the variables are the FMI 2.0 ones plus `time`.
#[test]
fn fmi3_description_loads_with_the_fmi_crate_parser() {
    let (d, _) = example();
    let xml = fmu_pack::fmi3_xml::model_description_xml(&d).unwrap();
    let parsed: fmi_schema::fmi3::Fmi3ModelDescription =
        fmi_schema::deserialize(&xml).expect("fmi-schema parses our FMI 3.0 XML");
    assert_eq!(parsed.fmi_version, "3.0");
    assert_eq!(parsed.instantiation_token, d.guid);
    assert_eq!(parsed.co_simulation.as_ref().unwrap().model_identifier, "Oscillator");
    let reals = d.variables.iter().filter(|v| v.base_type == fmi_core::BaseType::Float64).count();
    assert_eq!(parsed.model_variables.float64().len(), reals + 1, "the Float64 variables and time");
    assert_eq!(parsed.model_structure.unknowns.len(), d.outputs.len() + d.initial_unknowns.len());
}

/// A declared direct feedthrough (`Variable::depends_on`): the Sensors FMU's output `NAME`
/// lists the index of its input `NAME_true`, nothing else.
#[test]
fn declared_output_dependencies_are_written() {
    let description = fmi_core::describe::<sensors::Sensors>().unwrap();
    let root = parse(&model_description_xml(&description).unwrap());
    let scalars = root.child("ModelVariables").children("ScalarVariable");
    let index_of = |name: &str| scalars.iter().position(|s| s.attr("name") == Some(name)).unwrap() + 1;
    let unknowns = root.child("ModelStructure").child("Outputs").children("Unknown");
    assert_eq!(unknowns.len(), 12);
    for u in unknowns {
        let output = scalars[u.attr("index").unwrap().parse::<usize>().unwrap() - 1].attr("name").unwrap();
        let input = format!("{output}_true");
        assert_eq!(u.attr("dependencies"), Some(index_of(&input).to_string().as_str()), "{output}");
    }
}

/// `depends_on` must name inputs of the same model.
#[test]
fn dependencies_on_unknown_or_non_input_variables_are_rejected() {
    #[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
    struct Bad<const TARGET: u8>(f64);
    impl<const TARGET: u8> fmi_core::Model for Bad<TARGET> {
        fn info() -> fmi_core::ModelInfo {
            oscillator::Oscillator::info()
        }
        fn variables() -> Vec<fmi_core::Variable<Self>> {
            type V<const T: u8> = fmi_core::Variable<Bad<T>>;
            let target: &'static [&'static str] = if TARGET == 0 { &["nope"] } else { &["k"] };
            vec![
                V::<TARGET>::parameter("k", "", "", |m| m.0, |m, v| m.0 = v),
                V::<TARGET>::output("y", "", "", |m| m.0).depends_on(target),
            ]
        }
        fn exit_initialization_mode(&mut self, _: f64, _: &fmi_core::Logger) -> Result<(), fmi_core::ModelError> {
            Ok(())
        }
        fn do_step(&mut self, _: f64, _: f64, _: &fmi_core::Logger) -> Result<(), fmi_core::ModelError> {
            Ok(())
        }
    }
    use fmi_core::DescriptionError;
    let unknown = fmi_core::describe::<Bad<0>>().unwrap_err();
    assert_eq!(unknown, DescriptionError::DependencyNotAVariable { output: "y".into(), dependency: "nope".into() });
    assert_eq!(unknown.to_string(), "output 'y' depends on 'nope', which is not a variable");
    let parameter = fmi_core::describe::<Bad<1>>().unwrap_err();
    assert_eq!(parameter, DescriptionError::DependencyNotAnInput { output: "y".into(), dependency: "k".into() });
    assert_eq!(parameter.to_string(), "output 'y' depends on 'k', which is not an input");
}
