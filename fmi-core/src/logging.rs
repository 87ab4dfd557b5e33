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

    /// The category's bit in [`Logger`]'s mask of enabled categories.
    const fn bit(self) -> u8 {
        1 << self as u8
    }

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

/// [`Logger`]'s mask with every category enabled.
const ALL_CATEGORIES: u8 = (1 << LogCategory::ALL.len()) - 1;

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
///
/// [`Logger::log`] is inlined: with the message's category off it costs one test of a bit
/// mask (every FMI call logs itself under `logCalls`), and only a message that is sent is
/// converted and handed to the sink.
#[derive(Debug)]
pub struct Logger {
    sink: Option<Box<dyn LogSink>>,
    instance_name: CString,
    /// Bit `category as u8` set: the category is enabled.
    enabled: u8,
    warnings: bool,
}

impl Logger {
    /// A logger sending to `sink` (none: messages are dropped), all categories on or off.
    pub fn with_sink(sink: Option<Box<dyn LogSink>>, instance_name: &str, logging_on: bool) -> Self {
        Self {
            sink,
            instance_name: to_c_string(instance_name),
            enabled: if logging_on { ALL_CATEGORIES } else { 0 },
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
            self.enabled = if on { ALL_CATEGORIES } else { 0 };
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
            if on {
                self.enabled |= category.bit();
            } else {
                self.enabled &= !category.bit();
            }
            if category == LogCategory::StatusWarning {
                self.warnings = on;
            }
        }
        Ok(())
    }

    /// Logs `message` with `status` under `category`.
    #[inline]
    pub fn log(&self, status: Status, category: LogCategory, message: &str) {
        if self.sends(status, category) {
            self.send(status, category, message);
        }
    }

    /// Whether a message of `status` under `category` goes to the importer (see [`Logger`]).
    #[inline]
    fn sends(&self, status: Status, category: LogCategory) -> bool {
        match status {
            Status::Error | Status::Fatal => true,
            Status::Warning if self.warnings => true,
            _ => self.enabled & category.bit() != 0,
        }
    }

    /// The slow path of [`Self::log`]: out of line, so the inlined check stays small.
    #[inline(never)]
    fn send(&self, status: Status, category: LogCategory, message: &str) {
        let Some(sink) = &self.sink else { return };
        sink.send(&self.instance_name, status, category.name(), &to_c_string(message));
    }

    /// Logs an informational model message (category `logModel`).
    #[inline]
    pub fn info(&self, message: &str) {
        self.log(Status::Ok, LogCategory::Model, message);
    }

    /// Logs a warning (category `logStatusWarning`).
    #[inline]
    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, LogCategory::StatusWarning, message);
    }
}

/// A C string from any Rust string: interior NULs are replaced, never a reason to fail.
fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rule of [`Logger`]'s doc, written out independently of the mask.
    fn rule(status: Status, category: LogCategory, enabled: &[LogCategory], warnings: bool) -> bool {
        matches!(status, Status::Error | Status::Fatal)
            || (status == Status::Warning && warnings)
            || enabled.contains(&category)
    }

    #[test]
    fn the_mask_sends_exactly_what_the_rule_says() {
        use LogCategory::*;
        let statuses = [Status::Ok, Status::Warning, Status::Discard, Status::Error, Status::Fatal, Status::Pending];
        // (loggingOn at instantiation, SetDebugLogging(on, categories)) -> enabled, warnings
        type Setting = (bool, Option<(bool, &'static [&'static str])>, &'static [LogCategory], bool);
        let settings: [Setting; 6] = [
            (false, None, &[], true),
            (true, None, &LogCategory::ALL, true),
            (
                true,
                Some((false, &["logCalls"])),
                &[StatusWarning, StatusDiscard, StatusError, StatusFatal, Model],
                true,
            ),
            (
                true,
                Some((false, &["logStatusWarning", "logModel"])),
                &[StatusDiscard, StatusError, StatusFatal, Calls],
                false,
            ),
            (false, Some((true, &["logCalls"])), &[Calls], true),
            (true, Some((false, &[])), &[], false),
        ];
        for (logging_on, switch, enabled, warnings) in settings {
            let mut logger = Logger::with_sink(None, "test", logging_on);
            if let Some((on, categories)) = switch {
                logger.set_debug_logging(on, categories).unwrap();
            }
            for status in statuses {
                for category in LogCategory::ALL {
                    assert_eq!(
                        logger.sends(status, category),
                        rule(status, category, enabled, warnings),
                        "loggingOn {logging_on}, {switch:?}: {status:?} {category:?}"
                    );
                }
            }
        }
    }
}
