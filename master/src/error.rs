//! The error type of the master and the exit codes the CLI maps it to.

use std::fmt;

/// A failed FMU call: the C function and the importer's error.
pub type CallResult = Result<(), (&'static str, String)>;

/// What went wrong, which decides the process exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// A bad request: unknown variable, unparsable value, bad option (exit code 2).
    Config,
    /// A failure while loading or running: missing file, FMU rejected, FMI call failed (exit code 1).
    Runtime,
}

/// An error with a message that names the argument and the values involved.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub kind: ErrorKind,
    pub message: String,
}

impl Error {
    pub fn config(message: impl Into<String>) -> Self {
        Self { kind: ErrorKind::Config, message: message.into() }
    }

    pub fn runtime(message: impl Into<String>) -> Self {
        Self { kind: ErrorKind::Runtime, message: message.into() }
    }

    /// 2 for a bad request, 1 for a failure while loading or running.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            ErrorKind::Config => 2,
            ErrorKind::Runtime => 1,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// Up to `n` of `candidates` close to `word`, best first: normalised Levenshtein similarity
/// >= 0.5 (case-insensitive), then candidates containing `word`.
pub fn close_matches<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>, n: usize) -> Vec<String> {
    let w = word.to_lowercase();
    let mut scored: Vec<(f64, &str)> = candidates
        .into_iter()
        .filter_map(|c| {
            let cl = c.to_lowercase();
            let len = w.chars().count().max(cl.chars().count()).max(1);
            let sim = 1.0 - levenshtein(&w, &cl) as f64 / len as f64;
            let contains = !w.is_empty() && (cl.contains(&w) || (cl.len() >= 3 && w.contains(&cl)));
            (sim >= 0.5 || contains).then_some((if contains { sim.max(0.5) } else { sim }, c))
        })
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(b.1)));
    scored.into_iter().take(n).map(|(_, c)| c.to_owned()).collect()
}

/// "unknown variable 'h1_q' in controller (Foftsmc); close matches: 'h1_x', 'h1_z'".
pub fn unknown_name_message<'a>(
    kind: &str,
    name: &str,
    location: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> String {
    let matches = close_matches(name, candidates, 5);
    let hint = if matches.is_empty() {
        "; no close match".to_owned()
    } else {
        let quoted: Vec<String> = matches.iter().map(|m| format!("'{m}'")).collect();
        format!("; close matches: {}", quoted.join(", "))
    };
    format!("unknown {kind} '{name}' in {location}{hint}")
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let subst = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = subst.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_matches_rank_similar_names_first() {
        let names = ["tau_x", "tau_y", "tau_z", "F", "phi_d"];
        assert_eq!(close_matches("tau_q", names, 5), vec!["tau_x", "tau_y", "tau_z"]);
        assert_eq!(close_matches("PHI_D", names, 5), vec!["phi_d"]);
        assert!(close_matches("completely_different", names, 5).is_empty());
    }

    #[test]
    fn levenshtein_distances() {
        assert_eq!(levenshtein("kitten", "sitting"), 3);
        assert_eq!(levenshtein("", "abc"), 3);
        assert_eq!(levenshtein("abc", "abc"), 0);
    }
}
