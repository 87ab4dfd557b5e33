//! Dumps both fractional engines' outputs for given samples: the interface of the Python
//! oracle tests (`tests/python/test_fractional_oracles.py`).
//!
//! ```text
//! fractional_dump <derivative|integral> <order> <h> [n] < samples
//! ```
//!
//! Reads whitespace-separated samples u_0, u_1, ... from stdin (exactly n of them when n is
//! given) and prints one line per sample: `y_bounded y_full` (shortest round-trip decimal).

use std::io::{Read, Write};
use std::process::ExitCode;

use controllers::fractional::{BoundedGl, FullGl, Kind};

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if !(3..=4).contains(&args.len()) {
        return Err(format!(
            "usage: fractional_dump <derivative|integral> <order> <h> [n] < samples (got {} arguments)",
            args.len()
        ));
    }
    let kind = match args[0].as_str() {
        "derivative" | "D" => Kind::Derivative,
        "integral" | "I" => Kind::Integral,
        other => return Err(format!("kind must be 'derivative' or 'integral', got '{other}'")),
    };
    let order: f64 = args[1].parse().map_err(|e| format!("order: cannot parse '{}': {e}", args[1]))?;
    let h: f64 = args[2].parse().map_err(|e| format!("h: cannot parse '{}': {e}", args[2]))?;
    let n: Option<usize> = match args.get(3) {
        Some(s) => Some(s.parse().map_err(|e| format!("n: cannot parse '{s}': {e}"))?),
        None => None,
    };

    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).map_err(|e| format!("reading stdin: {e}"))?;
    let samples: Vec<f64> = text
        .split_ascii_whitespace()
        .enumerate()
        .map(|(i, s)| s.parse().map_err(|e| format!("sample {i}: cannot parse '{s}': {e}")))
        .collect::<Result<_, _>>()?;
    if let Some(n) = n
        && samples.len() != n
    {
        return Err(format!("expected {n} samples but got {}", samples.len()));
    }

    let mut bounded = BoundedGl::new(kind, order, h).map_err(|e| e.to_string())?;
    let mut full = FullGl::new(kind, order, h).map_err(|e| e.to_string())?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for u in samples {
        writeln!(out, "{:e} {:e}", bounded.step(u), full.step(u)).map_err(|e| format!("writing stdout: {e}"))?;
    }
    out.flush().map_err(|e| format!("writing stdout: {e}"))
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fractional_dump: {e}");
            ExitCode::from(2)
        }
    }
}
