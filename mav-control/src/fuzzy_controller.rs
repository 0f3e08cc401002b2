//! The fuzzy altitude law: adaptive (algorithm 0) or fixed (algorithm 2, same rule base with
//! the adaptation off).
//!
//! Inputs x_e = clip(rate_scale f(e)), x_r = clip(rate_scale de/dt) in [-1, 1], with f the
//! closing-speed demand of [`crate::closing`]; the 5 x 5 rule base of [`crate::rule_base`] with
//! sets placed by FCM ([`crate::partition`]); output the net vertical acceleration, m/s^2,
//! turned into a collective by the lift law ([`crate::lift`]). The initial consequents are the
//! PD-like surface theta_ab = output_scale (c_0a + c_1b) (within +/-consequent_limit), so near
//! the origin the fixed controller drives the closing speed to f(e) with the loop gain
//! K = output_scale rate_scale (1/s). Far from the sliding surface that gain alone would return
//! exponentially; the far-field term (`FuzzyConfig::far_gain`) makes it return at full
//! authority. The adaptation learns what the trim and this surface get wrong (payload, lift
//! gain, the identified plant's offsets).

use serde::{Deserialize, Serialize};

use crate::adaptation::{adapt, frozen, learning_weight, teaching_signal};
use crate::closing::ClosingCurve;
use crate::lift::LiftLaw;
use crate::partition::{place, PartitionSpec};
use crate::rule_base::{Inference, RuleBase, RULES, SETS};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FuzzyConfig {
    /// 1/s: slope of the closing-speed demand f(e) near the target, the decay rate the
    /// sliding error s = de/dt + f(e) asks for.
    pub closing_gain: f64,
    /// Fraction of the actuator's braking authority the demand f(e) plans with, in (0, 1].
    pub braking_fraction: f64,
    /// s/m: a closing speed (demanded or flown) of 1 / rate_scale maps to the edge of the
    /// input range.
    pub rate_scale: f64,
    /// m/s^2 per unit of scaled input: slope of the initial surface.
    pub output_scale: f64,
    /// s, time constant of the reference-rate filter.
    pub derivative_time_constant: f64,
    /// rad/s, bandwidth of the climb-rate observer ([`crate::observer`]).
    pub observer_bandwidth: f64,
    /// (m/s^2) / (m/s) / s: consequent learning rate.
    pub rate_consequent: f64,
    /// 1 / (m/s) / s: centre learning rate (scaled units per s per unit of s).
    pub rate_centre: f64,
    /// 1 / (m/s) / s: width learning rate.
    pub rate_width: f64,
    /// (m/s^2) / (m/s) / s: learning rate of the output offset, the one parameter every
    /// rule shares (the trim error the lift law does not know).
    pub rate_bias: f64,
    /// m/s^2: bound on the learned output offset.
    pub bias_limit: f64,
    /// 1/s: leakage toward the initial rule base (and the offset toward 0).
    pub leakage: f64,
    /// m/s: the width of the zone around the sliding surface where the rule base acts. The
    /// law learns only while |s| is below this (fading out over its outer fifth), where the
    /// rule base rather than the plant's limits decides the error; beyond it the far-field
    /// term acts. A reference moving at this rate or faster turns both off.
    pub teach_limit: f64,
    /// Extra loop gain beyond the learning zone, as a multiple of the loop gain K: the output
    /// gains far_gain K (|s| - teach_limit) toward s = 0 wherever |s| exceeds teach_limit,
    /// scaled by 1 - |r'| / teach_limit, so a state far from the sliding surface is driven
    /// back at up to full authority instead of exponentially, and a reference too fast to
    /// follow is not chased.
    pub far_gain: f64,
    /// m/s: no learning while |s| is below this (noise alone does not teach).
    pub dead_zone: f64,
    /// Multiplier on the FCM-derived sigmas: FCM measures how tight the data clusters are,
    /// which is narrower than the overlap a smooth control surface wants.
    pub width_scale: f64,
    /// Smallest Gaussian sigma, scaled units.
    pub width_min: f64,
    /// Largest Gaussian sigma, scaled units.
    pub width_max: f64,
    /// m/s^2: bound on every consequent.
    pub consequent_limit: f64,
    /// FCM weighting exponent m.
    pub fcm_exponent: f64,
    /// Seed of the FCM random starts (the placement is deterministic for a given config).
    pub fcm_seed: u64,
}

impl Default for FuzzyConfig {
    /// Closing curve, scaling gains, set overlap, observer bandwidth, consequent bound,
    /// learning rates, offset bound, learning zone and far-field gain tuned by `cargo run
    /// --release -p mav-control --example tune -- 3000 1,2,3,2024` (see `tuning`: per seed
    /// 3000 closed-loop evaluations of the training set on the cycle-averaged physics plant
    /// and the identified model, coupled as the FMUs are, never the paper's references; seed
    /// 2024 kept at training cost 0.5293 m, then refined with the far-field gain to 0.5287 m).
    /// The reference-rate filter, leakage, dead zone, width bounds and FCM settings are
    /// design choices, not tuned.
    fn default() -> Self {
        Self {
            closing_gain: 3.0393049704211177,
            braking_fraction: 0.999884033203125,
            rate_scale: 0.03468449862418342,
            output_scale: 146.26356707722957,
            derivative_time_constant: 0.001,
            observer_bandwidth: 13.61077730410844,
            rate_consequent: 13.136079979284368,
            rate_centre: 0.31527626575157797,
            rate_width: 0.24506871411722003,
            rate_bias: 15.418632673210041,
            bias_limit: 4.718800307545699,
            leakage: 0.0001,
            teach_limit: 4.182033065000957,
            far_gain: 5.1611328125,
            dead_zone: 0.01,
            width_scale: 3.2103212874620004,
            width_min: 0.05,
            width_max: 1.0,
            consequent_limit: 299.99999999999994,
            fcm_exponent: 2.0,
            fcm_seed: 1,
        }
    }
}

impl FuzzyConfig {
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("fuzzy.closing_gain", self.closing_gain),
            ("fuzzy.rate_scale", self.rate_scale),
            ("fuzzy.output_scale", self.output_scale),
            ("fuzzy.teach_limit", self.teach_limit),
            ("fuzzy.width_scale", self.width_scale),
            ("fuzzy.width_min", self.width_min),
            ("fuzzy.width_max", self.width_max),
            ("fuzzy.consequent_limit", self.consequent_limit),
            ("fuzzy.bias_limit", self.bias_limit),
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
            ("fuzzy.rate_bias", self.rate_bias),
            ("fuzzy.far_gain", self.far_gain),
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
        let w = self.observer_bandwidth;
        if !(w.is_finite() && w > 0.0 && w <= 1000.0) {
            return Err(format!(
                "fuzzy.observer_bandwidth must be in (0, 1000] rad/s, got {w}"
            ));
        }
        let b = self.braking_fraction;
        if !(b.is_finite() && b > 0.0 && b <= 1.0) {
            return Err(format!("fuzzy.braking_fraction must be in (0, 1], got {b}"));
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

    /// The demand f(e) for a vehicle with lift law `lift`, planned on its level-attitude
    /// authority.
    pub fn closing_curve(&self, lift: &LiftLaw) -> ClosingCurve {
        let (lo, hi) = lift.acceleration_range(1.0);
        ClosingCurve {
            gain: self.closing_gain,
            brake_climbing: self.braking_fraction * -lo,
            brake_descending: self.braking_fraction * hi,
        }
    }

    /// K = output_scale rate_scale, 1/s: the gain of the initial surface from the closing-speed
    /// error to the output, per unit of output scaling.
    pub fn loop_gain(&self) -> f64 {
        self.output_scale * self.rate_scale
    }

    /// What FCM places the sets from, for a vehicle with lift law `lift`.
    pub fn partition_spec(&self, lift: &LiftLaw) -> PartitionSpec {
        PartitionSpec {
            curve: self.closing_curve(lift),
            rate_scale: self.rate_scale,
            loop_gain: self.loop_gain(),
            acceleration_range: lift.acceleration_range(1.0),
            fcm_exponent: self.fcm_exponent,
            fcm_seed: self.fcm_seed,
            width_scale: self.width_scale,
            width_min: self.width_min,
            width_max: self.width_max,
        }
    }

    /// The rule base before any learning: FCM-placed sets and the PD-like surface.
    pub fn initial_rule_base(&self, lift: &LiftLaw) -> RuleBase {
        let p = place(&self.partition_spec(lift));
        self.rule_base_on(p.centres, p.widths)
    }

    /// The PD-like consequent surface on given sets. It is not clipped to the actuator's
    /// authority: a weighted average only reaches full climb or full braking where the rules
    /// around it ask for more.
    pub fn rule_base_on(&self, centres: [[f64; SETS]; 2], widths: [[f64; SETS]; 2]) -> RuleBase {
        let mut consequents = [0.0; RULES];
        for a in 0..SETS {
            for b in 0..SETS {
                let v = self.output_scale * (centres[0][a] + centres[1][b]);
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
    pub reference_rate: f64,
    curve: ClosingCurve,
    rules: RuleBase,
    initial: RuleBase,
    /// Learned output offset, m/s^2, added to the rule base's output.
    bias: f64,
    /// Steps in which the law was frozen by saturation (diagnostic).
    frozen_steps: u64,
}

impl FuzzyController {
    /// Runs the FCM placement; the config must be valid.
    pub fn new(config: FuzzyConfig, learning: bool, lift: &LiftLaw) -> Self {
        let initial = config.initial_rule_base(lift);
        Self::with_rule_base(config, learning, lift, initial)
    }

    /// A controller starting from (and leaking toward) a given rule base.
    pub fn with_rule_base(
        config: FuzzyConfig,
        learning: bool,
        lift: &LiftLaw,
        rules: RuleBase,
    ) -> Self {
        Self {
            curve: config.closing_curve(lift),
            config,
            learning,
            reference_rate: 0.0,
            rules,
            initial: rules,
            bias: 0.0,
            frozen_steps: 0,
        }
    }

    pub fn scaled_inputs(&self, e: f64, de: f64) -> [f64; 2] {
        clip(self.unclipped_inputs(self.curve.demand(e), de))
    }

    /// The scaled inputs before clipping, from the demand f(e) and the rate.
    fn unclipped_inputs(&self, demand: f64, de: f64) -> [f64; 2] {
        let k = self.config.rate_scale;
        [k * demand, k * de]
    }

    /// Net vertical acceleration command (m/s^2, unclamped) for error `e` and filtered rate
    /// `de`; learns afterwards when enabled. `lo..hi` is the acceleration the actuator can
    /// realise now.
    pub fn update(&mut self, e: f64, de: f64, dt: f64, lo: f64, hi: f64) -> f64 {
        let Output {
            inf,
            sliding,
            beta,
            u,
        } = self.output(e, de);
        if self.learning && dt > 0.0 && beta > 0.0 {
            let law = &self.config;
            let s = teaching_signal(sliding, law);
            if frozen(u, s, lo, hi) {
                self.frozen_steps += 1;
            } else if s != 0.0 || law.leakage > 0.0 {
                // The offset's regressor is 1: the same gradient step as a consequent's.
                self.bias += dt * (law.rate_bias * beta * s - law.leakage * self.bias);
                self.bias = self.bias.clamp(-law.bias_limit, law.bias_limit);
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

    /// The output `update` applies, before it learns.
    fn output(&self, e: f64, de: f64) -> Output {
        // The demand once per step: it is a square root on the braking curve.
        let demand = self.curve.demand(e);
        let raw = self.unclipped_inputs(demand, de);
        let x = clip(raw);
        let inf = self.rules.infer(x);
        let sliding = de + demand;
        let far = self.far_field(sliding);
        if !self.learning {
            return Output {
                u: inf.u + far,
                inf,
                sliding,
                beta: 0.0,
            };
        }
        let beta = learning_weight(raw, sliding, &self.config) * self.reference_fade();
        // The offset corrects the trim everywhere, the supervisor's region included; it
        // learns only inside the zone, like the rules.
        Output {
            u: self.blend(inf.u, beta, x) + self.bias + far,
            inf,
            sliding,
            beta,
        }
    }

    /// 1 for a still reference, 0 once it moves at `teach_limit` or faster: then the error
    /// reflects how fast the vehicle can follow, not a wrong rule or a state far off the
    /// surface, so neither the learning nor the far-field term should act on it.
    fn reference_fade(&self) -> f64 {
        (1.0 - self.reference_rate.abs() / self.config.teach_limit).clamp(0.0, 1.0)
    }

    /// The extra output beyond the learning zone (see `FuzzyConfig::far_gain`).
    fn far_field(&self, sliding: f64) -> f64 {
        let c = &self.config;
        let excess = (sliding.abs() - c.teach_limit).max(0.0);
        (c.far_gain * c.output_scale * c.rate_scale * excess * self.reference_fade())
            .copysign(sliding)
    }

    /// The output `update` would apply for these inputs, without learning.
    pub fn evaluate(&self, e: f64, de: f64) -> f64 {
        self.output(e, de).u
    }

    pub fn closing_curve(&self) -> &ClosingCurve {
        &self.curve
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

    /// The learned output offset, m/s^2.
    pub fn bias(&self) -> f64 {
        self.bias
    }

    /// Back to the rule base it was built with, with no offset and a still reference.
    pub fn reset(&mut self) {
        self.rules = self.initial;
        self.bias = 0.0;
        self.frozen_steps = 0;
        self.reference_rate = 0.0;
    }
}

fn clip([a, b]: [f64; 2]) -> [f64; 2] {
    [a.clamp(-1.0, 1.0), b.clamp(-1.0, 1.0)]
}

/// What one evaluation of the law gives: the learned rule base's inference, the sliding
/// error, the learned part's weight beta (0 with learning off) and the applied output.
struct Output {
    inf: Inference,
    sliding: f64,
    beta: f64,
    u: f64,
}
