//! Loading a packaged FMU through the `fmi` crate (rust-fmi) and looking variables up by name.
//!
//! The `fmi` crate unzips the archive into a temporary directory, parses `modelDescription.xml`
//! with `fmi-schema` and loads `binaries/linux64/<modelIdentifier>.so`. Its FMI 2 schema has no
//! `unit` attribute on `<Real>` (it is dropped silently), so the units are read here from the
//! extracted `modelDescription.xml` with quick-xml.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceCS};
use fmi::fmi2::schema::{Causality as SchemaCausality, ScalarVariableElement};
use fmi::traits::FmiImport;
use quick_xml::events::{BytesStart, Event};

use crate::error::{Error, unknown_name_message};

/// The FMI 2.0 base type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

/// The FMI 2.0 causality of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    fn from_schema(c: &SchemaCausality) -> Self {
        match c {
            SchemaCausality::Parameter => Self::Parameter,
            SchemaCausality::CalculatedParameter => Self::CalculatedParameter,
            SchemaCausality::Input => Self::Input,
            SchemaCausality::Output => Self::Output,
            SchemaCausality::Local => Self::Local,
            SchemaCausality::Independent => Self::Independent,
        }
    }

    /// The standard's spelling, as in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculatedParameter",
            Self::Input => "input",
            Self::Output => "output",
            Self::Local => "local",
            Self::Independent => "independent",
        }
    }
}

/// One `<ScalarVariable>` of the modelDescription.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    /// The `unit` attribute of the type element, else the unit of its `declaredType`.
    pub unit: Option<String>,
}

/// A loaded (unzipped, parsed, not yet instantiated) FMU.
#[derive(Debug)]
pub struct Fmu {
    path: PathBuf,
    import: Fmi2Import,
    model_name: String,
    variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
}

impl Fmu {
    /// Unzips and parses the FMU at `path`. A missing or unreadable file, a bad archive or a
    /// modelDescription the `fmi` crate rejects is a runtime error (exit code 1).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref().to_path_buf();
        if !path.is_file() {
            return Err(Error::runtime(format!("FMU file '{}' not found (or not a file)", path.display())));
        }
        let import: Fmi2Import = fmi::import::from_path(&path)
            .map_err(|e| Error::runtime(format!("cannot load FMU '{}' with the fmi crate: {e}", path.display())))?;
        let md = import.model_description();
        if md.co_simulation.is_none() {
            return Err(Error::runtime(format!("FMU '{}' has no CoSimulation interface", path.display())));
        }
        let xml_path = import.archive_path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| Error::runtime(format!("cannot read '{}': {e}", xml_path.display())))?;
        let units = read_units(&xml).map_err(|e| {
            Error::runtime(format!("cannot read units from modelDescription.xml of '{}': {e}", path.display()))
        })?;
        let variables: Vec<Variable> = md
            .get_model_variables()
            .map(|sv| Variable {
                name: sv.name.clone(),
                value_reference: sv.value_reference,
                var_type: match sv.elem {
                    ScalarVariableElement::Real(_) => VarType::Real,
                    ScalarVariableElement::Integer(_) => VarType::Integer,
                    ScalarVariableElement::Boolean(_) => VarType::Boolean,
                    ScalarVariableElement::String => VarType::String,
                    ScalarVariableElement::Enumeration => VarType::Enumeration,
                },
                causality: Causality::from_schema(&sv.causality),
                unit: units.get(&sv.name).cloned(),
            })
            .collect();
        let by_name = variables.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        let model_name = md.model_name.clone();
        Ok(Self { path, import, model_name, variables, by_name })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn model_name(&self) -> &str {
        &self.model_name
    }

    /// All variables in modelDescription order.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// The variable called `name`, or a config error (exit code 2) listing close matches;
    /// `role` names the FMU in the message ("plant", "controller").
    pub fn lookup(&self, role: &str, name: &str) -> Result<&Variable, Error> {
        self.variable(name).ok_or_else(|| {
            Error::config(unknown_name_message(
                "variable",
                name,
                &format!("{role} ({})", self.model_name),
                self.variables.iter().map(|v| v.name.as_str()),
            ))
        })
    }

    /// The Real variables with causality `causality`, in modelDescription order.
    pub fn reals(&self, causality: Causality) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(move |v| v.var_type == VarType::Real && v.causality == causality)
    }

    /// `DefaultExperiment/@stepSize`, if declared.
    pub fn default_step_size(&self) -> Option<f64> {
        self.import.model_description().default_experiment.as_ref().and_then(|d| d.step_size)
    }

    /// A new Co-Simulation instance (not visible, logging off).
    pub fn instantiate(&self, instance_name: &str) -> Result<InstanceCS, Error> {
        let instance = self.import.instantiate_cs(instance_name, false, false).map_err(|e| {
            Error::runtime(format!("fmi2Instantiate of '{instance_name}' ({}) failed: {e}", self.model_name))
        })?;
        let version = instance.get_version().to_owned();
        if version != "2.0" {
            return Err(Error::runtime(format!(
                "{}: expected fmi2GetVersion \"2.0\" but got \"{version}\"",
                self.model_name
            )));
        }
        Ok(instance)
    }
}

/// Variable name -> unit, from `<ScalarVariable name=..><Real unit=.. declaredType=..>` and
/// `<TypeDefinitions><SimpleType name=..><Real unit=..>`.
fn read_units(xml: &str) -> Result<HashMap<String, String>, quick_xml::Error> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut type_units: HashMap<String, String> = HashMap::new();
    let mut var_units: HashMap<String, String> = HashMap::new();
    let mut var_declared: HashMap<String, String> = HashMap::new();
    let mut current_var: Option<String> = None;
    let mut current_type: Option<String> = None;
    loop {
        match reader.read_event()? {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                "ScalarVariable" => current_var = attr(&e, "name")?,
                "SimpleType" => current_type = attr(&e, "name")?,
                "Real" | "Integer" => {
                    let unit = attr(&e, "unit")?;
                    if let Some(var) = &current_var {
                        if let Some(u) = unit {
                            var_units.insert(var.clone(), u);
                        }
                        if let Some(d) = attr(&e, "declaredType")? {
                            var_declared.insert(var.clone(), d);
                        }
                    } else if let (Some(ty), Some(u)) = (&current_type, unit) {
                        type_units.insert(ty.clone(), u);
                    }
                }
                _ => {}
            },
            Event::End(e) => match e.name().as_ref() {
                "ScalarVariable" => current_var = None,
                "SimpleType" => current_type = None,
                _ => {}
            },
            _ => {}
        }
    }
    for (var, ty) in var_declared {
        if let Some(u) = type_units.get(&ty) {
            var_units.entry(var).or_insert_with(|| u.clone());
        }
    }
    Ok(var_units)
}

fn attr(e: &BytesStart<'_>, key: &str) -> Result<Option<String>, quick_xml::Error> {
    match e.try_get_attribute(key)? {
        Some(a) => Ok(Some(a.normalized_value(quick_xml::XmlVersion::Implicit1_0)?.into_owned())),
        None => Ok(None),
    }
}

#[cfg(test)]
mod tests {
    use super::read_units;

    #[test]
    fn units_from_attribute_and_declared_type() {
        let xml = r#"<fmiModelDescription>
          <TypeDefinitions><SimpleType name="Force"><Real unit="N"/></SimpleType></TypeDefinitions>
          <ModelVariables>
            <ScalarVariable name="x" valueReference="0"><Real unit="m" start="0.0"/></ScalarVariable>
            <ScalarVariable name="F" valueReference="1"><Real declaredType="Force"/></ScalarVariable>
            <ScalarVariable name="n" valueReference="2"><Integer start="1"/></ScalarVariable>
          </ModelVariables></fmiModelDescription>"#;
        let u = read_units(xml).unwrap();
        assert_eq!(u.get("x").map(String::as_str), Some("m"));
        assert_eq!(u.get("F").map(String::as_str), Some("N"));
        assert_eq!(u.get("n"), None);
    }
}
