//! The folder of committed modelDescription.xml files (`modelDescription/<modelIdentifier>.xml`,
//! FMI 3.0 in `modelDescription/fmi3/`): writing it, and checking it for drift.

use std::fmt;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::fmi2_xml::model_description_xml;
use crate::registry::Entry;

/// The expected FMI 2.0 files: `(file name, XML)` of every entry.
pub fn expected(entries: &[Entry]) -> Result<Vec<(String, String)>, String> {
    expected_with(entries, model_description_xml)
}

/// The expected FMI 3.0 files (committed in `modelDescription/fmi3/`).
pub fn expected_fmi3(entries: &[Entry]) -> Result<Vec<(String, String)>, String> {
    expected_with(entries, crate::fmi3_xml::model_description_xml)
}

fn expected_with(
    entries: &[Entry],
    writer: fn(&fmi_core::ModelDescription) -> Result<String, String>,
) -> Result<Vec<(String, String)>, String> {
    entries
        .iter()
        .map(|entry| {
            let description = entry.describe()?;
            let xml = writer(&description)
                .map_err(|e| format!("writing modelDescription.xml of FMU '{}': {e}", entry.model_identifier()))?;
            Ok((format!("{}.xml", entry.model_identifier()), xml))
        })
        .collect()
}

/// What `write` did to one file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Written {
    Created,
    Updated,
    Unchanged,
}

/// Writes the expected files into `dir` (creating it); files whose contents are already right
/// are left untouched. Returns each path with what happened to it.
pub fn write(dir: &Path, expected: &[(String, String)]) -> Result<Vec<(PathBuf, Written)>, String> {
    fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let mut written = Vec::new();
    for (name, xml) in expected {
        let path = dir.join(name);
        let what = match fs::read(&path) {
            Ok(old) if old == xml.as_bytes() => Written::Unchanged,
            Ok(_) => Written::Updated,
            Err(e) if e.kind() == io::ErrorKind::NotFound => Written::Created,
            Err(e) => return Err(format!("reading {}: {e}", path.display())),
        };
        if what != Written::Unchanged {
            fs::write(&path, xml).map_err(|e| format!("writing {}: {e}", path.display()))?;
        }
        written.push((path, what));
    }
    Ok(written)
}

/// A difference between the folder and what the packager would write.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Problem {
    Missing(PathBuf),
    /// `line` is 1-based; a side is `None` when that file ends before the line.
    Differs {
        path: PathBuf,
        line: usize,
        expected: Option<String>,
        found: Option<String>,
    },
    /// An `.xml` file that belongs to no registered FMU.
    Extra(PathBuf),
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let side = |s: &Option<String>| {
            s.as_ref().map_or("<end of file>".to_string(), |s| {
                format!("`{}`", s.strip_suffix('\n').unwrap_or(s).trim_start().replace('\r', "\\r"))
            })
        };
        match self {
            Problem::Missing(path) => write!(f, "missing: {}", path.display()),
            Problem::Differs { path, line, expected, found } => {
                write!(f, "differs: {}:{line}: expected {} but found {}", path.display(), side(expected), side(found))
            }
            Problem::Extra(path) => write!(f, "extra: {} (no registered FMU has this modelIdentifier)", path.display()),
        }
    }
}

/// Compares `dir` with the expected files (nothing is written). Empty when up to date.
pub fn check(dir: &Path, expected: &[(String, String)]) -> Result<Vec<Problem>, String> {
    let mut problems = Vec::new();
    for (name, xml) in expected {
        let path = dir.join(name);
        match fs::read(&path) {
            Ok(bytes) => {
                let found = String::from_utf8_lossy(&bytes);
                if found != *xml {
                    let (line, expected, found) = first_difference(xml, &found);
                    problems.push(Problem::Differs { path, line, expected, found });
                }
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => problems.push(Problem::Missing(path)),
            Err(e) => return Err(format!("reading {}: {e}", path.display())),
        }
    }
    problems.extend(extra_files(dir, expected)?.into_iter().map(Problem::Extra));
    Ok(problems)
}

/// `.xml` files in `dir` that are not expected, sorted.
pub fn extra_files(dir: &Path, expected: &[(String, String)]) -> Result<Vec<PathBuf>, String> {
    let listing = match fs::read_dir(dir) {
        Ok(listing) => listing,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(format!("listing {}: {e}", dir.display())),
    };
    let mut extra = Vec::new();
    for item in listing {
        let item = item.map_err(|e| format!("listing {}: {e}", dir.display()))?;
        let name = item.file_name().to_string_lossy().into_owned();
        if name.ends_with(".xml") && !expected.iter().any(|(n, _)| *n == name) {
            extra.push(item.path());
        }
    }
    extra.sort();
    Ok(extra)
}

/// The first line (1-based) where `expected` and `found` differ, with both lines (line
/// endings included in the comparison, so a CRLF file is reported too).
fn first_difference(expected: &str, found: &str) -> (usize, Option<String>, Option<String>) {
    let mut e = expected.split_inclusive('\n');
    let mut f = found.split_inclusive('\n');
    let mut line = 1;
    loop {
        match (e.next(), f.next()) {
            (Some(a), Some(b)) if a == b => line += 1,
            (None, None) => return (line, None, None),
            (a, b) => return (line, a.map(str::to_owned), b.map(str::to_owned)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_difference_reports_line_and_sides() {
        assert_eq!(first_difference("a\nb\nc\n", "a\nx\nc\n"), (2, Some("b\n".into()), Some("x\n".into())));
        assert_eq!(first_difference("a\nb\n", "a\n"), (2, Some("b\n".into()), None));
        assert_eq!(first_difference("a\n", "a\nz\n"), (2, None, Some("z\n".into())));
        assert_eq!(first_difference("a\n", "a\r\n"), (1, Some("a\n".into()), Some("a\r\n".into())));
    }
}
