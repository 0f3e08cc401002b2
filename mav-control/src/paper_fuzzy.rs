//! The paper's adaptive fuzzy law as the paper states it (its section "Development of
//! Adaptive Fuzzy Controller"): inputs e and de/dt, five Gaussian sets each, product AND, the
//! weighted-average output u = sum_j w_j theta_j / sum_j w_j (its eq. 7), the centres and
//! widths of the sets re-placed during flight "by utilizing the FCM clustering technique,
//! where the error signal e(t) is utilized as a cost function", and the consequents tuned.
//!
//! What the paper leaves open, and what this implementation chooses:
//! * Scaling: x_e = clip(error_scale e_s), x_r = clip(rate_scale de/dt) in [-1, 1] (e_s = e on
//!   the plain plumbing). The output is a net vertical acceleration (m/s^2) like every law's.
//! * Initial sets: the FCM placement every fuzzy law here starts from ([`crate::partition`]),
//!   on this law's own scaling; initial consequents the PD-like surface
//!   theta_ab = output_scale (c_0a + c_1b).
//! * FCM in flight: every `period` seconds, FCM (5 clusters, m = `fcm_exponent`) on the
//!   scaled (x_e, x_r) samples of the last `window` seconds, warm-started from the cluster
//!   centres of the previous placement, for at most [`PLACEMENT_ITERATIONS`]. Each cluster gives one set per input as genfis3
//!   does (centre = the cluster centre's coordinate, sigma = `width_scale` times the
//!   membership-weighted spread, within [`width_min`, `width_max`]); the sets move a fraction
//!   `replacement` of the way to the new placement (1 = replaced outright). A collapsed
//!   partition (all the window's samples in one place, as in a long hover) is not used: it
//!   carries no information about where the sets should be.
//! * "e as the cost" for the consequents: the gradient of e^2 / 2 through the sign of the
//!   plant gain, theta_j' = rate_consequent e_s wbar_j - leakage (theta_j - theta_j0), with the
//!   same projection and saturation freeze as the project's law. With e of relative degree two
//!   this is integral action spread over the rules, not a sliding-mode law.

use std::collections::VecDeque;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::adaptation::frozen;
use crate::closing::ClosingCurve;
use crate::error::ConfigError;
use crate::fuzzy_controller::pd_surface;
use crate::knob::{knob, Knob};
use crate::laws::LawInput;
use crate::partition::{cluster_sets, place, spread, PartitionSpec};
use crate::rule_base::{RuleBase, SETS};

/// s: times this close count as equal in the window's and the placement period's
/// comparisons. A time accumulated from the steps differs between masters in the last bits
/// (libcosim's steps are differences of integer nanoseconds), and without it a placement or
/// a sample at the boundary falls one step apart and the flights part by millimetres.
const TIME_TOLERANCE: f64 = 1e-9;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PaperFuzzyConfig {
    /// 1/m: x_e = error_scale e_s.
    pub error_scale: f64,
    /// s/m: x_r = rate_scale de/dt.
    pub rate_scale: f64,
    /// m/s^2 per unit of scaled input: slope of the initial surface.
    pub output_scale: f64,
    /// Multiplier on the FCM-derived sigmas.
    pub width_scale: f64,
    /// m/s^2: bound on every consequent.
    pub consequent_limit: f64,
    /// (m/s^2) / m / s: consequent learning rate on e.
    pub rate_consequent: f64,
    /// Fraction of the way the sets move to each new FCM placement, (0, 1].
    pub replacement: f64,
    /// s: the sliding window FCM clusters.
    pub window: f64,
    /// s: time between two placements.
    pub period: f64,
    pub width_min: f64,
    pub width_max: f64,
    /// 1/s: leakage of the consequents toward their initial values.
    pub leakage: f64,
    pub fcm_exponent: f64,
    pub fcm_seed: u64,
}

impl Default for PaperFuzzyConfig {
    /// The tuner's starting point (placed by hand, the same surface as the project's law's
    /// start); the shipped values come from [`crate::tuned`]. Window, period, width bounds,
    /// leakage and FCM settings are design choices.
    fn default() -> Self {
        Self {
            error_scale: 0.375,
            rate_scale: 0.25,
            output_scale: 40.0,
            width_scale: 1.0,
            consequent_limit: 100.0,
            rate_consequent: 1.0,
            replacement: 0.5,
            window: 2.0,
            period: 0.5,
            width_min: 0.05,
            width_max: 1.0,
            leakage: 0.0001,
            fcm_exponent: 2.0,
            fcm_seed: 1,
        }
    }
}

pub const PAPER_KNOBS: &[Knob] = &[
    knob!("error_scale", paper.error_scale, "1/m", (> 0.0, 1e3), Log(0.01, 10.0),
        "Input scaling of the error"),
    knob!("rate_scale", paper.rate_scale, "s/m", (> 0.0, 1e3), Log(0.005, 3.0),
        "Input scaling of the error rate"),
    knob!("output_scale", paper.output_scale, "m/s2", (> 0.0, 1e4), Log(2.0, 300.0),
        "Slope of the initial surface per unit of scaled input"),
    knob!("width_scale", paper.width_scale, "", (> 0.0, 100.0), Log(0.5, 4.0),
        "Multiplier on the FCM-derived set widths"),
    knob!("consequent_limit", paper.consequent_limit, "m/s2", (> 0.0, 1e4), Log(20.0, 300.0),
        "Bound on every rule consequent"),
    knob!(
        "rate_consequent",
        paper.rate_consequent,
        "1/s3",
        (0.0, 1e6),
        Log(0.01, 300.0),
        "Consequent learning rate on the error"
    ),
    knob!("replacement", paper.replacement, "", (> 0.0, 1.0), Log(0.01, 1.0),
        "Fraction of the way the sets move to each new FCM placement"),
    knob!("window", paper.window, "s", (> 0.0, 100.0), Fixed,
        "Length of the sliding window of (e, de/dt) samples FCM clusters"),
    knob!("period", paper.period, "s", (> 0.0, 100.0), Fixed,
        "Time between two FCM placements"),
    knob!(
        "width_min",
        paper.width_min,
        "",
        (0.02, 10.0),
        Fixed,
        "Smallest set width (sigma), scaled units"
    ),
    knob!(
        "width_max",
        paper.width_max,
        "",
        (0.02, 10.0),
        Fixed,
        "Largest set width (sigma), scaled units"
    ),
    knob!(
        "leakage",
        paper.leakage,
        "1/s",
        (0.0, 100.0),
        Fixed,
        "Leakage of the consequents toward their initial values"
    ),
    knob!("fcm_exponent", paper.fcm_exponent, "", (> 1.0, 4.0), Fixed,
        "FCM weighting exponent m"),
];

/// Most samples the window holds, whatever the step (a bound on memory and on the cost of
/// one placement).
pub const WINDOW_CAPACITY: usize = 2048;

/// Most FCM iterations per placement. Each placement starts from the last one's centres, so
/// over a window that changes little the iterations of successive placements add up to the
/// batch solution, and over a moving one they track it; a full convergence every period
/// (about 70 iterations from a warm start) would cost seven times as much.
pub const PLACEMENT_ITERATIONS: usize = 10;

/// FCM's stopping tolerance on the change of the membership matrix (Frobenius norm).
pub const PLACEMENT_TOLERANCE: f64 = 1e-4;

impl PaperFuzzyConfig {
    pub fn check_consistency(&self) -> Result<(), ConfigError> {
        if self.width_max < self.width_min {
            return Err(ConfigError::Inconsistent(format!(
                "paper.width_max ({}) must be >= paper.width_min ({})",
                self.width_max, self.width_min
            )));
        }
        Ok(())
    }

    /// error_scale / rate_scale, 1/s: the decay rate on the initial surface's zero line.
    pub fn closing_gain(&self) -> f64 {
        self.error_scale / self.rate_scale
    }

    /// output_scale rate_scale, 1/s.
    pub fn loop_gain(&self) -> f64 {
        self.output_scale * self.rate_scale
    }

    fn partition_spec(&self, curve: &ClosingCurve, authority: (f64, f64)) -> PartitionSpec {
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
}

/// What one placement on a window gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowPlacement {
    /// Cluster centres in the scaled (x_e, x_r) plane: the next placement's warm start.
    pub clusters: [[f64; 2]; SETS],
    /// The sets per input, as in [`RuleBase`].
    pub centres: [[f64; SETS]; 2],
    pub widths: [[f64; SETS]; 2],
}

/// One FCM placement of the sets on `window`, warm-started from the cluster centres `warm`
/// (`warm[i]` = cluster i in the scaled (x_e, x_r) plane), or None when the window is too
/// short, FCM fails or the partition collapsed.
pub fn place_on_window(
    window: &[[f64; 2]],
    warm: &[[f64; 2]; SETS],
    config: &PaperFuzzyConfig,
) -> Option<WindowPlacement> {
    if window.len() < 2 * SETS {
        return None;
    }
    let data = DMatrix::from_fn(window.len(), 2, |r, c| window[r][c]);
    let mut opts = fuzzy::FcmOptions::new(SETS);
    opts.m = config.fcm_exponent;
    opts.init = fuzzy::Init::Centres(DMatrix::from_fn(SETS, 2, |i, k| warm[i][k]));
    opts.tol = PLACEMENT_TOLERANCE;
    opts.max_iter = PLACEMENT_ITERATIONS;
    opts.threads = 1;
    let res = fuzzy::fcm(&data, &opts).ok()?;
    if res.collapse.status != fuzzy::Collapse::None {
        return None;
    }
    let clusters = std::array::from_fn(|i| [res.centres[(i, 0)], res.centres[(i, 1)]]);
    let mut centres = [[0.0; SETS]; 2];
    let mut widths = [[0.0; SETS]; 2];
    for k in 0..2 {
        let mut sets = cluster_sets(window, &res, k, config.fcm_exponent, config.width_scale);
        for set in sets.iter_mut() {
            set.1 = set.1.clamp(config.width_min, config.width_max);
        }
        spread(&mut sets);
        for (i, (c, s)) in sets.into_iter().enumerate() {
            centres[k][i] = c;
            widths[k][i] = s;
        }
    }
    Some(WindowPlacement {
        clusters,
        centres,
        widths,
    })
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperFuzzy {
    pub config: PaperFuzzyConfig,
    rules: RuleBase,
    initial: RuleBase,
    /// Cluster centres of the last placement, the next one's warm start.
    clusters: [[f64; 2]; SETS],
    /// Scaled inputs of the last `window` seconds, oldest first, with their times.
    window: VecDeque<(f64, [f64; 2])>,
    /// Flight time, s.
    time: f64,
    /// Time of the last placement, s.
    placed_at: f64,
    placements: u64,
}

impl PaperFuzzy {
    /// Places the initial sets for the demand `curve` (the plumbing's) and the command range
    /// `authority`; the config must be valid.
    pub fn new(config: PaperFuzzyConfig, curve: &ClosingCurve, authority: (f64, f64)) -> Self {
        let p = place(&config.partition_spec(curve, authority));
        let rules = pd_surface(
            p.centres,
            p.widths,
            config.output_scale,
            config.consequent_limit,
        );
        Self {
            clusters: std::array::from_fn(|i| [p.centres[0][i], p.centres[1][i]]),
            config,
            rules,
            initial: rules,
            window: VecDeque::new(),
            time: 0.0,
            placed_at: 0.0,
            placements: 0,
        }
    }

    fn scaled(&self, x: &LawInput) -> [f64; 2] {
        let c = &self.config;
        [
            (c.error_scale * x.e_shaped).clamp(-1.0, 1.0),
            (c.rate_scale * x.de).clamp(-1.0, 1.0),
        ]
    }

    /// The command (m/s^2, unclamped); then adapts the consequents and, when a period has
    /// passed, re-places the sets.
    pub fn update(&mut self, x: &LawInput) -> f64 {
        let xs = self.scaled(x);
        let inf = self.rules.infer(xs);
        let u = inf.u;
        if x.dt <= 0.0 {
            return u;
        }
        let c = &self.config;
        if !frozen(u, x.e_shaped, x.lo, x.hi) {
            let lo = (-c.consequent_limit).max(x.lo);
            let hi = c.consequent_limit.min(x.hi).max(lo);
            for ((th, th0), w) in self
                .rules
                .consequents
                .iter_mut()
                .zip(&self.initial.consequents)
                .zip(&inf.wbar)
            {
                *th += x.dt * (c.rate_consequent * x.e_shaped * w - c.leakage * (*th - th0));
                *th = th.clamp(lo.min(*th0), hi.max(*th0));
            }
        }
        self.time += x.dt;
        self.window.push_back((self.time, xs));
        while self
            .window
            .front()
            .is_some_and(|&(t, _)| t <= self.time - c.window + TIME_TOLERANCE)
            || self.window.len() > WINDOW_CAPACITY
        {
            self.window.pop_front();
        }
        if self.time - self.placed_at >= c.period - TIME_TOLERANCE {
            self.placed_at = self.time;
            self.replace();
        }
        u
    }

    fn replace(&mut self) {
        let data: Vec<[f64; 2]> = self.window.iter().map(|&(_, x)| x).collect();
        let Some(p) = place_on_window(&data, &self.clusters, &self.config) else {
            return;
        };
        let a = self.config.replacement;
        for k in 0..2 {
            for i in 0..SETS {
                let (c, w) = (&mut self.rules.centres[k][i], &mut self.rules.widths[k][i]);
                *c = (1.0 - a) * *c + a * p.centres[k][i];
                *w = (1.0 - a) * *w + a * p.widths[k][i];
            }
        }
        self.clusters = p.clusters;
        self.placements += 1;
    }

    pub fn rule_base(&self) -> &RuleBase {
        &self.rules
    }

    pub fn initial_rule_base(&self) -> &RuleBase {
        &self.initial
    }

    /// The scaled samples FCM would cluster now, oldest first.
    pub fn window(&self) -> Vec<[f64; 2]> {
        self.window.iter().map(|&(_, x)| x).collect()
    }

    /// Cluster centres of the last placement (the initial sets' before the first).
    pub fn clusters(&self) -> &[[f64; 2]; SETS] {
        &self.clusters
    }

    /// Placements made so far (collapsed windows are not counted).
    pub fn placements(&self) -> u64 {
        self.placements
    }

    /// Flight time since the last placement, s.
    pub fn since_placement(&self) -> f64 {
        self.time - self.placed_at
    }

    pub fn reset(&mut self) {
        self.rules = self.initial;
        self.clusters =
            std::array::from_fn(|i| [self.initial.centres[0][i], self.initial.centres[1][i]]);
        self.window.clear();
        self.time = 0.0;
        self.placed_at = 0.0;
        self.placements = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(e: f64, de: f64) -> LawInput {
        LawInput {
            e,
            e_shaped: e,
            demand: 0.0,
            de,
            disturbance: None,
            reference_rate: 0.0,
            altitude: 0.0,
            applied: 0.0,
            dt: 0.01,
            lo: -20.0,
            hi: 20.0,
        }
    }

    #[test]
    fn the_sliding_window_placement_is_batch_fcm_on_the_window_from_the_last_centres() {
        let config = PaperFuzzyConfig {
            replacement: 1.0,
            ..PaperFuzzyConfig::default()
        };
        let mut law = PaperFuzzy::new(config.clone(), &ClosingCurve::linear(1.5), (-30.0, 12.0));
        // A decaying oscillation of the error, so the window holds structure.
        let signal = |k: usize| {
            let t = k as f64 * 0.01;
            let e = 2.0 * (-0.3 * t).exp() * (1.3 * t).cos();
            (e, -2.0 * 1.3 * (-0.3 * t).exp() * (1.3 * t).sin())
        };
        let mut k = 0;
        let mut checked = 0;
        while checked < 3 {
            let (e, de) = signal(k);
            let before_clusters = *law.clusters();
            let placements = law.placements();
            law.update(&input(e, de));
            if law.placements() > placements {
                // The placement runs after this step's sample entered the window.
                let window = law.window();
                let data = window.as_slice();
                let p = place_on_window(data, &before_clusters, &config).expect("a placement");
                assert_eq!(*law.clusters(), p.clusters);
                assert_eq!(law.rule_base().centres, p.centres);
                assert_eq!(law.rule_base().widths, p.widths);
                // And the same as a fresh batch FCM from those centres.
                let m = DMatrix::from_fn(data.len(), 2, |r, c| data[r][c]);
                let mut opts = fuzzy::FcmOptions::new(SETS);
                opts.init =
                    fuzzy::Init::Centres(DMatrix::from_fn(SETS, 2, |i, j| before_clusters[i][j]));
                opts.tol = PLACEMENT_TOLERANCE;
                opts.max_iter = PLACEMENT_ITERATIONS;
                opts.threads = 1;
                let batch = fuzzy::fcm(&m, &opts).unwrap();
                for (i, c) in p.clusters.iter().enumerate() {
                    assert_eq!(c[0], batch.centres[(i, 0)]);
                    assert_eq!(c[1], batch.centres[(i, 1)]);
                }
                checked += 1;
            }
            k += 1;
            assert!(k < 10_000, "no placement happened");
        }
        assert!(law.window().len() <= (config.window / 0.01).round() as usize + 1);
    }

    #[test]
    fn a_hover_window_collapses_and_leaves_the_sets_alone() {
        let mut law = PaperFuzzy::new(
            PaperFuzzyConfig::default(),
            &ClosingCurve::linear(1.5),
            (-30.0, 12.0),
        );
        let initial = *law.rule_base();
        for _ in 0..300 {
            law.update(&input(0.0, 0.0));
        }
        assert_eq!(law.placements(), 0);
        assert_eq!(law.rule_base().centres, initial.centres);
    }
}
