//! The project's fuzzy altitude law: adaptive, or fixed (the same rule base with the
//! adaptation off, tuned on its own).
//!
//! Inputs x_e = clip(rate_scale f(e)), x_r = clip(rate_scale de/dt) in [-1, 1], with f(e) the
//! closing-speed demand of the plumbing's demand stage (lambda e, or the braking curve of
//! [`crate::closing`], lambda = `closing_gain`); the 5 x 5 rule base of [`crate::rule_base`]
//! with sets placed by FCM ([`crate::partition`]); output a net vertical acceleration, m/s^2.
//! The initial consequents are the PD-like surface theta_ab = output_scale (c_0a + c_1b)
//! (within +/-consequent_limit), so near the origin the fixed controller drives the closing
//! speed to f(e) with the loop gain K = output_scale rate_scale (1/s). Far from the sliding
//! surface that gain alone would return exponentially; the far-field term
//! (`FuzzyConfig::far_gain`) makes it return at full authority. The adaptation
//! ([`crate::adaptation`]) learns what the trim and this surface get wrong (payload, lift
//! gain, the identified plant's offsets).

use serde::{Deserialize, Serialize};

use crate::adaptation::{adapt, frozen, learning_weight, teaching_signal};
use crate::closing::ClosingCurve;
use crate::error::ConfigError;
use crate::knob::{knob, Knob};
use crate::laws::LawInput;
use crate::partition::{place, PartitionSpec};
use crate::rule_base::{Inference, RuleBase, RULES, SETS};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FuzzyConfig {
    /// 1/s: the law's closing gain lambda, the decay rate the sliding error
    /// s = de/dt + lambda e_s asks for (the slope of the closing-speed demand near the target).
    pub closing_gain: f64,
    /// s/m: a closing speed (demanded or flown) of 1 / rate_scale maps to the edge of the
    /// input range.
    pub rate_scale: f64,
    /// m/s^2 per unit of scaled input: slope of the initial surface.
    pub output_scale: f64,
    /// (m/s^2) / (m/s) / s: consequent learning rate.
    pub rate_consequent: f64,
    /// 1 / (m/s) / s: centre learning rate (scaled units per s per unit of s).
    pub rate_centre: f64,
    /// 1 / (m/s) / s: width learning rate.
    pub rate_width: f64,
    /// 1/s: leakage toward the initial rule base.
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
    /// The tuner's starting point (placed by hand); the shipped values of the fixed and the
    /// adaptive law come from [`crate::tuned`]. The leakage, dead zone, width bounds and FCM
    /// settings are design choices, not tuned.
    fn default() -> Self {
        Self {
            closing_gain: 1.5,
            rate_scale: 0.25,
            output_scale: 40.0,
            rate_consequent: 0.5,
            rate_centre: 0.2,
            rate_width: 0.1,
            leakage: 0.0001,
            teach_limit: 1.0,
            far_gain: 0.0,
            dead_zone: 0.01,
            width_scale: 1.0,
            width_min: 0.05,
            width_max: 1.0,
            consequent_limit: 100.0,
            fcm_exponent: 2.0,
            fcm_seed: 1,
        }
    }
}

/// The rule-base surface, shared by the fixed and the adaptive law.
pub const FUZZY_SURFACE_KNOBS: &[Knob] = &[
    knob!("closing_gain", fuzzy.closing_gain, "1/s", (> 0.0, 1e3), Log(0.3, 30.0),
        "Closing gain lambda: slope of the closing-speed demand near the target"),
    knob!("rate_scale", fuzzy.rate_scale, "s/m", (> 0.0, 1e3), Log(0.005, 3.0),
        "Input scaling of the closing speeds lambda e_s and de/dt"),
    knob!("output_scale", fuzzy.output_scale, "m/s2", (> 0.0, 1e4), Log(2.0, 300.0),
        "Slope of the initial surface per unit of scaled input"),
    knob!("width_scale", fuzzy.width_scale, "", (> 0.0, 100.0), Log(0.5, 4.0),
        "Multiplier on the FCM-derived set widths"),
    knob!("consequent_limit", fuzzy.consequent_limit, "m/s2", (> 0.0, 1e4), Log(20.0, 300.0),
        "Bound on every rule consequent"),
    knob!("teach_limit", fuzzy.teach_limit, "m/s", (> 0.0, 100.0), Log(0.05, 5.0),
        "Half-width of the zone around the sliding surface where the rules act and learn"),
    knob!(
        "far_gain",
        fuzzy.far_gain,
        "",
        (0.0, 1e3),
        Linear(0.0, 20.0),
        "Extra loop gain beyond the zone, as a multiple of output_scale * rate_scale"
    ),
];

/// The adaptation, the adaptive law only.
pub const FUZZY_LEARNING_KNOBS: &[Knob] = &[
    knob!(
        "rate_consequent",
        fuzzy.rate_consequent,
        "1/s2",
        (0.0, 1e6),
        RelativeRate(1e-3, 1.0),
        "Consequent learning rate on the sliding error"
    ),
    knob!(
        "rate_centre",
        fuzzy.rate_centre,
        "1/m",
        (0.0, 1e3),
        Log(0.005, 2.0),
        "Set-centre learning rate"
    ),
    knob!(
        "rate_width",
        fuzzy.rate_width,
        "1/m",
        (0.0, 1e3),
        Log(0.005, 2.0),
        "Set-width learning rate"
    ),
];

/// Design choices of both fuzzy laws, not tuned.
pub const FUZZY_DESIGN_KNOBS: &[Knob] = &[
    knob!(
        "leakage",
        fuzzy.leakage,
        "1/s",
        (0.0, 100.0),
        Fixed,
        "Leakage of the learned parameters toward the initial rule base"
    ),
    knob!(
        "dead_zone",
        fuzzy.dead_zone,
        "m/s",
        (0.0, 100.0),
        Fixed,
        "No learning while the sliding error is below this"
    ),
    // Below about 0.02 a set is narrower than the change of a scaled input over one step and
    // exp(-d^2/2) underflows across most of the input range.
    knob!(
        "width_min",
        fuzzy.width_min,
        "",
        (0.02, 10.0),
        Fixed,
        "Smallest set width (sigma), scaled units"
    ),
    knob!(
        "width_max",
        fuzzy.width_max,
        "",
        (0.02, 10.0),
        Fixed,
        "Largest set width (sigma), scaled units"
    ),
    knob!("fcm_exponent", fuzzy.fcm_exponent, "", (> 1.0, 4.0), Fixed,
        "FCM weighting exponent m of the set placement"),
];

impl FuzzyConfig {
    /// The rules between knobs that their ranges cannot say.
    pub fn check_consistency(&self) -> Result<(), ConfigError> {
        if self.width_max < self.width_min {
            return Err(ConfigError::Inconsistent(format!(
                "fuzzy.width_max ({}) must be >= fuzzy.width_min ({})",
                self.width_max, self.width_min
            )));
        }
        if self.dead_zone >= self.teach_limit {
            return Err(ConfigError::Inconsistent(format!(
                "fuzzy.dead_zone ({}) must be below fuzzy.teach_limit ({})",
                self.dead_zone, self.teach_limit
            )));
        }
        Ok(())
    }

    /// K = output_scale rate_scale, 1/s: the gain of the initial surface from the closing-speed
    /// error to the output, per unit of output scaling.
    pub fn loop_gain(&self) -> f64 {
        self.output_scale * self.rate_scale
    }

    /// What FCM places the sets from, for the closing-speed demand `curve` and the
    /// level-attitude command range `authority`.
    pub fn partition_spec(&self, curve: &ClosingCurve, authority: (f64, f64)) -> PartitionSpec {
        PartitionSpec {
            curve: *curve,
            rate_scale: self.rate_scale,
            loop_gain: self.loop_gain(),
            acceleration_range: authority,
            fcm_exponent: self.fcm_exponent,
            fcm_seed: self.fcm_seed,
            width_scale: self.width_scale,
            width_min: self.width_min,
            width_max: self.width_max,
        }
    }

    /// The rule base before any learning: FCM-placed sets and the PD-like surface.
    pub fn initial_rule_base(&self, curve: &ClosingCurve, authority: (f64, f64)) -> RuleBase {
        let p = place(&self.partition_spec(curve, authority));
        pd_surface(
            p.centres,
            p.widths,
            self.output_scale,
            self.consequent_limit,
        )
    }
}

/// The PD-like consequent surface theta_ab = scale (c_0a + c_1b) on given sets, each within
/// +/-limit. It is not clipped to the actuator's authority: a weighted average only reaches
/// full climb or full braking where the rules around it ask for more.
pub fn pd_surface(
    centres: [[f64; SETS]; 2],
    widths: [[f64; SETS]; 2],
    scale: f64,
    limit: f64,
) -> RuleBase {
    let mut consequents = [0.0; RULES];
    for a in 0..SETS {
        for b in 0..SETS {
            let v = scale * (centres[0][a] + centres[1][b]);
            consequents[a * SETS + b] = v.clamp(-limit, limit);
        }
    }
    RuleBase {
        centres,
        widths,
        consequents,
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FuzzyController {
    pub config: FuzzyConfig,
    /// Adaptation on (adaptive law) or off (fixed law).
    pub learning: bool,
    rules: RuleBase,
    initial: RuleBase,
    /// Steps in which the law was frozen by saturation (diagnostic).
    frozen_steps: u64,
}

impl FuzzyController {
    /// A controller starting from (and leaking toward) the rule base `rules`, usually
    /// [`FuzzyConfig::initial_rule_base`].
    pub fn new(config: FuzzyConfig, learning: bool, rules: RuleBase) -> Self {
        Self {
            config,
            learning,
            rules,
            initial: rules,
            frozen_steps: 0,
        }
    }

    /// The scaled inputs (x_e, x_r) for the closing-speed demand f(e) and the rate de/dt.
    pub fn scaled_inputs(&self, demand: f64, de: f64) -> [f64; 2] {
        clip(self.unclipped_inputs(demand, de))
    }

    fn unclipped_inputs(&self, demand: f64, de: f64) -> [f64; 2] {
        let k = self.config.rate_scale;
        [k * demand, k * de]
    }

    /// Net vertical acceleration command (m/s^2, unclamped); learns afterwards when enabled.
    pub fn update(&mut self, x: &LawInput) -> f64 {
        let Output {
            inf,
            sliding,
            beta,
            u,
        } = self.output(x.demand, x.de, x.reference_rate);
        if self.learning && x.dt > 0.0 && beta > 0.0 {
            let law = &self.config;
            let s = teaching_signal(sliding, law.teach_limit, law.dead_zone);
            if frozen(u, s, x.lo, x.hi) {
                self.frozen_steps += 1;
            } else if s != 0.0 || law.leakage > 0.0 {
                adapt(
                    &mut self.rules,
                    &self.initial,
                    &inf,
                    beta,
                    s,
                    x.dt,
                    (x.lo, x.hi),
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
    fn output(&self, demand: f64, de: f64, reference_rate: f64) -> Output {
        let raw = self.unclipped_inputs(demand, de);
        let x = clip(raw);
        let inf = self.rules.infer(x);
        let sliding = de + demand;
        let fade = self.reference_fade(reference_rate);
        let far = self.far_field(sliding, fade);
        if !self.learning {
            return Output {
                u: inf.u + far,
                inf,
                sliding,
                beta: 0.0,
            };
        }
        let beta = learning_weight(raw, sliding, &self.config) * fade;
        Output {
            u: self.blend(inf.u, beta, x) + far,
            inf,
            sliding,
            beta,
        }
    }

    /// 1 for a still reference, 0 once it moves at `teach_limit` or faster: then the error
    /// reflects how fast the vehicle can follow, not a wrong rule or a state far off the
    /// surface, so neither the learning nor the far-field term should act on it.
    fn reference_fade(&self, reference_rate: f64) -> f64 {
        (1.0 - reference_rate.abs() / self.config.teach_limit).clamp(0.0, 1.0)
    }

    /// The extra output beyond the learning zone (see `FuzzyConfig::far_gain`).
    fn far_field(&self, sliding: f64, fade: f64) -> f64 {
        let c = &self.config;
        let excess = (sliding.abs() - c.teach_limit).max(0.0);
        (c.far_gain * c.loop_gain() * excess * fade).copysign(sliding)
    }

    /// The output `update` would apply for these inputs, without learning.
    pub fn evaluate(&self, demand: f64, de: f64, reference_rate: f64) -> f64 {
        self.output(demand, de, reference_rate).u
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
