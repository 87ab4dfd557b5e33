//! Status values and the error type that model and layer code return instead of raw statuses.

use crate::LogCategory;

/// The status of a call, as a Rust enum. Each boundary converts it to its C value in one place
/// (`fmi2::ffi::status`, `fmi3::ffi::status`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
}

impl Status {
    /// The log category under which messages of this status are reported.
    pub const fn log_category(self) -> LogCategory {
        match self {
            Status::Ok | Status::Pending => LogCategory::Model,
            Status::Warning => LogCategory::StatusWarning,
            Status::Discard => LogCategory::StatusDiscard,
            Status::Error => LogCategory::StatusError,
            Status::Fatal => LogCategory::StatusFatal,
        }
    }
}

/// An error raised by model code: the simulation of this instance cannot continue
/// (reported as Error, the instance goes to the Error state).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError(pub String);

impl ModelError {
    pub fn new(message: impl Into<String>) -> Self {
        Self(message.into())
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ModelError {}

impl From<String> for ModelError {
    fn from(message: String) -> Self {
        Self(message)
    }
}

/// A failed FMI call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    pub status: Status,
    pub message: String,
}

impl Fault {
    pub fn error(message: impl Into<String>) -> Self {
        Self { status: Status::Error, message: message.into() }
    }
    pub fn discard(message: impl Into<String>) -> Self {
        Self { status: Status::Discard, message: message.into() }
    }
}

impl From<ModelError> for Fault {
    fn from(e: ModelError) -> Self {
        Fault::error(e.0)
    }
}

/// Result of every safe FMI operation.
pub type FmiResult<T = ()> = Result<T, Fault>;
