//! The top-level altitude controller: algorithm selection, hover trim, tilt compensation,
//! attitude hold and mixer.

use serde::{Deserialize, Serialize};

use crate::attitude::{AttitudeConfig, AttitudeHold};
use crate::filter::DerivativeFilter;
use crate::fuzzy_controller::{FuzzyConfig, FuzzyController};
use crate::lift::LiftLaw;
use crate::mixer::Mixer;
use crate::observer::VerticalObserver;
use crate::pid::{Pid, PidConfig};
use crate::rule_base::{RuleBase, RULES, SETS};
use crate::signals::{Command, Measurement};

/// Altitude algorithm; the integer codes are the FMU's `algorithm` parameter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Algorithm {
    #[default]
    AdaptiveFuzzy,
    Pid,
    FixedFuzzy,
}

impl Algorithm {
    pub const ALL: [Algorithm; 3] = [
        Algorithm::AdaptiveFuzzy,
        Algorithm::Pid,
        Algorithm::FixedFuzzy,
    ];

    pub fn code(self) -> i32 {
        match self {
            Algorithm::AdaptiveFuzzy => 0,
            Algorithm::Pid => 1,
            Algorithm::FixedFuzzy => 2,
        }
    }

    pub fn from_code(code: i32) -> Result<Self, String> {
        match code {
            0 => Ok(Algorithm::AdaptiveFuzzy),
            1 => Ok(Algorithm::Pid),
            2 => Ok(Algorithm::FixedFuzzy),
            _ => Err(format!(
                "algorithm must be 0 (adaptive fuzzy), 1 (PID) or 2 (fixed fuzzy), got {code}"
            )),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Algorithm::AdaptiveFuzzy => "adaptive fuzzy",
            Algorithm::Pid => "PID",
            Algorithm::FixedFuzzy => "fixed fuzzy",
        }
    }
}

/// Hover amplitude of `mav_physics::PlantParams::default()` in the cycle-averaged mode
/// (`hover_amplitude_cycle_averaged`), deg; a test keeps the two in step.
pub const DEFAULT_HOVER_AMPLITUDE_DEG: f64 = 59.937_298_533_094_41;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ControllerConfig {
    pub algorithm: Algorithm,
    /// Collective amplitude that holds the vehicle at rest, deg (feedforward trim); the
    /// altitude law only supplies the increment.
    pub hover_amplitude_deg: f64,
    /// Actuator range [-limit, limit], deg; at most 90.
    pub amplitude_limit_deg: f64,
    /// Divide the collective by sqrt(cos(roll) cos(pitch)) so the vertical lift (~ a^2)
    /// does not drop when the vehicle tilts.
    pub tilt_compensation: bool,
    /// s, first-order lag of the wing amplitudes behind their commands (the plant's
    /// `actuator_time_constant`); the fuzzy law's climb-rate observer models it.
    pub actuator_time_constant: f64,
    pub pid: PidConfig,
    pub fuzzy: FuzzyConfig,
    pub attitude: AttitudeConfig,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::AdaptiveFuzzy,
            hover_amplitude_deg: DEFAULT_HOVER_AMPLITUDE_DEG,
            amplitude_limit_deg: 90.0,
            tilt_compensation: true,
            actuator_time_constant: 0.05,
            pid: PidConfig::default(),
            fuzzy: FuzzyConfig::default(),
            attitude: AttitudeConfig::default(),
        }
    }
}

impl ControllerConfig {
    /// The lift law of the vehicle this controller is trimmed for.
    pub fn lift_law(&self) -> LiftLaw {
        LiftLaw {
            hover_deg: self.hover_amplitude_deg,
            limit_deg: self.amplitude_limit_deg,
        }
    }

    pub fn validate(&self) -> Result<(), String> {
        let l = self.amplitude_limit_deg;
        if !(l.is_finite() && l > 0.0 && l <= 90.0) {
            return Err(format!("amplitude_limit_deg must be in (0, 90], got {l}"));
        }
        let h = self.hover_amplitude_deg;
        if !(h.is_finite() && h > 0.0 && h < l) {
            return Err(format!(
                "hover_amplitude_deg must be in (0, amplitude_limit_deg = {l}), got {h}"
            ));
        }
        let tau = self.actuator_time_constant;
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(format!(
                "actuator_time_constant must be finite and >= 0 s, got {tau}"
            ));
        }
        self.pid.validate()?;
        self.fuzzy.validate()?;
        self.attitude.validate()
    }
}

/// Each law has its own error-rate filter constant (tuned with its gains); the active
/// law's one is used, and `Command::error_rate` is that filter's output.
fn rate_filter_tau(config: &ControllerConfig) -> f64 {
    match config.algorithm {
        Algorithm::Pid => config.pid.derivative_time_constant,
        Algorithm::AdaptiveFuzzy | Algorithm::FixedFuzzy => config.fuzzy.derivative_time_constant,
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AltitudeController {
    config: ControllerConfig,
    filter: DerivativeFilter,
    observer: VerticalObserver,
    /// Acceleration the fuzzy law commanded for the step now ending, m/s^2.
    last_accel: f64,
    /// That command through the actuator lag: what the observer assumes the wings gave.
    applied_accel: f64,
    pid: Pid,
    fuzzy: FuzzyController,
    attitude: AttitudeHold,
    mixer: Mixer,
    last: Command,
}

impl AltitudeController {
    /// Validates the configuration and places the fuzzy sets (FCM, deterministic).
    pub fn new(config: ControllerConfig) -> Result<Self, String> {
        config.validate()?;
        let fuzzy = FuzzyController::new(
            config.fuzzy.clone(),
            config.algorithm == Algorithm::AdaptiveFuzzy,
            &config.lift_law(),
        );
        Ok(Self::assemble(config, fuzzy))
    }

    /// As `new`, but starting the fuzzy law from a given rule base instead of the FCM one.
    pub fn with_rule_base(config: ControllerConfig, rules: RuleBase) -> Result<Self, String> {
        config.validate()?;
        if !rules.is_finite() {
            return Err("rule base must be finite".into());
        }
        let fuzzy = FuzzyController::with_rule_base(
            config.fuzzy.clone(),
            config.algorithm == Algorithm::AdaptiveFuzzy,
            &config.lift_law(),
            rules,
        );
        Ok(Self::assemble(config, fuzzy))
    }

    fn assemble(config: ControllerConfig, fuzzy: FuzzyController) -> Self {
        let mut c = Self {
            filter: DerivativeFilter::new(rate_filter_tau(&config)),
            observer: VerticalObserver::new(config.fuzzy.observer_bandwidth),
            last_accel: 0.0,
            applied_accel: 0.0,
            pid: Pid::new(config.pid.clone()),
            fuzzy,
            attitude: AttitudeHold::new(config.attitude.clone()),
            mixer: Mixer {
                limit_deg: config.amplitude_limit_deg,
            },
            last: Command::default(),
            config,
        };
        c.last = c.idle_command();
        c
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

    pub fn algorithm(&self) -> Algorithm {
        self.config.algorithm
    }

    /// Switches algorithm and resets the loop state (a mode change mid-flight must not
    /// inherit another law's integrator).
    pub fn set_algorithm(&mut self, algorithm: Algorithm) {
        self.config.algorithm = algorithm;
        self.fuzzy.learning = algorithm == Algorithm::AdaptiveFuzzy;
        self.filter = DerivativeFilter::new(rate_filter_tau(&self.config));
        self.reset();
    }

    /// Clears filters and integrators and returns the fuzzy rule base to its initial
    /// (FCM) state.
    pub fn reset(&mut self) {
        self.filter.reset();
        self.observer.reset();
        self.last_accel = 0.0;
        self.applied_accel = 0.0;
        self.pid.reset();
        self.fuzzy.reset();
        self.last = self.idle_command();
    }

    /// One control step. Non-finite measurements or reference repeat the last command
    /// without touching any state, so a sensor glitch cannot poison the learned parameters.
    pub fn step(&mut self, meas: &Measurement, reference: f64, dt: f64) -> Command {
        let finite = reference.is_finite()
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
        let trim = self.config.hover_amplitude_deg;
        let tilt = if self.config.tilt_compensation {
            1.0 / (meas.roll.cos() * meas.pitch.cos()).max(0.5).sqrt()
        } else {
            1.0
        };
        let (level, saturated, de) = match self.config.algorithm {
            Algorithm::Pid => {
                let de = self.filter.update(e, dt);
                let (lo, hi) = (-l / tilt - trim, l / tilt - trim);
                let u = self.pid.update(e, de, dt, lo, hi);
                (trim + u, u > hi || u < lo, de)
            }
            Algorithm::AdaptiveFuzzy | Algorithm::FixedFuzzy => {
                // de/dt = r' - z': the reference rate by the derivative filter, the climb
                // rate from the observer (see `observer` for why not the filtered error).
                let tau = self.config.actuator_time_constant;
                self.applied_accel += dt / (tau + dt) * (self.last_accel - self.applied_accel);
                let climb = self.observer.update(meas.altitude, self.applied_accel, dt);
                let ref_rate = self.filter.update(reference, dt);
                self.fuzzy.reference_rate = ref_rate;
                let de = ref_rate - climb;
                let lift = self.config.lift_law();
                let (lo, hi) = lift.acceleration_range(tilt);
                let a = self.fuzzy.update(e, de, dt, lo, hi);
                self.last_accel = a.clamp(lo, hi);
                (lift.collective(self.last_accel), a > hi || a < lo, de)
            }
        };
        let collective = (level * tilt).clamp(-l, l);
        let att = self.attitude.step(meas);
        self.last = Command {
            amp_deg: self.mixer.mix(collective, &att),
            collective_deg: collective,
            error: e,
            error_rate: de,
            saturated,
        };
        self.last
    }

    pub fn last_command(&self) -> &Command {
        &self.last
    }

    /// The fuzzy rule base as it is now (learned under algorithm 0, fixed otherwise).
    pub fn rule_base(&self) -> &RuleBase {
        self.fuzzy.rule_base()
    }

    /// The fuzzy rule base as built (FCM placement and the PD-like surface).
    pub fn initial_rule_base(&self) -> &RuleBase {
        self.fuzzy.initial_rule_base()
    }

    /// `centres[k][i]`: set i of input k (0 the closing-speed demand of the error, 1 the error
    /// rate), scaled units.
    pub fn centres(&self) -> &[[f64; SETS]; 2] {
        &self.fuzzy.rule_base().centres
    }

    pub fn widths(&self) -> &[[f64; SETS]; 2] {
        &self.fuzzy.rule_base().widths
    }

    /// `consequents[5 a + b]`: net vertical acceleration of the rule for sets a and b, m/s^2.
    pub fn consequents(&self) -> &[f64; RULES] {
        &self.fuzzy.rule_base().consequents
    }

    /// The fuzzy law's learned output offset, m/s^2 (0 unless algorithm 0 has learned one).
    pub fn output_offset(&self) -> f64 {
        self.fuzzy.bias()
    }

    pub fn pid_integral(&self) -> f64 {
        self.pid.integral()
    }

    pub fn fuzzy(&self) -> &FuzzyController {
        &self.fuzzy
    }
}
