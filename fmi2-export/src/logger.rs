//! Messages to the master's logger, filtered by fmi2SetDebugLogging.

use crate::description::LOG_CATEGORIES;
use crate::Status;

/// Where messages go: the master's C callback, or a closure in tests.
pub type Sink = Box<dyn Fn(Status, &str, &str) + Send>;

pub struct Logger {
    sink: Option<Sink>,
    debug_on: bool,
    /// Bit i enables `LOG_CATEGORIES[i]`.
    enabled: u32,
}

const ALL: u32 = (1 << LOG_CATEGORIES.len()) - 1;

/// The `logStatus*` categories, which report returned problems rather than debug detail.
fn problems() -> u32 {
    LOG_CATEGORIES
        .iter()
        .enumerate()
        .filter(|(_, (name, _))| name.starts_with("logStatus"))
        .fold(0, |mask, (i, _)| mask | 1 << i)
}

fn bit(category: &str) -> Option<u32> {
    LOG_CATEGORIES
        .iter()
        .position(|(name, _)| *name == category)
        .map(|i| 1 << i)
}

impl Logger {
    pub fn new(sink: Option<Sink>, debug_on: bool) -> Self {
        Logger {
            sink,
            debug_on,
            enabled: ALL,
        }
    }

    /// Cheap test before formatting a debug message on a hot path.
    pub fn debug_on(&self) -> bool {
        self.debug_on
    }

    /// Problems (warning and worse) always reach the master: a user needs to see why a call
    /// failed even with debug logging off. Debug categories need logging on and the category.
    pub fn enabled(&self, category: &str) -> bool {
        let Some(b) = bit(category) else { return false };
        let on = self.enabled & b != 0;
        if b & problems() != 0 {
            on
        } else {
            self.debug_on && on
        }
    }

    pub fn log(&self, status: Status, category: &str, message: &str) {
        if let Some(sink) = &self.sink {
            if self.enabled(category) {
                sink(status, category, message);
            }
        }
    }

    /// The status category a message about a returned status belongs to.
    pub fn status_category(status: Status) -> &'static str {
        match status {
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
            _ => "logEvents",
        }
    }

    /// fmi2SetDebugLogging: with no categories, switch all; otherwise switch the named ones.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.debug_on = on;
            self.enabled = ALL;
            return Ok(());
        }
        let mut mask = 0;
        for c in categories {
            mask |= bit(c).ok_or_else(|| {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                format!("unknown log category {c:?}; declared: {}", known.join(", "))
            })?;
        }
        if on {
            // Naming debug categories selects exactly those; problem categories stay as they were.
            self.debug_on = true;
            self.enabled = (self.enabled & problems()) | mask;
        } else {
            self.enabled &= !mask;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    fn capture() -> (Logger, Arc<Mutex<Vec<String>>>) {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let s = seen.clone();
        let sink: Sink =
            Box::new(move |_, cat, msg| s.lock().unwrap().push(format!("{cat}: {msg}")));
        (Logger::new(Some(sink), false), seen)
    }

    #[test]
    fn errors_pass_with_logging_off_and_debug_does_not() {
        let (log, seen) = capture();
        log.log(Status::Error, "logStatusError", "bad");
        log.log(Status::Ok, "logCalls", "fmi2DoStep");
        assert_eq!(
            *seen.lock().unwrap(),
            vec!["logStatusError: bad".to_string()]
        );
    }

    #[test]
    fn named_categories_select_debug_output() {
        let (mut log, seen) = capture();
        log.set_debug_logging(true, &["logEvents"]).unwrap();
        log.log(Status::Ok, "logCalls", "hidden");
        log.log(Status::Ok, "logEvents", "shown");
        assert_eq!(*seen.lock().unwrap(), vec!["logEvents: shown".to_string()]);
        assert!(log.set_debug_logging(true, &["logNothing"]).is_err());
    }
}
