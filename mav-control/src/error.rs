//! The crate's error type: what is wrong with a configuration, named so a user can fix it.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum ConfigError {
    /// A knob outside its range (`range` as text, e.g. "(0, 1000]").
    OutOfRange {
        knob: String,
        value: f64,
        range: String,
    },
    /// An integer code that names no value of an enumeration.
    UnknownCode {
        what: &'static str,
        code: i32,
        allowed: String,
    },
    /// A name that names no value of an enumeration.
    UnknownName {
        what: &'static str,
        name: String,
        allowed: String,
    },
    /// A knob name that no table declares.
    UnknownKnob { name: String, known: String },
    /// A rule between knobs that does not hold.
    Inconsistent(String),
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            ConfigError::OutOfRange { knob, value, range } => {
                write!(f, "{knob} = {value} is outside {range}")
            }
            ConfigError::UnknownCode {
                what,
                code,
                allowed,
            } => write!(f, "{what} = {code} is not one of {allowed}"),
            ConfigError::UnknownName {
                what,
                name,
                allowed,
            } => write!(f, "{what} {name:?} is not one of {allowed}"),
            ConfigError::UnknownKnob { name, known } => {
                write!(f, "unknown setting {name:?}; known: {known}")
            }
            ConfigError::Inconsistent(why) => f.write_str(why),
        }
    }
}

impl std::error::Error for ConfigError {}

impl From<ConfigError> for String {
    fn from(e: ConfigError) -> String {
        e.to_string()
    }
}
