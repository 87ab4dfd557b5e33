//! The platforms the FMUs carry binaries for, and the toolchain that builds each.
//!
//! | platform        | Rust target                  | FMI 2.0 folder | FMI 3.0 folder   |
//! |-----------------|------------------------------|----------------|------------------|
//! | `linux64`       | `x86_64-unknown-linux-gnu`   | `linux64`      | `x86_64-linux`   |
//! | `win64`         | `x86_64-pc-windows-gnu`      | `win64`        | `x86_64-windows` |
//! | `aarch64-linux` | `aarch64-unknown-linux-gnu`  | none           | `aarch64-linux`  |
//! | `x86_64-darwin` | `x86_64-apple-darwin`        | `darwin64` (1) | `x86_64-darwin`  |
//! | `aarch64-darwin`| `aarch64-apple-darwin`       | `darwin64` (1) | `aarch64-darwin` |
//!
//! FMI 2.0 has no standard folder for aarch64 Linux (FMPy maps it to `linux64`, which already
//! holds the x86-64 binary), so the FMI 2.0 FMUs carry x86-64 Linux binaries only.
//! (1) FMI 2.0's one macOS folder, `darwin64`, is what FMPy loads on both kinds of Mac, so it
//! holds one universal file of both architectures ([`universal`]).
//!
//! The host binary (x86-64 Linux; on a Mac, that Mac's) is built by the `cargo` that runs the
//! packager. A foreign target is built by the first toolchain that has its standard library:
//! 1. the same toolchain, when it has the target installed (`rustup target add TARGET`);
//! 2. Debian's `rustc-web`/`cargo-web` (`/usr/bin/rustc`, `/usr/bin/cargo`) with its standard
//!    library built from the source in `rust-web-src` (`-Zbuild-std`), where rustup cannot
//!    download targets.
//!
//! The linker of the Linux and Windows targets (a cross gcc) is named in `.cargo/config.toml`.
//! The macOS targets are linked on Linux by LLVM's Mach-O linker (`ld64.lld-22`, Debian's
//! `lld-22`) against a stub of libSystem (`scripts/macos_sdk.py`); those settings are passed
//! as environment variables ([`cargo_command`]), so that a Mac builds natively with its own.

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

pub const X86_64_DARWIN: Platform = Platform {
    name: "x86_64-darwin",
    rust_target: "x86_64-apple-darwin",
    fmi2_folder: Some(DARWIN64),
    fmi3_folder: "x86_64-darwin",
    library_prefix: "lib",
    library_suffix: ".dylib",
    linker: Some(MACHO_LINKER),
    linker_package: Some("lld-22"),
};

pub const AARCH64_DARWIN: Platform = Platform {
    name: "aarch64-darwin",
    rust_target: "aarch64-apple-darwin",
    fmi2_folder: Some(DARWIN64),
    fmi3_folder: "aarch64-darwin",
    library_prefix: "lib",
    library_suffix: ".dylib",
    linker: Some(MACHO_LINKER),
    linker_package: Some("lld-22"),
};

/// FMI 2.0's macOS folder: one universal file for both architectures.
pub const DARWIN64: &str = "darwin64";
/// LLVM's Mach-O linker, for the macOS targets built on Linux.
const MACHO_LINKER: &str = "ld64.lld-22";
/// The oldest macOS the binaries run on (`minos`; arm64 Macs start at 11.0).
pub const MACOS_DEPLOYMENT_TARGET: &str = "11.0";

/// Every platform, the Linux host first.
pub const ALL: [&Platform; 5] = [&LINUX64, &WIN64, &AARCH64_LINUX, &X86_64_DARWIN, &AARCH64_DARWIN];

/// The environment variable that restricts a build, as `--platforms` does.
pub const PLATFORMS_VARIABLE: &str = "FMU_PACK_PLATFORMS";

/// The platform of the machine that runs the packager, whose binary its own `cargo` builds:
/// x86-64 Linux (every platform), or a Mac (its own platform only, `--platforms host`).
pub fn host() -> Option<&'static Platform> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Some(&LINUX64),
        ("macos", "x86_64") => Some(&X86_64_DARWIN),
        ("macos", "aarch64") => Some(&AARCH64_DARWIN),
        _ => None,
    }
}

/// The packager describes the FMUs and builds the host binary on the machine it runs on, so
/// that machine must be one of [`host`]'s; anywhere else its binary would land in the wrong
/// folder.
pub fn check_host() -> Result<&'static Platform, String> {
    host().ok_or_else(|| {
        format!(
            "fmu-pack build runs on x86-64 Linux, or on a Mac with --platforms host; this is {}-{}",
            std::env::consts::ARCH,
            std::env::consts::OS
        )
    })
}

impl Platform {
    /// The platform of the machine that runs the packager.
    pub fn is_host(&self) -> bool {
        host() == Some(self)
    }

    /// A macOS platform (a Mach-O library).
    pub fn is_darwin(&self) -> bool {
        self.rust_target.ends_with("-apple-darwin")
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

/// The platforms named by `selection` on the machine `host`: `all`, `host`, or a
/// comma-separated list of names. Only x86-64 Linux cross-builds; a Mac builds its own.
pub fn parse(selection: &str, host: &'static Platform) -> Result<Vec<&'static Platform>, String> {
    match selection.trim() {
        "host" => Ok(vec![host]),
        _ if host != &LINUX64 => Err(format!(
            "on {} fmu-pack builds the host platform only: --platforms host or {PLATFORMS_VARIABLE}=host",
            host.name
        )),
        "all" => Ok(ALL.to_vec()),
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

/// A universal ("fat") Mach-O file of the thin `libraries` (x86-64 and arm64, as `lipo -create`
/// writes it): a big-endian header, one entry per architecture, each file aligned as its
/// segments are (4 KiB pages on x86-64, 16 KiB on arm64).
pub fn universal(libraries: &[&[u8]]) -> Result<Vec<u8>, String> {
    const FAT_MAGIC: u32 = 0xcafe_babe;
    const MH_MAGIC_64: u32 = 0xfeed_facf;
    let mut thin = Vec::new();
    for library in libraries {
        let word = |at: usize| library.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        let (Some(MH_MAGIC_64), Some(cputype), Some(cpusubtype)) = (word(0), word(4), word(8)) else {
            return Err("not a thin 64-bit Mach-O file".into());
        };
        let align = match cputype {
            0x0100_0007 => 12, // CPU_TYPE_X86_64
            0x0100_000c => 14, // CPU_TYPE_ARM64
            other => return Err(format!("unexpected Mach-O CPU type {other:#x}")),
        };
        thin.push((cputype, cpusubtype, align, *library));
    }
    // lipo's order: by alignment, then CPU type (x86-64 first).
    thin.sort_by_key(|&(cputype, _, align, _)| (align, cputype));
    let header_size = 8 + 20 * thin.len();
    let mut out = Vec::new();
    out.extend(FAT_MAGIC.to_be_bytes());
    out.extend(u32::try_from(thin.len()).map_err(|e| e.to_string())?.to_be_bytes());
    let mut offset = header_size;
    let mut placed = Vec::new();
    for &(cputype, cpusubtype, align, library) in &thin {
        offset = offset.next_multiple_of(1 << align);
        for value in [cputype, cpusubtype, to_u32(offset)?, to_u32(library.len())?, align] {
            out.extend(value.to_be_bytes());
        }
        placed.push((offset, library));
        offset += library.len();
    }
    for (offset, library) in placed {
        out.resize(offset, 0);
        out.extend_from_slice(library);
    }
    Ok(out)
}

fn to_u32(value: usize) -> Result<u32, String> {
    u32::try_from(value).map_err(|_| "a universal Mach-O file holds at most 4 GiB".to_string())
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

/// What links a macOS library built on Linux: LLVM's Mach-O linker, the stub SDK at `sdk`
/// (`scripts/macos_sdk.py`), macOS 11.0 as the oldest. As environment variables, not in
/// `.cargo/config.toml`, so that a Mac's own builds keep Apple's linker. Changing them
/// rebuilds the standard library (about 2 minutes).
pub fn darwin_cross_environment(platform: &Platform, sdk: &Path) -> Vec<(String, String)> {
    let key = platform.rust_target.to_uppercase().replace('-', "_");
    vec![
        (format!("CARGO_TARGET_{key}_LINKER"), MACHO_LINKER.to_string()),
        (format!("CARGO_TARGET_{key}_RUSTFLAGS"), "-C linker-flavor=ld64.lld".to_string()),
        ("SDKROOT".to_string(), sdk.display().to_string()),
        ("MACOSX_DEPLOYMENT_TARGET".to_string(), MACOS_DEPLOYMENT_TARGET.to_string()),
    ]
}

/// The rustc arguments that link the macOS library of `package`: its install name under
/// `@rpath` (the linker's default is the absolute path of the build), and no debug map or
/// local symbols (`-S -x`; the exported functions stay). On Linux they go to `ld64.lld`
/// directly; on a Mac, through the C compiler (`-Wl,`).
pub fn darwin_link_args(platform: &Platform, package: &str) -> Vec<String> {
    let name = format!("@rpath/{}", platform.library_file_name(package));
    let args = ["-install_name", name.as_str(), "-S", "-x"];
    if platform.is_host() {
        vec!["-C".into(), format!("link-arg=-Wl,{}", args.join(","))]
    } else {
        args.iter().flat_map(|arg| ["-C".to_string(), format!("link-arg={arg}")]).collect()
    }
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
        assert_eq!(parse("all", &LINUX64).unwrap(), ALL.to_vec());
        assert_eq!(parse("host", &LINUX64).unwrap(), vec![&LINUX64]);
        assert_eq!(parse("win64, linux64,win64", &LINUX64).unwrap(), vec![&LINUX64, &WIN64]);
        assert_eq!(
            parse("aarch64-darwin,linux64,x86_64-darwin", &LINUX64).unwrap(),
            vec![&LINUX64, &X86_64_DARWIN, &AARCH64_DARWIN]
        );
        assert!(parse("linux64,darwin64", &LINUX64).unwrap_err().contains("unknown platform 'darwin64'"));
        assert!(parse("win64", &LINUX64).unwrap_err().contains("must include linux64"));
        // A Mac builds its own platform only, natively.
        assert_eq!(parse("host", &AARCH64_DARWIN).unwrap(), vec![&AARCH64_DARWIN]);
        assert!(parse("all", &AARCH64_DARWIN).unwrap_err().contains("host platform only"));
    }

    #[test]
    fn library_names_follow_each_platform() {
        assert_eq!(LINUX64.library_file_name("fmu-plant"), "libfmu_plant.so");
        assert_eq!(WIN64.library_file_name("fmu-plant"), "fmu_plant.dll");
        assert_eq!(AARCH64_LINUX.library_file_name("fmu-plant"), "libfmu_plant.so");
        assert_eq!(AARCH64_DARWIN.library_file_name("fmu-plant"), "libfmu_plant.dylib");
        assert_eq!(WIN64.binary_name("Pid"), "Pid.dll");
        assert_eq!(X86_64_DARWIN.binary_name("Pid"), "Pid.dylib");
    }

    #[test]
    fn platform_folders() {
        assert_eq!(AARCH64_LINUX.fmi2_folder, None);
        let folders: Vec<_> = ALL.iter().filter_map(|p| p.fmi2_folder).collect();
        assert_eq!(folders, ["linux64", "win64", "darwin64", "darwin64"]);
        let folders: Vec<_> = ALL.iter().map(|p| p.fmi3_folder).collect();
        assert_eq!(folders, ["x86_64-linux", "x86_64-windows", "aarch64-linux", "x86_64-darwin", "aarch64-darwin"]);
        let darwin: Vec<_> = ALL.iter().filter(|p| p.is_darwin()).map(|p| p.name).collect();
        assert_eq!(darwin, ["x86_64-darwin", "aarch64-darwin"]);
    }

    #[test]
    fn darwin_link_arguments_name_the_library_under_rpath() {
        let args = darwin_link_args(&AARCH64_DARWIN, "fmu-plant");
        assert_eq!(
            args,
            [
                "-C",
                "link-arg=-install_name",
                "-C",
                "link-arg=@rpath/libfmu_plant.dylib",
                "-C",
                "link-arg=-S",
                "-C",
                "link-arg=-x"
            ]
        );
        let env = darwin_cross_environment(&X86_64_DARWIN, Path::new("/sdk"));
        assert!(env.contains(&("CARGO_TARGET_X86_64_APPLE_DARWIN_LINKER".into(), "ld64.lld-22".into())));
        assert!(env.contains(&("SDKROOT".into(), "/sdk".into())));
        assert!(env.contains(&("MACOSX_DEPLOYMENT_TARGET".into(), "11.0".into())));
    }

    /// A thin 64-bit Mach-O header of `cputype` padded to `len` bytes.
    fn thin(cputype: u32, len: usize) -> Vec<u8> {
        let mut file = Vec::new();
        for word in [0xfeed_facf_u32, cputype, 3] {
            file.extend(word.to_le_bytes());
        }
        file.resize(len, 0xab);
        file
    }

    #[test]
    fn universal_file_layout() {
        let (x86, arm) = (thin(0x0100_0007, 5000), thin(0x0100_000c, 300));
        // Given arm64 first, x86-64 still comes first (lipo's order by alignment).
        let fat = universal(&[&arm, &x86]).unwrap();
        let be = |at: usize| u32::from_be_bytes(fat[at..at + 4].try_into().unwrap());
        assert_eq!((be(0), be(4)), (0xcafe_babe, 2));
        assert_eq!([be(8), be(12), be(16), be(20), be(24)], [0x0100_0007, 3, 4096, 5000, 12]);
        assert_eq!([be(28), be(32), be(36), be(40), be(44)], [0x0100_000c, 3, 16384, 300, 14]);
        assert_eq!(&fat[4096..9096], &x86[..]);
        assert_eq!(&fat[16384..], &arm[..]);
        assert!(universal(&[b"\x7fELF...."]).unwrap_err().contains("not a thin"));
    }
}
