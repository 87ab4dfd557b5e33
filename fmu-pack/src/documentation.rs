//! `documentation/` of every FMU, where FMI tools look for it (FMPy's GUI opens
//! `documentation/index.html`): one HTML page generated from the same [`ModelDescription`] as
//! modelDescription.xml (identity, default experiment, every variable with causality, unit,
//! range and start value), the model's notes (what it is, the paper, the equations, the
//! step-size limits) and `documentation/licenses/` with the project's license texts.
//!
//! The page is deterministic (no date) and self-contained (no scripts, no external files).

use std::fmt::Write;

use fmi_core::{BaseType, ModelDescription, StartValue, VariableDescription};

use crate::archive::{Entry, FmiVersion};
use crate::fmi2_xml::GENERATION_TOOL;

/// Path of the page inside the archive.
pub const INDEX: &str = "documentation/index.html";

/// The license files: `(path inside the archive, text)`. The workspace is licensed
/// `MIT OR Apache-2.0` (Cargo.toml); the texts are the repository's top-level files.
pub const LICENSES: [(&str, &str); 2] = [
    ("documentation/licenses/LICENSE-MIT", include_str!("../../LICENSE-MIT")),
    ("documentation/licenses/LICENSE-APACHE", include_str!("../../LICENSE-APACHE")),
];

/// The paper the models come from.
const PAPER: &str = "W. Zheng, Z. Li, B. Xiu, B. Zhao and Z. Guo, \u{201c}Robust fractional-order fast terminal \
                     sliding mode control of aerial manipulator derived from a mutable inertia parameters model\u{201d}";

/// What the variable table cannot say about a model: plain text, escaped when written.
#[derive(Debug)]
pub struct Notes {
    /// What the model is (paragraphs).
    pub summary: &'static [&'static str],
    /// The equations it implements (list items; equation numbers are the paper's).
    pub equations: &'static [&'static str],
    /// Limits on the communication step (list items).
    pub step_size: &'static [&'static str],
    /// The topic page of the source repository that has the rest.
    pub topic: &'static str,
}

const CONTROLLER_STEP: &str = "The law runs at k * sample_period (default 1 ms) inside each communication step, on \
    the inputs held at their value at the step's start; the outputs hold the last command. Use a communication step \
    of at most sample_period (DefaultExperiment stepSize). A longer step runs several samples on held inputs, a delay \
    the loop does not tolerate for long; the instance then logs one warning (logStatusWarning, status OK) saying how \
    many samples ran on held inputs.";

const STABILITY_LIMIT: &str = "Largest stable communication step in the default 40 s scenario (every position error \
    within 0.5 m and every attitude error within 0.2 rad over [10 s, 40 s]), Gauss-Seidel and Jacobi alike: Foftsmc \
    3 ms, Ftsmc 1 ms, Pid 10 ms (every tested step). Keep the step at sample_period (1 ms): FTSMC has no margin.";

const CONTROLLER_WIRING: &str = "Every input (x, y, z, vx, vy, vz, phi, theta, psi, p, q, r, F_cd_*, tau_cd_*) has \
    the name of an AerialManipulator output, and the outputs F, tau_x, tau_y, tau_z are the plant's inputs. The \
    natural ordering is Gauss-Seidel, controller first: plant outputs at t, controller doStep(t, h), controller \
    outputs, plant doStep(t, h). Outputs change only in doStep (no direct feedthrough).";

const CONTROLLER_PLANT_MODEL: &str = "Parameters that describe the plant and must follow it: mass (the plant's m_UAM = \
    m_b + link1_mass + ... + link4_mass), gravity, and (FOFTSMC, FTSMC) J_xx, J_yy, J_zz (the plant's J_b_xx, J_b_yy, \
    J_b_zz); the take-off reference takeoff_* is the scenario's. With the plant's masses changed and these left at \
    their defaults the controller models another plant. The project's scenario sets them from the plant's \
    parameters unless they are set on purpose; the plant's start thrust F is m_UAM g.";

const CONTROLLER_INITIALIZATION: &str = "In Initialization Mode every output reads the reference and command of the \
    first sample, computed from the inputs set so far on copies of the law (the fractional memory and the latched \
    take-off pose do not advance); the first doStep computes that sample again from the inputs it is given.";

/// The notes of the FMU `model_identifier` (`None` for a model without notes).
pub fn notes(model_identifier: &str) -> Option<&'static Notes> {
    Some(match model_identifier {
        "AerialManipulator" => &Notes {
            summary: &[
                "The plant: a quadrotor (m_b = 2.65 kg, J_b = 0.05 E kg m\u{b2}, wheelbase 0.55 m) carrying the 4-DOF \
                 arm of the paper's Tables 1 and 2 (Craig's modified DH; total mass 3.353 kg), whose motion disturbs \
                 it. World frame NED, body frame FRD, thrust -F e3.",
                "Inputs F, tau_x, tau_y, tau_z come from a controller (Foftsmc, Ftsmc or Pid, wired by name); the \
                 outputs are the UAV's position, velocity, attitude (Euler ZYX) and body rates, the joint angles, the \
                 coupling force and torque F_cd, tau_cd of the paper's form (8) and the COM offset r_oc. Every output \
                 changes only in doStep (no direct feedthrough). In Initialization Mode the outputs are the initial \
                 kinematics and F_cd, tau_cd of form (8) from the current inputs.",
            ],
            equations: &[
                "Exact coupled rigid-body dynamics with prescribed joint motion (eqs. 1-8): a 6x6 symmetric \
                 positive-definite solve for the world acceleration of the UAV's centre O and the body angular \
                 acceleration; F_cd, tau_cd of form (8) from the same solve (never lagged).",
                "Corrections to the paper's extracted equations: COM position p_cj = o_j + R_j r_cj (eq. 6 drops o_j); \
                 F_cd uses m_m, not m_UAM (eq. 5); the inertial-velocity terms of (2)-(5), which break Galilean \
                 invariance, are removed; the arm's internal angular momentum is the sum over the links.",
                "Arm motion: eq. (26) from arm_t0 (default 10 s); arm_start_mode 0 = as the paper, 1 = the \
                 momentum-consistent impulse, 2 = a smooth blend; arm_source = 1 drives the joints from the inputs \
                 q*_in, qd*_in, qdd*_in.",
                "Integration: classic RK4 on a unit quaternion at the fixed internal step dt_internal.",
            ],
            step_size: &[
                "Any communication step h works: the plant integrates n = ceil(h / dt_internal) equal sub-steps \
                 (dt_internal default 1 ms), split at the trajectory's breakpoints, with the inputs held over the \
                 step.",
                "In a closed loop the controllers set the limit: keep the communication step at their sample_period \
                 (1 ms).",
            ],
            topic: "docs/models.md, section \u{201c}The plant: AerialManipulator\u{201d}",
        },
        "Foftsmc" => &Notes {
            summary: &[
                "The paper's fractional-order fast terminal sliding mode controller for the aerial manipulator. Its \
                 fractional memory (bounded, fixed size) is FMU state: get/set/serialize FMU state continue the run \
                 bit for bit.",
                CONTROLLER_WIRING,
                CONTROLLER_PLANT_MODEL,
                CONTROLLER_INITIALIZATION,
            ],
            equations: &[
                "Position loop eqs. (9)-(14), attitude loop eqs. (21)-(23), orders gamma_p1 = 0.4, gamma_p2 = 0.6, \
                 gamma_a1 = 0.2, gamma_a2 = 0.8.",
                "Virtual acceleration to thrust and desired roll/pitch (NED) with tilt (35\u{b0}) and thrust limits; a \
                 second-order command filter gives the attitude references and their derivatives; torque from the \
                 exact Euler kinematics.",
                "Switching gains rho of (13)/(23) from the F_cd/tau_cd inputs through a 50 ms low-pass (or constants, \
                 rho_source = 1).",
                "Fractional operators: a bounded-memory Gr\u{fc}nwald-Letnikov engine (exact 16-sample window + a \
                 sum-of-exponentials tail), within 4e-11 relative of full-memory GL over 60 s at 1 ms.",
                "Readings of the paper (surface_reading, t2_reading): by default sign(e) inside the integral of (9) \
                 and the exact derivative for T2.",
            ],
            step_size: &[CONTROLLER_STEP, STABILITY_LIMIT],
            topic: "docs/models.md, section \u{201c}The controllers: Foftsmc, Ftsmc, Pid\u{201d}",
        },
        "Ftsmc" => &Notes {
            summary: &[
                "Reference controller: the fast terminal sliding mode controller, the integer-order limit (gamma1 = 1, \
                 gamma2 = 0) of Foftsmc with the same gains.",
                CONTROLLER_WIRING,
                CONTROLLER_PLANT_MODEL,
                CONTROLLER_INITIALIZATION,
            ],
            equations: &[
                "The Foftsmc law (eqs. 9-14 and 21-23) with integer orders: gamma1 = 1, gamma2 = 0.",
                "Switching gains rho of (13)/(23) from the F_cd/tau_cd inputs through a 50 ms low-pass (or constants, \
                 rho_source = 1).",
            ],
            step_size: &[CONTROLLER_STEP, STABILITY_LIMIT],
            topic: "docs/models.md, section \u{201c}The controllers: Foftsmc, Ftsmc, Pid\u{201d}",
        },
        "Pid" => &Notes {
            summary: &[
                "Reference controller: a PX4-style cascade PID (position P, velocity PID, attitude P, rate PID) with \
                 the paper's gains.",
                CONTROLLER_WIRING,
                CONTROLLER_PLANT_MODEL,
                CONTROLLER_INITIALIZATION,
            ],
            equations: &[
                "Cascade: position P, velocity PID, attitude P, rate PID; a 20 ms low-pass on every D term \
                 (d_filter_tau); anti-windup clamps.",
                "Reference: built in (reference_mode = 0), a C3 take-off from the pose at the first sample to hover at \
                 z = -1 m over 5 s; or from the inputs *_ref_in.",
            ],
            step_size: &[CONTROLLER_STEP, STABILITY_LIMIT],
            topic: "docs/models.md, section \u{201c}The controllers: Foftsmc, Ftsmc, Pid\u{201d}",
        },
        "Sensors" => &Notes {
            summary: &[
                "Seeded measurement noise between plant and controller: motion capture (position, attitude, velocity) \
                 and IMU (body rates), white noise, bias, sample-and-hold. With default parameters (all 0) it is \
                 transparent: each output equals its input, bit for bit.",
                "Wiring (a naming scheme): the input NAME_true is fed by the plant output NAME; the output NAME feeds \
                 the controller input NAME in place of the plant's. The other controller inputs (F_cd_*, tau_cd_*) \
                 still come from the plant.",
            ],
            equations: &[
                "NAME = NAME_true(t_k) + bias + sigma n_k at the group's sample instants t_k = k sample_period, held \
                 in between; n_k standard normal (Marsaglia's polar method on Xoshiro256++, seeded by SplitMix64 from \
                 seed; group g draws from stream g).",
                "At a sample instant the output follows its input directly: a declared direct feedthrough \
                 (ModelStructure/Outputs lists NAME_true as the dependency of NAME).",
            ],
            step_size: &[
                "Any communication step works. Each group samples at k * sample_period_<group> and holds in between; \
                 sample_period_<group> = 0 samples at every communication point.",
                "Per step (Gauss-Seidel): plant outputs to Sensors inputs, Sensors outputs to controller inputs, \
                 controller doStep, plant doStep, Sensors doStep.",
            ],
            topic: "docs/models.md, section \u{201c}The sensors: Sensors\u{201d}",
        },
        "Oscillator" => &Notes {
            summary: &["A small example model of the FMI layer (not part of the paper): a driven, damped mass-spring \
                 oscillator with a force input and a Boolean brake input. Its fault-injection parameter lets tests \
                 check that a panic or a non-finite state inside model code is contained."],
            equations: &[
                "m x'' + c x' + k x = F(t), integrated with classic RK4 at a fixed internal step; brake = true \
                 doubles the damping.",
            ],
            step_size: &[
                "Any communication step h works: n = ceil(h / max_internal_step) equal RK4 sub-steps, with the \
                 inputs held over the step.",
            ],
            topic: "docs/fmi-layer.md",
        },
        _ => return None,
    })
}

/// The `documentation/` entries of the FMI `version` FMU described by `description`:
/// `index.html` and the license files.
pub fn entries(description: &ModelDescription, version: FmiVersion) -> Vec<Entry> {
    let mut entries =
        vec![Entry { name: INDEX.into(), contents: index_html(description, version).into_bytes(), mode: 0o644 }];
    entries.extend(LICENSES.iter().map(|(name, text)| Entry {
        name: (*name).into(),
        contents: text.as_bytes().to_vec(),
        mode: 0o644,
    }));
    entries
}

/// One row of the variable table: what modelDescription.xml says about a variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub name: String,
    pub value_reference: u32,
    pub causality: &'static str,
    pub variability: &'static str,
    pub initial: &'static str,
    pub type_name: &'static str,
    pub unit: &'static str,
    pub min: String,
    pub max: String,
    pub start: String,
    pub description: &'static str,
}

/// The variables as the FMI `version` modelDescription.xml lists them, in its order (FMI 3.0:
/// the independent variable `time` first).
pub fn rows(description: &ModelDescription, version: FmiVersion) -> Vec<Row> {
    let text = |value: Option<StartValue>| value.map(|v| v.xml()).unwrap_or_default();
    let mut rows = Vec::with_capacity(description.variables.len() + 1);
    if version == FmiVersion::Fmi3 {
        rows.push(Row {
            name: "time".into(),
            value_reference: fmi3::time_value_reference(description),
            causality: "independent",
            variability: "continuous",
            initial: "",
            type_name: "Float64",
            unit: "s",
            min: String::new(),
            max: String::new(),
            start: String::new(),
            description: "Simulation time",
        });
    }
    rows.extend(description.variables.iter().map(|v: &VariableDescription| Row {
        name: v.name.into(),
        value_reference: v.value_reference,
        causality: v.causality.xml(),
        variability: v.variability.xml(),
        initial: v.initial.map_or("", |i| i.xml()),
        type_name: type_name(v.base_type, version),
        unit: v.unit,
        min: text(v.min),
        max: text(v.max),
        start: text(v.start),
        description: v.description,
    }));
    rows
}

fn type_name(base_type: BaseType, version: FmiVersion) -> &'static str {
    match (version, base_type) {
        (FmiVersion::Fmi2, _) => base_type.xml(),
        (FmiVersion::Fmi3, BaseType::Float64) => "Float64",
        (FmiVersion::Fmi3, BaseType::Int32) => "Int32",
        (FmiVersion::Fmi3, BaseType::Boolean) => "Boolean",
    }
}

/// The HTML page of the FMU.
pub fn index_html(description: &ModelDescription, version: FmiVersion) -> String {
    let info = &description.info;
    let (standard, token) = match version {
        FmiVersion::Fmi2 => ("FMI 2.0 Co-Simulation", "guid"),
        FmiVersion::Fmi3 => ("FMI 3.0 Co-Simulation", "instantiationToken"),
    };
    let mut h = String::new();
    let title = escape(info.model_name);
    // `write!` into a String cannot fail.
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n<style>\n\
         body {{ font-family: sans-serif; max-width: 70em; margin: 1em auto; padding: 0 1em; line-height: 1.4; }}\n\
         table {{ border-collapse: collapse; font-size: 90%; }}\n\
         th, td {{ border: 1px solid #ccc; padding: 0.2em 0.4em; text-align: left; vertical-align: top; }}\n\
         code {{ font-size: 95%; }}\n</style>\n</head>\n<body>\n<h1>{title}</h1>\n<p>{}</p>\n",
        escape(info.description)
    );
    let _ = write!(
        h,
        "<table>\n<tr><th>standard</th><td>{standard}</td></tr>\n\
         <tr><th>modelIdentifier</th><td><code>{}</code></td></tr>\n\
         <tr><th>{token}</th><td><code>{}</code></td></tr>\n\
         <tr><th>version</th><td>{}</td></tr>\n<tr><th>author</th><td>{}</td></tr>\n\
         <tr><th>generated by</th><td>{}</td></tr>\n</table>\n",
        escape(info.model_identifier),
        escape(&description.guid),
        escape(info.version),
        escape(info.author),
        escape(GENERATION_TOOL),
    );

    let notes = notes(info.model_identifier);
    h.push_str("<h2 id=\"model\">The model</h2>\n");
    for paragraph in notes.map_or(&[][..], |n| n.summary) {
        let _ = writeln!(h, "<p>{}</p>", escape(paragraph));
    }
    let _ = writeln!(h, "<p>From the paper: {}.</p>", escape(PAPER));
    if let Some(notes) = notes {
        h.push_str("<h2 id=\"equations\">Equations</h2>\n");
        list(&mut h, notes.equations);
        let _ = writeln!(
            h,
            "<p>The derivations, checks and measured results: {} in the source repository.</p>",
            escape(notes.topic)
        );
    }

    let e = &info.default_experiment;
    h.push_str("<h2 id=\"step-size\">Step size</h2>\n");
    let _ = writeln!(
        h,
        "<p>DefaultExperiment: startTime {} s, stopTime {} s, stepSize {} s (the default communication step).</p>",
        StartValue::Float64(e.start_time).xml(),
        StartValue::Float64(e.stop_time).xml(),
        StartValue::Float64(e.step_size).xml()
    );
    list(&mut h, notes.map_or(&[][..], |n| n.step_size));

    let rows = rows(description, version);
    let _ = writeln!(
        h,
        "<h2 id=\"variables\">Variables</h2>\n<p>{} variables, as modelDescription.xml lists them.</p>",
        rows.len()
    );
    h.push_str(
        "<table id=\"variable-table\">\n<tr><th>name</th><th>valueReference</th><th>causality</th>\
         <th>variability</th><th>initial</th><th>type</th><th>unit</th><th>min</th><th>max</th><th>start</th>\
         <th>description</th></tr>\n",
    );
    for row in &rows {
        let _ = writeln!(
            h,
            "<tr class=\"variable\"><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
             <td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&row.name),
            row.value_reference,
            row.causality,
            row.variability,
            row.initial,
            row.type_name,
            escape(row.unit),
            escape(&row.min),
            escape(&row.max),
            escape(&row.start),
            escape(row.description),
        );
    }
    h.push_str("</table>\n");

    h.push_str("<h2 id=\"license\">License</h2>\n<p>MIT OR Apache-2.0, at your option: ");
    let links: Vec<String> = LICENSES
        .iter()
        .map(|(path, _)| {
            let relative = path.trim_start_matches("documentation/");
            let name = relative.trim_start_matches("licenses/");
            format!("<a href=\"{relative}\">{name}</a>")
        })
        .collect();
    h.push_str(&links.join(", "));
    h.push_str(".</p>\n</body>\n</html>\n");
    h
}

fn list(h: &mut String, items: &[&str]) {
    if items.is_empty() {
        return;
    }
    h.push_str("<ul>\n");
    for item in items {
        let _ = writeln!(h, "<li>{}</li>", escape(item));
    }
    h.push_str("</ul>\n");
}

/// Text as HTML character data or a quoted attribute value.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry;

    #[test]
    fn every_registered_fmu_has_notes() {
        for entry in registry::entries() {
            let notes = notes(entry.model_identifier())
                .unwrap_or_else(|| panic!("no documentation notes for '{}'", entry.model_identifier()));
            assert!(!notes.summary.is_empty() && !notes.equations.is_empty() && !notes.step_size.is_empty());
        }
    }

    #[test]
    fn the_page_lists_every_variable_of_the_description() {
        for entry in registry::entries() {
            let description = entry.describe().unwrap();
            for version in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
                let page = index_html(&description, version);
                let rows = rows(&description, version);
                let extra = usize::from(version == FmiVersion::Fmi3);
                assert_eq!(rows.len(), description.variables.len() + extra);
                assert_eq!(page.matches("<tr class=\"variable\">").count(), rows.len(), "{}", entry.model_identifier());
                for row in &rows {
                    assert!(page.contains(&format!(
                        "<td><code>{}</code></td><td>{}</td>",
                        escape(&row.name),
                        row.value_reference
                    )));
                }
            }
        }
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
        // Pid's description holds an apostrophe ("the paper's gains").
        let pid = registry::select(&["Pid".to_string()]).unwrap()[0].describe().unwrap();
        assert!(index_html(&pid, FmiVersion::Fmi2).contains("the paper&#39;s gains"));
    }

    #[test]
    fn entries_carry_the_page_and_both_licenses() {
        let description = fmi_core::describe::<oscillator::Oscillator>().unwrap();
        let entries = entries(&description, FmiVersion::Fmi3);
        let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(
            names,
            ["documentation/index.html", "documentation/licenses/LICENSE-MIT", "documentation/licenses/LICENSE-APACHE"]
        );
        assert!(String::from_utf8_lossy(&entries[1].contents).contains("Permission is hereby granted"));
        assert!(String::from_utf8_lossy(&entries[2].contents).contains("Apache License"));
        let page = String::from_utf8_lossy(&entries[0].contents).into_owned();
        assert!(page.contains("href=\"licenses/LICENSE-MIT\"") && page.contains("instantiationToken"));
        assert!(page.contains("<td><code>time</code></td><td>15</td><td>independent</td>"), "{page}");
    }
}
