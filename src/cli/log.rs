//! The FMUs' warnings and errors reach fwmav through the fmi crate's logger; this prints them.

use std::collections::BTreeMap;
use std::sync::Mutex;

/// Prints the FMUs' warnings and errors, each distinct line once: a sweep or the benchmark
/// flies thousands of instances that say the same thing (e.g. that wind does not act on the
/// identified model), and [`report_repeats`] counts the rest at the end. What the master holds
/// goes into the error of the call it explains instead (or comes back later).
struct StderrLog {
    /// Every line printed so far, with how often it came again.
    seen: Mutex<BTreeMap<String, u64>>,
}

/// Distinct lines remembered; beyond them every line is printed.
const MAX_SEEN: usize = 1000;

impl log::Log for StderrLog {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, record: &log::Record) {
        if fwmav::master::hold(record) || !self.enabled(record.metadata()) {
            return;
        }
        let line = format!(
            "{}: {}",
            record.level().as_str().to_lowercase(),
            record.args()
        );
        let mut seen = self.seen.lock().unwrap_or_else(|e| e.into_inner());
        match seen.get_mut(&line) {
            Some(repeats) => *repeats += 1,
            None => {
                eprintln!("fwmav: {line}");
                if seen.len() < MAX_SEEN {
                    seen.insert(line, 0);
                }
            }
        }
    }
    fn flush(&self) {}
}

static LOGGER: StderrLog = StderrLog {
    seen: Mutex::new(BTreeMap::new()),
};

/// Makes [`StderrLog`] the process's logger.
pub fn install() {
    let _ = log::set_logger(&LOGGER).map(|()| log::set_max_level(log::LevelFilter::Warn));
}

/// How often each line printed once came again.
pub fn report_repeats() {
    let seen = LOGGER.seen.lock().unwrap_or_else(|e| e.into_inner());
    for (line, repeats) in seen.iter().filter(|(_, n)| **n > 0) {
        let times = if *repeats == 1 { "time" } else { "times" };
        eprintln!("fwmav: {line} [said {repeats} more {times}]");
    }
}
