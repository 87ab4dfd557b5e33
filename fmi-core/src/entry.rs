//! What a boundary needs to instantiate a model without knowing its type, and the safe parts of
//! reading its arguments.

use std::path::PathBuf;
use std::sync::OnceLock;

use crate::instance::{AnyInstance, Instance};
use crate::{DescriptionError, Logger, Model, ModelDescription, describe};

/// Creates an instance of one model type for the interface the function is for.
type Create<I> = fn(String, Logger, Option<PathBuf>) -> I;

/// One model a library can instantiate, found by its GUID (FMI 3.0: its instantiationToken,
/// the same string). Held in the library's `static` list of models, so the description that
/// instantiation compares GUIDs against is built once per process, not once per instance
/// (0.05-0.14 ms a model, docs/benchmarks.md).
#[derive(Debug)]
pub struct ModelEntry {
    describe: fn() -> Result<ModelDescription, DescriptionError>,
    create: Create<Box<dyn AnyInstance>>,
    create_model_exchange: Create<Option<Box<dyn AnyInstance>>>,
    provides_model_exchange: fn() -> bool,
    /// The description, once built without error.
    description: OnceLock<ModelDescription>,
}

impl ModelEntry {
    pub const fn of<M: Model>() -> Self {
        fn create<M: Model>(guid: String, logger: Logger, resources: Option<PathBuf>) -> Box<dyn AnyInstance> {
            Box::new(Instance::<M>::new(guid, logger, resources))
        }
        fn create_model_exchange<M: Model>(
            guid: String,
            logger: Logger,
            resources: Option<PathBuf>,
        ) -> Option<Box<dyn AnyInstance>> {
            Instance::<M>::new_model_exchange(guid, logger, resources).map(|i| Box::new(i) as Box<dyn AnyInstance>)
        }
        fn provides_model_exchange<M: Model>() -> bool {
            M::model_exchange().is_some()
        }
        Self {
            describe: describe::<M>,
            create: create::<M>,
            create_model_exchange: create_model_exchange::<M>,
            provides_model_exchange: provides_model_exchange::<M>,
            description: OnceLock::new(),
        }
    }

    /// The model's description (its GUID, variables, ...).
    pub fn describe(&self) -> Result<ModelDescription, DescriptionError> {
        (self.describe)()
    }

    /// A new instance of the model, in state Instantiated.
    pub fn create(&self, guid: String, logger: Logger, resources: Option<PathBuf>) -> Box<dyn AnyInstance> {
        (self.create)(guid, logger, resources)
    }

    /// Whether the model offers Model Exchange.
    pub fn provides_model_exchange(&self) -> bool {
        (self.provides_model_exchange)()
    }

    /// A new Model Exchange instance, in state Instantiated; `None` when the model is
    /// Co-Simulation only.
    pub fn create_model_exchange(
        &self,
        guid: String,
        logger: Logger,
        resources: Option<PathBuf>,
    ) -> Option<Box<dyn AnyInstance>> {
        (self.create_model_exchange)(guid, logger, resources)
    }

    /// The model's description, built on the first call and kept (an error is not kept: the
    /// next call builds it again and reports it again).
    pub fn description(&self) -> Result<&ModelDescription, DescriptionError> {
        if let Some(description) = self.description.get() {
            return Ok(description);
        }
        let built = self.describe()?;
        Ok(self.description.get_or_init(|| built))
    }

    pub fn guid(&self) -> Result<&str, DescriptionError> {
        self.description().map(|d| d.guid.as_str())
    }
}

/// The text of a caught panic's payload.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".to_string())
}

/// The directory of an `fmuResourceLocation` URI: `file:///p`, `file://localhost/p`,
/// `file:/p`, percent-decoded. Anything else: no resource directory.
pub fn resource_directory(uri: &str) -> Option<PathBuf> {
    let path = uri
        .strip_prefix("file://localhost/")
        .or_else(|| uri.strip_prefix("file:///"))
        .or_else(|| uri.strip_prefix("file:/"))
        .map(|rest| format!("/{rest}"))?;
    let bytes = path.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        match (bytes[i], bytes.get(i + 1).and_then(|&b| hex(b)), bytes.get(i + 2).and_then(|&b| hex(b))) {
            (b'%', Some(hi), Some(lo)) => {
                decoded.push((hi * 16 + lo) as u8);
                i += 3;
            }
            (b, _, _) => {
                decoded.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8(decoded).ok().map(PathBuf::from)
}
