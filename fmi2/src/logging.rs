//! The importer's `fmi2CallbackLogger` as the core's [`LogSink`].

use std::ffi::CStr;

use fmi_core::{LogSink, Logger, Status};

use crate::types::{fmi2CallbackFunctions, fmi2ComponentEnvironment, fmi2Status, fmi2String, status};

/// The FMI 2.0 `fmi2CallbackLogger` with its componentEnvironment.
#[derive(Debug)]
struct Fmi2Sink {
    callback: unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
    environment: fmi2ComponentEnvironment,
}

// SAFETY: the environment pointer is an opaque token handed back to the importer's own
// callback; the importer owns its thread-safety (FMI: one instance is used by one thread at
// a time). We never dereference it.
#[allow(unsafe_code)]
unsafe impl Send for Fmi2Sink {}

impl LogSink for Fmi2Sink {
    fn send(&self, instance_name: &CStr, s: Status, category: &CStr, message: &CStr) {
        // SAFETY: the callback is the importer's fmi2CallbackLogger; every string is a valid
        // NUL-terminated C string that outlives the call; the format "%s" consumes exactly
        // one `char*` argument, so a '%' inside the message is printed, not interpreted.
        #[allow(unsafe_code)]
        unsafe {
            (self.callback)(
                self.environment,
                instance_name.as_ptr(),
                status(s),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// A logger sending to the importer's callback, if it gave one.
pub(crate) fn logger(callbacks: Option<&fmi2CallbackFunctions>, instance_name: &str, logging_on: bool) -> Logger {
    let sink = callbacks.and_then(|c| {
        let callback = c.logger?;
        Some(Box::new(Fmi2Sink { callback, environment: c.componentEnvironment }) as Box<dyn LogSink>)
    });
    Logger::with_sink(sink, instance_name, logging_on)
}
