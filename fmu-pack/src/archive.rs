//! The FMU archive: a reproducible zip with `modelDescription.xml`, one binary per platform,
//! `binaries/<platform>/<modelIdentifier>.<so|dll>` (the folders of [`crate::platforms`]), and
//! `documentation/` ([`crate::documentation`]).

use std::fs;
use std::io::{Cursor, Read, Write};
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipArchive, ZipWriter};

/// Platform folder of the binaries (FMI 2.0: `binaries/linux64`).
pub const PLATFORM: &str = "linux64";
/// FMI 3.0's platform tuple folder of the same binaries.
pub const PLATFORM_FMI3: &str = "x86_64-linux";

/// The FMI version of an archive: where its binary goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

impl FmiVersion {
    pub const fn platform(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => PLATFORM,
            FmiVersion::Fmi3 => PLATFORM_FMI3,
        }
    }
}

/// One file of an FMU archive.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// Path inside the archive: relative, forward slashes.
    pub name: String,
    pub contents: Vec<u8>,
    /// Unix permission bits.
    pub mode: u32,
}

/// The entries of the FMI 2.0 FMU `model_identifier`, in archive order.
pub fn entries(model_identifier: &str, model_description_xml: &str, library: Vec<u8>) -> Vec<Entry> {
    entries_for(FmiVersion::Fmi2, model_identifier, model_description_xml, library)
}

/// The entries of the FMU `model_identifier` of FMI version `version` with its x86-64 Linux
/// binary only, in archive order.
pub fn entries_for(
    version: FmiVersion,
    model_identifier: &str,
    model_description_xml: &str,
    library: Vec<u8>,
) -> Vec<Entry> {
    let binary = Binary { folder: version.platform(), file_name: format!("{model_identifier}.so"), contents: library };
    entries_with_binaries(model_description_xml, vec![binary])
}

/// One platform's binary of an FMU: `binaries/<folder>/<file_name>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Binary {
    /// The platform folder (`linux64`, `win64`, `x86_64-linux`, ...).
    pub folder: &'static str,
    /// `<modelIdentifier>.so` or `<modelIdentifier>.dll`.
    pub file_name: String,
    pub contents: Vec<u8>,
}

/// The entries of an FMU with `binaries`, in archive order: the description, then the
/// binaries in the order given.
pub fn entries_with_binaries(model_description_xml: &str, binaries: Vec<Binary>) -> Vec<Entry> {
    let description =
        Entry { name: "modelDescription.xml".into(), contents: model_description_xml.as_bytes().to_vec(), mode: 0o644 };
    let binaries = binaries.into_iter().map(|b| Entry {
        name: format!("binaries/{}/{}", b.folder, b.file_name),
        contents: b.contents,
        mode: 0o755,
    });
    std::iter::once(description).chain(binaries).collect()
}

/// The zip archive of `entries`, byte-for-byte reproducible: deflate, a fixed timestamp
/// (1980-01-01 00:00), Unix permissions, no extra fields.
pub fn archive(entries: &[Entry]) -> Result<Vec<u8>, String> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for entry in entries {
        check_name(&entry.name)?;
        let options = SimpleFileOptions::DEFAULT
            .compression_method(CompressionMethod::Deflated)
            .compression_level(Some(9))
            .last_modified_time(DateTime::DEFAULT)
            .system(zip::System::Unix)
            .unix_permissions(entry.mode);
        zip.start_file(entry.name.as_str(), options).map_err(|e| format!("zip entry {}: {e}", entry.name))?;
        zip.write_all(&entry.contents).map_err(|e| format!("zip entry {}: {e}", entry.name))?;
    }
    Ok(zip.finish().map_err(|e| format!("finishing zip: {e}"))?.into_inner())
}

fn check_name(name: &str) -> Result<(), String> {
    let bad = name.is_empty()
        || name.starts_with('/')
        || name.contains('\\')
        || name.split('/').any(|part| part.is_empty() || part == "." || part == "..");
    if bad {
        return Err(format!("invalid archive path '{name}': must be relative with forward slashes"));
    }
    Ok(())
}

/// Reads `bytes` back and checks that it holds exactly `expected` (names, order, contents,
/// permissions, compression).
pub fn verify(bytes: &[u8], expected: &[Entry]) -> Result<(), String> {
    let mut zip = ZipArchive::new(Cursor::new(bytes)).map_err(|e| format!("reopening the archive: {e}"))?;
    let names: Vec<String> = zip.file_names_raw().map(|n| String::from_utf8_lossy(n).into_owned()).collect();
    let expected_names: Vec<&str> = expected.iter().map(|e| e.name.as_str()).collect();
    if zip.len() != expected.len() {
        return Err(format!("archive holds {names:?}, expected {expected_names:?}"));
    }
    for (index, entry) in expected.iter().enumerate() {
        let mut file = zip.by_index(index).map_err(|e| format!("reading entry {index}: {e}"))?;
        if file.name_raw() != entry.name.as_bytes() {
            let name = String::from_utf8_lossy(file.name_raw()).into_owned();
            return Err(format!("entry {index} is '{name}', expected '{}'", entry.name));
        }
        if file.compression() != CompressionMethod::Deflated {
            return Err(format!("entry '{}' is not deflated", entry.name));
        }
        if file.unix_mode().map(|m| m & 0o777) != Some(entry.mode) {
            let mode = file.unix_mode().map_or("none".to_string(), |m| format!("{:o}", m & 0o777));
            return Err(format!("entry '{}' has mode {mode}, expected {:o}", entry.name, entry.mode));
        }
        let mut contents = Vec::with_capacity(entry.contents.len());
        // Reading to the end also checks the CRC-32.
        file.read_to_end(&mut contents).map_err(|e| format!("reading entry '{}': {e}", entry.name))?;
        if contents != entry.contents {
            return Err(format!("entry '{}' differs from what was written", entry.name));
        }
    }
    Ok(())
}

/// Writes the FMI 2.0 FMU `<out_dir>/<model_identifier>.fmu` (through a temporary file, so a
/// failed run never leaves a truncated FMU), verifies it and returns its path and size.
pub fn write_fmu(
    out_dir: &Path,
    model_identifier: &str,
    model_description_xml: &str,
    library: Vec<u8>,
) -> Result<(PathBuf, u64), String> {
    write_fmu_for(FmiVersion::Fmi2, out_dir, model_identifier, model_description_xml, library)
}

/// [`write_fmu`] for FMI version `version`.
pub fn write_fmu_for(
    version: FmiVersion,
    out_dir: &Path,
    model_identifier: &str,
    model_description_xml: &str,
    library: Vec<u8>,
) -> Result<(PathBuf, u64), String> {
    write_entries(out_dir, model_identifier, &entries_for(version, model_identifier, model_description_xml, library))
}

/// Writes `<out_dir>/<model_identifier>.fmu` holding `entries` (through a temporary file, so a
/// failed run never leaves a truncated FMU), verifies it and returns its path and size.
pub fn write_entries(out_dir: &Path, model_identifier: &str, entries: &[Entry]) -> Result<(PathBuf, u64), String> {
    let bytes = archive(entries)?;
    fs::create_dir_all(out_dir).map_err(|e| format!("creating {}: {e}", out_dir.display()))?;
    let path = out_dir.join(format!("{model_identifier}.fmu"));
    let partial = out_dir.join(format!(".{model_identifier}.fmu.partial"));
    fs::write(&partial, &bytes).map_err(|e| format!("writing {}: {e}", partial.display()))?;
    fs::rename(&partial, &path).map_err(|e| format!("renaming {} to {}: {e}", partial.display(), path.display()))?;
    let written = fs::read(&path).map_err(|e| format!("reading back {}: {e}", path.display()))?;
    verify(&written, entries).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((path, written.len() as u64))
}
