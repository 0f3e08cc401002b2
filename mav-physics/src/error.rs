//! The crate's error type: a parameter set that cannot fly, or a step that cannot be taken,
//! named so that a user can fix it.

/// Everything [`crate::PlantParams::validate`], [`crate::Plant::new`] and
/// [`crate::Plant::step`] refuse.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PhysicsError {
    #[error("parameter `{name}` is not finite ({value})")]
    NonFiniteParameter { name: &'static str, value: f64 },
    #[error("parameter `{name}` = {value} {unit} is outside [{min}, {max}]")]
    ParameterOutOfRange {
        name: &'static str,
        value: f64,
        unit: &'static str,
        min: f64,
        max: f64,
    },
    /// A switch or code parameter with a value that names nothing (`allowed` as text).
    #[error("parameter `{name}` = {value} must be {allowed}")]
    UnknownCode {
        name: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// A rule between parameters that does not hold; the message names both.
    #[error("{0}")]
    Inconsistent(String),
    #[error("step size h = {h} must be finite and >= 0")]
    InvalidStep { h: f64 },
    #[error("step size h = {h} s needs {substeps} sub-steps of {h_max} s; use smaller steps")]
    TooManySubsteps { h: f64, substeps: f64, h_max: f64 },
    #[error("input `{name}`[{index}] = {value} is not finite; state kept")]
    NonFiniteInput {
        name: &'static str,
        index: usize,
        value: f64,
    },
    #[error("state became non-finite during the step from t = {t} s; state kept")]
    Diverged { t: f64 },
}

/// For callers whose own errors are still text (the FMU adapters hand a message to the FMI
/// layer), so that `?` keeps working there.
impl From<PhysicsError> for String {
    fn from(e: PhysicsError) -> String {
        e.to_string()
    }
}
