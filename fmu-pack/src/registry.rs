//! The FMUs this workspace produces.
//!
//! Each [`Library`] is one cdylib crate of the workspace; it provides one or more FMUs. Its
//! shared library, built for each platform, is copied into each of its FMUs as
//! `binaries/<platform>/<modelIdentifier>.<so|dll>`,
//! next to that FMU's own modelDescription.xml (the library tells its models apart by the
//! GUID that `fmi2Instantiate` receives).
//!
//! The packager links the *model* crates (rlibs) to call [`fmi_core::describe`], never the cdylib
//! crates: two libraries that export `fmi2*` symbols cannot be linked into one binary.

use fmi_core::{Accessor, Causality, Model, ModelDescription};

/// One FMU: a model type, seen through plain function pointers.
#[derive(Debug, Clone, Copy)]
pub struct FmuModel {
    /// `modelIdentifier` of the model (infallible, so names can be listed and selected even
    /// when a description fails).
    pub model_identifier: fn() -> &'static str,
    /// `fmi_core::describe::<M>`.
    pub describe: fn() -> Result<ModelDescription, fmi_core::DescriptionError>,
    /// `direct_feedthrough::<M>`.
    pub direct_feedthrough: fn() -> Vec<(&'static str, &'static str)>,
}

/// The entry of model type `M` in [`LIBRARIES`].
pub const fn fmu<M: Model>() -> FmuModel {
    FmuModel {
        model_identifier: model_identifier::<M>,
        describe: fmi_core::describe::<M>,
        direct_feedthrough: direct_feedthrough::<M>,
    }
}

/// `(output, input)` pairs where reading the output right after setting the input (no doStep
/// in between) gives a different value: a direct feedthrough that the output does not declare
/// (`Variable::depends_on`), which contradicts its dependencies in ModelStructure/Outputs. A heuristic on `M::default()`: each
/// input is moved away from its start value once; it finds no false positives, but may miss a
/// dependency that the default state hides.
pub fn direct_feedthrough<M: Model>() -> Vec<(&'static str, &'static str)> {
    #[derive(PartialEq)]
    enum Value {
        Real(u64),
        Integer(i32),
        Boolean(bool),
    }
    let read = |model: &M, accessor: &Accessor<M>| match accessor {
        Accessor::Float64 { get, .. } => Value::Real(get(model).to_bits()),
        Accessor::Int32 { get, .. } => Value::Integer(get(model)),
        Accessor::Boolean { get, .. } => Value::Boolean(get(model)),
    };
    let variables = M::variables();
    let base = M::default();
    let mut found = Vec::new();
    for input in variables.iter().filter(|v| v.causality == Causality::Input) {
        let mut model = base.clone();
        match &input.accessor {
            Accessor::Float64 { get, set: Some(set), .. } => {
                let v = get(&model);
                set(&mut model, if v == 0.0 { 1.0 } else { 2.0 * v });
            }
            Accessor::Int32 { get, set: Some(set), .. } => {
                let v = get(&model);
                set(&mut model, v.wrapping_add(1));
            }
            Accessor::Boolean { get, set: Some(set) } => {
                let v = get(&model);
                set(&mut model, !v);
            }
            _ => continue,
        }
        for output in
            variables.iter().filter(|v| v.causality == Causality::Output && !v.depends_on.contains(&input.name))
        {
            if read(&model, &output.accessor) != read(&base, &output.accessor) {
                found.push((output.name, input.name));
            }
        }
    }
    found
}

fn model_identifier<M: Model>() -> &'static str {
    M::info().model_identifier
}

/// One cdylib crate of the workspace and the FMUs it provides.
#[derive(Debug)]
pub struct Library {
    /// Cargo package name: `cargo build -p <package> --lib`; the file name of its shared library
    /// on each platform follows from it (`Platform::library_file_name`).
    pub package: &'static str,
    pub models: &'static [FmuModel],
}

/// Every FMU library of the workspace.
///
/// To register an FMU, add its model crate (the rlib with the variable table, not the cdylib)
/// to `[dependencies]` in fmu-pack/Cargo.toml and one line here:
/// - another model of an existing library: one more `fmu::<Type>()` in its `models`;
/// - a new library: one more `Library { .. }` line.
pub const LIBRARIES: &[Library] = &[
    Library { package: "fmu-example", models: &[fmu::<oscillator::Oscillator>()] },
    // The plant.
    Library { package: "fmu-plant", models: &[fmu::<aerial_manipulator::fmu::AerialManipulatorFmu>()] },
    // The three controllers from one library: the law is picked from the GUID.
    Library {
        package: "fmu-controller",

        models: &[
            fmu::<controllers::fmu::FoftsmcFmu>(),
            fmu::<controllers::fmu::FtsmcFmu>(),
            fmu::<controllers::fmu::PidFmu>(),
        ],
    },
    // Measurement noise between plant and controller.
    Library { package: "fmu-sensors", models: &[fmu::<sensors::Sensors>()] },
];

/// An FMU of the registry together with the library that provides it.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    pub library: &'static Library,
    pub model: FmuModel,
}

impl Entry {
    pub fn model_identifier(&self) -> &'static str {
        (self.model.model_identifier)()
    }

    /// The model's description; the error names the FMU.
    pub fn describe(&self) -> Result<ModelDescription, String> {
        let description =
            (self.model.describe)().map_err(|e| format!("describing FMU '{}' failed: {e}", self.model_identifier()))?;
        if description.info.model_identifier != self.model_identifier() {
            return Err(format!(
                "FMU '{}' describes itself as '{}'",
                self.model_identifier(),
                description.info.model_identifier
            ));
        }
        Ok(description)
    }

    /// Warnings about the model that do not stop packaging (see [`direct_feedthrough`]).
    pub fn warnings(&self) -> Vec<String> {
        (self.model.direct_feedthrough)()
            .into_iter()
            .map(|(output, input)| {
                format!(
                    "FMU '{}': output '{output}' changes when input '{input}' is set, without a doStep \
                     (direct feedthrough), but ModelStructure/Outputs does not declare it",
                    self.model_identifier()
                )
            })
            .collect()
    }
}

/// All FMUs, in registry order.
pub fn entries() -> Vec<Entry> {
    LIBRARIES.iter().flat_map(|library| library.models.iter().map(move |&model| Entry { library, model })).collect()
}

/// The FMUs named by `names` (all of them when empty), in registry order, without duplicates.
/// Fails with the unknown names.
pub fn select(names: &[String]) -> Result<Vec<Entry>, String> {
    let all = entries();
    let unknown: Vec<&str> =
        names.iter().map(String::as_str).filter(|n| !all.iter().any(|e| e.model_identifier() == *n)).collect();
    if !unknown.is_empty() {
        let known: Vec<&str> = all.iter().map(Entry::model_identifier).collect();
        return Err(format!("unknown FMU {} (known: {})", quoted(&unknown), known.join(", ")));
    }
    Ok(all.into_iter().filter(|e| names.is_empty() || names.iter().any(|n| n == e.model_identifier())).collect())
}

fn quoted(names: &[&str]) -> String {
    names.iter().map(|n| format!("'{n}'")).collect::<Vec<_>>().join(", ")
}

/// Registry consistency: unique model identifiers, valid file names. Checked by every command.
pub fn check() -> Result<(), String> {
    let all = entries();
    for (i, entry) in all.iter().enumerate() {
        let id = entry.model_identifier();
        if all[..i].iter().any(|e| e.model_identifier() == id) {
            return Err(format!("modelIdentifier '{id}' is registered twice"));
        }
        if id.is_empty()
            || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            || id.starts_with(|c: char| c.is_ascii_digit())
        {
            return Err(format!("modelIdentifier '{id}' is not a valid C identifier"));
        }
    }
    for library in LIBRARIES {
        if library.models.is_empty() {
            return Err(format!("library '{}' provides no FMU", library.package));
        }
        if library.package.is_empty()
            || !library.package.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            return Err(format!("library package name '{}' is not a cargo package name", library.package));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registry_is_consistent() {
        check().unwrap();
        assert!(entries().iter().any(|e| e.model_identifier() == "Oscillator"));
        for entry in entries() {
            entry.describe().unwrap();
        }
    }

    /// Output `y` reads the state, output `z` reads the input directly.
    #[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
    struct Feedthrough {
        u: f64,
        on: bool,
        state: f64,
    }

    impl Model for Feedthrough {
        fn info() -> fmi_core::ModelInfo {
            oscillator::Oscillator::info()
        }

        fn variables() -> Vec<fmi_core::Variable<Self>> {
            type V = fmi_core::Variable<Feedthrough>;
            vec![
                V::input("u", "", "", |m| m.u, |m, v| m.u = v),
                V::boolean_input("on", "", |m| m.on, |m, v| m.on = v),
                V::output("y", "", "", |m| m.state),
                V::output("z", "", "", |m| if m.on { 0.0 } else { 3.0 * m.u }),
            ]
        }

        fn exit_initialization_mode(&mut self, _: f64, _: &fmi_core::Logger) -> Result<(), fmi_core::ModelError> {
            Ok(())
        }

        fn do_step(&mut self, _: f64, h: f64, _: &fmi_core::Logger) -> Result<(), fmi_core::ModelError> {
            self.state += h * self.u;
            Ok(())
        }
    }

    #[test]
    fn direct_feedthrough_is_found() {
        assert_eq!(direct_feedthrough::<Feedthrough>(), [("z", "u")]);
        let entry = Entry { library: &LIBRARIES[0], model: fmu::<Feedthrough>() };
        let warnings = entry.warnings();
        assert_eq!(warnings.len(), 1);
        assert!(warnings[0].contains("output 'z'") && warnings[0].contains("input 'u'"), "{warnings:?}");
    }

    /// A variable table `describe` rejects (duplicate name).
    #[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
    struct Broken(Feedthrough);

    impl Model for Broken {
        fn info() -> fmi_core::ModelInfo {
            fmi_core::ModelInfo { model_identifier: "Broken", ..Feedthrough::info() }
        }

        fn variables() -> Vec<fmi_core::Variable<Self>> {
            type V = fmi_core::Variable<Broken>;
            vec![V::output("y", "", "", |m| m.0.state), V::output("y", "", "", |m| m.0.state)]
        }

        fn exit_initialization_mode(&mut self, _: f64, _: &fmi_core::Logger) -> Result<(), fmi_core::ModelError> {
            Ok(())
        }

        fn do_step(&mut self, _: f64, _: f64, _: &fmi_core::Logger) -> Result<(), fmi_core::ModelError> {
            Ok(())
        }
    }

    #[test]
    fn describe_errors_name_the_fmu() {
        let entry = Entry { library: &LIBRARIES[0], model: fmu::<Broken>() };
        let err = entry.describe().unwrap_err();
        assert!(err.contains("FMU 'Broken'") && err.contains("'y' is declared twice"), "{err}");
        // The model's own identifier must match what it says about itself.
        let mismatch = Entry {
            library: &LIBRARIES[0],
            model: FmuModel { model_identifier: || "Other", ..fmu::<oscillator::Oscillator>() },
        };
        assert!(mismatch.describe().unwrap_err().contains("describes itself as 'Oscillator'"));
    }

    #[test]
    fn select_by_name() {
        assert_eq!(select(&[]).unwrap().len(), entries().len());
        let one = select(&["Oscillator".to_string(), "Oscillator".to_string()]).unwrap();
        assert_eq!(one.len(), 1);
        let err = select(&["Nope".to_string()]).unwrap_err();
        assert!(err.contains("'Nope'") && err.contains("Oscillator"), "{err}");
    }
}
