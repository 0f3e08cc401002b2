//! The FMUs' warnings and errors reach fwmav through the fmi crate's logger; this prints them.

/// Prints the FMUs' warnings and errors; what the master holds goes into the error of the call
/// it explains instead (or comes back later).
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, record: &log::Record) {
        if fwmav::master::hold(record) {
            return;
        }
        if self.enabled(record.metadata()) {
            eprintln!(
                "fwmav: {}: {}",
                record.level().as_str().to_lowercase(),
                record.args()
            );
        }
    }
    fn flush(&self) {}
}

static LOGGER: StderrLog = StderrLog;

/// Makes [`StderrLog`] the process's logger.
pub fn install() {
    let _ = log::set_logger(&LOGGER).map(|()| log::set_max_level(log::LevelFilter::Warn));
}
