//! Hyper-parameter tuning by closed-loop simulation.
//!
//! Procedure, the same for every law on every plumbing, with the same budget, seeds and
//! training set: over the law's [`space`] (the tuned knobs of the law and of the stages it
//! reads), a seeded random search over the box (log-uniform for the positive gains) for the
//! first third of the budget, the starting configuration being the first sample, then compass
//! searches (each coordinate +/- step, step halved after a sweep without improvement, stopping
//! below 1e-4) from the best random samples in turn, best first, until the budget is spent.
//! One such search runs per seed ([`tune_best_of`]); each seed's result is then refined by a
//! compass search with a third of the budget ([`refine`]). The shipped gains are the lowest
//! training cost; the other seeds' results are kept (see [`crate::tuned`]) to measure the
//! seed-to-seed spread. Every evaluation flies the whole training set from rest. Cost = the mean over the training cases
//! of each case's RMSE, with a penalty only for candidates whose actuator activity exceeds
//! [`SLEW_LIMIT_DEG_PER_S`]; a non-finite run costs infinity.
//!
//! The training set must not contain the paper's six test references; [`training_set`]
//! builds the one used for the shipped defaults: steps of other sizes and directions, a
//! ramp, a chirp, a 1.5 Hz sine too fast to follow, a 0.2 Hz square wave (repeated
//! transients, where a learning law that accumulates shows it), and a step flown with an
//! unmodelled payload, all with seeded sensor noise ([`TRAINING_NOISE`]). The `tune`
//! example flies it on the physics plant and again (without the payload case) on the
//! identified model, each starting in hover trim with the commands one step late, as the
//! FMUs are coupled in the paper's experiment.

use serde::{Deserialize, Serialize};

use crate::controller::{AltitudeController, ControllerConfig};
use crate::knob::{Knob, Search};
use crate::law::{Law, Plumbing};
use crate::reference::Reference;
use crate::sim::{run, ControlledPlant, RunStats, SensorNoise};
use fuzzy::SplitMix64;

/// One training run: a plant in its initial state, a reference and a duration.
#[derive(Clone, Debug)]
pub struct TrainingCase<P> {
    pub name: String,
    pub plant: P,
    pub reference: Reference,
    pub duration: f64,
    pub noise: Option<SensorNoise>,
}

/// The search space of a law on a plumbing: every tuned knob the two read
/// ([`ControllerConfig::knobs`]), the relative rates last. Every law gets the knobs of the
/// stages it reads, so no law gets a tuned stage another is denied.
pub fn space(law: Law, plumbing: Plumbing) -> Vec<&'static Knob> {
    let knobs: Vec<&'static Knob> = ControllerConfig::knobs(law, plumbing)
        .into_iter()
        .filter(|k| k.is_tuned())
        .collect();
    let relative = |k: &&Knob| matches!(k.search, Search::RelativeRate(..));
    knobs
        .iter()
        .filter(|k| !relative(k))
        .chain(knobs.iter().filter(|k| relative(k)))
        .copied()
        .collect()
}

/// The training references (none of them one of the paper's six), each with its duration;
/// `payload` marks the case flown with an unmodelled extra mass.
pub fn training_references() -> Vec<(&'static str, Reference, f64, bool)> {
    vec![
        (
            "step 0->3 m at 1 s",
            Reference::Step {
                time: 1.0,
                before: 0.0,
                after: 3.0,
            },
            20.0,
            false,
        ),
        (
            "step 2->-2 m at 10 s",
            Reference::Step {
                time: 10.0,
                before: 2.0,
                after: -2.0,
            },
            25.0,
            false,
        ),
        (
            "ramp 0->6 m over 2-10 s",
            Reference::Ramp {
                t0: 2.0,
                t1: 10.0,
                start: 0.0,
                end: 6.0,
            },
            20.0,
            false,
        ),
        (
            "chirp 0.5 m, 0.05->0.5 Hz, 1 m offset",
            Reference::Chirp {
                amplitude: 0.5,
                f0: 0.05,
                f1: 0.5,
                duration: 30.0,
                offset: 1.0,
            },
            30.0,
            false,
        ),
        (
            "sine 0.7 m at 1.5 Hz, 0.5 m offset",
            Reference::Sine {
                amplitude: 0.7,
                frequency: 1.5,
                offset: 0.5,
            },
            15.0,
            false,
        ),
        (
            "square 0.6 m at 0.2 Hz, 1 m offset",
            Reference::Square {
                amplitude: 0.6,
                frequency: 0.2,
                offset: 1.0,
            },
            30.0,
            false,
        ),
        (
            "step 0->7 m at 0 s",
            Reference::Step {
                time: 0.0,
                before: 0.0,
                after: 7.0,
            },
            20.0,
            false,
        ),
        (
            "step 0->2 m at 1 s, with payload",
            Reference::Step {
                time: 1.0,
                before: 0.0,
                after: 2.0,
            },
            30.0,
            true,
        ),
    ]
}

/// Sensor noise of the training runs: without it the search rewards ever higher derivative
/// gains that a real altimeter would turn into actuator chatter.
pub const TRAINING_NOISE: SensorNoise = SensorNoise {
    seed: 0,
    altitude: 0.01,
    angle: 0.002,
    rate: 0.01,
};
const TRAINING_NOISE_SEED: u64 = 0x5EED;

/// Builds training cases from [`training_references`]; `make_plant(payload)` returns the
/// plant at rest, with the unmodelled payload when the flag is set.
pub fn training_set<P, F>(mut make_plant: F) -> Vec<TrainingCase<P>>
where
    F: FnMut(bool) -> P,
{
    training_references()
        .into_iter()
        .enumerate()
        .map(|(i, (name, reference, duration, payload))| TrainingCase {
            name: name.to_string(),
            plant: make_plant(payload),
            reference,
            duration,
            noise: Some(SensorNoise {
                seed: TRAINING_NOISE_SEED + i as u64,
                ..TRAINING_NOISE
            }),
        })
        .collect()
}

/// Actuator-activity bound of the search, deg/s of mean |d collective / dt| over the
/// training set. RMSE alone rewards ever higher gains that turn sensor noise into
/// full-range chatter of the wings; candidates above this bound are penalised.
pub const SLEW_LIMIT_DEG_PER_S: f64 = 150.0;

/// The tuning cost of one configuration, m: the mean over the cases of each case's RMSE plus
/// the mean of each case's RMSE over its last quarter (where the steps and the ramp hold a
/// level), plus (mean slew / [`SLEW_LIMIT_DEG_PER_S`] - 1) when that is positive (zero for
/// every admissible candidate); infinity if a run fails. The whole-flight RMSE is decided by
/// the transients, so alone it buys a faster climb with a limit cycle in the hold (seen: PID
/// at +/-7 cm); the second term prices the hold as much as the flight.
pub fn cost<P: ControlledPlant + Clone>(
    config: &ControllerConfig,
    cases: &[TrainingCase<P>],
    dt: f64,
) -> f64 {
    case_stats(config, cases, dt).map_or(f64::INFINITY, |v| cost_of(&v))
}

/// [`cost`] from the cases' statistics (infinity for none).
pub fn cost_of(stats: &[RunStats]) -> f64 {
    if stats.is_empty() {
        return f64::INFINITY;
    }
    let n = stats.len() as f64;
    let mean = |f: fn(&RunStats) -> f64| stats.iter().map(f).sum::<f64>() / n;
    let rmse = mean(|s| s.rmse);
    let settled = mean(|s| s.rmse_last_quarter);
    let slew = mean(|s| s.mean_abs_slew);
    rmse + settled + (slew / SLEW_LIMIT_DEG_PER_S - 1.0).max(0.0)
}

/// Statistics of each case's run, or None if the config is invalid or a run is not finite.
pub fn case_stats<P: ControlledPlant + Clone>(
    config: &ControllerConfig,
    cases: &[TrainingCase<P>],
    dt: f64,
) -> Option<Vec<RunStats>> {
    // The fuzzy sets are placed once per configuration; each case starts from a copy.
    let proto = AltitudeController::new(config.clone()).ok()?;
    let mut out = Vec::with_capacity(cases.len());
    for case in cases {
        let mut c = proto.clone();
        let mut plant = case.plant.clone();
        let s = run(
            &mut c,
            &mut plant,
            &case.reference,
            case.duration,
            dt,
            case.noise,
            |_, _, _, _| {},
        );
        if !s.finite || !s.rmse.is_finite() {
            return None;
        }
        out.push(s);
    }
    Some(out)
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TuneResult {
    pub config: ControllerConfig,
    pub cost: f64,
    pub initial_cost: f64,
    pub evaluations: usize,
    /// (evaluation index, best cost so far) each time the best improved.
    pub history: Vec<(usize, f64)>,
    /// (name, tuned value).
    pub values: Vec<(String, f64)>,
}

/// [`tune`] once per seed, each run on its own thread; the runs sorted by training cost, best
/// first (equal costs keep the order of `seeds`). The cost surface of a closed loop has many
/// basins and one seeded search settles in one of them.
pub fn tune_best_of<P: ControlledPlant + Clone + Sync>(
    base: &ControllerConfig,
    space: &[&Knob],
    cases: &[TrainingCase<P>],
    budget: usize,
    seeds: &[u64],
    dt: f64,
) -> Vec<(u64, TuneResult)> {
    let mut runs: Vec<(u64, TuneResult)> = std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .iter()
            .map(|&seed| scope.spawn(move || (seed, tune(base, space, cases, budget, seed, dt))))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    runs.sort_by(|a, b| a.1.cost.total_cmp(&b.1.cost));
    runs
}

/// Tunes the parameters of `space` in `base` (its `algorithm` selects the controller) with
/// at most `budget` closed-loop evaluations of the training set (fewer only when every
/// compass restart has converged).
pub fn tune<P: ControlledPlant + Clone>(
    base: &ControllerConfig,
    space: &[&Knob],
    cases: &[TrainingCase<P>],
    budget: usize,
    seed: u64,
    dt: f64,
) -> TuneResult {
    search(base, space, cases, budget, budget / 3, seed, dt)
}

/// The compass search alone, from `base` (a previous tune), over `space` with at most
/// `budget` evaluations: the second stage of the shipped procedure, for every law alike.
pub fn refine<P: ControlledPlant + Clone>(
    base: &ControllerConfig,
    space: &[&Knob],
    cases: &[TrainingCase<P>],
    budget: usize,
    dt: f64,
) -> TuneResult {
    search(base, space, cases, budget, 0, 0, dt)
}

fn search<P: ControlledPlant + Clone>(
    base: &ControllerConfig,
    space: &[&Knob],
    cases: &[TrainingCase<P>],
    budget: usize,
    random_budget: usize,
    seed: u64,
    dt: f64,
) -> TuneResult {
    let mut rng = SplitMix64::new(seed);
    let make = |x: &[f64]| {
        let mut c = base.clone();
        for (p, &u) in space.iter().zip(x) {
            p.set_search_point(&mut c, u);
        }
        c
    };
    let initial_cost = cost(base, cases, dt);
    let mut evals = 1usize;
    let mut best = Incumbent {
        cost: initial_cost,
        x: space.iter().map(|p| p.search_point(base)).collect(),
        history: vec![(0, initial_cost)],
    };
    let mut samples: Vec<(f64, Vec<f64>)> = Vec::new();
    while evals < random_budget.max(1) && evals < budget {
        let x: Vec<f64> = space.iter().map(|_| rng.uniform()).collect();
        let c = cost(&make(&x), cases, dt);
        evals += 1;
        best.offer(evals - 1, c, &x);
        samples.push((c, x));
    }
    // Local searches from the best random samples in turn, best first: one compass search
    // stops in the first local minimum, and the cost surface of a closed loop with
    // saturation has many.
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut starts = samples.into_iter().map(|(_, x)| x);
    let mut here = best.x.clone();
    let mut here_cost = best.cost;
    let mut step = 0.125;
    while evals < budget {
        let mut improved = false;
        for i in 0..space.len() {
            for dir in [1.0, -1.0] {
                if evals >= budget {
                    break;
                }
                let mut x = here.clone();
                x[i] = (x[i] + dir * step).clamp(0.0, 1.0);
                if x[i] == here[i] {
                    continue;
                }
                let c = cost(&make(&x), cases, dt);
                evals += 1;
                best.offer(evals - 1, c, &x);
                if c < here_cost {
                    here = x;
                    here_cost = c;
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            step *= 0.5;
        }
        if step < 1e-4 && evals < budget {
            // Converged: the next start is the best random sample not yet searched from.
            match starts.find(|x| *x != here) {
                Some(x) => {
                    here_cost = cost(&make(&x), cases, dt);
                    evals += 1;
                    here = x;
                    step = 0.125;
                }
                None => break,
            }
        }
    }
    let config = make(&best.x);
    let values = space
        .iter()
        .map(|p| (p.path.to_string(), (p.get)(&config)))
        .collect();
    TuneResult {
        config,
        cost: best.cost,
        initial_cost,
        evaluations: evals,
        history: best.history,
        values,
    }
}

/// The best point a search has evaluated so far, in unit coordinates.
struct Incumbent {
    cost: f64,
    x: Vec<f64>,
    /// (evaluation index, cost) each time it improved.
    history: Vec<(usize, f64)>,
}

impl Incumbent {
    fn offer(&mut self, evaluation: usize, cost: f64, x: &[f64]) {
        if cost < self.cost {
            self.cost = cost;
            self.x = x.to_vec();
            self.history.push((evaluation, cost));
        }
    }
}
