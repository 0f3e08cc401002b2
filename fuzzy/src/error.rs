/// Everything that can go wrong in this crate; the message names the offending setting or field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A setting that can never work (c < 2, m <= 1, tol <= 0, ...).
    #[error("invalid setting: {0}")]
    InvalidSetting(String),
    /// Data that cannot be used (empty, non-finite, too short for the lags).
    #[error("invalid data: {0}")]
    InvalidData(String),
    /// Shapes that do not fit together.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// A numerical breakdown (overflow, a failed factorisation).
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A model file that is malformed, of another format or version, or inconsistent.
    #[error("model file: {0}")]
    Format(String),
    /// Reading or writing a file failed.
    #[error("i/o: {0}")]
    Io(String),
}

pub type Result<T> = std::result::Result<T, Error>;

pub(crate) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(p) => Err(Error::InvalidData(format!(
            "{what} holds a non-finite value ({}) at flat index {p}",
            values[p]
        ))),
    }
}
