//! Versioned JSON model files.
//!
//! A file names its format and version first, so a reader can refuse anything it does not
//! understand before looking at the rest. Version 1:
//!
//! ```json
//! {
//!   "format": "fwmav-fuzzy-model",
//!   "version": 1,
//!   "kind": "ts",                       // or "arx"
//!   "input_names": ["a1", "a2", "a3", "a4"],
//!   "output_names": ["v_bx", "..."],
//!   "structure": {"output_lags": [1, ...], "input_lags": [1, ...], "input_delay": 1},
//!   "regressor_names": ["v_bx(t-1)", "...", "a1(t-1)", "..."],
//!   "normalisation": {
//!     "inputs":  {"kind": "z_score", "offset": [...], "scale": [...]},
//!     "outputs": {"kind": "z_score", "offset": [...], "scale": [...]}
//!   },
//!   "rules": [{"centres": [...], "sigmas": [...]}],      // one per rule; [] for arx
//!   "consequents": [[[a_1, ..., a_n, b], ...], ...],     // [output][rule][coef]; arx: 1 rule
//!   "training": {"samples": 9999, "least_squares": {"method": "local", "ridge": 0.0},
//!                "steady_state": {"u": [...], "y": [...]},  // only if fitted at rest there
//!                "clustering": {"clusters": 3, "m": 2.0, "seed": 0, ...}},  // null for arx
//!   "metrics": {"train_one_step": {"samples": 9999, "rmse": [...], "nrmse": [...], "vaf": [...]}}
//! }
//! ```
//!
//! MF centres/sigmas and consequents live in the normalised regressor space; predictions are
//! mapped back with `normalisation.outputs`.
//!
//! Fields added within version 1 (`training.steady_state`) are optional and omitted when
//! unused, so a file that does not use them reads the same everywhere; a reader older than the
//! field refuses a file that uses it (unknown fields are errors).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::fcm::{Collapse, StopRule};
use crate::identify::ClusterSpace;
use crate::least_squares::LsOptions;
use crate::membership::{Antecedent, WidthOptions};
use crate::metrics::Metrics;
use crate::narx::{ModelKind, NarxModel, NarxStructure, SteadyState};
use crate::normalise::Normaliser;
use crate::ts::{AffineModel, StaticMap, TsModel};

pub const FORMAT_NAME: &str = "fwmav-fuzzy-model";
pub const FORMAT_VERSION: u64 = 1;

/// How a model was trained (written to and read from the file; not used for inference).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainingInfo {
    /// Rows of the regression (samples after the initial conditions).
    pub samples: usize,
    pub least_squares: LsOptions,
    /// The equilibrium the model was fitted to reproduce exactly, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steady_state: Option<SteadyState>,
    /// FCM settings and outcome; None for ARX.
    pub clustering: Option<ClusteringInfo>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClusteringInfo {
    pub clusters: usize,
    pub m: f64,
    pub seed: u64,
    pub restarts: usize,
    pub tolerance: f64,
    pub max_iter: usize,
    pub stop_rule: StopRule,
    pub init: String,
    pub cluster_space: ClusterSpace,
    pub width: WidthOptions,
    /// Lowest objective over the restarts (the run kept).
    pub objective: f64,
    pub iterations: usize,
    pub converged: bool,
    pub fpc: f64,
    pub collapse: Collapse,
    /// Derived seed of the kept run, `restart_seed(seed, r)` for the kept restart r; the same
    /// `seed` and `restarts` reproduce the whole search.
    pub best_seed: u64,
    pub restart_objectives: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RuleV1 {
    centres: Vec<f64>,
    sigmas: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct NormalisationV1 {
    inputs: Normaliser,
    outputs: Normaliser,
}

/// What every version of the file has, read before the rest; serde skips the other fields
/// without building them.
#[derive(Deserialize)]
struct Header {
    format: Option<serde_json::Value>,
    version: Option<serde_json::Value>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFileV1 {
    format: String,
    version: u64,
    kind: ModelKind,
    input_names: Vec<String>,
    output_names: Vec<String>,
    structure: NarxStructure,
    regressor_names: Vec<String>,
    normalisation: NormalisationV1,
    rules: Vec<RuleV1>,
    consequents: Vec<Vec<Vec<f64>>>,
    training: Option<TrainingInfo>,
    metrics: BTreeMap<String, Metrics>,
}

impl NarxModel {
    pub fn to_json(&self) -> Result<String> {
        let (rules, consequents) = match &self.map {
            StaticMap::Ts(m) => (
                m.antecedent
                    .centres_rows()
                    .into_iter()
                    .zip(m.antecedent.sigmas_rows())
                    .map(|(centres, sigmas)| RuleV1 { centres, sigmas })
                    .collect(),
                m.consequents_nested(),
            ),
            StaticMap::Affine(m) => (
                Vec::new(),
                m.coefficients_nested()
                    .into_iter()
                    .map(|c| vec![c])
                    .collect(),
            ),
        };
        let file = ModelFileV1 {
            format: FORMAT_NAME.into(),
            version: FORMAT_VERSION,
            kind: self.kind(),
            input_names: self.input_names.clone(),
            output_names: self.output_names.clone(),
            structure: self.structure.clone(),
            regressor_names: self.regressor_names(),
            normalisation: NormalisationV1 {
                inputs: self.input_norm.clone(),
                outputs: self.output_norm.clone(),
            },
            rules,
            consequents,
            training: self.training.clone(),
            metrics: self.metrics.clone(),
        };
        serde_json::to_string_pretty(&file)
            .map_err(|e| Error::Format(format!("cannot serialise: {e}")))
    }

    pub fn from_json(text: &str) -> Result<Self> {
        // The format and version first, then the typed parse: straight from the text, not
        // through a serde_json::Value tree, which took most of the reading (a plant FMU reads
        // six models at initialization, and again from every state it deserializes).
        let malformed = |e: serde_json::Error| Error::Format(format!("malformed JSON: {e}"));
        let header: Header = match text.trim_start().as_bytes().first() {
            Some(b'{') => serde_json::from_str(text).map_err(malformed)?,
            _ => {
                serde_json::from_str::<serde::de::IgnoredAny>(text).map_err(malformed)?;
                return Err(Error::Format("top level is not a JSON object".into()));
            }
        };
        match header.format.as_ref().and_then(|v| v.as_str()) {
            Some(FORMAT_NAME) => {}
            Some(other) => {
                return Err(Error::Format(format!(
                    "format is \"{other}\", expected \"{FORMAT_NAME}\""
                )))
            }
            None => {
                return Err(Error::Format(format!(
                    "no \"format\" field: not a {FORMAT_NAME} file"
                )))
            }
        }
        match header.version.as_ref().and_then(|v| v.as_u64()) {
            Some(FORMAT_VERSION) => {}
            Some(v) => {
                return Err(Error::Format(format!(
                    "unknown version {v} (this build reads version {FORMAT_VERSION})"
                )))
            }
            None => {
                return Err(Error::Format(
                    "\"version\" missing or not a non-negative integer".into(),
                ))
            }
        }
        let file: ModelFileV1 = serde_json::from_str(text)
            .map_err(|e| Error::Format(format!("invalid version-1 model: {e}")))?;
        file.into_model()
    }

    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        std::fs::write(path, self.to_json()? + "\n")
            .map_err(|e| Error::Io(format!("{}: {e}", path.display())))
    }

    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::Io(format!("{}: {e}", path.display())))?;
        Self::from_json(&text).map_err(|e| match e {
            Error::Format(m) => Error::Format(format!("{}: {m}", path.display())),
            other => other,
        })
    }
}

fn fmt_err(e: Error) -> Error {
    match e {
        Error::Format(_) => e,
        other => Error::Format(other.to_string()),
    }
}

impl ModelFileV1 {
    fn into_model(self) -> Result<NarxModel> {
        let s = &self.structure;
        s.validate().map_err(fmt_err)?;
        let (ni, no, nr) = (s.n_inputs(), s.n_outputs(), s.n_regressors());
        if self.input_names.len() != ni || self.output_names.len() != no {
            return Err(Error::Format(format!(
                "structure has {ni} inputs and {no} outputs, names {} and {}",
                self.input_names.len(),
                self.output_names.len()
            )));
        }
        let expected = s.regressor_names(&self.input_names, &self.output_names);
        if self.regressor_names != expected {
            return Err(Error::Format(format!(
                "regressor_names do not follow from structure and names (expected {expected:?})"
            )));
        }
        self.normalisation.inputs.validate("normalisation.inputs")?;
        self.normalisation
            .outputs
            .validate("normalisation.outputs")?;
        if self.normalisation.inputs.dim() != ni || self.normalisation.outputs.dim() != no {
            return Err(Error::Format(format!(
                "normalisation has {} inputs and {} outputs, structure {ni} and {no}",
                self.normalisation.inputs.dim(),
                self.normalisation.outputs.dim()
            )));
        }
        if self.consequents.len() != no {
            return Err(Error::Format(format!(
                "consequents for {} outputs, structure has {no}",
                self.consequents.len()
            )));
        }
        let map = match self.kind {
            ModelKind::Ts => {
                if self.rules.is_empty() {
                    return Err(Error::Format("a ts model needs at least one rule".into()));
                }
                if let Some(i) = self
                    .rules
                    .iter()
                    .position(|r| r.centres.len() != nr || r.sigmas.len() != nr)
                {
                    return Err(Error::Format(format!(
                        "rule {i} must have {nr} centres and sigmas (one per regressor)"
                    )));
                }
                let nrules = self.rules.len();
                if self
                    .consequents
                    .iter()
                    .any(|o| o.len() != nrules || o.iter().any(|t| t.len() != nr + 1))
                {
                    return Err(Error::Format(format!(
                        "consequents must be [{no} outputs][{nrules} rules][{} coefficients]",
                        nr + 1
                    )));
                }
                let (centres, sigmas) = self
                    .rules
                    .into_iter()
                    .map(|r| (r.centres, r.sigmas))
                    .unzip();
                let ant = Antecedent::new(centres, sigmas).map_err(fmt_err)?;
                StaticMap::Ts(TsModel::new(ant, self.consequents).map_err(fmt_err)?)
            }
            ModelKind::Arx => {
                if !self.rules.is_empty() {
                    return Err(Error::Format("an arx model has no rules".into()));
                }
                if self
                    .consequents
                    .iter()
                    .any(|o| o.len() != 1 || o[0].len() != nr + 1)
                {
                    return Err(Error::Format(format!(
                        "arx consequents must be [{no} outputs][1][{} coefficients]",
                        nr + 1
                    )));
                }
                let coefs = self
                    .consequents
                    .into_iter()
                    .map(|mut o| o.remove(0))
                    .collect();
                StaticMap::Affine(AffineModel::new(coefs).map_err(fmt_err)?)
            }
        };
        if let Some(t) = &self.training {
            if (self.kind == ModelKind::Ts) != t.clustering.is_some() {
                return Err(Error::Format(
                    "training.clustering must be present for ts and null for arx".into(),
                ));
            }
        }
        if let Some((name, _)) = self
            .metrics
            .iter()
            .find(|(_, m)| m.rmse.len() != no || m.nrmse.len() != no || m.vaf.len() != no)
        {
            return Err(Error::Format(format!(
                "metrics \"{name}\" must have one value per output ({no})"
            )));
        }
        Ok(NarxModel {
            structure: self.structure,
            input_names: self.input_names,
            output_names: self.output_names,
            input_norm: self.normalisation.inputs,
            output_norm: self.normalisation.outputs,
            map,
            training: self.training,
            metrics: self.metrics,
        })
    }
}
