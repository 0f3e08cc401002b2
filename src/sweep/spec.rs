//! Sweep specifications (TOML): fixed settings, grid axes (every combination) and zipped axes
//! (varied together), checked against the FMUs' variable tables before any run.
//!
//! ```toml
//! duration = 40.0
//! [fixed]
//! "plant.model" = 0
//! [grid]
//! law = ["pid", "adaptive_fuzzy", "fixed_fuzzy"]
//! reference = [1, 2, 3]
//! [zip]
//! "plant.mass" = [0.036, 0.040, 0.044]
//! "plant.flap_frequency" = [21.0, 22.0, 23.0]
//! ```
//!
//! Keys: `scenario` (a label with no effect on the run, to pair runs); `law` (adaptive_fuzzy, pid, fixed_fuzzy, adrc, paper_fuzzy; default adaptive_fuzzy)
//! and `plumbing` (plain, shared; default shared); `gains_rank` (0 = the shipped gains, k =
//! the k-th next seed's tune); `reference` (1..6, the paper's, or a path to a `t,z` CSV file,
//! relative to the spec) or a shape fed to `altitude_ref`: `reference.shape` = "step"
//! (`reference.start` until `reference.time`, then `reference.end`), "ramp" (from
//! `reference.start` at `reference.time` to `reference.end` over `reference.duration`),
//! "sine" or "square" (`reference.offset` + `reference.amplitude` at `reference.frequency`);
//! `plant.NAME` and `controller.NAME` for any parameter of the FMUs (a Boolean as `true` or
//! `false`, an Enumeration as its number); `disturbance.payload`
//! (kg) at `disturbance.payload_time` (s); `disturbance.gust` (m/s, a 1-cosine gust of wind
//! along `disturbance.gust_axis`, "x", "y" or "z", world NED, default "x") at
//! `disturbance.gust_time` (s) lasting `disturbance.gust_duration` (s); `noise.altitude` (m,
//! standard deviation of Gaussian noise on the altitude the controller sees) with
//! `noise.seed`; `master.step` (s, the communication step, default the spec's `step`).

use anyhow::anyhow;
use fmi2_export::{Causality, Description, VarType};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// A setting's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Number(f64),
    Text(String),
    /// A Boolean parameter's value (`true`/`false` in the TOML).
    Switch(bool),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Value::Number(x) => write!(f, "{x}"),
            Value::Text(s) => write!(f, "{s}"),
            Value::Switch(b) => write!(f, "{b}"),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    #[serde(default = "default_duration")]
    duration: f64,
    #[serde(default = "default_step")]
    step: f64,
    #[serde(default)]
    fixed: BTreeMap<String, toml::Value>,
    #[serde(default)]
    grid: toml::Table,
    #[serde(default)]
    zip: toml::Table,
}

fn default_duration() -> f64 {
    40.0
}

fn default_step() -> f64 {
    0.01
}

/// The most runs one spec may ask for.
pub const MAX_RUNS: usize = 1_000_000;

/// A checked spec, expanded into runs.
#[derive(Clone, Debug)]
pub struct Spec {
    pub duration: f64,
    pub step: f64,
    /// The varied keys, in the order of the CSV columns: grid keys, then zip keys.
    pub axes: Vec<String>,
    /// One map per run: every key (fixed and varied) to its value.
    pub runs: Vec<BTreeMap<String, Value>>,
    /// Directory that relative reference files are taken from.
    pub base: PathBuf,
}

/// Keys with a value of their own kind (checked by name below).
const NAMED: [&str; 8] = [
    "scenario",
    "law",
    "plumbing",
    "gains_rank",
    "reference",
    "reference.shape",
    "disturbance.gust_axis",
    "noise.seed",
];

/// Keys holding a number >= 0.
const NON_NEGATIVE: [&str; 8] = [
    "disturbance.payload",
    "disturbance.payload_time",
    "disturbance.gust",
    "disturbance.gust_time",
    "disturbance.gust_duration",
    "noise.altitude",
    "reference.time",
    "reference.duration",
];

/// Keys holding any finite number.
const NUMBERS: [&str; 6] = [
    "reference.start",
    "reference.end",
    "reference.amplitude",
    "reference.frequency",
    "reference.offset",
    "master.step",
];

/// The reference shapes `reference.shape` takes.
pub const SHAPES: [&str; 4] = ["step", "ramp", "sine", "square"];

fn convert(key: &str, v: &toml::Value) -> anyhow::Result<Value> {
    match v {
        toml::Value::Integer(i) => Ok(Value::Number(*i as f64)),
        toml::Value::Float(x) if x.is_finite() => Ok(Value::Number(*x)),
        toml::Value::String(s) => Ok(Value::Text(s.clone())),
        toml::Value::Boolean(b) => Ok(Value::Switch(*b)),
        other => Err(anyhow!(
            "{key}: {other} is not a number, a string or a Boolean"
        )),
    }
}

/// Is `value` acceptable for `key`? FMU parameters are checked against their declarations.
fn check(
    key: &str,
    value: &Value,
    plant: &Description,
    controller: &Description,
) -> anyhow::Result<()> {
    let num = |v: &Value| match v {
        Value::Number(x) => Ok(*x),
        other => Err(anyhow!("{key} = {other}: expected a number")),
    };
    match key {
        "law" => match value {
            Value::Text(s) => mav_control::Law::from_slug(s)
                .map(|_| ())
                .map_err(Into::into),
            _ => Err(anyhow!(
                "law = {value}: use a name ({})",
                mav_control::Law::allowed()
            )),
        },
        "plumbing" => match value {
            Value::Text(s) => mav_control::Plumbing::from_slug(s)
                .map(|_| ())
                .map_err(Into::into),
            _ => Err(anyhow!(
                "plumbing = {value}: use a name ({})",
                mav_control::Plumbing::allowed()
            )),
        },
        "scenario" => {
            let x = num(value)?;
            (x >= 0.0 && x.fract() == 0.0)
                .then_some(())
                .ok_or_else(|| anyhow!("scenario = {x}: a label, a non-negative integer"))
        }
        "gains_rank" => {
            let x = num(value)?;
            (x >= 0.0 && x.fract() == 0.0)
                .then_some(())
                .ok_or_else(|| anyhow!("gains_rank = {x}: 0 (shipped) or a seed's rank 1, 2, ..."))
        }
        "reference.shape" => match value {
            Value::Text(s) if SHAPES.contains(&s.as_str()) => Ok(()),
            _ => Err(anyhow!(
                "reference.shape = {value}: use one of {}",
                SHAPES.join(", ")
            )),
        },
        "reference" => match value {
            Value::Number(x) if (1.0..=6.0).contains(x) && x.fract() == 0.0 => Ok(()),
            Value::Text(_) => Ok(()),
            _ => Err(anyhow!(
                "reference = {value}: use 1..6 (the paper's) or a CSV file path"
            )),
        },
        "disturbance.gust_axis" => match value {
            Value::Text(a) if ["x", "y", "z"].contains(&a.as_str()) => Ok(()),
            _ => Err(anyhow!(
                "disturbance.gust_axis = {value}: use \"x\", \"y\" or \"z\" (world NED axes)"
            )),
        },
        "noise.seed" => {
            let x = num(value)?;
            (x >= 0.0 && x.fract() == 0.0)
                .then_some(())
                .ok_or_else(|| anyhow!("noise.seed = {x}: a non-negative integer"))
        }
        k if NON_NEGATIVE.contains(&k) => {
            let x = num(value)?;
            (x >= 0.0)
                .then_some(())
                .ok_or_else(|| anyhow!("{k} = {x} must be >= 0"))
        }
        k if NUMBERS.contains(&k) => num(value).map(|_| ()),
        k if NAMED.contains(&k) => unreachable!("{k} is matched by name above"),
        _ => {
            let known = "law, plumbing, gains_rank, reference, reference.*, plant.NAME, controller.NAME, disturbance.*, noise.* or master.step";
            let (fmu, name) = key
                .split_once('.')
                .ok_or_else(|| anyhow!("unknown key {key:?}: use {known}"))?;
            let d = match fmu {
                "plant" => plant,
                "controller" => controller,
                _ => return Err(anyhow!("unknown key {key:?}: use {known}")),
            };
            let v = d
                .variable_by_name(name)
                .filter(|v| v.causality == Causality::Parameter)
                .ok_or_else(|| {
                    anyhow!(
                        "unknown key {key:?}: {} has no parameter {name:?}",
                        d.model_identifier()
                    )
                })?;
            if fmu == "controller" && ["law", "plumbing", "reference"].contains(&name) {
                return Err(anyhow!("{key}: use the key {name:?} instead"));
            }
            match (v.var_type, value) {
                (VarType::String, Value::Text(_)) | (VarType::Boolean, Value::Switch(_)) => Ok(()),
                // What the FMU's set call would refuse (a range, an Enumeration's items),
                // refused before the sweep, in its words.
                (VarType::Real, Value::Number(x)) => {
                    v.admits(*x).map_err(|e| anyhow!("{key}: {e}"))
                }
                (VarType::Integer, Value::Number(x)) if x.fract() == 0.0 => {
                    v.admits(*x).map_err(|e| anyhow!("{key}: {e}"))
                }
                _ => Err(anyhow!(
                    "{key} = {value}: expected a {}",
                    v.var_type.xml_name()
                )),
            }
        }
    }
}

fn list(key: &str, v: &toml::Value) -> anyhow::Result<Vec<Value>> {
    let items = v
        .as_array()
        .ok_or_else(|| anyhow!("{key}: expected a list of values"))?;
    if items.is_empty() {
        return Err(anyhow!("{key}: the list is empty"));
    }
    items.iter().map(|x| convert(key, x)).collect()
}

impl Spec {
    pub fn load(
        path: &Path,
        plant: &Description,
        controller: &Description,
    ) -> anyhow::Result<Spec> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow!("cannot read spec {}: {e}", path.display()))?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Spec::parse(&text, base, plant, controller)
            .map_err(|e| anyhow!("spec {}: {e}", path.display()))
    }

    pub fn parse(
        text: &str,
        base: PathBuf,
        plant: &Description,
        controller: &Description,
    ) -> anyhow::Result<Spec> {
        let raw: RawSpec = toml::from_str(text)?;
        if !(raw.duration.is_finite() && raw.duration > 0.0) {
            return Err(anyhow!("duration = {} must be > 0", raw.duration));
        }
        if !(raw.step.is_finite() && raw.step > 0.0 && raw.step <= raw.duration) {
            return Err(anyhow!(
                "step = {} must be > 0 and at most the duration",
                raw.step
            ));
        }
        let mut fixed = BTreeMap::new();
        for (k, v) in &raw.fixed {
            let value = convert(k, v)?;
            check(k, &value, plant, controller)?;
            fixed.insert(k.clone(), value);
        }
        let mut axes = Vec::new();
        let mut grid: Vec<(String, Vec<Value>)> = Vec::new();
        for (k, v) in &raw.grid {
            let values = list(&format!("grid.{k}"), v)?;
            for value in &values {
                check(k, value, plant, controller)?;
            }
            grid.push((k.clone(), values));
        }
        let mut zip: Vec<(String, Vec<Value>)> = Vec::new();
        for (k, v) in &raw.zip {
            let values = list(&format!("zip.{k}"), v)?;
            for value in &values {
                check(k, value, plant, controller)?;
            }
            if let Some((k0, v0)) = zip.first() {
                if v0.len() != values.len() {
                    return Err(anyhow!("zip.{k} has {} values but zip.{k0} has {}: zipped lists must be equally long", values.len(), v0.len()));
                }
            }
            zip.push((k.clone(), values));
        }
        for (k, _) in grid.iter().chain(&zip) {
            if fixed.contains_key(k) || axes.contains(k) {
                return Err(anyhow!(
                    "{k} is given more than once (in fixed, grid or zip)"
                ));
            }
            axes.push(k.clone());
        }
        let zip_len = zip.first().map_or(1, |(_, v)| v.len());
        let total = grid
            .iter()
            .try_fold(zip_len, |n, (_, v)| n.checked_mul(v.len()))
            .filter(|n| *n <= MAX_RUNS)
            .ok_or_else(|| anyhow!("the grid asks for more than {MAX_RUNS} runs"))?;
        let mut runs = Vec::with_capacity(total);
        for index in 0..total {
            let mut run = fixed.clone();
            let mut rest = index;
            for (k, values) in grid.iter().rev() {
                run.insert(k.clone(), values[rest % values.len()].clone());
                rest /= values.len();
            }
            for (k, values) in &zip {
                run.insert(k.clone(), values[rest].clone());
            }
            runs.push(run);
        }
        let spec = Spec {
            duration: raw.duration,
            step: raw.step,
            axes,
            runs,
            base,
        };
        spec.check_references()?;
        Ok(spec)
    }

    /// Every reference file must exist and parse, and every shaped reference make sense,
    /// before anything runs.
    fn check_references(&self) -> anyhow::Result<()> {
        let mut seen = Vec::new();
        for run in &self.runs {
            shaped_reference(run)?;
            if let Some(Value::Text(file)) = run.get("reference") {
                if !seen.contains(file) {
                    crate::paper::ReferenceSource::from_csv(&self.base.join(file))?;
                    seen.push(file.clone());
                }
            }
        }
        Ok(())
    }
}

fn number(run: &BTreeMap<String, Value>, key: &str) -> Option<f64> {
    match run.get(key) {
        Some(Value::Number(x)) => Some(*x),
        _ => None,
    }
}

/// The reference a run's `reference.*` keys shape, if it has `reference.shape`.
pub fn shaped_reference(
    run: &BTreeMap<String, Value>,
) -> anyhow::Result<Option<mav_control::Reference>> {
    use mav_control::Reference;
    let Some(Value::Text(shape)) = run.get("reference.shape") else {
        if let Some(k) = run.keys().find(|k| k.starts_with("reference.")) {
            return Err(anyhow!("{k} is given without reference.shape"));
        }
        return Ok(None);
    };
    if run.contains_key("reference") {
        return Err(anyhow!(
            "a run has both reference and reference.shape: give one"
        ));
    }
    let get = |k: &str| number(run, &format!("reference.{k}")).unwrap_or(0.0);
    let (amplitude, frequency, offset) = (get("amplitude"), get("frequency"), get("offset"));
    Ok(Some(match shape.as_str() {
        "step" => Reference::Step {
            time: get("time"),
            before: get("start"),
            after: get("end"),
        },
        "ramp" => {
            let (t0, length) = (get("time"), get("duration"));
            if length <= 0.0 {
                return Err(anyhow!(
                    "reference.duration = {length}: a ramp needs a duration > 0"
                ));
            }
            Reference::Ramp {
                t0,
                t1: t0 + length,
                start: get("start"),
                end: get("end"),
            }
        }
        "sine" | "square" if frequency <= 0.0 => {
            return Err(anyhow!(
                "reference.frequency = {frequency}: a {shape} needs a frequency > 0"
            ))
        }
        "sine" => Reference::Sine {
            amplitude,
            frequency,
            offset,
        },
        "square" => Reference::Square {
            amplitude,
            frequency,
            offset,
        },
        other => {
            return Err(anyhow!(
                "reference.shape {other:?} is not one of {}",
                SHAPES.join(", ")
            ))
        }
    }))
}

/// The identity of a run: its settings, canonical (sorted keys), for resuming.
pub fn run_id(run: &BTreeMap<String, Value>) -> String {
    run.iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(";")
}
