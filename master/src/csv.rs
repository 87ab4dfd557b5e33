//! CSV output in the format of the FMPy master (python/aerialfmu/cosim/README.md): line 1 `time,<names>`,
//! line 2 the units (`s,<units>`, `1` when dimensionless), then one row per recorded point.
//! Floats are written with `{:?}` (shortest representation that round-trips), so reading the
//! file back gives the exact doubles.

use std::io::{self, BufWriter, Write};
use std::path::Path;

use crate::error::Error;
use crate::master::Recording;

/// Writes `rec` to `out`.
pub fn write_csv_to(rec: &Recording, out: impl Write) -> io::Result<()> {
    let mut w = BufWriter::with_capacity(1 << 16, out);
    writeln!(w, "{}", rec.names.join(","))?;
    writeln!(w, "{}", rec.units.join(","))?;
    for r in 0..rec.n_rows() {
        let row = rec.row(r);
        write!(w, "{:?}", row[0])?;
        for x in &row[1..] {
            write!(w, ",{x:?}")?;
        }
        writeln!(w)?;
    }
    w.flush()
}

/// Writes `rec` to the file `path` (created or truncated, with its parent folders).
pub fn write_csv(rec: &Recording, path: &Path) -> Result<(), Error> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| Error::runtime(format!("cannot create the folder '{}': {e}", parent.display())))?;
    }
    let file = std::fs::File::create(path)
        .map_err(|e| Error::runtime(format!("cannot create CSV file '{}': {e}", path.display())))?;
    write_csv_to(rec, file).map_err(|e| Error::runtime(format!("cannot write CSV file '{}': {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn header_units_and_round_trip_floats() {
        let rec = Recording {
            names: vec!["time".into(), "x".into(), "F".into()],
            units: vec!["s".into(), "m".into(), "N".into()],
            data: vec![0.0, 0.1, -1e-300, 0.001, 1.0 / 3.0, 2.5e20],
            connections: vec![],
            n_steps: 1,
            init_time: Duration::ZERO,
            loop_time: Duration::ZERO,
            me_stats: None,
        };
        let mut buf = Vec::new();
        write_csv_to(&rec, &mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time,x,F");
        assert_eq!(lines[1], "s,m,N");
        let back: Vec<f64> = lines[2..].iter().flat_map(|l| l.split(',')).map(|s| s.parse().unwrap()).collect();
        assert_eq!(
            back.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            rec.data.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
}
