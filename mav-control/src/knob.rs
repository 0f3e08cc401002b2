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

    /// The search variable: the value itself, or for a relative rate the ratio
    /// rate / (closing gain x loop gain) (see [`Search::RelativeRate`]).
    fn search_variable(&self, c: &ControllerConfig) -> f64 {
        let v = (self.get)(c);
        match self.search {
            Search::RelativeRate(..) => v / (c.closing_gain() * c.loop_gain()),
            _ => v,
        }
    }

    /// Where the knob's value in `c` lies in its search interval, mapped to [0, 1] (0 for a
    /// fixed knob).
    pub fn search_point(&self, c: &ControllerConfig) -> f64 {
        let v = self.search_variable(c);
        let u = match self.search {
            Search::Fixed => 0.0,
            Search::Linear(lo, hi) => (v - lo) / (hi - lo),
            Search::Log(lo, hi) | Search::RelativeRate(lo, hi) => {
                (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
            }
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Sets the knob to the point `u` of its search interval (a fixed knob is left alone); a
    /// relative rate after the gains it is relative to (the tuner's space keeps them last).
    pub fn set_search_point(&self, c: &mut ControllerConfig, u: f64) {
        let u = u.clamp(0.0, 1.0);
        let log = |lo: f64, hi: f64| (lo.ln() + u * (hi.ln() - lo.ln())).exp();
        let v = match self.search {
            Search::Fixed => return,
            Search::Linear(lo, hi) => lo + u * (hi - lo),
            Search::Log(lo, hi) => log(lo, hi),
            Search::RelativeRate(lo, hi) => log(lo, hi) * c.closing_gain() * c.loop_gain(),
        };
        (self.set)(c, v);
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

/// Every knob of every table, in a fixed order (general, stages, each law's, then the
/// attitude hold's).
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
        crate::attitude::ATTITUDE_KNOBS,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The value at a knob's path in the configuration's JSON form.
    fn at(json: &serde_json::Value, path: &str) -> Option<f64> {
        path.split('.').fold(json, |v, key| &v[key]).as_f64()
    }

    #[test]
    fn every_knob_is_the_setting_at_its_json_path_and_set_checks_its_range() {
        let config = ControllerConfig::default();
        let json = serde_json::to_value(&config).unwrap();
        for k in all() {
            assert_eq!(at(&json, k.path), Some((k.get)(&config)), "{}", k.path);
            let inside = if k.admits(1.0) { 1.0 } else { k.max };
            let mut c = config.clone();
            c.set(k.path, inside).unwrap();
            assert_eq!(at(&serde_json::to_value(&c).unwrap(), k.path), Some(inside));
            for outside in [f64::NAN, k.max * 2.0 + 1.0] {
                let e = c.set(k.path, outside).unwrap_err().to_string();
                assert!(e.contains(k.path), "{e}");
            }
        }
        let names: Vec<&str> = all().map(|k| k.path).collect();
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "a path declared twice");
    }
}
