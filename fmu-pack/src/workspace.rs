//! The workspace around the packager: its root, its target directory, `cargo build`.

use std::env;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::platforms::{self, Platform, Toolchain};

/// The workspace root: the nearest directory above the current one whose Cargo.toml has a
/// `[workspace]` table and which holds `fmu-pack/`; otherwise the workspace this binary was
/// built from.
pub fn root() -> Result<PathBuf, String> {
    if let Ok(cwd) = env::current_dir() {
        for dir in cwd.ancestors() {
            if is_our_workspace(dir) {
                return Ok(dir.to_path_buf());
            }
        }
    }
    let built_from = Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf);
    match built_from {
        Some(dir) if is_our_workspace(&dir) => Ok(dir),
        _ => Err(format!(
            "cannot find the workspace root: no Cargo.toml with [workspace] and fmu-pack/ above {} or at {}",
            env::current_dir().map(|d| d.display().to_string()).unwrap_or_else(|_| "the current directory".into()),
            Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap_or(Path::new("/")).display()
        )),
    }
}

fn is_our_workspace(dir: &Path) -> bool {
    dir.join("fmu-pack").join("Cargo.toml").is_file()
        && fs::read_to_string(dir.join("Cargo.toml"))
            .is_ok_and(|text| text.lines().any(|line| line.trim() == "[workspace]"))
}

/// The cargo executable: `$CARGO` (set when run through cargo), else `cargo` on the PATH.
fn cargo() -> PathBuf {
    env::var_os("CARGO").map(PathBuf::from).unwrap_or_else(|| PathBuf::from("cargo"))
}

/// The target directory cargo uses for the workspace at `root` (it honours
/// `CARGO_TARGET_DIR` and `build.target-dir`): `target_directory` of `cargo metadata`.
pub fn target_dir(root: &Path) -> Result<PathBuf, String> {
    let output = Command::new(cargo())
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(root)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("running cargo metadata: {e}"))?;
    if !output.status.success() {
        return Err(format!("cargo metadata failed ({})", output.status));
    }
    let json = String::from_utf8(output.stdout).map_err(|_| "cargo metadata printed non-UTF-8 output".to_string())?;
    json_string_field(&json, "target_directory")
        .map(PathBuf::from)
        .ok_or_else(|| "cargo metadata output has no target_directory".to_string())
}

/// The value of the first string field `"key":"..."` of a JSON text (cargo metadata prints
/// compact JSON), unescaped. Enough for a path; not a JSON parser.
fn json_string_field(json: &str, key: &str) -> Option<String> {
    let pattern = format!("\"{key}\":\"");
    let start = json.find(&pattern)? + pattern.len();
    let mut value = String::new();
    let mut chars = json[start..].chars();
    loop {
        match chars.next()? {
            '"' => return Some(value),
            '\\' => match chars.next()? {
                'n' => value.push('\n'),
                't' => value.push('\t'),
                'r' => value.push('\r'),
                'b' => value.push('\u{8}'),
                'f' => value.push('\u{c}'),
                'u' => {
                    let hex: String = chars.by_ref().take(4).collect();
                    value.push(char::from_u32(u32::from_str_radix(&hex, 16).ok()?)?);
                }
                c => value.push(c),
            },
            c => value.push(c),
        }
    }
}

/// `cargo build [--release] -p <package>... --lib [--target-dir DIR]` in `root`.
pub fn cargo_build(root: &Path, packages: &[&str], release: bool, target_dir: Option<&Path>) -> Result<(), String> {
    let mut command = Command::new(cargo());
    command.arg("build").current_dir(root);
    if release {
        command.arg("--release");
    }
    for package in packages {
        command.args(["-p", package]);
    }
    command.arg("--lib");
    if let Some(dir) = target_dir {
        command.arg("--target-dir").arg(dir);
    }
    eprintln!("running {command:?}");
    let status = command.status().map_err(|e| format!("running cargo build: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build failed ({status})"));
    }
    Ok(())
}

/// Builds the libraries of `packages` for the foreign `platform` with `toolchain`, into
/// `<target_dir>/cross/<rust target>/<profile>/`.
pub fn cross_build(
    root: &Path,
    packages: &[&str],
    platform: &Platform,
    toolchain: &Toolchain,
    release: bool,
    target_dir: &Path,
) -> Result<(), String> {
    let cross = target_dir.join("cross");
    if platform.is_darwin() {
        let environment = platforms::darwin_cross_environment(platform, &macos_sdk(root, &cross)?);
        return darwin_build(packages, platform, release, || {
            let mut command = platforms::cargo_command(toolchain, platform, &cross, "rustc");
            command.current_dir(root).envs(environment.iter().cloned());
            command
        });
    }
    let mut command = platforms::cargo_command(toolchain, platform, &cross, "build");
    command.current_dir(root);
    if release {
        command.arg("--release");
    }
    for package in packages {
        command.args(["-p", package]);
    }
    command.arg("--lib");
    eprintln!("running {command:?} ({} binaries, toolchain: {toolchain:?})", platform.name);
    let status = command.status().map_err(|e| format!("running cargo build for {}: {e}", platform.name))?;
    if !status.success() {
        return Err(format!("cargo build for {} ({}) failed ({status})", platform.name, platform.rust_target));
    }
    Ok(())
}

/// Builds the libraries of `packages` on a Mac for that Mac (the host), with its own toolchain,
/// into `<target_dir>/<profile>/`.
pub fn darwin_host_build(
    root: &Path,
    packages: &[&str],
    platform: &Platform,
    release: bool,
    target_dir: &Path,
) -> Result<(), String> {
    darwin_build(packages, platform, release, || {
        let mut command = Command::new(cargo());
        command.arg("rustc").arg("--target-dir").arg(target_dir).current_dir(root);
        if env::var_os("MACOSX_DEPLOYMENT_TARGET").is_none() {
            command.env("MACOSX_DEPLOYMENT_TARGET", platforms::MACOS_DEPLOYMENT_TARGET);
        }
        command
    })
}

/// `<cargo rustc> -p <package> --lib [--release] -- <link arguments>` for each package: one
/// cargo call per library, for each its own install name (the dependencies, the standard
/// library included, are built once).
fn darwin_build(
    packages: &[&str],
    platform: &Platform,
    release: bool,
    cargo_rustc: impl Fn() -> Command,
) -> Result<(), String> {
    for package in packages {
        let mut command = cargo_rustc();
        command.args(["-p", package, "--lib"]);
        if release {
            command.arg("--release");
        }
        command.arg("--").args(platforms::darwin_link_args(platform, package));
        eprintln!("running {command:?} ({} binaries)", platform.name);
        let status = command.status().map_err(|e| format!("running cargo rustc for {}: {e}", platform.name))?;
        if !status.success() {
            return Err(format!(
                "cargo rustc -p {package} for {} ({}) failed ({status})",
                platform.name, platform.rust_target
            ));
        }
    }
    Ok(())
}

/// The stub SDK that links macOS libraries on Linux: `SDKROOT` when set, else
/// `<cross_dir>/macos-sdk`, made (once) by `scripts/macos_sdk.py` from its pinned package.
pub fn macos_sdk(root: &Path, cross_dir: &Path) -> Result<PathBuf, String> {
    if let Some(sdk) = env::var_os("SDKROOT").filter(|s| !s.is_empty()) {
        return Ok(PathBuf::from(sdk));
    }
    let out = cross_dir.join("macos-sdk");
    let venv = root.join(".venv/bin/python");
    let python = if venv.is_file() { venv } else { PathBuf::from("python3") };
    let mut command = Command::new(&python);
    command.arg(root.join("scripts/macos_sdk.py")).arg("--out").arg(&out).stdout(Stdio::null());
    let status = command.status().map_err(|e| format!("running {command:?}: {e}"))?;
    if !status.success() {
        return Err(format!("making the macOS stub SDK failed ({status}): {command:?}"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_this_workspace() {
        let root = root().unwrap();
        assert!(root.join("fmu-pack/Cargo.toml").is_file());
        assert!(root.join("fmi2").is_dir());
    }

    #[test]
    fn json_field() {
        let json = r#"{"packages":[],"target_directory":"/a b/t\"x\\y\u00e9","version":1}"#;
        assert_eq!(json_string_field(json, "target_directory").unwrap(), "/a b/t\"x\\y\u{e9}");
        assert_eq!(json_string_field(json, "missing"), None);
    }
}
