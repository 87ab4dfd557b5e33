//! Loading a packaged FMU (FMI 2.0 or FMI 3.0, told apart by `fmiVersion`) through the `fmi`
//! crate (rust-fmi) and looking variables up by name.
//!
//! The `fmi` crate unzips the archive into a temporary directory, parses `modelDescription.xml`
//! with `fmi-schema` and loads `binaries/linux64/<modelIdentifier>.so` (FMI 3.0:
//! `binaries/x86_64-linux/`). Its FMI 2 schema has no `unit` attribute on `<Real>` (it is
//! dropped silently), so the units are read here from the extracted `modelDescription.xml` with
//! quick-xml.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::Common;
use fmi::fmi2::schema::{Causality as SchemaCausality, ScalarVariableElement};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::schema::{AbstractVariableTrait, Causality as Schema3Causality, VariableType};
use fmi::traits::FmiImport;
use quick_xml::events::{BytesStart, Event};

use crate::error::{Error, unknown_name_message};
use crate::instance::{Instance, MeUnit};
use crate::me::MeIntegrator;

/// The base type of a scalar variable (FMI 3.0: Float64 is Real, Int32 is Integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
    /// An FMI 3.0 type the master does not handle (Float32, Int8, ..., Binary, Clock).
    Other,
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

    fn from_schema3(c: Schema3Causality) -> Self {
        match c {
            Schema3Causality::Parameter | Schema3Causality::StructuralParameter => Self::Parameter,
            Schema3Causality::CalculatedParameter => Self::CalculatedParameter,
            Schema3Causality::Input => Self::Input,
            Schema3Causality::Output => Self::Output,
            Schema3Causality::Local | Schema3Causality::Dependent => Self::Local,
            Schema3Causality::Independent => Self::Independent,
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

/// The `fmi` crate's import of either standard.
#[derive(Debug)]
enum Import {
    Fmi2(Fmi2Import),
    Fmi3(Fmi3Import),
}

/// A loaded (unzipped, parsed, not yet instantiated) FMU.
#[derive(Debug)]
pub struct Fmu {
    path: PathBuf,
    import: Import,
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
        let cannot_load =
            |e: fmi::Error| Error::runtime(format!("cannot load FMU '{}' with the fmi crate: {e}", path.display()));
        let version = fmi::import::peek_descr_path(&path).map_err(cannot_load)?.fmi_version;
        let (import, has_co_simulation, model_name, variables) = if version.starts_with("3.") {
            let import: Fmi3Import = fmi::import::from_path(&path).map_err(cannot_load)?;
            let md = import.model_description();
            let variables = md.model_variables.iter_abstract().map(variable3).collect::<Vec<_>>();
            let (cs, name) = (md.co_simulation.is_some(), md.model_name.clone());
            (Import::Fmi3(import), cs, name, variables)
        } else {
            let import: Fmi2Import = fmi::import::from_path(&path).map_err(cannot_load)?;
            let md = import.model_description();
            let variables = md.get_model_variables().map(variable2).collect::<Vec<_>>();
            let (cs, name) = (md.co_simulation.is_some(), md.model_name.clone());
            (Import::Fmi2(import), cs, name, variables)
        };
        if !has_co_simulation {
            return Err(Error::runtime(format!("FMU '{}' has no CoSimulation interface", path.display())));
        }
        let archive_path = match &import {
            Import::Fmi2(i) => i.archive_path(),
            Import::Fmi3(i) => i.archive_path(),
        };
        let xml_path = archive_path.join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| Error::runtime(format!("cannot read '{}': {e}", xml_path.display())))?;
        let units = read_units(&xml).map_err(|e| {
            Error::runtime(format!("cannot read units from modelDescription.xml of '{}': {e}", path.display()))
        })?;
        let variables: Vec<Variable> =
            variables.into_iter().map(|v| Variable { unit: units.get(&v.name).cloned(), ..v }).collect();
        let by_name = variables.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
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
        match &self.import {
            Import::Fmi2(i) => i.model_description().default_experiment.as_ref().and_then(|d| d.step_size),
            Import::Fmi3(i) => i.model_description().default_experiment.as_ref().and_then(|d| d.step_size),
        }
    }

    /// The FMI version of the FMU: 2 or 3.
    pub fn fmi_version(&self) -> u8 {
        match self.import {
            Import::Fmi2(_) => 2,
            Import::Fmi3(_) => 3,
        }
    }

    /// A new Co-Simulation instance (not visible, logging off; FMI 3.0: no Event Mode, no
    /// early return, no intermediate variables).
    pub fn instantiate(&self, instance_name: &str) -> Result<Instance, Error> {
        match self.instantiate_once(instance_name) {
            Err(e) if crate::python_host::is_missing_python(&e.message) => {
                crate::python_host::ensure_libpython().map_err(|why| {
                    Error::runtime(format!(
                        "{} leaves the Python C API to its host (a PythonFMU export), and libpython could \
                         not be loaded: {why}",
                        self.model_name
                    ))
                })?;
                self.instantiate_once(instance_name)
            }
            other => other,
        }
    }

    fn instantiate_once(&self, instance_name: &str) -> Result<Instance, Error> {
        let failed = |call: &str, e: fmi::Error| {
            Error::runtime(format!("{call} of '{instance_name}' ({}) failed: {e}", self.model_name))
        };
        let (instance, version, expected) = match &self.import {
            Import::Fmi2(import) => {
                let i = import.instantiate_cs(instance_name, false, false).map_err(|e| failed("fmi2Instantiate", e))?;
                let version = i.get_version().to_owned();
                (Instance::Fmi2(i), version, "2.0")
            }
            Import::Fmi3(import) => {
                use fmi::fmi3::{Common as _, Fmi3Model as _};
                let i = import
                    .instantiate_cs(instance_name, false, false, false, false, &[])
                    .map_err(|e| failed("fmi3InstantiateCoSimulation", e))?;
                let version = i.get_version().to_owned();
                (Instance::Fmi3(i), version, "3.0")
            }
        };
        if version != expected {
            return Err(Error::runtime(format!(
                "{}: expected GetVersion \"{expected}\" but got \"{version}\"",
                self.model_name
            )));
        }
        Ok(instance)
    }
}

impl Fmu {
    /// Whether the FMU declares `<ModelExchange>`.
    pub fn has_model_exchange(&self) -> bool {
        match &self.import {
            Import::Fmi2(i) => i.model_description().model_exchange.is_some(),
            Import::Fmi3(i) => i.model_description().model_exchange.is_some(),
        }
    }

    /// A new FMI 2.0 Model Exchange instance (not visible, logging off) with its solver at
    /// relative tolerance `rtol` ([`crate::me`]). A configuration error for an FMI 3.0 FMU, an
    /// FMU without `<ModelExchange>` or one with event indicators (state events: not handled).
    pub fn instantiate_me(&self, instance_name: &str, rtol: f64) -> Result<Instance, Error> {
        let Import::Fmi2(import) = &self.import else {
            return Err(Error::config(format!(
                "{}: a Model Exchange unit must be an FMI 2.0 FMU here (this one is FMI 3.0)",
                self.model_name
            )));
        };
        let md = import.model_description();
        if md.model_exchange.is_none() {
            return Err(Error::config(format!(
                "'{}' ({}) declares no <ModelExchange> interface",
                self.path.display(),
                self.model_name
            )));
        }
        if md.num_event_indicators() > 0 {
            return Err(Error::config(format!(
                "{}: {} event indicators; the master's ME host handles time events only",
                self.model_name,
                md.num_event_indicators()
            )));
        }
        let integrator = MeIntegrator::new(md.num_states(), rtol).map_err(Error::config)?;
        let instance = import.instantiate_me(instance_name, false, false).map_err(|e| {
            Error::runtime(format!(
                "fmi2Instantiate (ModelExchange) of '{instance_name}' ({}) failed: {e}",
                self.model_name
            ))
        })?;
        Ok(Instance::Fmi2Me(Box::new(MeUnit { instance, integrator })))
    }
}

/// A variable of an FMI 2.0 description (unit filled in later).
fn variable2(sv: &fmi::fmi2::schema::ScalarVariable) -> Variable {
    Variable {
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
        unit: None,
    }
}

/// A variable of an FMI 3.0 description (unit filled in later).
fn variable3(v: &dyn AbstractVariableTrait) -> Variable {
    Variable {
        name: v.name().to_owned(),
        value_reference: v.value_reference(),
        var_type: match v.data_type() {
            VariableType::FmiFloat64 => VarType::Real,
            VariableType::FmiInt32 => VarType::Integer,
            VariableType::FmiBoolean => VarType::Boolean,
            VariableType::FmiString => VarType::String,
            _ => VarType::Other,
        },
        causality: Causality::from_schema3(v.causality()),
        unit: None,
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
                // FMI 3.0: the typed element is the variable; its type a <Float64Type>.
                "Float64" | "Int32" => {
                    if let Some(name) = attr(&e, "name")? {
                        if let Some(unit) = attr(&e, "unit")? {
                            var_units.insert(name.clone(), unit);
                        }
                        if let Some(declared) = attr(&e, "declaredType")? {
                            var_declared.insert(name, declared);
                        }
                    }
                }
                "Float64Type" | "Int32Type" => {
                    if let (Some(ty), Some(unit)) = (attr(&e, "name")?, attr(&e, "unit")?) {
                        type_units.insert(ty, unit);
                    }
                }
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
