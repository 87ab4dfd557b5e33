//! The platforms the FMUs carry binaries for, and the toolchain that builds each.
//!
//! | platform        | Rust target                  | FMI 2.0 folder | FMI 3.0 folder   |
//! |-----------------|------------------------------|----------------|------------------|
//! | `linux64`       | `x86_64-unknown-linux-gnu`   | `linux64`      | `x86_64-linux`   |
//! | `win64`         | `x86_64-pc-windows-gnu`      | `win64`        | `x86_64-windows` |
//! | `aarch64-linux` | `aarch64-unknown-linux-gnu`  | none           | `aarch64-linux`  |
//!
//! FMI 2.0 has no standard folder for aarch64 Linux (FMPy maps it to `linux64`, which already
//! holds the x86-64 binary), so the FMI 2.0 FMUs carry x86-64 binaries only.
//!
//! The host (x86-64 Linux) binary is built by the `cargo` that runs the packager. A foreign
//! target is built by the first toolchain that has its standard library:
//! 1. the same toolchain, when it has the target installed (`rustup target add TARGET`);
//! 2. Debian's `rustc-web`/`cargo-web` (`/usr/bin/rustc`, `/usr/bin/cargo`) with its standard
//!    library built from the source in `rust-web-src` (`-Zbuild-std`), where rustup cannot
//!    download targets.
//!
//! The linker of each foreign target (a cross gcc) is named in `.cargo/config.toml`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// One platform the FMUs can carry a binary for.
#[derive(Debug, PartialEq, Eq)]
pub struct Platform {
    /// The name used on the command line (`--platforms`).
    pub name: &'static str,
    pub rust_target: &'static str,
    /// `binaries/<folder>` in FMI 2.0, if the standard names one.
    pub fmi2_folder: Option<&'static str>,
    /// `binaries/<folder>` in FMI 3.0.
    pub fmi3_folder: &'static str,
    /// Shared-library file name of crate `name`, without the extension (`lib` + name on Unix).
    pub library_prefix: &'static str,
    pub library_suffix: &'static str,
    /// The cross linker `.cargo/config.toml` names, checked before a build.
    pub linker: Option<&'static str>,
    /// The Debian package that provides [`Self::linker`].
    pub linker_package: Option<&'static str>,
}

pub const LINUX64: Platform = Platform {
    name: "linux64",
    rust_target: "x86_64-unknown-linux-gnu",
    fmi2_folder: Some("linux64"),
    fmi3_folder: "x86_64-linux",
    library_prefix: "lib",
    library_suffix: ".so",
    linker: None,
    linker_package: None,
};

pub const WIN64: Platform = Platform {
    name: "win64",
    rust_target: "x86_64-pc-windows-gnu",
    fmi2_folder: Some("win64"),
    fmi3_folder: "x86_64-windows",
    library_prefix: "",
    library_suffix: ".dll",
    linker: Some("x86_64-w64-mingw32-gcc"),
    linker_package: Some("gcc-mingw-w64-x86-64"),
};

pub const AARCH64_LINUX: Platform = Platform {
    name: "aarch64-linux",
    rust_target: "aarch64-unknown-linux-gnu",
    fmi2_folder: None,
    fmi3_folder: "aarch64-linux",
    library_prefix: "lib",
    library_suffix: ".so",
    linker: Some("aarch64-linux-gnu-gcc"),
    linker_package: Some("gcc-aarch64-linux-gnu"),
};

/// Every platform, the host first.
pub const ALL: [&Platform; 3] = [&LINUX64, &WIN64, &AARCH64_LINUX];

/// The environment variable that restricts a build, as `--platforms` does.
pub const PLATFORMS_VARIABLE: &str = "FMU_PACK_PLATFORMS";

/// The packager describes the FMUs and builds the linux64 binary on the machine it runs on,
/// so that machine must be x86-64 Linux; anywhere else its "host" binary would land in the
/// wrong folder.
pub fn check_host() -> Result<(), String> {
    if cfg!(all(target_arch = "x86_64", target_os = "linux")) {
        Ok(())
    } else {
        Err(format!(
            "fmu-pack build runs on x86-64 Linux (its own build is the linux64 binary); this is {}-{}",
            std::env::consts::ARCH,
            std::env::consts::OS
        ))
    }
}

impl Platform {
    /// The platform of the machine that runs the packager (checked by [`check_host`]).
    pub fn is_host(&self) -> bool {
        self == &LINUX64
    }

    /// File name of the shared library of the cdylib package `package`.
    pub fn library_file_name(&self, package: &str) -> String {
        format!("{}{}{}", self.library_prefix, package.replace('-', "_"), self.library_suffix)
    }

    /// Name of the binary inside an FMU: `<modelIdentifier>.so` or `.dll`.
    pub fn binary_name(&self, model_identifier: &str) -> String {
        format!("{model_identifier}{}", self.library_suffix)
    }
}

/// The platforms named by `selection`: `all`, `host`, or a comma-separated list of names.
pub fn parse(selection: &str) -> Result<Vec<&'static Platform>, String> {
    match selection.trim() {
        "all" => Ok(ALL.to_vec()),
        "host" => Ok(vec![&LINUX64]),
        list => {
            let mut chosen: Vec<&'static Platform> = Vec::new();
            for name in list.split(',').map(str::trim) {
                let platform = ALL.iter().find(|p| p.name == name).ok_or_else(|| {
                    let names: Vec<&str> = ALL.iter().map(|p| p.name).collect();
                    format!("unknown platform '{name}' (expected all, host or a list of {})", names.join(", "))
                })?;
                if !chosen.contains(platform) {
                    chosen.push(platform);
                }
            }
            if !chosen.contains(&&LINUX64) {
                return Err("the platforms must include linux64 (the packager describes the FMUs on the host)".into());
            }
            chosen.sort_by_key(|p| ALL.iter().position(|q| q == p));
            Ok(chosen)
        }
    }
}

/// How a foreign target's binaries are built.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Toolchain {
    /// The packager's own cargo, whose rustc has the target's standard library.
    Installed,
    /// Debian's rustc-web: `/usr/bin/cargo` with `RUSTC=/usr/bin/rustc`, building the standard
    /// library from source when its sysroot has none for the target.
    Debian { build_std: bool },
}

const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_CARGO: &str = "/usr/bin/cargo";
const DEBIAN_STD_SOURCE: &str = "/usr/lib/rustlib/src/rust/library/std/Cargo.toml";

/// Whether the sysroot of `rustc` holds a standard library for `target`.
fn has_std(rustc: &Path, target: &str) -> bool {
    let Ok(output) = Command::new(rustc).args(["--print", "target-libdir", "--target", target]).output() else {
        return false;
    };
    if !output.status.success() {
        return false;
    }
    let dir = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
    std::fs::read_dir(dir)
        .is_ok_and(|entries| entries.flatten().any(|e| e.file_name().to_string_lossy().starts_with("libstd-")))
}

/// Whether `program` is an executable on the PATH.
fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|path| std::env::split_paths(&path).any(|dir| dir.join(program).is_file()))
}

/// The toolchain that builds `platform`'s binaries here, or what to install.
pub fn toolchain(platform: &Platform) -> Result<Toolchain, String> {
    if let (Some(linker), Some(package)) = (platform.linker, platform.linker_package)
        && !on_path(linker)
    {
        return Err(format!(
            "building {} needs the linker {linker} (Debian package {package}; scripts/setup installs it), \
             or restrict the build: --platforms host or {PLATFORMS_VARIABLE}=host",
            platform.name
        ));
    }
    let rustc = std::env::var_os("RUSTC").map(PathBuf::from).unwrap_or_else(|| PathBuf::from("rustc"));
    if has_std(&rustc, platform.rust_target) {
        return Ok(Toolchain::Installed);
    }
    if Path::new(DEBIAN_RUSTC).is_file() && Path::new(DEBIAN_CARGO).is_file() {
        if has_std(Path::new(DEBIAN_RUSTC), platform.rust_target) {
            return Ok(Toolchain::Debian { build_std: false });
        }
        if Path::new(DEBIAN_STD_SOURCE).is_file() {
            return Ok(Toolchain::Debian { build_std: true });
        }
    }
    Err(format!(
        "no Rust standard library for {target} ({name}): run `rustup target add {target}`, or install Debian's \
         rustc-web, cargo-web and rust-web-src (scripts/setup does), or restrict the build: --platforms host \
         or {PLATFORMS_VARIABLE}=host",
        target = platform.rust_target,
        name = platform.name
    ))
}

/// `cargo <subcommand> --target <platform> --target-dir <target_dir>` with `toolchain` (and
/// `-Zbuild-std` where it needs one); the caller adds the rest of the arguments.
pub fn cargo_command(toolchain: &Toolchain, platform: &Platform, target_dir: &Path, subcommand: &str) -> Command {
    let mut command = match toolchain {
        Toolchain::Installed => {
            Command::new(std::env::var_os("CARGO").map(PathBuf::from).unwrap_or_else(|| PathBuf::from("cargo")))
        }
        Toolchain::Debian { .. } => {
            let mut command = Command::new(DEBIAN_CARGO);
            // Debian's cargo with Debian's rustc, not the rustup proxy first on the PATH.
            command.env("RUSTC", DEBIAN_RUSTC).env("RUSTDOC", "/usr/bin/rustdoc").env_remove("RUSTUP_TOOLCHAIN");
            command
        }
    };
    command.arg(subcommand).args(["--target", platform.rust_target]).arg("--target-dir").arg(target_dir);
    if let Toolchain::Debian { build_std: true } = toolchain {
        // -Z flags on a stable toolchain: the documented RUSTC_BOOTSTRAP opt-in.
        command.env("RUSTC_BOOTSTRAP", "1").arg("-Zbuild-std=std,panic_unwind");
    }
    command
}

/// The environment a foreign platform's test binaries need: cargo's runner (Wine, qemu) when
/// none is set, and the include folder of clang's own headers for bindgen (the official FMI
/// headers are parsed for the mingw target too, and libclang finds `mm_malloc.h` only there).
pub fn test_environment(platform: &Platform, root: &Path) -> Vec<(String, String)> {
    let key = platform.rust_target.to_uppercase().replace('-', "_");
    let mut env = Vec::new();
    let runner_variable = format!("CARGO_TARGET_{key}_RUNNER");
    if std::env::var_os(&runner_variable).is_none() {
        let runner = match platform.name {
            "win64" => Some(root.join("scripts/wine-run").display().to_string()),
            "aarch64-linux" => Some("qemu-aarch64 -L /usr/aarch64-linux-gnu".to_string()),
            _ => None,
        };
        if let Some(runner) = runner {
            env.push((runner_variable, runner));
        }
    }
    let bindgen_variable = format!("BINDGEN_EXTRA_CLANG_ARGS_{}", platform.rust_target.replace('-', "_"));
    if std::env::var_os(&bindgen_variable).is_none()
        && let Some(include) = clang_include_dir()
    {
        env.push((bindgen_variable, format!("-I{}", include.display())));
    }
    env
}

/// `<llvm>/lib/clang/<version>/include` beside the newest libclang of `/usr/lib/llvm-*`, the
/// folder that holds clang's own headers (`mm_malloc.h`, `stddef.h`).
fn clang_include_dir() -> Option<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir("/usr/lib")
        .ok()?
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("llvm-"))
        .flat_map(|llvm| std::fs::read_dir(llvm.path().join("lib/clang")).into_iter().flatten().flatten())
        .map(|version| version.path().join("include"))
        .filter(|include| include.join("mm_malloc.h").is_file())
        .collect();
    found.sort();
    found.pop()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selections() {
        assert_eq!(parse("all").unwrap(), ALL.to_vec());
        assert_eq!(parse("host").unwrap(), vec![&LINUX64]);
        assert_eq!(parse("win64, linux64,win64").unwrap(), vec![&LINUX64, &WIN64]);
        assert!(parse("linux64,darwin64").unwrap_err().contains("unknown platform 'darwin64'"));
        assert!(parse("win64").unwrap_err().contains("must include linux64"));
    }

    #[test]
    fn library_names_follow_each_platform() {
        assert_eq!(LINUX64.library_file_name("fmu-plant"), "libfmu_plant.so");
        assert_eq!(WIN64.library_file_name("fmu-plant"), "fmu_plant.dll");
        assert_eq!(AARCH64_LINUX.library_file_name("fmu-plant"), "libfmu_plant.so");
        assert_eq!(WIN64.binary_name("Pid"), "Pid.dll");
    }

    #[test]
    fn fmi2_has_no_aarch64_folder() {
        assert_eq!(AARCH64_LINUX.fmi2_folder, None);
        let folders: Vec<_> = ALL.iter().filter_map(|p| p.fmi2_folder).collect();
        assert_eq!(folders, ["linux64", "win64"]);
        let folders: Vec<_> = ALL.iter().map(|p| p.fmi3_folder).collect();
        assert_eq!(folders, ["x86_64-linux", "x86_64-windows", "aarch64-linux"]);
    }
}
