use std::fmt;

/// Everything that can go wrong in this crate; the message names the offending setting or field.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A setting that can never work (c < 2, m <= 1, tol <= 0, ...).
    InvalidSetting(String),
    /// Data that cannot be used (empty, non-finite, too short for the lags).
    InvalidData(String),
    /// Shapes that do not fit together.
    Dimension(String),
    /// A numerical breakdown (overflow, a failed factorisation).
    Numerical(String),
    /// A model file that is malformed, of another format or version, or inconsistent.
    Format(String),
    /// Reading or writing a file failed.
    Io(String),
}

pub type Result<T> = std::result::Result<T, Error>;

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidSetting(m) => write!(f, "invalid setting: {m}"),
            Error::InvalidData(m) => write!(f, "invalid data: {m}"),
            Error::Dimension(m) => write!(f, "dimension mismatch: {m}"),
            Error::Numerical(m) => write!(f, "numerical failure: {m}"),
            Error::Format(m) => write!(f, "model file: {m}"),
            Error::Io(m) => write!(f, "i/o: {m}"),
        }
    }
}

impl std::error::Error for Error {}

pub(crate) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(p) => Err(Error::InvalidData(format!(
            "{what} holds a non-finite value ({}) at flat index {p}",
            values[p]
        ))),
    }
}
