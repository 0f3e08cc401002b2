//! The fuzzy altitude law: adaptive (algorithm 0) or fixed (algorithm 2, same rule base with
//! the adaptation off).
//!
//! Inputs x_e = clip(error_scale e), x_r = clip(rate_scale de/dt) in [-1, 1]; the 5 x 5 rule
//! base of [`crate::rule_base`] with sets placed by FCM ([`crate::partition`]); output the
//! collective increment over the hover trim, deg. The initial consequents are the PD-like
//! surface theta_ab = output_scale clip(c_0a + c_1b, -1, 1), so near the origin the fixed
//! controller acts as a PD with kp ~ output_scale error_scale, kd ~ output_scale rate_scale,
//! and the adaptation learns what the trim and this surface get wrong (payload, gain changes).

use serde::{Deserialize, Serialize};

use crate::adaptation::{adapt, frozen, learning_weight, teaching_signal};
use crate::partition::{place, PartitionSpec};
use crate::rule_base::{RuleBase, RULES, SETS};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FuzzyConfig {
    /// 1/m: e = 1 / error_scale maps to the edge of the input range.
    pub error_scale: f64,
    /// s/m.
    pub rate_scale: f64,
    /// deg: the largest initial consequent.
    pub output_scale: f64,
    /// s, time constant of the error-rate filter.
    pub derivative_time_constant: f64,
    /// 1/s: slope of the sliding error s = de/dt + lambda e (the decay rate the learning
    /// asks for), also the decay rate of the FCM data trajectories.
    pub lambda: f64,
    /// deg / (m/s) / s: consequent learning rate.
    pub rate_consequent: f64,
    /// 1 / (m/s) / s: centre learning rate (scaled units per s per unit of s).
    pub rate_centre: f64,
    /// 1 / (m/s) / s: width learning rate.
    pub rate_width: f64,
    /// 1/s: leakage toward the initial rule base.
    pub leakage: f64,
    /// m/s: |s| used for learning is bounded by this.
    pub teach_limit: f64,
    /// m/s: no learning while |s| is below this (noise alone does not teach).
    pub dead_zone: f64,
    /// Multiplier on the FCM-derived sigmas: FCM measures how tight the data clusters are,
    /// which is narrower than the overlap a smooth control surface wants.
    pub width_scale: f64,
    /// Smallest Gaussian sigma, scaled units.
    pub width_min: f64,
    /// Largest Gaussian sigma, scaled units.
    pub width_max: f64,
    /// deg: bound on every consequent.
    pub consequent_limit: f64,
    /// FCM weighting exponent m.
    pub fcm_exponent: f64,
    /// Seed of the FCM random starts (the placement is deterministic for a given config).
    pub fcm_seed: u64,
}

impl Default for FuzzyConfig {
    /// Scaling gains, rate filter, set overlap, lambda, learning rates and leakage tuned by
    /// `cargo run --release -p mav-control --example tune -- 200 2024` (see `tuning`: 200
    /// closed-loop evaluations of the training set on the cycle-averaged physics plant,
    /// never the paper's references; training cost 0.5451 m). The limits, dead zone and FCM
    /// settings are design choices, not tuned.
    fn default() -> Self {
        Self {
            error_scale: 2.683_335_046_090_866_7,
            rate_scale: 0.020_400_469_235_504_905,
            output_scale: 59.040_283_750_404_72,
            derivative_time_constant: 0.038_942_204_733_888_56,
            lambda: 1.331_929_021_637_129_6,
            rate_consequent: 55.328_070_926_062_18,
            rate_centre: 0.094_196_583_495_842_09,
            rate_width: 0.103_722_266_300_543_57,
            leakage: 1e-4,
            teach_limit: 2.0,
            dead_zone: 0.01,
            width_scale: 4.0,
            width_min: 0.05,
            width_max: 1.0,
            consequent_limit: 90.0,
            fcm_exponent: 2.0,
            fcm_seed: 1,
        }
    }
}

impl FuzzyConfig {
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("fuzzy.error_scale", self.error_scale),
            ("fuzzy.rate_scale", self.rate_scale),
            ("fuzzy.output_scale", self.output_scale),
            ("fuzzy.lambda", self.lambda),
            ("fuzzy.teach_limit", self.teach_limit),
            ("fuzzy.width_scale", self.width_scale),
            ("fuzzy.width_min", self.width_min),
            ("fuzzy.width_max", self.width_max),
            ("fuzzy.consequent_limit", self.consequent_limit),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} must be finite and > 0, got {v}"));
            }
        }
        let non_negative = [
            ("fuzzy.rate_consequent", self.rate_consequent),
            ("fuzzy.rate_centre", self.rate_centre),
            ("fuzzy.rate_width", self.rate_width),
            ("fuzzy.leakage", self.leakage),
            ("fuzzy.dead_zone", self.dead_zone),
            (
                "fuzzy.derivative_time_constant",
                self.derivative_time_constant,
            ),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} must be finite and >= 0, got {v}"));
            }
        }
        // Below about 0.02 a set is narrower than the change of a scaled input over one step
        // and exp(-d^2/2) underflows across most of the input range.
        if self.width_min < 0.02 {
            return Err(format!(
                "fuzzy.width_min must be >= 0.02, got {}",
                self.width_min
            ));
        }
        if self.width_max < self.width_min {
            return Err(format!(
                "fuzzy.width_max ({}) must be >= fuzzy.width_min ({})",
                self.width_max, self.width_min
            ));
        }
        if self.dead_zone >= self.teach_limit {
            return Err(format!(
                "fuzzy.dead_zone ({}) must be below fuzzy.teach_limit ({})",
                self.dead_zone, self.teach_limit
            ));
        }
        if !(self.fcm_exponent.is_finite() && self.fcm_exponent > 1.0 && self.fcm_exponent <= 4.0) {
            return Err(format!(
                "fuzzy.fcm_exponent must be in (1, 4], got {}",
                self.fcm_exponent
            ));
        }
        Ok(())
    }

    fn partition_spec(&self) -> PartitionSpec {
        PartitionSpec {
            error_scale: self.error_scale,
            rate_scale: self.rate_scale,
            lambda: self.lambda,
            fcm_exponent: self.fcm_exponent,
            fcm_seed: self.fcm_seed,
            width_scale: self.width_scale,
            width_min: self.width_min,
            width_max: self.width_max,
        }
    }

    /// The rule base before any learning: FCM-placed sets and the PD-like surface.
    pub fn initial_rule_base(&self) -> RuleBase {
        let p = place(&self.partition_spec());
        self.rule_base_on(p.centres, p.widths)
    }

    /// The PD-like consequent surface on given sets.
    pub fn rule_base_on(&self, centres: [[f64; SETS]; 2], widths: [[f64; SETS]; 2]) -> RuleBase {
        let mut consequents = [0.0; RULES];
        for a in 0..SETS {
            for b in 0..SETS {
                let v = self.output_scale * (centres[0][a] + centres[1][b]).clamp(-1.0, 1.0);
                consequents[a * SETS + b] = v.clamp(-self.consequent_limit, self.consequent_limit);
            }
        }
        RuleBase {
            centres,
            widths,
            consequents,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FuzzyController {
    pub config: FuzzyConfig,
    /// Adaptation on (algorithm 0) or off (algorithm 2).
    pub learning: bool,
    rules: RuleBase,
    initial: RuleBase,
    /// Steps in which the law was frozen by saturation (diagnostic).
    frozen_steps: u64,
}

impl FuzzyController {
    /// Runs the FCM placement; the config must be valid.
    pub fn new(config: FuzzyConfig, learning: bool) -> Self {
        let initial = config.initial_rule_base();
        Self::with_rule_base(config, learning, initial)
    }

    /// A controller starting from (and leaking toward) a given rule base.
    pub fn with_rule_base(config: FuzzyConfig, learning: bool, rules: RuleBase) -> Self {
        Self {
            config,
            learning,
            rules,
            initial: rules,
            frozen_steps: 0,
        }
    }

    pub fn scaled_inputs(&self, e: f64, de: f64) -> [f64; 2] {
        let [a, b] = self.unclipped_inputs(e, de);
        [a.clamp(-1.0, 1.0), b.clamp(-1.0, 1.0)]
    }

    fn unclipped_inputs(&self, e: f64, de: f64) -> [f64; 2] {
        [self.config.error_scale * e, self.config.rate_scale * de]
    }

    /// Output increment over trim (deg, unclamped) for error `e` and filtered rate `de`;
    /// learns afterwards when enabled. `lo..hi` is the increment the actuator can realise.
    pub fn update(&mut self, e: f64, de: f64, dt: f64, lo: f64, hi: f64) -> f64 {
        let x = self.scaled_inputs(e, de);
        let inf = self.rules.infer(x);
        if !self.learning {
            return inf.u;
        }
        let beta = learning_weight(self.unclipped_inputs(e, de));
        let u = self.blend(inf.u, beta, x);
        if dt > 0.0 && beta > 0.0 {
            let law = &self.config;
            let s = teaching_signal(e, de, law);
            if frozen(u, s, lo, hi) {
                self.frozen_steps += 1;
            } else if s != 0.0 || law.leakage > 0.0 {
                adapt(
                    &mut self.rules,
                    &self.initial,
                    &inf,
                    beta,
                    s,
                    dt,
                    (lo, hi),
                    law,
                );
            }
        }
        u
    }

    /// Learned output handed over to the initial rule base (the supervisor) near the edge
    /// of the learning zone; see [`crate::adaptation`].
    fn blend(&self, u_learned: f64, beta: f64, x: [f64; 2]) -> f64 {
        if beta >= 1.0 {
            u_learned
        } else {
            beta * u_learned + (1.0 - beta) * self.initial.infer(x).u
        }
    }

    /// The output for given inputs without learning.
    pub fn evaluate(&self, e: f64, de: f64) -> f64 {
        let x = self.scaled_inputs(e, de);
        let u = self.rules.infer(x).u;
        if self.learning {
            self.blend(u, learning_weight(self.unclipped_inputs(e, de)), x)
        } else {
            u
        }
    }

    pub fn rule_base(&self) -> &RuleBase {
        &self.rules
    }

    pub fn initial_rule_base(&self) -> &RuleBase {
        &self.initial
    }

    pub fn frozen_steps(&self) -> u64 {
        self.frozen_steps
    }

    /// Back to the rule base it was built with.
    pub fn reset(&mut self) {
        self.rules = self.initial;
        self.frozen_steps = 0;
    }
}
