//! Settings of `fwmav identify`, from defaults or a TOML file (unknown keys are refused).

use anyhow::anyhow;
use fuzzy::{ClusterSpace, LsMethod};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Seed of the validation run's random steps (the training sweep is deterministic).
    pub seed: u64,
    /// Length of each data run, s (the paper: 100 s).
    pub duration: f64,
    /// Sample time, s (the paper: 0.01 s).
    pub step: f64,
    pub excitation: Excitation,
    pub model: ModelSettings,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Excitation {
    /// Amplitude of the collective sweep around hover, deg: the commands span [-90, 90].
    pub collective_amplitude: f64,
    /// Frequencies of the collective sweep, Hz: a sum of sines, one per entry.
    pub collective_frequencies: Vec<f64>,
    /// Differential (roll, pitch, yaw) sine amplitudes, deg.
    pub differential_amplitude: [f64; 3],
    /// Differential (roll, pitch, yaw) sine frequencies, Hz.
    pub differential_frequencies: [f64; 3],
    /// Safety-pilot altitude loop that keeps the vehicle in the test volume, deg/m, deg/(m/s).
    pub altitude_hold: [f64; 2],
    /// Validation: random steps held between these times, s.
    pub step_hold: [f64; 2],
    /// Training: full climbs, every `full_climb_period` s for `full_climb_hold` s the pilot
    /// commands full collective amplitude, so the data covers the saturated regime up to the
    /// top climb rate. 0 = none (the sweep alone reaches full amplitude only at its crests).
    pub full_climb_hold: f64,
    pub full_climb_period: f64,
    /// Training: a random binary signal of ± these (roll, pitch) amplitudes, deg, added to the
    /// differential sines, a new sign drawn every `differential_binary_clock` s. Its crest
    /// factor is 1 (every sample at the full amplitude), so it excites the rates as much as
    /// its bound allows; the sines of 0.5 deg hardly do. [0, 0] = none. The validation flight
    /// is unchanged by it.
    pub differential_binary: [f64; 2],
    pub differential_binary_clock: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModelSettings {
    /// Number of rules (Gaussian MFs per regressor): the paper uses 3.
    pub clusters: usize,
    /// FCM weighting exponent.
    pub m: f64,
    pub restarts: usize,
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Past outputs per output signal, y(k), y(k-1), ...
    pub output_lags: usize,
    /// Past inputs per input signal, u(k), u(k-1), ...
    pub input_lags: usize,
    /// "product" (cluster [regressors, outputs] together: genfis3, Babuska) or "input".
    pub cluster_space: ClusterSpace,
    /// "local" (per-rule weighted least squares) or "global".
    pub least_squares: LsMethod,
    pub ridge: f64,
    /// Fit every model to be exactly at rest at the flight test's hover trim (all four
    /// amplitudes at the trim, every output 0), a constraint on the least squares. Without it
    /// (the paper's plain least squares) the models hover several degrees off the trim.
    pub rest_at_trim: bool,
    /// Outputs whose models also take the attitude (roll and pitch, rad) as inputs, e.g.
    /// ["v_bx", "v_by"]: the lateral velocities integrate the tilt. None in the paper's setting.
    pub attitude_inputs: Vec<String>,
    /// Outputs whose models take the amplitudes lift-shaped, a |a| / 90 deg, in their place,
    /// e.g. ["v_bz"]: the lift goes as a |a|, so on these inputs it is linear up to the full
    /// climb. None in the paper's setting.
    pub lift_inputs: Vec<String>,
    /// Outputs whose models also take their own output times the mean |amplitude| / 90 deg,
    /// e.g. ["v_bz"]: the flapping counter-force goes as |a| times the velocity, so the time
    /// constant shrinks as the amplitude grows. None in the paper's setting.
    pub damping_inputs: Vec<String>,
    /// s: every model sees the amplitudes through a first-order lag of this time constant,
    /// the actuators' state rather than the commands (the physics plant's actuators are a
    /// 0.05 s lag); the plant file declares it, and the plant FMU runs the same lag. 0 = the
    /// commands (the paper's setting).
    pub actuator_time_constant: f64,
    /// Per output, products of two signals at k its model also takes, last, e.g.
    /// `v_bx = ["w_by*v_bz", "w_bz*v_by"]` (the Coriolis terms): each signal an output, an
    /// angle (roll, pitch, sin_roll, cos_roll, sin_pitch, cos_pitch), an |amplitude| / 90 deg
    /// (abs_1..abs_4) or a lift-shaped amplitude (lift_1..lift_4), the amplitudes as the
    /// models see them (`fmu_plant::identified::Product`). None in the paper's setting.
    pub product_inputs: BTreeMap<String, Vec<String>>,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            seed: 2024,
            duration: 100.0,
            step: 0.01,
            excitation: Excitation::default(),
            model: ModelSettings::default(),
        }
    }
}

impl Default for Excitation {
    fn default() -> Self {
        Excitation {
            collective_amplitude: 150.0,
            collective_frequencies: vec![0.3, 0.7],
            differential_amplitude: [0.5, 0.5, 0.5],
            differential_frequencies: [0.43, 0.61, 0.29],
            altitude_hold: [5.0, 10.0],
            step_hold: [0.3, 2.0],
            full_climb_hold: 0.0,
            full_climb_period: 20.0,
            differential_binary: [0.0, 0.0],
            differential_binary_clock: 0.1,
        }
    }
}

impl Default for ModelSettings {
    fn default() -> Self {
        ModelSettings {
            clusters: 3,
            m: 1.3,
            restarts: 5,
            tolerance: 1e-6,
            max_iterations: 500,
            output_lags: 1,
            input_lags: 1,
            cluster_space: ClusterSpace::Product,
            least_squares: LsMethod::Local,
            ridge: 1e-8,
            rest_at_trim: true,
            attitude_inputs: Vec::new(),
            lift_inputs: Vec::new(),
            damping_inputs: Vec::new(),
            actuator_time_constant: 0.0,
            product_inputs: BTreeMap::new(),
        }
    }
}

impl Config {
    pub fn load(path: &Path) -> anyhow::Result<Config> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow!("cannot read config {}: {e}", path.display()))?;
        let c: Config =
            toml::from_str(&text).map_err(|e| anyhow!("config {}: {e}", path.display()))?;
        c.validate()
            .map_err(|e| anyhow!("config {}: {e}", path.display()))?;
        Ok(c)
    }

    pub fn validate(&self) -> anyhow::Result<()> {
        let m = &self.model;
        if m.clusters < 2 {
            return Err(anyhow!(
                "model.clusters = {} must be at least 2",
                m.clusters
            ));
        }
        if !(m.m.is_finite() && m.m > 1.0) {
            return Err(anyhow!(
                "model.m = {} must be > 1 (FCM weighting exponent)",
                m.m
            ));
        }
        if m.restarts == 0 || m.max_iterations == 0 {
            return Err(anyhow!(
                "model.restarts and model.max_iterations must be at least 1"
            ));
        }
        if !(m.tolerance.is_finite() && m.tolerance > 0.0) {
            return Err(anyhow!("model.tolerance = {} must be > 0", m.tolerance));
        }
        if m.output_lags == 0 {
            return Err(anyhow!(
                "model.output_lags must be at least 1 (a NARX model feeds back y(k))",
            ));
        }
        if m.input_lags == 0 {
            return Err(anyhow!("model.input_lags must be at least 1"));
        }
        for (key, outputs) in [
            ("attitude_inputs", &m.attitude_inputs),
            ("lift_inputs", &m.lift_inputs),
            ("damping_inputs", &m.damping_inputs),
        ] {
            if let Some(bad) = outputs
                .iter()
                .find(|o| !super::flight::OUTPUTS.contains(&o.as_str()))
            {
                return Err(anyhow!(
                    "model.{key}: {bad:?} is not an output ({:?})",
                    super::flight::OUTPUTS
                ));
            }
        }
        for (output, terms) in &m.product_inputs {
            if !super::flight::OUTPUTS.contains(&output.as_str()) {
                return Err(anyhow!(
                    "model.product_inputs: {output:?} is not an output ({:?})",
                    super::flight::OUTPUTS
                ));
            }
            for (i, term) in terms.iter().enumerate() {
                fmu_plant::identified::Product::parse(term)
                    .map_err(|e| anyhow!("model.product_inputs.{output}: {e}"))?;
                if terms[..i].contains(term) {
                    return Err(anyhow!(
                        "model.product_inputs.{output}: {term:?} is listed twice"
                    ));
                }
            }
        }
        if !(m.actuator_time_constant.is_finite() && m.actuator_time_constant >= 0.0) {
            return Err(anyhow!(
                "model.actuator_time_constant = {} must be >= 0 (s)",
                m.actuator_time_constant
            ));
        }
        if !(m.ridge.is_finite() && m.ridge >= 0.0) {
            return Err(anyhow!("model.ridge = {} must be >= 0", m.ridge));
        }
        if !(self.step.is_finite() && self.step > 0.0) {
            return Err(anyhow!("step = {} must be > 0", self.step));
        }
        let samples = self.duration / self.step;
        if !(samples.is_finite() && samples >= 100.0 * m.clusters as f64) {
            return Err(anyhow!(
                "duration = {} s gives {samples:.0} samples: need at least 100 per cluster",
                self.duration
            ));
        }
        let e = &self.excitation;
        if e.collective_frequencies.is_empty()
            || e.collective_frequencies
                .iter()
                .any(|f| !(f.is_finite() && *f > 0.0))
        {
            return Err(anyhow!(
                "excitation.collective_frequencies must be positive frequencies (Hz)",
            ));
        }
        if !(e.step_hold[0].is_finite() && e.step_hold[0] > 0.0 && e.step_hold[1] >= e.step_hold[0])
        {
            return Err(anyhow!(
                "excitation.step_hold = [min, max] with 0 < min <= max"
            ));
        }
        if !(e.full_climb_hold.is_finite()
            && e.full_climb_hold >= 0.0
            && e.full_climb_period.is_finite()
            && e.full_climb_period > e.full_climb_hold)
        {
            return Err(anyhow!(
                "excitation.full_climb_hold must be >= 0 and below excitation.full_climb_period"
            ));
        }
        if !(e
            .differential_binary
            .iter()
            .all(|a| a.is_finite() && *a >= 0.0)
            && e.differential_binary_clock.is_finite()
            && e.differential_binary_clock >= self.step)
        {
            return Err(anyhow!(
                "excitation.differential_binary must be amplitudes >= 0 (deg) and excitation.differential_binary_clock at least one step (s)"
            ));
        }
        Ok(())
    }
}
