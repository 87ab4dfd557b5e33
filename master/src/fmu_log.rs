//! What the FMUs log, on standard error.
//!
//! The `fmi` crate passes every message an FMU sends to its logger callback to the `log`
//! facade, the level from the status (Warning: `Warn`, Error and Fatal: `Error`, OK: `Info`);
//! the target is the instance name for FMI 2.0 (module path `logger`) and the category for
//! FMI 3.0, whose callback has no instance name (module path `fmu`). [`install`] prints
//! warnings and errors as `fmu-master: [controller] warning: message` (FMI 3.0:
//! `[FMU, logStatusWarning]`), so a user sees, for example, a controller's warning about a
//! communication step longer than its sample period. The Python extension
//! does not install it: there the caller owns standard error.

use log::{Level, LevelFilter, Log, Metadata, Record};

struct StderrLog;

impl Log for StderrLog {
    fn enabled(&self, metadata: &Metadata<'_>) -> bool {
        metadata.level() <= Level::Warn
    }

    fn log(&self, record: &Record<'_>) {
        if self.enabled(record.metadata()) {
            let level = if record.level() == Level::Warn { "warning" } else { "error" };
            let source = match record.module_path() {
                Some("fmu") => format!("FMU, {}", record.target()),
                _ => record.target().to_owned(),
            };
            eprintln!("fmu-master: [{source}] {level}: {}", record.args());
        }
    }

    fn flush(&self) {}
}

static STDERR_LOG: StderrLog = StderrLog;

/// Installs the standard-error logger (once per process; a logger set before stays).
pub fn install() {
    if log::set_logger(&STDERR_LOG).is_ok() {
        log::set_max_level(LevelFilter::Warn);
    }
}
