//! Logging through the importer's callback, with declared categories.

use std::ffi::{CStr, CString};

use crate::Status;

/// The log categories declared in modelDescription.xml and accepted by SetDebugLogging.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogCategory {
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    Calls,
    Model,
}

impl LogCategory {
    /// Every category, in the order of modelDescription.xml.
    pub const ALL: [LogCategory; 6] = [
        LogCategory::StatusWarning,
        LogCategory::StatusDiscard,
        LogCategory::StatusError,
        LogCategory::StatusFatal,
        LogCategory::Calls,
        LogCategory::Model,
    ];

    /// The name in modelDescription.xml and in log messages.
    pub const fn name(self) -> &'static CStr {
        match self {
            LogCategory::StatusWarning => c"logStatusWarning",
            LogCategory::StatusDiscard => c"logStatusDiscard",
            LogCategory::StatusError => c"logStatusError",
            LogCategory::StatusFatal => c"logStatusFatal",
            LogCategory::Calls => c"logCalls",
            LogCategory::Model => c"logModel",
        }
    }

    pub const fn description(self) -> &'static str {
        match self {
            LogCategory::StatusWarning => "Warnings",
            LogCategory::StatusDiscard => "Discarded calls",
            LogCategory::StatusError => "Errors: illegal calls, bad arguments, model failures",
            LogCategory::StatusFatal => "Fatal errors: the instance is unusable",
            LogCategory::Calls => "Every FMI function call with its arguments",
            LogCategory::Model => "Messages from the model",
        }
    }

    /// The category named `name` (as SetDebugLogging passes it).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name().to_bytes() == name.as_bytes())
    }
}

/// `(name, description)` of every category, for the description writers.
pub const LOG_CATEGORIES: [(&str, &str); 6] = {
    let mut out = [("", ""); 6];
    let mut i = 0;
    while i < out.len() {
        let category = LogCategory::ALL[i];
        out[i] = (
            match category.name().to_str() {
                Ok(name) => name,
                Err(_) => "",
            },
            category.description(),
        );
        i += 1;
    }
    out
};

/// The importer's log callback behind one standard's ABI (each boundary crate has its own), so
/// model code logs through [`Logger`] whichever standard it is exported to.
pub trait LogSink: Send + std::fmt::Debug {
    /// Hands one message to the importer. `status` is the standard-neutral [`Status`].
    fn send(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr);
}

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
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), crate::UnknownLogCategory> {
        if categories.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            self.warnings = on;
            return Ok(());
        }
        let mut chosen = Vec::with_capacity(categories.len());
        for name in categories {
            match LogCategory::from_name(name) {
                Some(category) => chosen.push(category),
                None => return Err(crate::UnknownLogCategory { name: name.to_string() }),
            }
        }
        for category in chosen {
            self.enabled[category as usize] = on;
            if category == LogCategory::StatusWarning {
                self.warnings = on;
            }
        }
        Ok(())
    }

    /// Logs `message` with `status` under `category`.
    pub fn log(&self, status: Status, category: LogCategory, message: &str) {
        let always = matches!(status, Status::Error | Status::Fatal) || (status == Status::Warning && self.warnings);
        if !(always || self.enabled[category as usize]) {
            return;
        }
        let Some(sink) = &self.sink else { return };
        sink.send(&self.instance_name, status, category.name(), &to_c_string(message));
    }

    /// Logs an informational model message (category `logModel`).
    pub fn info(&self, message: &str) {
        self.log(Status::Ok, LogCategory::Model, message);
    }

    /// Logs a warning (category `logStatusWarning`).
    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, LogCategory::StatusWarning, message);
    }
}

/// A C string from any Rust string: interior NULs are replaced, never a reason to fail.
fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).unwrap_or_default()
}
