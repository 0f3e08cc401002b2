//! The plumbing: the stages around a law that are not its rule base or gains, shared by every
//! law so that a comparison compares laws.
//!
//! * **Measurement** of e and de/dt: e itself and a filtered derivative of it
//!   ([`crate::filter`]), or the observer's: the altitude and climb rate of an extended state
//!   observer ([`crate::observer`]) predicted to when the command computed now starts to act
//!   (one communication step ahead behind a Jacobi master, with the command already on its way),
//!   against the reference predicted by its rate.
//! * **Demand shaping** of e: none, or the braking curve of [`crate::closing`], which replaces e
//!   by e_s = f(e) / lambda (lambda the law's closing gain, so e_s = e near the target) and
//!   limits the closing speed a large error asks for to one the vehicle can brake from.
//! * **Output mapping** of the law's command, a net vertical acceleration v (m/s^2): a
//!   collective linear in degrees, hover + v / (dv/da at hover), or the inversion of the lift
//!   law ([`crate::lift`]).
//! * **Offset**: none, or an output offset learned from the sliding error
//!   s = de/dt + lambda e_s (a PI on s), bounded, frozen while the output is saturated in the
//!   direction it would push, and only inside a zone around the sliding surface.
//!
//! Every law works in the same units (m/s^2 out, m and m/s in), so each stage is independent of
//! the law behind it. [`Stages::of`] names the stages of each [`Plumbing`];
//! [`Stages::knobs`] says which of them each law reads, the one place that does.

use serde::{Deserialize, Serialize};

use crate::adaptation::{frozen, teaching_signal, zone_fade};
use crate::closing::ClosingCurve;
use crate::filter::DerivativeFilter;
use crate::knob::{knob, Knob};
use crate::law::{Law, Plumbing};
use crate::lift::LiftLaw;
use crate::observer::VerticalObserver;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StageConfig {
    /// s, time constant of the error-rate filter (filtered-derivative measurement).
    pub rate_filter_tau: f64,
    /// rad/s, bandwidth of the climb-rate observer (observer measurement).
    pub observer_bandwidth: f64,
    /// Fraction of the actuator's braking authority the braking curve plans with, (0, 1].
    pub braking_fraction: f64,
    /// (m/s^2) / (m/s) / s, learning rate of the output offset.
    pub offset_rate: f64,
    /// m/s^2, bound on the learned offset.
    pub offset_limit: f64,
    /// m/s, the offset learns only while |s| and the reference rate are below this.
    pub offset_zone: f64,
    /// s, time constant of the reference-rate filter (both measurements use r').
    pub reference_filter_tau: f64,
    /// 1/s, leakage of the offset toward 0.
    pub offset_leakage: f64,
    /// m/s, no offset learning while |s| is below this (noise alone does not teach).
    pub offset_dead_zone: f64,
}

impl Default for StageConfig {
    /// The tuner's starting point; the tuned values of each law come from [`crate::tuned`].
    fn default() -> Self {
        Self {
            rate_filter_tau: 0.05,
            observer_bandwidth: 10.0,
            braking_fraction: 0.5,
            offset_rate: 0.5,
            offset_limit: 5.0,
            offset_zone: 1.0,
            reference_filter_tau: 0.001,
            offset_leakage: 1e-4,
            offset_dead_zone: 0.01,
        }
    }
}

pub const STAGE_KNOBS: &[Knob] = &[
    knob!(
        "rate_filter_tau",
        stages.rate_filter_tau,
        "s",
        (0.0, 10.0),
        Log(0.005, 0.3),
        "Filtered-derivative measurement: time constant of the error-rate filter"
    ),
    knob!("observer_bandwidth", stages.observer_bandwidth, "rad/s", (> 0.0, 1000.0), Log(2.0, 60.0),
        "Observer measurement: bandwidth of the climb-rate extended state observer"),
    knob!("braking_fraction", stages.braking_fraction, "", (> 0.0, 1.0), Linear(0.05, 1.0),
        "Braking-curve demand: fraction of the braking authority the curve plans with"),
    knob!(
        "offset_rate",
        stages.offset_rate,
        "1/s2",
        (0.0, 1e6),
        RelativeRate(1e-3, 1.0),
        "Learned offset: learning rate on the sliding error"
    ),
    knob!("offset_limit", stages.offset_limit, "m/s2", (> 0.0, 50.0), Log(0.1, 20.0),
        "Learned offset: bound on the offset"),
    knob!("offset_zone", stages.offset_zone, "m/s", (> 0.0, 100.0), Log(0.05, 5.0),
        "Learned offset: learns only while the sliding error and the reference rate are below this"),
    knob!(
        "reference_filter_tau",
        stages.reference_filter_tau,
        "s",
        (0.0, 10.0),
        Fixed,
        "Time constant of the reference-rate filter"
    ),
    knob!(
        "offset_leakage",
        stages.offset_leakage,
        "1/s",
        (0.0, 100.0),
        Fixed,
        "Learned offset: leakage toward 0"
    ),
    knob!(
        "offset_dead_zone",
        stages.offset_dead_zone,
        "m/s",
        (0.0, 100.0),
        Fixed,
        "Learned offset: no learning while the sliding error is below this"
    ),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum RateSource {
    FilteredDerivative,
    Observer,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Demand {
    Error,
    BrakingCurve,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum OutputMap {
    LinearDegrees,
    LiftInversion,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum OffsetPath {
    None,
    Learned,
}

/// The stage set of a plumbing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stages {
    pub rate: RateSource,
    pub demand: Demand,
    pub output: OutputMap,
    pub offset: OffsetPath,
}

impl Stages {
    pub fn of(plumbing: Plumbing) -> Stages {
        match plumbing {
            Plumbing::Plain => Stages {
                rate: RateSource::FilteredDerivative,
                demand: Demand::Error,
                output: OutputMap::LinearDegrees,
                offset: OffsetPath::None,
            },
            Plumbing::Shared => Stages {
                rate: RateSource::Observer,
                demand: Demand::BrakingCurve,
                output: OutputMap::LiftInversion,
                offset: OffsetPath::Learned,
            },
        }
    }

    /// Whether `law` reads the measurement stage of `plumbing`. Every law does, except ADRC
    /// on the plain plumbing: an extended state observer is part of ADRC, so where the
    /// plumbing has none (a filtered derivative) ADRC brings its own, and where it has one
    /// ADRC uses it (its climb rate and disturbance estimate).
    pub fn reads_measurement(law: Law, plumbing: Plumbing) -> bool {
        !(law == Law::Adrc && Stages::of(plumbing).rate != RateSource::Observer)
    }

    /// The stage knobs `law` uses on `plumbing`.
    pub fn knobs(law: Law, plumbing: Plumbing) -> Vec<&'static Knob> {
        let s = Stages::of(plumbing);
        let named = |names: &[&str]| -> Vec<&'static Knob> {
            STAGE_KNOBS
                .iter()
                .filter(|k| names.contains(&k.name))
                .collect()
        };
        let mut out = Vec::new();
        if Stages::reads_measurement(law, plumbing) {
            out.extend(named(match s.rate {
                RateSource::FilteredDerivative => &["rate_filter_tau"],
                RateSource::Observer => &["observer_bandwidth"],
            }));
        }
        if s.demand == Demand::BrakingCurve {
            out.extend(named(&["braking_fraction"]));
        }
        if s.offset == OffsetPath::Learned {
            out.extend(named(&[
                "offset_rate",
                "offset_limit",
                "offset_zone",
                "offset_leakage",
                "offset_dead_zone",
            ]));
        }
        out.extend(named(&["reference_filter_tau"]));
        out
    }
}

impl OutputMap {
    /// The range of the law's command v (m/s^2) the actuator can realise with the collective
    /// limited to `limit_deg / tilt`.
    pub fn range(self, lift: &LiftLaw, tilt: f64) -> (f64, f64) {
        match self {
            OutputMap::LiftInversion => lift.acceleration_range(tilt),
            OutputMap::LinearDegrees => {
                let (k, l, h) = (lift.hover_slope(), lift.limit_deg / tilt, lift.hover_deg);
                (k * (-l - h), k * (l - h))
            }
        }
    }

    /// The collective (deg, before tilt compensation) for command `v`.
    pub fn collective(self, lift: &LiftLaw, v: f64) -> f64 {
        match self {
            OutputMap::LiftInversion => lift.collective(v),
            OutputMap::LinearDegrees => lift.hover_deg + v / lift.hover_slope(),
        }
    }
}

/// The measurement stage's state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RateStage {
    Filtered(DerivativeFilter),
    Observer(VerticalObserver),
}

impl RateStage {
    pub fn new(source: RateSource, config: &StageConfig) -> RateStage {
        match source {
            RateSource::FilteredDerivative => {
                RateStage::Filtered(DerivativeFilter::new(config.rate_filter_tau))
            }
            RateSource::Observer => {
                RateStage::Observer(VerticalObserver::new(config.observer_bandwidth))
            }
        }
    }

    /// (e, de/dt, the observer's disturbance estimate) as the law sees them. `applied` is the
    /// acceleration the wings gave over the step now ending; `next` the one they will give
    /// over the next `horizon` seconds, before the command computed now arrives (`horizon` 0
    /// when it acts at once).
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        reference: f64,
        altitude: f64,
        reference_rate: f64,
        applied: f64,
        next: f64,
        horizon: f64,
        dt: f64,
    ) -> (f64, f64, Option<f64>) {
        let e = reference - altitude;
        match self {
            RateStage::Filtered(f) => (e, f.update(e, dt), None),
            RateStage::Observer(o) => {
                let v = o.update(altitude, applied, dt);
                let (z, v) = o.predict(horizon, next).unwrap_or((altitude, v));
                (
                    reference + horizon * reference_rate - z,
                    reference_rate - v,
                    Some(o.disturbance()),
                )
            }
        }
    }

    pub fn reset(&mut self) {
        match self {
            RateStage::Filtered(f) => f.reset(),
            RateStage::Observer(o) => o.reset(),
        }
    }
}

/// The demand-shaping stage: e_s from e, for a law of closing gain lambda.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DemandStage {
    demand: Demand,
    curve: ClosingCurve,
}

impl DemandStage {
    /// `authority` is the level-attitude command range (lo < 0 < hi) the braking curve plans
    /// on; [`Demand::Error`] gives the linear curve f(e) = lambda e.
    pub fn new(
        demand: Demand,
        lambda: f64,
        authority: (f64, f64),
        config: &StageConfig,
    ) -> DemandStage {
        let curve = match demand {
            Demand::Error => ClosingCurve::linear(lambda),
            Demand::BrakingCurve => ClosingCurve {
                gain: lambda,
                brake_climbing: config.braking_fraction * -authority.0,
                brake_descending: config.braking_fraction * authority.1,
            },
        };
        DemandStage { demand, curve }
    }

    /// (f(e), e_s): the closing-speed demand, m/s, and the shaped error f(e) / lambda, m
    /// (e itself, exactly, without shaping).
    pub fn shape(&self, e: f64) -> (f64, f64) {
        match self.demand {
            Demand::Error => (self.curve.gain * e, e),
            Demand::BrakingCurve => {
                let f = self.curve.demand(e);
                (f, f / self.curve.gain)
            }
        }
    }

    pub fn curve(&self) -> &ClosingCurve {
        &self.curve
    }
}

/// The learned-offset stage's state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LearnedOffset {
    value: f64,
}

impl LearnedOffset {
    /// The offset to add to command `v` this step (m/s^2); learns from the sliding error `s`
    /// afterwards. `lo..hi` is the realisable command range.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        config: &StageConfig,
        s: f64,
        reference_rate: f64,
        v: f64,
        lo: f64,
        hi: f64,
        dt: f64,
    ) -> f64 {
        let used = self.value;
        let zone = config.offset_zone;
        let teach = teaching_signal(s, zone, config.offset_dead_zone);
        if dt > 0.0 && !frozen(v + used, teach, lo, hi) {
            let weight = zone_fade(s / zone) * zone_fade(reference_rate / zone);
            let b =
                used + dt * (config.offset_rate * weight * teach - config.offset_leakage * used);
            self.value = b.clamp(-config.offset_limit, config.offset_limit);
        }
        used
    }

    pub fn value(&self) -> f64 {
        self.value
    }

    pub fn reset(&mut self) {
        self.value = 0.0;
    }
}
