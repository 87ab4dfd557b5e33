//! The command line, through the built binary.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn fmu_pack(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fmu-pack")).args(args).output().expect("fmu-pack runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn help_exits_0() {
    for args in [&["--help"][..], &["-h"], &["help"], &["help", "build"]] {
        let o = fmu_pack(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        assert!(stdout(&o).contains("Usage: fmu-pack"), "{args:?}");
    }
    for command in ["build", "descriptions", "list"] {
        for help in ["--help", "-h"] {
            let o = fmu_pack(&[command, help]);
            assert_eq!(o.status.code(), Some(0), "{command} {help}");
            assert!(stdout(&o).contains(&format!("Usage: fmu-pack {command}")), "{command} {help}: {}", stdout(&o));
        }
    }
    let build = stdout(&fmu_pack(&["build", "--help"]));
    for option in ["--out", "--debug", "--no-cargo", "--target-dir"] {
        assert!(build.contains(option), "{option}");
    }
}

#[test]
fn usage_errors_exit_2_with_a_message() {
    let cases: &[(&[&str], &str)] = &[
        (&[], "no command given"),
        (&["frobnicate"], "unknown command 'frobnicate'"),
        (&["--frobnicate"], "unknown option '--frobnicate'"),
        (&["build", "--frobnicate"], "unknown option '--frobnicate'"),
        (&["build", "-x"], "unknown option '-x'"),
        (&["build", "--out"], "option '--out' needs a value"),
        (&["build", "--debug=yes"], "option '--debug' takes no value"),
        (&["build", "--no-cargo", "NoSuchFmu"], "unknown FMU 'NoSuchFmu'"),
        (&["descriptions", "--check", "--bogus"], "unknown option '--bogus'"),
        (&["descriptions", "extra"], "unexpected argument 'extra'"),
        (&["list", "--all"], "unknown option '--all'"),
        (&["help", "nope"], "unknown command 'nope'"),
    ];
    for (args, message) in cases {
        let o = fmu_pack(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(message), "{args:?}: expected {message:?} in {err:?}");
        assert!(err.contains("--help"), "{args:?}: points to the help: {err:?}");
        assert!(stdout(&o).is_empty(), "{args:?}");
    }
    // The unknown FMU message lists the known ones.
    assert!(stderr(&fmu_pack(&["build", "NoSuchFmu"])).contains("Oscillator"));
}

#[test]
fn list_shows_the_example() {
    let o = fmu_pack(&["list"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    let guid = fmi_core::describe::<oscillator::Oscillator>().unwrap().guid;
    let line = text.lines().find(|l| l.starts_with("Oscillator ")).expect("a line for Oscillator");
    assert!(line.contains("fmu-example") && line.contains("libfmu_example.so"), "{line}");
    assert!(line.contains(&guid), "{line}");
    assert!(line.trim_end().ends_with(" 15"), "{line}");
    assert!(text.lines().next().unwrap().starts_with("modelIdentifier"));
}

#[test]
fn descriptions_check_passes_on_fresh_write_and_reports_drift() {
    let dir = tempfile::tempdir().unwrap();
    let md = dir.path().join("md");

    let o = fmu_pack(&["descriptions", "--dir", arg(&md), "--check"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains(&format!("missing: {}", md.join("Oscillator.xml").display())), "{}", stderr(&o));
    assert!(!md.exists(), "--check writes nothing");

    let o = fmu_pack(&["descriptions", "--dir", arg(&md)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("created: "));
    let file = md.join("Oscillator.xml");
    let written = fs::read_to_string(&file).unwrap();
    let expected =
        fmu_pack::fmi2_xml::model_description_xml(&fmi_core::describe::<oscillator::Oscillator>().unwrap()).unwrap();
    assert_eq!(written, expected);
    let written3 = fs::read_to_string(md.join("fmi3/Oscillator.xml")).unwrap();
    let expected3 =
        fmu_pack::fmi3_xml::model_description_xml(&fmi_core::describe::<oscillator::Oscillator>().unwrap()).unwrap();
    assert_eq!(written3, expected3);

    let o = fmu_pack(&["descriptions", &format!("--dir={}", arg(&md))]);
    assert!(stdout(&o).contains("unchanged: "), "{}", stdout(&o));

    let o = fmu_pack(&["descriptions", "--check", "--dir", arg(&md)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("up to date"));

    // Modify a start value on line 47 (or wherever): the message names file, line, both texts.
    let modified = written.replacen("start=\"4.0\"", "start=\"5.0\"", 1);
    assert_ne!(modified, written);
    let line = written.lines().position(|l| l.contains("start=\"4.0\"")).unwrap() + 1;
    fs::write(&file, &modified).unwrap();
    fs::write(md.join("Stale.xml"), "<x/>").unwrap();
    fs::write(md.join("README.md"), "not an xml file: ignored").unwrap();
    let o = fmu_pack(&["descriptions", "--check", "--dir", arg(&md)]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains(&format!("differs: {}:{line}: expected `", file.display())), "{err}");
    assert!(err.contains("start=\"4.0\"") && err.contains("start=\"5.0\""), "{err}");
    assert!(err.contains(&format!("extra: {}", md.join("Stale.xml").display())), "{err}");
    assert!(!err.contains("README"), "{err}");
    assert!(err.contains(&format!("2 problem(s) in {}:", md.display())), "{err}");
    // The FMI 3.0 folder is checked too, and is up to date.
    assert!(stdout(&o).contains(&format!("in {} are up to date", md.join("fmi3").display())), "{}", stdout(&o));
    assert_eq!(fs::read_to_string(&file).unwrap(), modified, "--check writes nothing");

    // Truncation is reported at the first missing line.
    fs::remove_file(md.join("Stale.xml")).unwrap();
    let half: String = written.lines().take(10).map(|l| format!("{l}\n")).collect();
    fs::write(&file, half).unwrap();
    let err = stderr(&fmu_pack(&["descriptions", "--check", "--dir", arg(&md)]));
    assert!(err.contains(":11: expected `") && err.contains("but found <end of file>"), "{err}");

    // Writing repairs it (and warns about stale files without deleting them).
    fs::write(md.join("Stale.xml"), "<x/>").unwrap();
    let o = fmu_pack(&["descriptions", "--dir", arg(&md)]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains("updated: "));
    assert!(stderr(&o).contains("Stale.xml belongs to no registered FMU"));
    assert_eq!(fs::read_to_string(&file).unwrap(), expected);
}

/// The committed `modelDescription/` folder is what the packager writes.
#[test]
fn committed_descriptions_are_up_to_date() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let o = fmu_pack(&["descriptions", "--check", "--dir", arg(&root.join("modelDescription"))]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "modelDescription/ is stale; run `cargo run -p fmu-pack -- descriptions`:\n{}",
        stderr(&o)
    );
}

#[test]
fn build_without_cargo_packages_the_built_library() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target");
    let out = dir.path().join("out");
    // A stand-in library per platform, each with its own bytes.
    let library = b"\x7fELF stand-in for the cdylib".repeat(100);
    let dll = b"MZ stand-in for the Windows DLL".repeat(100);
    let aarch64 = b"\x7fELF stand-in for the aarch64 cdylib".repeat(100);
    // Thin Mach-O stand-ins: a 64-bit header (magic, CPU type, subtype) and filler.
    let macho = |cputype: u32, len: usize| {
        let mut file: Vec<u8> = [0xfeed_facf_u32, cputype, 0].iter().flat_map(|w| w.to_le_bytes()).collect();
        file.resize(len, 0x5a);
        file
    };
    let (x86_64_darwin, aarch64_darwin) = (macho(0x0100_0007, 3000), macho(0x0100_000c, 2000));
    for (dir, file, bytes) in [
        ("debug", "libfmu_example.so", &library),
        ("cross/x86_64-pc-windows-gnu/debug", "fmu_example.dll", &dll),
        ("cross/aarch64-unknown-linux-gnu/debug", "libfmu_example.so", &aarch64),
        ("cross/x86_64-apple-darwin/debug", "libfmu_example.dylib", &x86_64_darwin),
        ("cross/aarch64-apple-darwin/debug", "libfmu_example.dylib", &aarch64_darwin),
    ] {
        fs::create_dir_all(target.join(dir)).unwrap();
        fs::write(target.join(dir).join(file), bytes).unwrap();
    }
    let build =
        ["build", "--no-cargo", "--debug", "--platforms", "all", "--target-dir", arg(&target), "--out", arg(&out)];

    let o = fmu_pack(&[&build[..], &["Oscillator"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let fmu = out.join("Oscillator.fmu");
    let size = fs::metadata(&fmu).unwrap().len();
    let guid = fmi_core::describe::<oscillator::Oscillator>().unwrap().guid;
    let fmu3 = out.join("fmi3/Oscillator.fmu");
    let size3 = fs::metadata(&fmu3).unwrap().len();
    assert_eq!(
        stdout(&o),
        format!("{}  {size} bytes  {guid}\n{}  {size3} bytes  {guid}\n", fmu.display(), fmu3.display())
    );

    // One library per platform, two archives: FMI 2.0 has folders for x86-64 Linux, Windows
    // and macOS (one universal file of both architectures), FMI 3.0 for aarch64 Linux too and
    // for each macOS architecture.
    let binaries = |archive: &Path| -> Vec<(String, Vec<u8>)> {
        let mut zip = zip::ZipArchive::new(fs::File::open(archive).unwrap()).unwrap();
        let mut found = Vec::new();
        for index in 0..zip.len() {
            let mut file = zip.by_index(index).unwrap();
            let name = String::from_utf8_lossy(file.name_raw()).into_owned();
            if name.starts_with("binaries/") {
                let mut bytes = Vec::new();
                std::io::Read::read_to_end(&mut file, &mut bytes).unwrap();
                found.push((name, bytes));
            }
        }
        found
    };
    assert_eq!(
        binaries(&fmu),
        [
            ("binaries/linux64/Oscillator.so".to_string(), library.clone()),
            ("binaries/win64/Oscillator.dll".into(), dll.clone()),
            (
                "binaries/darwin64/Oscillator.dylib".into(),
                fmu_pack::platforms::universal(&[&x86_64_darwin, &aarch64_darwin]).unwrap()
            ),
        ]
    );
    assert_eq!(
        binaries(&fmu3),
        [
            ("binaries/x86_64-linux/Oscillator.so".to_string(), library.clone()),
            ("binaries/x86_64-windows/Oscillator.dll".into(), dll.clone()),
            ("binaries/aarch64-linux/Oscillator.so".into(), aarch64.clone()),
            ("binaries/x86_64-darwin/Oscillator.dylib".into(), x86_64_darwin.clone()),
            ("binaries/aarch64-darwin/Oscillator.dylib".into(), aarch64_darwin.clone()),
        ]
    );

    // The host platform only.
    let host_out = dir.path().join("host");
    let o = fmu_pack(&[
        "build",
        "--no-cargo",
        "--debug",
        "--platforms",
        "host",
        "--target-dir",
        arg(&target),
        "--out",
        arg(&host_out),
        "Oscillator",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        binaries(&host_out.join("Oscillator.fmu")),
        [("binaries/linux64/Oscillator.so".to_string(), library.clone())]
    );

    // Same inputs, same bytes.
    let (first, first3) = (fs::read(&fmu).unwrap(), fs::read(&fmu3).unwrap());
    let o = fmu_pack(&[&build[..], &["Oscillator"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(fs::read(&fmu).unwrap(), first);
    assert_eq!(fs::read(&fmu3).unwrap(), first3);

    // A library that was not built is an error (exit 1) that names the FMU and the path.
    let o = fmu_pack(&["build", "--no-cargo", "--target-dir", arg(&target), "--out", arg(&out), "Oscillator"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("FMU 'Oscillator'") && err.contains("release/libfmu_example.so"), "{err}");

    // So is an unknown platform (exit 2, usage).
    let o = fmu_pack(&["build", "--no-cargo", "--platforms", "linux64,darwin", "--target-dir", arg(&target)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown platform 'darwin'"), "{}", stderr(&o));
}
