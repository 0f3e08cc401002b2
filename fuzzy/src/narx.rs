//! Dynamic models of NARX form, y(t) = f(y(t-1), ..., y(t-ny), u(t-delay), ..., u(t-delay-nu+1)),
//! with f a TS model or an affine map (ARX baseline on exactly the same regressors).
//!
//! With the default delay 1 this is y(k+1) = f(y(k..k-ny+1), u(k..k-nu+1)). A static map
//! y(t) = f(u(t)) is output lags 0, input lags 1, delay 0.
//!
//! Signals are normalised per signal (every lagged copy of a signal shares its scaling); the
//! map works on normalised regressors and predicts normalised outputs.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock, Weak};

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;

use crate::error::{check_finite, Error, Result};
use crate::fcm::FcmResult;
use crate::identify::{fit_ts, TsFitOptions};
use crate::least_squares::{fit_affine, ExactPoint, LsMethod, LsOptions};
use crate::metrics::Metrics;
use crate::model_file::{ClusteringInfo, TrainingInfo};
use crate::normalise::{NormKind, Normaliser};
use crate::ts::StaticMap;

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NarxStructure {
    /// Per output signal: how many past values y(t-1) .. y(t-ny) enter (0 = none).
    pub output_lags: Vec<usize>,
    /// Per input signal: how many values u(t-delay) .. u(t-delay-nu+1) enter (0 = none).
    pub input_lags: Vec<usize>,
    /// Samples from an input to the first output it affects (1 = y(k+1) from u(k)).
    pub input_delay: usize,
}

impl NarxStructure {
    pub fn new(
        output_lags: Vec<usize>,
        input_lags: Vec<usize>,
        input_delay: usize,
    ) -> Result<Self> {
        let s = Self {
            output_lags,
            input_lags,
            input_delay,
        };
        s.validate()?;
        Ok(s)
    }

    /// Every output with `ny` lags, every input with `nu` lags, delay 1.
    pub fn uniform(n_outputs: usize, ny: usize, n_inputs: usize, nu: usize) -> Self {
        Self {
            output_lags: vec![ny; n_outputs],
            input_lags: vec![nu; n_inputs],
            input_delay: 1,
        }
    }

    /// y(t) = f(u(t)).
    pub fn static_map(n_outputs: usize, n_inputs: usize) -> Self {
        Self {
            output_lags: vec![0; n_outputs],
            input_lags: vec![1; n_inputs],
            input_delay: 0,
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        if self.output_lags.is_empty() {
            return Err(Error::InvalidSetting(
                "a NARX structure needs at least one output".into(),
            ));
        }
        if self.n_regressors() == 0 {
            return Err(Error::InvalidSetting(
                "a NARX structure needs at least one regressor (all lags are 0)".into(),
            ));
        }
        Ok(())
    }

    pub fn n_outputs(&self) -> usize {
        self.output_lags.len()
    }

    pub fn n_inputs(&self) -> usize {
        self.input_lags.len()
    }

    pub fn n_regressors(&self) -> usize {
        self.output_lags.iter().sum::<usize>() + self.input_lags.iter().sum::<usize>()
    }

    /// First sample index t that can be predicted (all its regressors exist); samples before
    /// it are initial conditions.
    pub fn first_predicted(&self) -> usize {
        let y = self.output_lags.iter().copied().max().unwrap_or(0);
        let u = self
            .input_lags
            .iter()
            .filter(|&&l| l > 0)
            .map(|&l| self.input_delay + l - 1)
            .max()
            .unwrap_or(0);
        y.max(u)
    }

    /// Regressor order: for each output o, y_o(t-1) .. y_o(t-ny_o); then for each input s,
    /// u_s(t-delay) .. u_s(t-delay-nu_s+1).
    pub fn regressor_names(&self, input_names: &[String], output_names: &[String]) -> Vec<String> {
        let lag = |name: &str, l: usize| {
            if l == 0 {
                format!("{name}(t)")
            } else {
                format!("{name}(t-{l})")
            }
        };
        let mut v = Vec::with_capacity(self.n_regressors());
        for (o, &ny) in self.output_lags.iter().enumerate() {
            for l in 0..ny {
                v.push(lag(&output_names[o], l + 1));
            }
        }
        for (s, &nu) in self.input_lags.iter().enumerate() {
            for l in 0..nu {
                v.push(lag(&input_names[s], self.input_delay + l));
            }
        }
        v
    }

    /// Regressor of sample t from accessors y(time, output) and u(time, input).
    fn fill(
        &self,
        t: usize,
        y: impl Fn(usize, usize) -> f64,
        u: impl Fn(usize, usize) -> f64,
        out: &mut [f64],
    ) {
        let mut q = 0;
        for (o, &ny) in self.output_lags.iter().enumerate() {
            for l in 0..ny {
                out[q] = y(t - 1 - l, o);
                q += 1;
            }
        }
        for (s, &nu) in self.input_lags.iter().enumerate() {
            for l in 0..nu {
                out[q] = u(t - self.input_delay - l, s);
                q += 1;
            }
        }
    }

    fn check_series(&self, u: &DMatrix<f64>, y: &DMatrix<f64>) -> Result<()> {
        if u.ncols() != self.n_inputs() || y.ncols() != self.n_outputs() {
            return Err(Error::Dimension(format!(
                "structure has {} inputs and {} outputs, data {} and {}",
                self.n_inputs(),
                self.n_outputs(),
                u.ncols(),
                y.ncols()
            )));
        }
        if u.nrows() != y.nrows() {
            return Err(Error::Dimension(format!(
                "inputs have {} samples, outputs {}",
                u.nrows(),
                y.nrows()
            )));
        }
        if u.nrows() <= self.first_predicted() {
            return Err(Error::InvalidData(format!(
                "{} samples cannot fill lags needing {} initial samples",
                u.nrows(),
                self.first_predicted()
            )));
        }
        Ok(())
    }

    /// Regressors X ((N - t0) x n_regressors) and targets T ((N - t0) x n_outputs), t0 =
    /// `first_predicted()`, from inputs U (N x n_inputs) and outputs Y (N x n_outputs).
    pub fn regressors(
        &self,
        u: &DMatrix<f64>,
        y: &DMatrix<f64>,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
        self.check_series(u, y)?;
        let t0 = self.first_predicted();
        let rows = u.nrows() - t0;
        let mut x = DMatrix::zeros(rows, self.n_regressors());
        let mut r = vec![0.0; self.n_regressors()];
        for k in 0..rows {
            self.fill(k + t0, |t, o| y[(t, o)], |t, s| u[(t, s)], &mut r);
            for (j, &v) in r.iter().enumerate() {
                x[(k, j)] = v;
            }
        }
        let tgt = y.rows(t0, rows).into_owned();
        Ok((x, tgt))
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    Ts,
    Arx,
}

/// Signal names (also written to the model file).
#[derive(Debug, Clone, PartialEq)]
pub struct SignalNames {
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
}

impl SignalNames {
    pub fn new<S: Into<String>>(
        inputs: impl IntoIterator<Item = S>,
        outputs: impl IntoIterator<Item = S>,
    ) -> Self {
        Self {
            inputs: inputs.into_iter().map(Into::into).collect(),
            outputs: outputs.into_iter().map(Into::into).collect(),
        }
    }

    /// u1.., y1..
    pub fn numbered(n_inputs: usize, n_outputs: usize) -> Self {
        Self {
            inputs: (1..=n_inputs).map(|i| format!("u{i}")).collect(),
            outputs: (1..=n_outputs).map(|i| format!("y{i}")).collect(),
        }
    }
}

/// Inputs held at `u` keep the outputs at `y` (physical units): prior knowledge such as a
/// hover trim. A model fitted with it reproduces this equilibrium exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteadyState {
    pub u: Vec<f64>,
    pub y: Vec<f64>,
}

impl SteadyState {
    /// The point of the normalised regression this steady state is: every lag at its value.
    fn exact_point(
        &self,
        structure: &NarxStructure,
        un: &Normaliser,
        yn: &Normaliser,
    ) -> Result<ExactPoint> {
        if self.u.len() != structure.n_inputs() || self.y.len() != structure.n_outputs() {
            return Err(Error::Dimension(format!(
                "steady state has {} inputs and {} outputs, the structure {} and {}",
                self.u.len(),
                self.y.len(),
                structure.n_inputs(),
                structure.n_outputs()
            )));
        }
        check_finite("steady-state inputs", &self.u)?;
        check_finite("steady-state outputs", &self.y)?;
        let mut u = vec![0.0; self.u.len()];
        un.apply_row(&self.u, &mut u);
        let mut y = vec![0.0; self.y.len()];
        yn.apply_row(&self.y, &mut y);
        let mut x = vec![0.0; structure.n_regressors()];
        structure.fill(
            structure.first_predicted(),
            |_, o| y[o],
            |_, s| u[s],
            &mut x,
        );
        Ok(ExactPoint { x, y })
    }
}

/// Output series with the index of the first predicted sample; rows before `start` are the
/// measured initial conditions.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    pub start: usize,
    pub y: DMatrix<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    pub one_step: Metrics,
    pub free_run: Metrics,
    pub one_step_prediction: Prediction,
    pub free_run_prediction: Prediction,
}

#[derive(Debug, Clone, PartialEq)]
pub struct NarxModel {
    pub structure: NarxStructure,
    pub input_names: Vec<String>,
    pub output_names: Vec<String>,
    /// Per input signal.
    pub input_norm: Normaliser,
    /// Per output signal (also the scaling of the predicted outputs).
    pub output_norm: Normaliser,
    /// Map from normalised regressors to normalised y(t).
    pub map: StaticMap,
    pub training: Option<TrainingInfo>,
    /// Named metric sets, e.g. "train_one_step", "validation_free_run".
    pub metrics: BTreeMap<String, Metrics>,
}

fn prepare(
    u: &DMatrix<f64>,
    y: &DMatrix<f64>,
    structure: &NarxStructure,
    names: &SignalNames,
    norm: NormKind,
) -> Result<(Normaliser, Normaliser, DMatrix<f64>, DMatrix<f64>)> {
    structure.validate()?;
    structure.check_series(u, y)?;
    if names.inputs.len() != u.ncols() || names.outputs.len() != y.ncols() {
        return Err(Error::Dimension(format!(
            "{} input and {} output names for {} inputs and {} outputs",
            names.inputs.len(),
            names.outputs.len(),
            u.ncols(),
            y.ncols()
        )));
    }
    check_finite("input series", u.as_slice())?;
    check_finite("output series", y.as_slice())?;
    let un = Normaliser::fit(norm, u)?;
    let yn = Normaliser::fit(norm, y)?;
    let (x, t) = structure.regressors(&un.apply(u)?, &yn.apply(y)?)?;
    Ok((un, yn, x, t))
}

impl NarxModel {
    pub fn kind(&self) -> ModelKind {
        match self.map {
            StaticMap::Ts(_) => ModelKind::Ts,
            StaticMap::Affine(_) => ModelKind::Arx,
        }
    }

    /// Identifies a TS NARX model on one experiment (U: N x n_inputs, Y: N x n_outputs),
    /// at rest exactly at `steady` if given. Normalisation is fitted on this data. The FCM
    /// result is returned for inspection (its summary is also stored in `training`).
    pub fn fit_ts(
        u: &DMatrix<f64>,
        y: &DMatrix<f64>,
        structure: NarxStructure,
        names: SignalNames,
        norm: NormKind,
        opts: &TsFitOptions,
        steady: Option<&SteadyState>,
    ) -> Result<(Self, FcmResult)> {
        let (un, yn, x, t) = prepare(u, y, &structure, &names, norm)?;
        let point = steady
            .map(|s| s.exact_point(&structure, &un, &yn))
            .transpose()?;
        let fit = fit_ts(&x, &t, opts, point.as_ref())?;
        let f = &fit.fcm;
        let training = TrainingInfo {
            samples: x.nrows(),
            least_squares: opts.ls,
            steady_state: steady.cloned(),
            clustering: Some(ClusteringInfo {
                clusters: opts.fcm.clusters,
                m: opts.fcm.m,
                seed: opts.fcm.seed,
                restarts: opts.fcm.restarts,
                tolerance: opts.fcm.tol,
                max_iter: opts.fcm.max_iter,
                stop_rule: opts.fcm.stop,
                init: opts.fcm.init.name().to_string(),
                cluster_space: opts.cluster_space,
                width: opts.width,
                objective: f.objective,
                iterations: f.iterations,
                converged: f.converged,
                fpc: f.fpc,
                collapse: f.collapse.status,
                best_seed: f.seed,
                restart_objectives: f.restarts.iter().map(|r| r.objective).collect(),
            }),
        };
        let model = Self {
            structure,
            input_names: names.inputs,
            output_names: names.outputs,
            input_norm: un,
            output_norm: yn,
            map: StaticMap::Ts(fit.model),
            training: Some(training),
            metrics: BTreeMap::new(),
        };
        Ok((model, fit.fcm))
    }

    /// The linear ARX baseline on exactly the regressors `fit_ts` would use (global LS),
    /// with the same optional steady state.
    pub fn fit_arx(
        u: &DMatrix<f64>,
        y: &DMatrix<f64>,
        structure: NarxStructure,
        names: SignalNames,
        norm: NormKind,
        ridge: f64,
        steady: Option<&SteadyState>,
    ) -> Result<Self> {
        let (un, yn, x, t) = prepare(u, y, &structure, &names, norm)?;
        let point = steady
            .map(|s| s.exact_point(&structure, &un, &yn))
            .transpose()?;
        let map = fit_affine(&x, &t, ridge, point.as_ref())?;
        Ok(Self {
            structure,
            input_names: names.inputs,
            output_names: names.outputs,
            input_norm: un,
            output_norm: yn,
            map: StaticMap::Affine(map),
            training: Some(TrainingInfo {
                samples: x.nrows(),
                least_squares: LsOptions {
                    method: LsMethod::Global,
                    ridge,
                },
                steady_state: steady.cloned(),
                clustering: None,
            }),
            metrics: BTreeMap::new(),
        })
    }

    pub fn regressor_names(&self) -> Vec<String> {
        self.structure
            .regressor_names(&self.input_names, &self.output_names)
    }

    /// Predictions from measured regressors (physical units, N x n_outputs).
    pub fn predict_one_step(&self, u: &DMatrix<f64>, y: &DMatrix<f64>) -> Result<Prediction> {
        self.structure.check_series(u, y)?;
        let (x, _) = self
            .structure
            .regressors(&self.input_norm.apply(u)?, &self.output_norm.apply(y)?)?;
        let pn = self.map.predict(&x)?;
        let p = self.output_norm.invert(&pn)?;
        let t0 = self.structure.first_predicted();
        let mut out = y.clone();
        out.rows_mut(t0, p.nrows()).copy_from(&p);
        Ok(Prediction { start: t0, y: out })
    }

    /// Free-run simulation driven by `u` (N x n_inputs): only the first `first_predicted()`
    /// rows of `y_init` are used (initial conditions), every later output is fed back.
    pub fn simulate(&self, u: &DMatrix<f64>, y_init: &DMatrix<f64>) -> Result<Prediction> {
        let s = &self.structure;
        let t0 = s.first_predicted();
        let n = u.nrows();
        if u.ncols() != s.n_inputs() || y_init.ncols() != s.n_outputs() {
            return Err(Error::Dimension(format!(
                "model has {} inputs and {} outputs, got {} and {}",
                s.n_inputs(),
                s.n_outputs(),
                u.ncols(),
                y_init.ncols()
            )));
        }
        if n <= t0 || y_init.nrows() < t0 {
            return Err(Error::InvalidData(format!(
                "simulation needs more than {t0} input samples and {t0} initial outputs"
            )));
        }
        let un = self.input_norm.apply(u)?;
        let mut yn = DMatrix::zeros(n, s.n_outputs());
        for t in 0..t0 {
            for o in 0..s.n_outputs() {
                yn[(t, o)] = self.output_norm.apply_value(o, y_init[(t, o)]);
            }
        }
        let mut reg = vec![0.0; s.n_regressors()];
        let mut scratch = vec![0.0; self.map.scratch_len()];
        let mut out = vec![0.0; s.n_outputs()];
        for t in t0..n {
            s.fill(t, |tt, o| yn[(tt, o)], |tt, j| un[(tt, j)], &mut reg);
            self.map.eval_into(&reg, &mut scratch, &mut out);
            for (o, &v) in out.iter().enumerate() {
                yn[(t, o)] = v;
            }
        }
        let mut y = self.output_norm.invert(&yn)?;
        for t in 0..t0 {
            for o in 0..s.n_outputs() {
                y[(t, o)] = y_init[(t, o)];
            }
        }
        Ok(Prediction { start: t0, y })
    }

    /// One-step and free-run metrics on measured (U, Y), scored from `first_predicted()` on.
    pub fn evaluate(&self, u: &DMatrix<f64>, y: &DMatrix<f64>) -> Result<Evaluation> {
        let p1 = self.predict_one_step(u, y)?;
        let pf = self.simulate(u, y)?;
        Ok(Evaluation {
            one_step: Metrics::compute(y, &p1.y, p1.start)?,
            free_run: Metrics::compute(y, &pf.y, pf.start)?,
            one_step_prediction: p1,
            free_run_prediction: pf,
        })
    }
}

/// Sample-by-sample simulation for closed loops (e.g. the identified model as a plant).
/// `step` does not allocate. Clones share the model, which does not change as it runs, so
/// saving a running simulation (an FMU state) copies only its histories.
#[derive(Debug, Clone)]
pub struct NarxSimulator {
    shared: Arc<SharedModel>,
    /// Normalised outputs, newest first.
    y_hist: Vec<Vec<f64>>,
    /// Normalised inputs, newest first.
    u_hist: Vec<Vec<f64>>,
    reg: Vec<f64>,
    scratch: Vec<f64>,
    out_n: Vec<f64>,
    out: Vec<f64>,
}

impl NarxSimulator {
    /// Starts from rest at constant outputs `y0` and inputs `u0` (physical units) for all the
    /// history the lags need.
    pub fn new(model: NarxModel, y0: &[f64], u0: &[f64]) -> Result<Self> {
        Self::of_shared(Arc::new(SharedModel::new(model)), y0, u0)
    }

    fn of_shared(shared: Arc<SharedModel>, y0: &[f64], u0: &[f64]) -> Result<Self> {
        let model = &shared.model;
        let s = &model.structure;
        if y0.len() != s.n_outputs() || u0.len() != s.n_inputs() {
            return Err(Error::Dimension(format!(
                "model has {} outputs and {} inputs, initial values {} and {}",
                s.n_outputs(),
                s.n_inputs(),
                y0.len(),
                u0.len()
            )));
        }
        let ny = s.output_lags.iter().copied().max().unwrap_or(0).max(1);
        let nu = s.input_lags.iter().copied().max().unwrap_or(0).max(1);
        let mut yn = vec![0.0; y0.len()];
        model.output_norm.apply_row(y0, &mut yn);
        let mut unrm = vec![0.0; u0.len()];
        model.input_norm.apply_row(u0, &mut unrm);
        Ok(Self {
            y_hist: vec![yn; ny],
            u_hist: vec![unrm; nu],
            reg: vec![0.0; s.n_regressors()],
            scratch: vec![0.0; model.map.scratch_len()],
            out_n: vec![0.0; s.n_outputs()],
            out: y0.to_vec(),
            shared,
        })
    }

    /// Pushes the newest input u(k) and returns y(k + input_delay) (physical units).
    pub fn step(&mut self, u: &[f64]) -> &[f64] {
        let model = &self.shared.model;
        debug_assert_eq!(u.len(), model.structure.n_inputs());
        self.u_hist.rotate_right(1);
        model.input_norm.apply_row(u, &mut self.u_hist[0]);
        let s = &model.structure;
        let mut q = 0;
        for (o, &ny) in s.output_lags.iter().enumerate() {
            for l in 0..ny {
                self.reg[q] = self.y_hist[l][o];
                q += 1;
            }
        }
        for (j, &nu) in s.input_lags.iter().enumerate() {
            for l in 0..nu {
                self.reg[q] = self.u_hist[l][j];
                q += 1;
            }
        }
        model
            .map
            .eval_into(&self.reg, &mut self.scratch, &mut self.out_n);
        self.y_hist.rotate_right(1);
        self.y_hist[0].copy_from_slice(&self.out_n);
        model.output_norm.invert_row(&self.out_n, &mut self.out);
        &self.out
    }

    /// Latest output (physical units).
    pub fn output(&self) -> &[f64] {
        &self.out
    }

    pub fn model(&self) -> &NarxModel {
        &self.shared.model
    }

    /// Whether `self` and `other` run the same model object (not a copy of it).
    pub fn shares_model_with(&self, other: &NarxSimulator) -> bool {
        Arc::ptr_eq(&self.shared, &other.shared)
    }
}

/// The model of one or more simulators, with its text in the JSON format once it was needed.
#[derive(Debug)]
struct SharedModel {
    model: NarxModel,
    json: OnceLock<Box<RawValue>>,
}

/// The shared models whose text is known, in this process: a simulator deserialized from a
/// text one of them has takes that model instead of parsing it again. Restoring an FMU state,
/// and the layer's check that each serialized state reads back, then cost the histories, not
/// the model (which was most of the work of a plant state's serialization).
static KNOWN: Mutex<Vec<Weak<SharedModel>>> = Mutex::new(Vec::new());

impl SharedModel {
    fn new(model: NarxModel) -> Self {
        SharedModel {
            model,
            json: OnceLock::new(),
        }
    }

    fn remember(shared: &Arc<SharedModel>) {
        let mut known = KNOWN.lock().unwrap_or_else(|e| e.into_inner());
        known.retain(|w| w.strong_count() > 0);
        known.push(Arc::downgrade(shared));
    }

    /// The model's text, written at the first call.
    fn json(self: &Arc<Self>) -> Result<&RawValue> {
        if self.json.get().is_none() {
            let text = RawValue::from_string(self.model.to_json()?)
                .map_err(|e| Error::Format(format!("the model's JSON: {e}")))?;
            if self.json.set(text).is_ok() {
                Self::remember(self);
            }
        }
        Ok(self.json.get().expect("set above"))
    }

    /// The shared model of `text`: a known one, or `text` parsed (and then known).
    fn of_json(text: Box<RawValue>) -> Result<Arc<SharedModel>> {
        let found = KNOWN
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .iter()
            .filter_map(Weak::upgrade)
            .find(|m| m.json.get().is_some_and(|j| j.get() == text.get()));
        if let Some(found) = found {
            return Ok(found);
        }
        let shared = Arc::new(SharedModel {
            model: NarxModel::from_json(text.get())?,
            json: OnceLock::from(text),
        });
        Self::remember(&shared);
        Ok(shared)
    }
}

/// A simulator as data, for saving a running simulation (e.g. an FMU state): the model in the
/// versioned JSON format, as a JSON value of its own (not a string of it, which would escape
/// every quote), and the normalised histories.
#[derive(Serialize)]
struct SimulatorData<'a> {
    model: &'a RawValue,
    y_hist: &'a [Vec<f64>],
    u_hist: &'a [Vec<f64>],
    out: &'a [f64],
}

/// [`SimulatorData`] as read back.
#[derive(Deserialize)]
struct SimulatorDataOwned {
    model: Box<RawValue>,
    y_hist: Vec<Vec<f64>>,
    u_hist: Vec<Vec<f64>>,
    out: Vec<f64>,
}

impl Serialize for NarxSimulator {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        SimulatorData {
            model: self.shared.json().map_err(serde::ser::Error::custom)?,
            y_hist: &self.y_hist,
            u_hist: &self.u_hist,
            out: &self.out,
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for NarxSimulator {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        use serde::de::Error as _;
        let data = SimulatorDataOwned::deserialize(d)?;
        let shared = SharedModel::of_json(data.model).map_err(D::Error::custom)?;
        let u0 = vec![0.0; shared.model.structure.n_inputs()];
        let mut sim = NarxSimulator::of_shared(shared, &data.out, &u0).map_err(D::Error::custom)?;
        let fits = |h: &[Vec<f64>], want: &[Vec<f64>]| {
            h.len() == want.len() && h.iter().zip(want).all(|(a, b)| a.len() == b.len())
        };
        if !fits(&data.y_hist, &sim.y_hist) || !fits(&data.u_hist, &sim.u_hist) {
            return Err(D::Error::custom(
                "simulator history does not fit its model's lags",
            ));
        }
        sim.y_hist = data.y_hist;
        sim.u_hist = data.u_hist;
        Ok(sim)
    }
}

#[cfg(test)]
mod simulator_state_tests {
    use super::*;

    fn fitted() -> (NarxModel, DMatrix<f64>) {
        let n = 400;
        let u = DMatrix::from_fn(n, 1, |k, _| (k as f64 * 0.05).sin());
        let mut y = DMatrix::zeros(n, 1);
        for k in 1..n {
            y[(k, 0)] = 0.9 * y[(k - 1, 0)] + 0.2 * u[(k - 1, 0)];
        }
        let model = NarxModel::fit_arx(
            &u,
            &y,
            NarxStructure::uniform(1, 1, 1, 1),
            SignalNames::numbered(1, 1),
            NormKind::ZScore,
            0.0,
            None,
        )
        .unwrap();
        (model, u)
    }

    #[test]
    fn a_saved_simulator_resumes_bit_identically() {
        let (model, u) = fitted();
        let mut a = NarxSimulator::new(model, &[0.0], &[0.0]).unwrap();
        for k in 0..50 {
            a.step(&[u[(k, 0)]]);
        }
        let text = serde_json::to_string(&a).unwrap();
        let mut b: NarxSimulator = serde_json::from_str(&text).unwrap();
        for k in 50..100 {
            assert_eq!(
                a.step(&[u[(k, 0)]])[0].to_bits(),
                b.step(&[u[(k, 0)]])[0].to_bits()
            );
        }
    }

    #[test]
    fn a_simulator_read_back_takes_the_living_model_and_parses_an_unknown_one() {
        let (model, _) = fitted();
        let a = NarxSimulator::new(model.clone(), &[0.0], &[0.0]).unwrap();
        let text = serde_json::to_string(&a).unwrap();
        // The model is a JSON object inside the state, in the model file's format.
        let state: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(state["model"]["format"], "fwmav-fuzzy-model");
        let b: NarxSimulator = serde_json::from_str(&text).unwrap();
        assert!(b.shares_model_with(&a));
        // Once no simulator holds it, the text is parsed again, to the same model.
        drop((a, b));
        let c: NarxSimulator = serde_json::from_str(&text).unwrap();
        assert_eq!(c.model().to_json().unwrap(), model.to_json().unwrap());
        // A damaged model is refused as it was before, and not taken for a known one.
        let damaged = text.replacen("\"format\"", "\"formaat\"", 1);
        assert!(serde_json::from_str::<NarxSimulator>(&damaged).is_err());
    }
}
