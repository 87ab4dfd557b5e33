//! The FMU zip: layout, contents, permissions, reproducibility.

use std::io::{Cursor, Read};

use fmu_pack::archive::{archive, entries, verify, write_fmu};
use fmu_pack::fmi2_xml::model_description_xml;
use zip::ZipArchive;

fn fake_library() -> Vec<u8> {
    let mut bytes = b"\x7fELF not really a library".to_vec();
    bytes.extend((0..20_000u32).map(|i| (i * 7 % 251) as u8));
    bytes
}

fn example_xml() -> String {
    model_description_xml(&fmi_core::describe::<oscillator::Oscillator>().unwrap()).unwrap()
}

#[test]
fn layout_and_contents() {
    let dir = tempfile::tempdir().unwrap();
    let xml = example_xml();
    let library = fake_library();
    let (path, size) = write_fmu(dir.path(), "Oscillator", &xml, library.clone()).unwrap();
    assert_eq!(path, dir.path().join("Oscillator.fmu"));
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(bytes.len() as u64, size);
    // No temporary file is left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["Oscillator.fmu"]);

    let mut zip = ZipArchive::new(Cursor::new(&bytes)).unwrap();
    let names: Vec<&[u8]> = zip.file_names_raw().collect();
    assert_eq!(names, [b"modelDescription.xml".as_slice(), b"binaries/linux64/Oscillator.so".as_slice()]);
    for (index, (contents, mode)) in [(xml.as_bytes(), 0o644), (&library[..], 0o755)].into_iter().enumerate() {
        let mut file = zip.by_index(index).unwrap();
        assert_eq!(file.compression(), zip::CompressionMethod::Deflated);
        assert_eq!(file.unix_mode().unwrap() & 0o777, mode);
        assert!(file.is_file());
        let modified = file.last_modified().unwrap();
        assert_eq!((modified.year(), modified.month(), modified.day()), (1980, 1, 1));
        let mut read = Vec::new();
        file.read_to_end(&mut read).unwrap();
        assert_eq!(read, contents);
    }
}

#[test]
fn reproducible() {
    let xml = example_xml();
    let first = archive(&entries("Oscillator", &xml, fake_library())).unwrap();
    let second = archive(&entries("Oscillator", &xml, fake_library())).unwrap();
    assert_eq!(first, second);

    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let (pa, _) = write_fmu(a.path(), "Oscillator", &xml, fake_library()).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1100));
    let (pb, _) = write_fmu(b.path(), "Oscillator", &xml, fake_library()).unwrap();
    assert_eq!(std::fs::read(pa).unwrap(), std::fs::read(pb).unwrap(), "no timestamps in the archive");
}

#[test]
fn verify_detects_differences() {
    let xml = example_xml();
    let expected = entries("Oscillator", &xml, fake_library());
    let bytes = archive(&expected).unwrap();
    verify(&bytes, &expected).unwrap();

    let mut other = expected.clone();
    other[1].contents.push(0);
    assert!(verify(&bytes, &other).unwrap_err().contains("differs"));
    let mut other = expected.clone();
    other[1].name = "binaries/linux64/Other.so".into();
    assert!(verify(&bytes, &other).unwrap_err().contains("Other.so"));
    let mut other = expected.clone();
    other[0].mode = 0o600;
    assert!(verify(&bytes, &other).unwrap_err().contains("mode"));
    assert!(verify(&bytes, &expected[..1]).is_err());
    let mut corrupt = bytes.clone();
    let middle = corrupt.len() / 2;
    corrupt[middle] ^= 0xff;
    assert!(verify(&corrupt, &expected).is_err(), "CRC or inflate error");
}

#[test]
fn archive_paths_are_checked() {
    for name in ["/abs.xml", "./modelDescription.xml", "binaries\\linux64\\x.so", "a//b", "../x", ""] {
        let entry = fmu_pack::archive::Entry { name: name.into(), contents: vec![], mode: 0o644 };
        assert!(archive(&[entry]).is_err(), "{name:?} must be rejected");
    }
}
