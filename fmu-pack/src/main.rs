//! `fmu-pack`: builds the FMU libraries, writes modelDescription.xml files and zips FMUs.
//!
//! Exit codes: 0 success, 1 failure (I/O, build, description, drift found by `--check`),
//! 2 usage error (unknown subcommand, flag or FMU name).

use std::collections::BTreeSet;
use std::ffi::OsString;
use std::fs;
use std::path::PathBuf;
use std::process::ExitCode;

use fmu_pack::archive::FmiVersion;
use fmu_pack::descriptions::{self, Written};
use fmu_pack::platforms::{self, Platform};
use fmu_pack::registry::{self, Entry};
use fmu_pack::{archive, documentation, fmi2_xml, fmi3_xml, workspace};

const USAGE: &str = "\
fmu-pack: builds the FMUs of this workspace and their modelDescription.xml files

Usage: fmu-pack <COMMAND> [OPTIONS]

Commands:
  build         Build the FMU libraries and write the .fmu archives
  descriptions  Write (or --check) the committed modelDescription/<modelIdentifier>.xml files
  list          List the registered FMUs
  cross-check   Write the FMI Cross-Check packages of every FMU
  cargo         Run cargo for a foreign platform with the toolchain that builds it (tests under Wine, qemu)
  help          Print this help, or the help of a command

Run 'fmu-pack <COMMAND> --help' for the options of a command.";

const BUILD_USAGE: &str = "\
Build the FMU libraries and write the .fmu archives

Usage: fmu-pack build [OPTIONS] [FMU...]

Arguments:
  [FMU...]            modelIdentifiers of the FMUs to write (default: all; see 'fmu-pack list')

Options:
  --out DIR           Where to write <modelIdentifier>.fmu (FMI 2.0) and fmi3/<modelIdentifier>.fmu
                      (FMI 3.0) (default: dist/ at the workspace root)
  --debug             Use the debug profile instead of --release
  --no-cargo          Do not run cargo build: package the libraries already built
  --target-dir DIR    Cargo target directory (default: CARGO_TARGET_DIR, or what cargo metadata says);
                      foreign platforms build into DIR/cross/<rust target>/
  --platforms LIST    all (default), host, or a comma-separated list of linux64, win64,
                      aarch64-linux (FMI 3.0 only: FMI 2.0 has no folder for it),
                      x86_64-darwin, aarch64-darwin (FMI 2.0: one universal darwin64 file);
                      the FMU_PACK_PLATFORMS variable sets the default. On a Mac: host only
  -h, --help          Print this help";

const DESCRIPTIONS_USAGE: &str = "\
Write the modelDescription.xml of every FMU as <modelIdentifier>.xml (FMI 2.0) and
fmi3/<modelIdentifier>.xml (FMI 3.0)

Usage: fmu-pack descriptions [OPTIONS]

Options:
  --dir DIR     Folder of the files (default: modelDescription/ at the workspace root)
  --check       Write nothing; exit 1 listing every file that is missing, differs or is extra
  -h, --help    Print this help";

const LIST_USAGE: &str = "\
List the registered FMUs: modelIdentifier, library, GUID, number of variables

Usage: fmu-pack list

Options:
  -h, --help    Print this help";

const CROSS_CHECK_USAGE: &str = "\
Write DIR/fmus/2.0/cs/linux64/fmu-pack/<version>/<Model>/ for every FMU: <Model>.fmu,
<Model>_ref.csv, <Model>_in.csv, <Model>_ref.opt, ReadMe.md (references computed from the models)

Usage: fmu-pack cross-check --out DIR [--fmus DIR]

Options:
  --out DIR     Root of the cross-check repository to write
  --fmus DIR    Folder of the current <modelIdentifier>.fmu files (default: dist/ at the workspace root)
  -h, --help    Print this help";

const CARGO_USAGE: &str = "\
Run cargo for a foreign platform, with the toolchain `fmu-pack build` uses for it: adds
--target and --target-dir <target>/cross (and -Zbuild-std with Debian's Rust), and for tests
the runner (scripts/wine-run for win64, qemu-aarch64 for aarch64-linux) and bindgen's clang
include folder.

Usage: fmu-pack cargo --platform NAME -- CARGO_ARGS...

Example: fmu-pack cargo --platform win64 -- test --release -p fmu-plant --test conformance

Options:
  --platform NAME   win64, aarch64-linux, or x86_64-darwin, aarch64-darwin (build only: nothing
                    runs Mach-O here)
  -h, --help        Print this help";

/// Why a command stopped.
#[derive(Debug)]
enum Failure {
    /// Bad command line: exit code 2; the string names the command for the help hint.
    Usage(String, &'static str),
    /// Anything else: exit code 1.
    Failed(String),
    /// Already reported (e.g. `--check` listed the problems): exit code 1.
    Reported,
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Failed(message)
    }
}

type CommandResult = Result<(), Failure>;

fn main() -> ExitCode {
    let args: Vec<OsString> = std::env::args_os().skip(1).collect();
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(message, command)) => {
            let help =
                if command.is_empty() { "fmu-pack --help".to_string() } else { format!("fmu-pack {command} --help") };
            eprintln!("fmu-pack: error: {message}\nRun '{help}' for usage.");
            ExitCode::from(2)
        }
        Err(Failure::Failed(message)) => {
            eprintln!("fmu-pack: error: {message}");
            ExitCode::from(1)
        }
        Err(Failure::Reported) => ExitCode::from(1),
    }
}

fn run(args: Vec<OsString>) -> CommandResult {
    let mut args = Args::new(args);
    let Some(command) = args.next_raw()? else {
        return Err(Failure::Usage("no command given".into(), ""));
    };
    match command.as_str() {
        "build" => build(args),
        "descriptions" => descriptions(args),
        "list" => list(args),
        "cross-check" => cross_check(args),
        "cargo" => cross_cargo(args),
        "-h" | "--help" => {
            args.finish("")?;
            println!("{USAGE}");
            Ok(())
        }
        "help" => {
            let topic = args.next_raw()?;
            args.finish("help")?;
            let text = match topic.as_deref() {
                None => USAGE,
                Some("build") => BUILD_USAGE,
                Some("descriptions") => DESCRIPTIONS_USAGE,
                Some("list") => LIST_USAGE,
                Some("cross-check") => CROSS_CHECK_USAGE,
                Some("cargo") => CARGO_USAGE,
                Some(other) => return Err(Failure::Usage(format!("unknown command '{other}'"), "")),
            };
            println!("{text}");
            Ok(())
        }
        other if other.starts_with('-') => Err(Failure::Usage(format!("unknown option '{other}'"), "")),
        other => Err(Failure::Usage(format!("unknown command '{other}'"), "")),
    }
}

/// A minimal argument parser: `--flag`, `--option VALUE`, `--option=VALUE`, positionals,
/// `--` ends the options.
struct Args {
    rest: std::vec::IntoIter<OsString>,
    only_positionals: bool,
}

/// One parsed argument.
enum Arg {
    /// `--name` (the value of `--name=value` is kept for [`Args::value`]).
    Long(String, Option<String>),
    Short(char),
    Positional(String),
}

impl Args {
    fn new(args: Vec<OsString>) -> Self {
        Self { rest: args.into_iter(), only_positionals: false }
    }

    fn next_raw(&mut self) -> Result<Option<String>, Failure> {
        self.rest.next().map(utf8).transpose()
    }

    fn next(&mut self, command: &'static str) -> Result<Option<Arg>, Failure> {
        let Some(arg) = self.next_raw()? else { return Ok(None) };
        if self.only_positionals {
            return Ok(Some(Arg::Positional(arg)));
        }
        if arg == "--" {
            self.only_positionals = true;
            return self.next(command);
        }
        if let Some(long) = arg.strip_prefix("--") {
            return Ok(Some(match long.split_once('=') {
                Some((name, value)) => Arg::Long(name.to_string(), Some(value.to_string())),
                None => Arg::Long(long.to_string(), None),
            }));
        }
        let mut chars = arg.chars();
        match (chars.next(), chars.next(), chars.next()) {
            (Some('-'), Some(c), None) => Ok(Some(Arg::Short(c))),
            (Some('-'), Some(_), Some(_)) => Err(Failure::Usage(format!("unknown option '{arg}'"), command)),
            _ => Ok(Some(Arg::Positional(arg))),
        }
    }

    /// The value of option `--name`: inline (`--name=v`) or the next argument.
    fn value(&mut self, name: &str, inline: Option<String>, command: &'static str) -> Result<String, Failure> {
        match inline {
            Some(v) if !v.is_empty() => Ok(v),
            Some(_) => Err(Failure::Usage(format!("option '--{name}' needs a value"), command)),
            None => match self.next_raw()? {
                Some(v) if !v.starts_with("--") && !v.is_empty() => Ok(v),
                _ => Err(Failure::Usage(format!("option '--{name}' needs a value"), command)),
            },
        }
    }

    /// Fails when arguments are left.
    fn finish(mut self, command: &'static str) -> CommandResult {
        match self.next_raw()? {
            None => Ok(()),
            Some(arg) => Err(Failure::Usage(format!("unexpected argument '{arg}'"), command)),
        }
    }
}

fn utf8(arg: OsString) -> Result<String, Failure> {
    arg.into_string().map_err(|a| Failure::Usage(format!("argument {a:?} is not valid UTF-8"), ""))
}

fn flag_without_value(name: &str, inline: Option<String>, command: &'static str) -> CommandResult {
    match inline {
        None => Ok(()),
        Some(_) => Err(Failure::Usage(format!("option '--{name}' takes no value"), command)),
    }
}

fn unknown(arg: Arg, command: &'static str) -> Failure {
    let text = match arg {
        Arg::Long(name, _) => format!("unknown option '--{name}'"),
        Arg::Short(c) => format!("unknown option '-{c}'"),
        Arg::Positional(p) => format!("unexpected argument '{p}'"),
    };
    Failure::Usage(text, command)
}

fn build(mut args: Args) -> CommandResult {
    const CMD: &str = "build";
    let (mut out, mut debug, mut no_cargo, mut target_dir, mut names) = (None, false, false, None, Vec::new());
    let mut selection = std::env::var(platforms::PLATFORMS_VARIABLE).ok().filter(|s| !s.trim().is_empty());
    while let Some(arg) = args.next(CMD)? {
        match arg {
            Arg::Long(name, inline) => match name.as_str() {
                "out" => out = Some(PathBuf::from(args.value(&name, inline, CMD)?)),
                "target-dir" => target_dir = Some(PathBuf::from(args.value(&name, inline, CMD)?)),
                "platforms" => selection = Some(args.value(&name, inline, CMD)?),
                "debug" => {
                    flag_without_value(&name, inline, CMD)?;
                    debug = true;
                }
                "no-cargo" => {
                    flag_without_value(&name, inline, CMD)?;
                    no_cargo = true;
                }
                "help" => return help(BUILD_USAGE),
                _ => return Err(unknown(Arg::Long(name, inline), CMD)),
            },
            Arg::Short('h') => return help(BUILD_USAGE),
            Arg::Positional(name) => names.push(name),
            arg => return Err(unknown(arg, CMD)),
        }
    }
    registry::check()?;
    let selected = registry::select(&names).map_err(|e| Failure::Usage(e, CMD))?;
    let host = platforms::check_host()?;
    let platforms =
        platforms::parse(selection.as_deref().unwrap_or("all"), host).map_err(|e| Failure::Usage(e, CMD))?;
    let root = workspace::root()?;

    // Describe first: a broken variable table fails before a long build.
    let mut fmus = Vec::new();
    for entry in &selected {
        let description = entry.describe()?;
        let writing = |e: String| format!("writing modelDescription.xml of FMU '{}': {e}", entry.model_identifier());
        let text = fmi2_xml::model_description_xml(&description).map_err(writing)?;
        let text3 = fmi3_xml::model_description_xml(&description).map_err(writing)?;
        fmus.push((entry, description, text, text3));
        warn(entry);
    }

    let packages: Vec<&str> = selected.iter().map(|e| e.library.package).collect::<BTreeSet<_>>().into_iter().collect();
    let target_dir = match target_dir {
        Some(dir) => dir,
        None => workspace::target_dir(&root)?,
    };
    let profile = if debug { "debug" } else { "release" };
    if !no_cargo {
        if host.is_darwin() {
            workspace::darwin_host_build(&root, &packages, host, !debug, &target_dir)?;
        } else {
            workspace::cargo_build(&root, &packages, !debug, Some(&target_dir))?;
        }
    }
    for platform in platforms.iter().filter(|p| !p.is_host()) {
        if !no_cargo {
            let toolchain = platforms::toolchain(platform)?;
            workspace::cross_build(&root, &packages, platform, &toolchain, !debug, &target_dir)?;
        }
    }
    let library_dir = |platform: &Platform| {
        if platform.is_host() {
            target_dir.join(profile)
        } else {
            target_dir.join("cross").join(platform.rust_target).join(profile)
        }
    };
    let out = out.unwrap_or_else(|| root.join("dist"));

    for (entry, description, text, text3) in fmus {
        let mut fmi2_binaries: Vec<archive::Binary> = Vec::new();
        let mut fmi3_binaries = Vec::new();
        let mut darwin64 = Vec::new();
        for platform in &platforms {
            let library_path = library_dir(platform).join(platform.library_file_name(entry.library.package));
            let library = fs::read(&library_path).map_err(|e| {
                let hint = if no_cargo { " (built? try without --no-cargo)" } else { "" };
                format!(
                    "reading the {} library of FMU '{}' ({}): {}: {e}{hint}",
                    platform.name,
                    entry.model_identifier(),
                    entry.library.package,
                    library_path.display()
                )
            })?;
            let file_name = platform.binary_name(entry.model_identifier());
            match platform.fmi2_folder {
                Some(platforms::DARWIN64) => darwin64.push(library.clone()),
                Some(folder) => fmi2_binaries.push(archive::Binary {
                    folder,
                    file_name: file_name.clone(),
                    contents: library.clone(),
                }),
                None => {}
            }
            fmi3_binaries.push(archive::Binary { folder: platform.fmi3_folder, file_name, contents: library });
        }
        // FMI 2.0's darwin64: one file for both kinds of Mac (a thin one when a Mac builds its own).
        if !darwin64.is_empty() {
            let contents = if darwin64.len() == 1 {
                darwin64.remove(0)
            } else {
                let thin: Vec<&[u8]> = darwin64.iter().map(Vec::as_slice).collect();
                platforms::universal(&thin)
                    .map_err(|e| format!("the universal library of FMU '{}': {e}", entry.model_identifier()))?
            };
            let file_name = platforms::X86_64_DARWIN.binary_name(entry.model_identifier());
            fmi2_binaries.push(archive::Binary { folder: platforms::DARWIN64, file_name, contents });
        }
        let id = entry.model_identifier();
        for (version, dir, text, binaries) in [
            (FmiVersion::Fmi2, out.clone(), &text, fmi2_binaries),
            (FmiVersion::Fmi3, out.join("fmi3"), &text3, fmi3_binaries),
        ] {
            let mut entries = archive::entries_with_binaries(text, binaries);
            entries.extend(documentation::entries(&description, version));
            let (path, size) = archive::write_entries(&dir, id, &entries)?;
            println!("{}  {size} bytes  {}", path.display(), description.guid);
        }
    }
    Ok(())
}

fn cross_cargo(mut args: Args) -> CommandResult {
    const CMD: &str = "cargo";
    let mut platform = None;
    let mut cargo_args = Vec::new();
    while let Some(arg) = args.next(CMD)? {
        match arg {
            Arg::Long(name, inline) if name == "platform" => platform = Some(args.value(&name, inline, CMD)?),
            Arg::Long(name, None) if name == "help" => return help(CARGO_USAGE),
            Arg::Short('h') if cargo_args.is_empty() => return help(CARGO_USAGE),
            Arg::Positional(value) if args.only_positionals => cargo_args.push(value),
            arg => return Err(unknown(arg, CMD)),
        }
    }
    let name = platform.ok_or_else(|| Failure::Usage("--platform NAME is required".into(), CMD))?;
    let platform = platforms::ALL.iter().copied().find(|p| p.name == name && !p.is_host()).ok_or_else(|| {
        Failure::Usage(
            format!("'{name}' is not a foreign platform (win64, aarch64-linux, x86_64-darwin, aarch64-darwin)"),
            CMD,
        )
    })?;
    if cargo_args.is_empty() {
        return Err(Failure::Usage("no cargo arguments after --".into(), CMD));
    }
    let root = workspace::root()?;
    let toolchain = platforms::toolchain(platform)?;
    let target_dir = workspace::target_dir(&root)?.join("cross");
    let subcommand = cargo_args.remove(0);
    let mut runner = platforms::cargo_command(&toolchain, platform, &target_dir, &subcommand);
    runner.args(&cargo_args).current_dir(&root);
    if platform.is_darwin() {
        runner.envs(platforms::darwin_cross_environment(platform, &workspace::macos_sdk(&root, &target_dir)?));
    }
    runner.envs(platforms::test_environment(platform, &root));
    eprintln!("running {runner:?}");
    let status = runner.status().map_err(|e| format!("running cargo for {}: {e}", platform.name))?;
    if status.success() { Ok(()) } else { Err(Failure::Reported) }
}

fn descriptions(mut args: Args) -> CommandResult {
    const CMD: &str = "descriptions";
    let (mut dir, mut check) = (None, false);
    while let Some(arg) = args.next(CMD)? {
        match arg {
            Arg::Long(name, inline) => match name.as_str() {
                "dir" => dir = Some(PathBuf::from(args.value(&name, inline, CMD)?)),
                "check" => {
                    flag_without_value(&name, inline, CMD)?;
                    check = true;
                }
                "help" => return help(DESCRIPTIONS_USAGE),
                _ => return Err(unknown(Arg::Long(name, inline), CMD)),
            },
            Arg::Short('h') => return help(DESCRIPTIONS_USAGE),
            arg => return Err(unknown(arg, CMD)),
        }
    }
    registry::check()?;
    let dir = match dir {
        Some(dir) => dir,
        None => workspace::root()?.join("modelDescription"),
    };
    let folders = [
        (dir.clone(), descriptions::expected(&registry::entries())?),
        (dir.join("fmi3"), descriptions::expected_fmi3(&registry::entries())?),
    ];
    registry::entries().iter().for_each(warn);
    let mut up_to_date = true;
    for (dir, expected) in &folders {
        up_to_date &= write_or_check(dir, expected, check)?;
    }
    if !up_to_date {
        return Err(Failure::Reported);
    }
    Ok(())
}

/// `descriptions` for one folder: write, or `--check` and report. `false` when the check
/// found problems (already printed).
fn write_or_check(dir: &std::path::Path, expected: &[(String, String)], check: bool) -> Result<bool, Failure> {
    if check {
        let problems = descriptions::check(dir, expected)?;
        if problems.is_empty() {
            println!("{} modelDescription file(s) in {} are up to date", expected.len(), dir.display());
            return Ok(true);
        }
        for problem in &problems {
            eprintln!("{problem}");
        }
        eprintln!(
            "fmu-pack: {} problem(s) in {}: run 'cargo run -p fmu-pack -- descriptions' to regenerate",
            problems.len(),
            dir.display()
        );
        return Ok(false);
    }
    for (path, what) in descriptions::write(dir, expected)? {
        let what = match what {
            Written::Created => "created",
            Written::Updated => "updated",
            Written::Unchanged => "unchanged",
        };
        println!("{what}: {}", path.display());
    }
    for path in descriptions::extra_files(dir, expected)? {
        eprintln!("warning: {} belongs to no registered FMU (left in place; remove it)", path.display());
    }
    Ok(true)
}

fn list(mut args: Args) -> CommandResult {
    const CMD: &str = "list";
    if let Some(arg) = args.next(CMD)? {
        return match arg {
            Arg::Long(name, None) if name == "help" => help(LIST_USAGE),
            Arg::Short('h') => help(LIST_USAGE),
            arg => Err(unknown(arg, CMD)),
        };
    }
    registry::check()?;
    let rows: Vec<[String; 4]> = registry::entries()
        .iter()
        .map(|entry: &Entry| {
            let description = entry.describe()?;
            Ok([
                entry.model_identifier().to_string(),
                format!("{} ({})", entry.library.package, platforms::LINUX64.library_file_name(entry.library.package)),
                description.guid,
                description.variables.len().to_string(),
            ])
        })
        .collect::<Result<_, String>>()?;
    let header = ["modelIdentifier", "library", "GUID", "variables"].map(String::from);
    let mut widths = [0; 4];
    for row in std::iter::once(&header).chain(&rows) {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.len());
        }
    }
    for row in std::iter::once(&header).chain(&rows) {
        let line: Vec<String> = row.iter().zip(widths).map(|(cell, w)| format!("{cell:<w$}")).collect();
        println!("{}", line.join("  ").trim_end());
    }
    Ok(())
}

fn cross_check(mut args: Args) -> CommandResult {
    const CMD: &str = "cross-check";
    let (mut out, mut fmus) = (None, None);
    while let Some(arg) = args.next(CMD)? {
        match arg {
            Arg::Long(name, inline) if name == "out" => out = Some(PathBuf::from(args.value(&name, inline, CMD)?)),
            Arg::Long(name, inline) if name == "fmus" => fmus = Some(PathBuf::from(args.value(&name, inline, CMD)?)),
            Arg::Long(name, None) if name == "help" => return help(CROSS_CHECK_USAGE),
            Arg::Short('h') => return help(CROSS_CHECK_USAGE),
            arg => return Err(unknown(arg, CMD)),
        }
    }
    let out = out.ok_or_else(|| Failure::Usage("option '--out DIR' is required".into(), CMD))?;
    let fmus = match fmus {
        Some(dir) => dir,
        None => workspace::root()?.join("dist"),
    };
    for (path, size) in fmu_pack::cross_check::write_all(&fmus, &out)? {
        println!("{}  {size} bytes", path.display());
    }
    Ok(())
}

fn warn(entry: &Entry) {
    for warning in entry.warnings() {
        eprintln!("warning: {warning}");
    }
}

fn help(text: &str) -> CommandResult {
    println!("{text}");
    Ok(())
}
