//! Status values and the error type that model and layer code return instead of raw statuses.

use crate::LogCategory;

/// The status of a call, as a Rust enum. Each boundary converts it to its C value in one place
/// (`fmi2::types::status`, `fmi3::types::status`).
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
/// (reported as Error, the instance goes to the Error state). Its message is logged as is.
///
/// Each model crate has its own error enum and a `From` impl into [`ModelError::Model`], so
/// that `?` works in the model's `Model` methods.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The model's own typed error.
    #[error(transparent)]
    Model(Box<dyn std::error::Error + Send + Sync + 'static>),
    /// A one-off message of code that has no error type of its own.
    #[error("{0}")]
    Message(String),
}

impl ModelError {
    /// A one-off message ([`ModelError::Message`]); model crates use their typed errors.
    pub fn new(message: impl Into<String>) -> Self {
        Self::Message(message.into())
    }

    /// Wraps a model's typed error ([`ModelError::Model`]).
    pub fn model(error: impl std::error::Error + Send + Sync + 'static) -> Self {
        Self::Model(Box::new(error))
    }
}

/// The names given to `SetDebugLogging` include one that is not a log category.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown log category '{name}' (known: {})", known_log_categories())]
pub struct UnknownLogCategory {
    pub name: String,
}

fn known_log_categories() -> String {
    crate::logging::LOG_CATEGORIES.iter().map(|(c, _)| *c).collect::<Vec<_>>().join(", ")
}

/// A failed FMI call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    pub status: Status,
    pub message: String,
}

impl Fault {
    /// An Error with `message` (a text or a typed error's message).
    pub fn error(message: impl std::fmt::Display) -> Self {
        Self { status: Status::Error, message: message.to_string() }
    }
    pub fn discard(message: impl std::fmt::Display) -> Self {
        Self { status: Status::Discard, message: message.to_string() }
    }
}

impl From<ModelError> for Fault {
    fn from(e: ModelError) -> Self {
        Fault::error(e)
    }
}

/// Result of every safe FMI operation.
pub type FmiResult<T = ()> = Result<T, Fault>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_pass_through_to_the_fault() {
        let unknown = UnknownLogCategory { name: "logNope".into() };
        assert_eq!(
            Fault::error(&unknown).message,
            "unknown log category 'logNope' (known: logStatusWarning, logStatusDiscard, logStatusError, \
             logStatusFatal, logCalls, logModel)"
        );
        #[derive(Debug, thiserror::Error)]
        #[error("model says {0}")]
        struct Typed(u8);
        let fault = Fault::from(ModelError::model(Typed(7)));
        assert_eq!((fault.status, fault.message.as_str()), (Status::Error, "model says 7"));
        assert_eq!(Fault::from(ModelError::new("plain")).message, "plain");
    }
}
