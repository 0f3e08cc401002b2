//! Knob tables: every numeric setting of a configuration struct declared once, with its unit,
//! description, valid range and tuning search interval. The range checks, the controller
//! FMU's parameters, the `key=value` edits of the examples and the tuner's search space are
//! all derived from the tables next to each struct ([`crate::pid::PID_KNOBS`], ...).

use crate::controller::ControllerConfig;
use crate::error::ConfigError;

/// How the tuner searches a knob.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Search {
    /// Not searched: a design choice, the same for every tune.
    Fixed,
    /// Uniform in [lo, hi].
    Linear(f64, f64),
    /// Log-uniform in [lo, hi], lo > 0.
    Log(f64, f64),
    /// A learning rate on the law's output, searched log-uniformly as the ratio in [lo, hi] of
    /// the adaptation bandwidth it gives (rate / loop gain) to the closing gain: the stability
    /// argument of [`crate::adaptation`] needs learning slower than the loop it corrects, and a
    /// ratio keeps every candidate on that side whatever gains it is paired with.
    RelativeRate(f64, f64),
}

/// One numeric setting of a [`ControllerConfig`].
#[derive(Clone, Copy, Debug)]
pub struct Knob {
    /// Short name: the last part of the FMU parameter name (`kp` in `pid.plain.kp`).
    pub name: &'static str,
    /// Path in the configuration's JSON form (`pid.kp`), also the `key=value` key.
    pub path: &'static str,
    /// In the FMI unit syntax of the FMUs (`m/s2`, `1/s`); empty for dimensionless.
    pub unit: &'static str,
    pub description: &'static str,
    pub min: f64,
    pub max: f64,
    /// True when `min` itself is not allowed (a strictly positive gain).
    pub min_open: bool,
    pub search: Search,
    pub get: fn(&ControllerConfig) -> f64,
    pub set: fn(&mut ControllerConfig, f64),
}

impl Knob {
    pub fn range_text(&self) -> String {
        format!(
            "{}{}, {}]",
            if self.min_open { "(" } else { "[" },
            self.min,
            self.max
        )
    }

    pub fn admits(&self, v: f64) -> bool {
        v.is_finite() && (v > self.min || (!self.min_open && v == self.min)) && v <= self.max
    }

    pub fn check(&self, config: &ControllerConfig) -> Result<(), ConfigError> {
        let value = (self.get)(config);
        if self.admits(value) {
            Ok(())
        } else {
            Err(ConfigError::OutOfRange {
                knob: self.path.to_owned(),
                value,
                range: self.range_text(),
            })
        }
    }

    pub fn is_tuned(&self) -> bool {
        self.search != Search::Fixed
    }
}

/// Declares a [`Knob`] on a field of [`ControllerConfig`]:
/// `knob!("kp", pid.kp, "1/s2", (0.0, 1e4), Log(0.5, 500.0), "description")`; a range written
/// `(> 0.0, max)` excludes its minimum.
macro_rules! knob {
    ($name:literal, $($field:ident).+, $unit:literal, (> $min:expr, $max:expr), $search:expr, $desc:literal) => {
        knob!(@make $name, $($field).+, $unit, $min, $max, true, $search, $desc)
    };
    ($name:literal, $($field:ident).+, $unit:literal, ($min:expr, $max:expr), $search:expr, $desc:literal) => {
        knob!(@make $name, $($field).+, $unit, $min, $max, false, $search, $desc)
    };
    (@make $name:literal, $($field:ident).+, $unit:literal, $min:expr, $max:expr, $open:expr, $search:expr, $desc:literal) => {
        $crate::knob::Knob {
            name: $name,
            path: stringify!($($field).+),
            unit: $unit,
            description: $desc,
            min: $min,
            max: $max,
            min_open: $open,
            search: {
                #[allow(unused_imports)]
                use $crate::knob::Search::*;
                $search
            },
            get: |c| c.$($field).+,
            set: |c, v| c.$($field).+ = v,
        }
    };
}
pub(crate) use knob;

/// Every knob of every table, in a fixed order (general, stages, then each law's).
pub fn all() -> impl Iterator<Item = &'static Knob> {
    [
        crate::controller::GENERAL_KNOBS,
        crate::stages::STAGE_KNOBS,
        crate::pid::PID_KNOBS,
        crate::fuzzy_controller::FUZZY_SURFACE_KNOBS,
        crate::fuzzy_controller::FUZZY_LEARNING_KNOBS,
        crate::fuzzy_controller::FUZZY_DESIGN_KNOBS,
        crate::adrc::ADRC_KNOBS,
        crate::adrc::ADRC_OBSERVER_KNOBS,
        crate::paper_fuzzy::PAPER_KNOBS,
    ]
    .into_iter()
    .flatten()
}

/// The knob at `path` (`"pid.kp"`).
pub fn by_path(path: &str) -> Result<&'static Knob, ConfigError> {
    all()
        .find(|k| k.path == path)
        .ok_or_else(|| ConfigError::UnknownKnob {
            name: path.to_owned(),
            known: all().map(|k| k.path).collect::<Vec<_>>().join(", "),
        })
}
