//! The crate's error type: what is wrong with a configuration or the tuned-gains table, named
//! so a user can fix it.

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A knob outside its range (`range` as text, e.g. "(0, 1000]").
    #[error("{knob} = {value} is outside {range}")]
    OutOfRange {
        knob: String,
        value: f64,
        range: String,
    },
    /// An integer code that names no value of an enumeration.
    #[error("{what} = {code} is not one of {allowed}")]
    UnknownCode {
        what: &'static str,
        code: i32,
        allowed: String,
    },
    /// A name that names no value of an enumeration.
    #[error("{what} {name:?} is not one of {allowed}")]
    UnknownName {
        what: &'static str,
        name: String,
        allowed: String,
    },
    /// A knob name that no table declares.
    #[error("unknown setting {name:?}; known: {known}")]
    UnknownKnob { name: String, known: String },
    /// A rule between knobs that does not hold.
    #[error("{0}")]
    Inconsistent(String),
    /// A tuned-gains table that is not JSON of its schema.
    #[error("{0}")]
    TableSyntax(String),
    /// A tuned-gains table of another format or version.
    #[error("format {found_format:?} version {found_version} is not {format:?} version {version}", format = crate::tuned::FORMAT, version = crate::tuned::VERSION)]
    TableFormat {
        found_format: String,
        found_version: u32,
    },
    /// A tuned run whose configuration does not validate.
    #[error("{law}/{plumbing}: {error}")]
    TunedRun {
        law: crate::Law,
        plumbing: crate::Plumbing,
        error: Box<ConfigError>,
    },
}

/// For callers whose own errors are still text (the FMU adapters, the examples' argument
/// parsing), so that `?` keeps working there.
impl From<ConfigError> for String {
    fn from(e: ConfigError) -> String {
        e.to_string()
    }
}
