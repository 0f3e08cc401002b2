//! The top-level altitude controller: a law on a plumbing, hover trim, tilt compensation,
//! attitude hold and mixer.
//!
//! One step: e = r - z; the measurement stage gives de/dt; the demand stage e_s; the law its
//! command v (m/s^2); the offset stage adds its offset; v is clamped to what the actuator can
//! realise and the output stage turns it into a collective, divided by the tilt factor, mixed
//! with the attitude hold's differentials.

use serde::{Deserialize, Serialize};

use crate::attitude::{AttitudeConfig, AttitudeHold};
use crate::error::ConfigError;
use crate::filter::DerivativeFilter;
use crate::knob::{self, knob, Knob};
use crate::law::{Law, Plumbing};
use crate::laws::{LawCore, LawInput};
use crate::lift::LiftLaw;
use crate::mixer::Mixer;
use crate::rule_base::RuleBase;
use crate::signals::{Command, Measurement};
use crate::stages::{
    DemandStage, LearnedOffset, OffsetPath, OutputMap, RateStage, StageConfig, Stages,
};
use crate::{adrc, fuzzy_controller, paper_fuzzy, pid, tuned};

/// Hover amplitude of `mav_physics::PlantParams::default()` in the cycle-averaged mode
/// (`hover_amplitude_cycle_averaged`), deg; a test keeps the two in step.
pub const DEFAULT_HOVER_AMPLITUDE_DEG: f64 = 59.937_298_533_094_41;

/// The shortest step the laws differentiate and discretise over, s. Shorter steps only
/// amplify rounding (a difference over 5e-324 s is infinite, and below about 1e-154 s dt^2
/// underflows to 0 in the observers), so they count as a repeated sample. Found by fuzzing.
pub const MIN_STEP: f64 = 1e-9;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ControllerConfig {
    pub law: Law,
    pub plumbing: Plumbing,
    /// Collective amplitude that holds the vehicle at rest, deg (feedforward trim); the
    /// altitude law only supplies the increment.
    pub hover_amplitude_deg: f64,
    /// Actuator range [-limit, limit], deg; at most 90.
    pub amplitude_limit_deg: f64,
    /// Divide the collective by sqrt(cos(roll) cos(pitch)) so the vertical lift (~ a^2)
    /// does not drop when the vehicle tilts.
    pub tilt_compensation: bool,
    /// s, first-order lag of the wing amplitudes behind their commands (the plant's
    /// `actuator_time_constant`), which the observers model.
    pub actuator_time_constant: f64,
    /// The master applies a command one communication step after the step that computed it
    /// (Jacobi coupling: every output is read at the end of a step and set before the next,
    /// as FMPy's SSP simulation, libcosim and fwmav do); the observers model that delay.
    /// False for a master that steps the controller before the plant within a step.
    pub coupling_delay: bool,
    pub stages: StageConfig,
    pub pid: pid::PidConfig,
    pub fuzzy: fuzzy_controller::FuzzyConfig,
    pub adrc: adrc::AdrcConfig,
    pub paper: paper_fuzzy::PaperFuzzyConfig,
    pub attitude: AttitudeConfig,
}

pub const GENERAL_KNOBS: &[Knob] = &[
    knob!("hover_amplitude", hover_amplitude_deg, "deg", (> 0.0, 90.0), Fixed,
        "Hover-trim feedforward: the collective amplitude that holds the vehicle at rest"),
    knob!("amplitude_limit", amplitude_limit_deg, "deg", (> 0.0, 90.0), Fixed,
        "Actuator range [-limit, limit] of every output amplitude"),
    knob!(
        "actuator_time_constant",
        actuator_time_constant,
        "s",
        (0.0, 10.0),
        Fixed,
        "Wing-amplitude lag the observers assume (the plant's actuator_time_constant)"
    ),
];

impl Default for ControllerConfig {
    /// The shipped gains of the default law on the default plumbing.
    fn default() -> Self {
        ControllerConfig::tuned(Law::default(), Plumbing::default())
    }
}

impl ControllerConfig {
    /// `law` on `plumbing` at the tuner's hand-placed starting point.
    pub fn untuned(law: Law, plumbing: Plumbing) -> Self {
        Self {
            law,
            plumbing,
            hover_amplitude_deg: DEFAULT_HOVER_AMPLITUDE_DEG,
            amplitude_limit_deg: 90.0,
            tilt_compensation: true,
            actuator_time_constant: 0.05,
            coupling_delay: true,
            stages: StageConfig::default(),
            pid: pid::PidConfig::default(),
            fuzzy: fuzzy_controller::FuzzyConfig::default(),
            adrc: adrc::AdrcConfig::default(),
            paper: paper_fuzzy::PaperFuzzyConfig::default(),
            attitude: AttitudeConfig::default(),
        }
    }

    /// `law` on `plumbing` with the shipped gains ([`crate::tuned`]); the starting point if
    /// the shipped table has none for it.
    pub fn tuned(law: Law, plumbing: Plumbing) -> Self {
        Self::tuned_rank(law, plumbing, 0).unwrap_or_else(|| Self::untuned(law, plumbing))
    }

    /// `law` on `plumbing` with the gains of the `rank`-th best seeded tune (0 = shipped).
    pub fn tuned_rank(law: Law, plumbing: Plumbing, rank: usize) -> Option<Self> {
        let run = tuned::shipped().ok()?.run(law, plumbing, rank)?;
        let mut c = Self::untuned(law, plumbing);
        run.apply(&mut c).ok()?;
        Some(c)
    }

    /// The lift law of the vehicle this controller is trimmed for.
    pub fn lift_law(&self) -> LiftLaw {
        LiftLaw {
            hover_deg: self.hover_amplitude_deg,
            limit_deg: self.amplitude_limit_deg,
        }
    }

    /// The law's closing gain lambda, 1/s: near the target its error decays as exp(-lambda t)
    /// on its sliding surface de/dt + lambda e = 0 (the demand stage plans with it).
    pub fn closing_gain(&self) -> f64 {
        match self.law {
            Law::Pid => self.pid.closing_gain(),
            Law::AdaptiveFuzzy | Law::FixedFuzzy => self.fuzzy.closing_gain,
            Law::Adrc => self.adrc.closing_gain(),
            Law::PaperFuzzy => self.paper.closing_gain(),
        }
    }

    /// The law's gain from the sliding error to its command near the origin, 1/s (what a
    /// learning rate on the output is measured against).
    pub fn loop_gain(&self) -> f64 {
        match self.law {
            Law::Pid => self.pid.kd,
            Law::AdaptiveFuzzy | Law::FixedFuzzy => self.fuzzy.loop_gain(),
            Law::Adrc => self.adrc.loop_gain(),
            Law::PaperFuzzy => self.paper.loop_gain(),
        }
    }

    /// The knobs the law and its plumbing read, stages first.
    pub fn knobs(law: Law, plumbing: Plumbing) -> Vec<&'static Knob> {
        let mut out = Stages::knobs(law, plumbing);
        let tables: &[&'static [Knob]] = match law {
            Law::Pid => &[pid::PID_KNOBS],
            Law::FixedFuzzy => &[
                fuzzy_controller::FUZZY_SURFACE_KNOBS,
                fuzzy_controller::FUZZY_DESIGN_KNOBS,
            ],
            Law::AdaptiveFuzzy => &[
                fuzzy_controller::FUZZY_SURFACE_KNOBS,
                fuzzy_controller::FUZZY_LEARNING_KNOBS,
                fuzzy_controller::FUZZY_DESIGN_KNOBS,
            ],
            Law::Adrc if Stages::reads_measurement(law, plumbing) => &[adrc::ADRC_KNOBS],
            Law::Adrc => &[adrc::ADRC_KNOBS, adrc::ADRC_OBSERVER_KNOBS],
            Law::PaperFuzzy => &[paper_fuzzy::PAPER_KNOBS],
        };
        out.extend(tables.iter().flat_map(|t| t.iter()));
        out
    }

    /// Every knob in range, and the rules between knobs.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for k in knob::all() {
            k.check(self)?;
        }
        let (l, h) = (self.amplitude_limit_deg, self.hover_amplitude_deg);
        if h >= l {
            return Err(ConfigError::Inconsistent(format!(
                "hover_amplitude_deg ({h}) must be below amplitude_limit_deg ({l})"
            )));
        }
        let (lo, hi) = self.lift_law().acceleration_range(1.0);
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(ConfigError::Inconsistent(format!(
                "hover_amplitude_deg ({h}) is too small for amplitude_limit_deg ({l}): the lift \
                 law's acceleration range comes out [{lo}, {hi}] m/s^2"
            )));
        }
        let s = &self.stages;
        if s.offset_dead_zone >= s.offset_zone {
            return Err(ConfigError::Inconsistent(format!(
                "stages.offset_dead_zone ({}) must be below stages.offset_zone ({})",
                s.offset_dead_zone, s.offset_zone
            )));
        }
        self.fuzzy.check_consistency()?;
        self.paper.check_consistency()
    }

    /// Sets the knob at `path` (`"pid.kp"`), checking its range.
    pub fn set(&mut self, path: &str, value: f64) -> Result<(), ConfigError> {
        let k = knob::by_path(path)?;
        let mut trial = self.clone();
        (k.set)(&mut trial, value);
        k.check(&trial)?;
        *self = trial;
        Ok(())
    }

    /// A configuration from JSON such as `{"law": "pid", "plumbing": "plain", "pid": {"kp":
    /// 12}}`: the shipped gains of that law and plumbing (defaults when absent) with the
    /// given fields over them. `law` and `plumbing` may be names or the FMU's integer codes;
    /// unknown keys are refused (serde would drop them silently).
    pub fn from_json(json: &str) -> Result<ControllerConfig, ConfigError> {
        use serde_json::Value;
        let bad = |why: String| ConfigError::Inconsistent(why);
        let mut given: Value = if json.trim().is_empty() {
            Value::Object(Default::default())
        } else {
            serde_json::from_str(json)
                .map_err(|e| bad(format!("configuration is not valid JSON: {e}")))?
        };
        if !given.is_object() {
            return Err(bad("the configuration must be a JSON object".into()));
        }
        fn pick<T>(
            given: &mut Value,
            key: &str,
            code: fn(i32) -> Result<T, ConfigError>,
            name: fn(&str) -> Result<T, ConfigError>,
        ) -> Result<Option<T>, ConfigError> {
            match given.get(key) {
                None => Ok(None),
                Some(Value::String(s)) => name(s).map(Some),
                Some(v) => match v.as_i64().and_then(|c| i32::try_from(c).ok()) {
                    Some(c) => code(c).map(Some),
                    None => Err(ConfigError::Inconsistent(format!(
                        "{key} must be a name or an integer code, got {v}"
                    ))),
                },
            }
        }
        let law = pick(&mut given, "law", Law::from_code, Law::from_slug)?.unwrap_or_default();
        let plumbing = pick(
            &mut given,
            "plumbing",
            Plumbing::from_code,
            Plumbing::from_slug,
        )?
        .unwrap_or_default();
        let mut merged = serde_json::to_value(ControllerConfig::tuned(law, plumbing))
            .map_err(|e| bad(e.to_string()))?;
        given["law"] = Value::String(law.slug().into());
        given["plumbing"] = Value::String(plumbing.slug().into());
        merge(&mut merged, &given, "")?;
        let config: ControllerConfig = serde_json::from_value(merged)
            .map_err(|e| bad(format!("invalid configuration: {e}")))?;
        config.validate()?;
        Ok(config)
    }
}

/// Writes `given` over `base`, refusing keys `base` does not have.
fn merge(
    base: &mut serde_json::Value,
    given: &serde_json::Value,
    path: &str,
) -> Result<(), ConfigError> {
    use serde_json::Value;
    match (base, given) {
        (Value::Object(b), Value::Object(g)) => {
            for (k, v) in g {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                let slot = b.get_mut(k).ok_or_else(|| ConfigError::UnknownKnob {
                    name: p.clone(),
                    known: knob::all().map(|k| k.path).collect::<Vec<_>>().join(", "),
                })?;
                merge(slot, v, &p)?;
            }
            Ok(())
        }
        (b, g) => {
            *b = g.clone();
            Ok(())
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AltitudeController {
    config: ControllerConfig,
    stages: Stages,
    rate: RateStage,
    reference_filter: DerivativeFilter,
    demand: DemandStage,
    offset: LearnedOffset,
    law: LawCore,
    /// The last command, clamped, m/s^2.
    last_command: f64,
    /// The one before it: what a Jacobi master applied over the step now ending.
    previous_command: f64,
    /// That command through the actuator lag: what the observers assume the wings give.
    applied: f64,
    attitude: AttitudeHold,
    mixer: Mixer,
    last: Command,
    /// A step produced a non-finite signal (a step far longer than the laws can discretise,
    /// a measurement beyond any physical range): the state is lost until [`Self::reset`].
    #[serde(default)]
    diverged: bool,
}

impl AltitudeController {
    /// Checks a controller read back from a saved state, which carries each stage's copy of
    /// the configuration its steps take their bounds from: the configuration must validate,
    /// and the plumbing's stages and the law (with its own configuration) must be the ones it
    /// names.
    pub fn check_restored(&self) -> Result<(), ConfigError> {
        let c = &self.config;
        c.validate()?;
        if self.stages != Stages::of(c.plumbing) {
            return Err(ConfigError::Inconsistent(format!(
                "the saved stages are not those of plumbing {:?}",
                c.plumbing.slug()
            )));
        }
        let law_matches = match (&self.law, c.law) {
            (LawCore::Pid(l), Law::Pid) => l.config == c.pid,
            (LawCore::Fuzzy(l), Law::AdaptiveFuzzy | Law::FixedFuzzy) => {
                l.config == c.fuzzy && l.learning == (c.law == Law::AdaptiveFuzzy)
            }
            (LawCore::Adrc(l), Law::Adrc) => l.config == c.adrc,
            (LawCore::Paper(l), Law::PaperFuzzy) => l.config == c.paper,
            _ => false,
        };
        if !law_matches {
            return Err(ConfigError::Inconsistent(format!(
                "the saved law or its settings are not law {:?} of the saved configuration",
                c.law.slug()
            )));
        }
        Ok(())
    }

    /// Validates the configuration and builds the law on its plumbing (placing the fuzzy
    /// sets by FCM, deterministically).
    pub fn new(config: ControllerConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        let stages = Stages::of(config.plumbing);
        let lift = config.lift_law();
        let authority = stages.output.range(&lift, 1.0);
        let demand = DemandStage::new(
            stages.demand,
            config.closing_gain(),
            authority,
            &config.stages,
        );
        let law = LawCore::new(&config, demand.curve(), authority);
        let mut c = Self {
            stages,
            rate: RateStage::new(stages.rate, &config.stages),
            reference_filter: DerivativeFilter::new(config.stages.reference_filter_tau),
            demand,
            offset: LearnedOffset::default(),
            law,
            last_command: 0.0,
            previous_command: 0.0,
            applied: 0.0,
            attitude: AttitudeHold::new(config.attitude.clone()),
            mixer: Mixer {
                limit_deg: config.amplitude_limit_deg,
            },
            last: Command::default(),
            diverged: false,
            config,
        };
        c.last = c.idle_command();
        Ok(c)
    }

    fn idle_command(&self) -> Command {
        let h = self.config.hover_amplitude_deg;
        Command {
            amp_deg: [h; 4],
            collective_deg: h,
            ..Command::default()
        }
    }

    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    pub fn law(&self) -> Law {
        self.config.law
    }

    pub fn plumbing(&self) -> Plumbing {
        self.config.plumbing
    }

    /// Clears filters, observers and integrators and returns a fuzzy rule base to its
    /// initial (FCM) state.
    pub fn reset(&mut self) {
        self.rate.reset();
        self.reference_filter.reset();
        self.offset.reset();
        self.law.reset();
        self.last_command = 0.0;
        self.previous_command = 0.0;
        self.applied = 0.0;
        self.last = self.idle_command();
        self.diverged = false;
    }

    /// One control step of `dt` seconds. Non-finite measurements or reference repeat the
    /// last command without touching any state, so a sensor glitch cannot poison what the
    /// laws have learned. A step shorter than [`MIN_STEP`] counts as a repeated sample
    /// (dt = 0). A step whose signals come out non-finite (see [`Self::diverged`]) also
    /// repeats the last command, and so does every step after it until [`Self::reset`].
    pub fn step(&mut self, meas: &Measurement, reference: f64, dt: f64) -> Command {
        let dt = if dt < MIN_STEP { dt.min(0.0) } else { dt };
        let finite = !self.diverged
            && reference.is_finite()
            && meas.altitude.is_finite()
            && meas.roll.is_finite()
            && meas.pitch.is_finite()
            && meas.w_b.iter().all(|v| v.is_finite())
            && dt.is_finite()
            && dt >= 0.0;
        if !finite {
            return self.last;
        }
        let e = reference - meas.altitude;
        let l = self.config.amplitude_limit_deg;
        let tilt = if self.config.tilt_compensation {
            1.0 / (meas.roll.cos() * meas.pitch.cos()).max(0.5).sqrt()
        } else {
            1.0
        };
        let lift = self.config.lift_law();
        let (lo, hi) = self.stages.output.range(&lift, tilt);
        // Behind a Jacobi master the command of two steps ago acted over the step now
        // ending, the last one acts over the next, and this one arrives a step from now.
        let tau = self.config.actuator_time_constant;
        let lag = |applied: f64, command: f64| applied + dt / (tau + dt) * (command - applied);
        let (acting, next, horizon) = if self.config.coupling_delay {
            (self.previous_command, self.last_command, dt)
        } else {
            (self.last_command, self.last_command, 0.0)
        };
        self.applied = lag(self.applied, acting);
        let reference_rate = self.reference_filter.update(reference, dt);
        let (e_law, de, disturbance) = self.rate.update(
            reference,
            meas.altitude,
            reference_rate,
            self.applied,
            lag(self.applied, next),
            horizon,
            dt,
        );
        let (demand, e_shaped) = self.demand.shape(e_law);
        let input = LawInput {
            e: e_law,
            e_shaped,
            demand,
            de,
            disturbance,
            reference_rate,
            altitude: meas.altitude,
            applied: self.applied,
            dt,
            lo,
            hi,
        };
        let mut v = self.law.update(&input);
        if self.stages.offset == OffsetPath::Learned {
            v += self.offset.step(
                &self.config.stages,
                de + demand,
                reference_rate,
                v,
                lo,
                hi,
                dt,
            );
        }
        // Every state feeds one of these, so a state gone to NaN or infinity shows here
        // (the actuator range would otherwise clamp it into a plausible command); the rule
        // base the adaptation just moved feeds them only from the next step on.
        let signals = [
            e_law,
            de,
            disturbance.unwrap_or(0.0),
            reference_rate,
            self.applied,
            v,
        ];
        let rules_finite = self.law.rule_base().is_none_or(RuleBase::is_finite);
        if !(rules_finite && signals.iter().all(|x| x.is_finite())) {
            self.diverged = true;
            return self.last;
        }
        self.previous_command = self.last_command;
        self.last_command = v.clamp(lo, hi);
        let level = self.stages.output.collective(&lift, self.last_command);
        let collective = (level * tilt).clamp(-l, l);
        let att = self.attitude.step(meas);
        self.last = Command {
            amp_deg: self.mixer.mix(collective, &att),
            collective_deg: collective,
            error: e,
            error_rate: de,
            saturated: v > hi || v < lo,
        };
        self.last
    }

    /// True once a step's signals came out non-finite: the state (observer, integrators,
    /// learned rules) is lost, the command stays at the last finite one, and only
    /// [`Self::reset`] brings the controller back.
    pub fn diverged(&self) -> bool {
        self.diverged
    }

    pub fn last_command(&self) -> &Command {
        &self.last
    }

    /// The rule base of a fuzzy law as it is now (learned by the adaptive laws).
    pub fn rule_base(&self) -> Option<&RuleBase> {
        self.law.rule_base()
    }

    /// The rule base of a fuzzy law as built (FCM placement and the PD-like surface).
    pub fn initial_rule_base(&self) -> Option<&RuleBase> {
        self.law.initial_rule_base()
    }

    /// The learned output offset, m/s^2 (0 unless the plumbing learns one).
    pub fn output_offset(&self) -> f64 {
        self.offset.value()
    }

    /// The PID law's integral of the error, m s (0 for the other laws).
    pub fn pid_integral(&self) -> f64 {
        match &self.law {
            LawCore::Pid(p) => p.integral(),
            _ => 0.0,
        }
    }

    pub fn law_core(&self) -> &LawCore {
        &self.law
    }

    /// The command range the output stage realises at level attitude, m/s^2.
    pub fn authority(&self) -> (f64, f64) {
        self.stages.output.range(&self.config.lift_law(), 1.0)
    }

    pub fn output_map(&self) -> OutputMap {
        self.stages.output
    }
}
