//! Logging through the importer's callback, with declared categories.

use std::ffi::{CStr, CString};

use crate::Status;

/// The log categories declared in modelDescription.xml and accepted by SetDebugLogging.
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    ("logStatusWarning", "Warnings"),
    ("logStatusDiscard", "Discarded calls"),
    ("logStatusError", "Errors: illegal calls, bad arguments, model failures"),
    ("logStatusFatal", "Fatal errors: the instance is unusable"),
    ("logCalls", "Every FMI function call with its arguments"),
    ("logModel", "Messages from the model"),
];

/// The importer's log callback behind one standard's ABI (each boundary crate has its own), so
/// model code logs through [`Logger`] whichever standard it is exported to.
pub trait LogSink: Send + std::fmt::Debug {
    /// Hands one message to the importer. `status` is the standard-neutral [`Status`].
    fn send(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr);
}

const WARNING_CATEGORY: &str = "logStatusWarning";

/// Sends messages to the importer's logger. Errors and fatal errors are always sent; warnings
/// unless the importer switched `logStatusWarning` off with SetDebugLogging (a warning
/// says a result may be wrong, so it does not wait for debug logging); other messages only
/// when their category is enabled.
#[derive(Debug)]
pub struct Logger {
    sink: Option<Box<dyn LogSink>>,
    instance_name: CString,
    enabled: [bool; LOG_CATEGORIES.len()],
    warnings: bool,
}

impl Logger {
    /// A logger sending to `sink` (none: messages are dropped), all categories on or off.
    pub fn with_sink(sink: Option<Box<dyn LogSink>>, instance_name: &str, logging_on: bool) -> Self {
        Self {
            sink,
            instance_name: to_c_string(instance_name),
            enabled: [logging_on; LOG_CATEGORIES.len()],
            warnings: true,
        }
    }

    /// A logger that discards everything (for running models outside an importer).
    pub fn silent() -> Self {
        Self::with_sink(None, "silent", false)
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    /// SetDebugLogging: with no categories, switch all; unknown categories are an error.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            self.warnings = on;
            return Ok(());
        }
        let mut indices = Vec::with_capacity(categories.len());
        for name in categories {
            match LOG_CATEGORIES.iter().position(|(c, _)| c == name) {
                Some(i) => indices.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
                    return Err(format!("unknown log category '{name}' (known: {})", known.join(", ")));
                }
            }
        }
        for i in indices {
            self.enabled[i] = on;
            if LOG_CATEGORIES[i].0 == WARNING_CATEGORY {
                self.warnings = on;
            }
        }
        Ok(())
    }

    fn is_enabled(&self, category: &str) -> bool {
        // Nothing enabled (the usual case: every call logs under logCalls): no string compares.
        self.enabled != [false; LOG_CATEGORIES.len()]
            && LOG_CATEGORIES.iter().zip(self.enabled).any(|((c, _), on)| on && *c == category)
    }

    /// Logs `message` with `status` under `category`.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let always = matches!(status, Status::Error | Status::Fatal) || (status == Status::Warning && self.warnings);
        if !(always || self.is_enabled(category)) {
            return;
        }
        let Some(sink) = &self.sink else { return };
        sink.send(&self.instance_name, status, &to_c_string(category), &to_c_string(message));
    }

    /// Logs an informational model message (category `logModel`).
    pub fn info(&self, message: &str) {
        self.log(Status::Ok, "logModel", message);
    }

    /// Logs a warning (category `logStatusWarning`).
    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, WARNING_CATEGORY, message);
    }
}

/// A C string from any Rust string: interior NULs are replaced, never a reason to fail.
fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).unwrap_or_default()
}
