//! `fwmav benchmark`: every law on every plumbing flies the same seeded Monte-Carlo
//! scenarios on both plants, through the packaged FMUs (a sweep spec underneath, so
//! `scripts/sweep.py` runs the same scenarios on a Dask cluster), with every seeded tune of
//! each law so that a difference within the seed spread counts as a tie; then the
//! statistics (bootstrap CI of the mean RMSE, paired Wilcoxon tests), box plots, and a table
//! of RMSE against the communication step.
//!
//! Interrupted, it resumes where it stopped (the sweep's runs.csv), but only with the same
//! scenarios, gains and FMU files (`made_from`).
//!
//! Files in `--out`: `spec.toml` and `scenarios.csv` (what was flown), `runs.csv` (the
//! sweep's, one row per run), `summary.csv` (plant, plumbing, law: scenarios, mean cost,
//! its 95 % CI, failures, mean overshoot, median settling time, median command total
//! variation), `pairs.csv` (plant, plumbing, law_a, law_b: wins, ties, Wilcoxon p),
//! `<plant>.png` (box plots), `steps.csv` and `steps/` (the step table).

pub mod scenarios;
pub mod stats;

use anyhow::anyhow;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::csv_file::{write_table, Column};
use mav_control::{Law, Plumbing};
use scenarios::{Scenario, PLANTS};

pub struct Options {
    pub out: PathBuf,
    pub scenarios: usize,
    pub seed: u64,
    pub jobs: usize,
    pub plots: bool,
    pub progress: bool,
    /// Also run the table of RMSE against the communication step.
    pub steps: bool,
}

/// Communication steps of the step table, s.
pub const STEPS: [f64; 5] = [0.002, 0.005, 0.01, 0.02, 0.05];

/// One run of runs.csv, as the report needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub scenario: usize,
    pub plant: String,
    pub plumbing: Plumbing,
    pub law: Law,
    pub rank: usize,
    /// None for a failed or diverged run.
    pub rmse: Option<f64>,
    pub overshoot: Option<f64>,
    pub settling_time: Option<f64>,
    pub command_tv: Option<f64>,
}

fn plant_name(model: &str) -> anyhow::Result<String> {
    PLANTS
        .iter()
        .find(|p| p.1.to_string() == model || format!("{}", p.1 as f64) == model)
        .map(|p| p.0.to_string())
        .ok_or_else(|| anyhow!("runs.csv: plant.model {model:?} is not a benchmark plant"))
}

/// The runs of a benchmark's runs.csv.
pub fn read_runs(path: &Path) -> anyhow::Result<Vec<Record>> {
    let mut r =
        csv::Reader::from_path(path).map_err(|e| anyhow!("cannot read {}: {e}", path.display()))?;
    let headers = r.headers()?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| anyhow!("{} has no column {name:?}", path.display()))
    };
    let (scenario, model, plumbing, law, rank) = (
        col("scenario")?,
        col("plant.model")?,
        col("plumbing")?,
        col("law")?,
        col("gains_rank")?,
    );
    let (rmse, overshoot, settling, tv, status) = (
        col("rmse")?,
        col("overshoot")?,
        col("settling_time")?,
        col("command_tv")?,
        col("status")?,
    );
    let mut out = Vec::new();
    for row in r.records() {
        let row = row.map_err(|e| anyhow!("{}: {e}", path.display()))?;
        let num = |i: usize| row[i].parse::<f64>().ok().filter(|x| x.is_finite());
        let int = |i: usize| {
            row[i]
                .parse::<f64>()
                .map(|x| x as usize)
                .map_err(|e| anyhow!("{}: {:?}: {e}", path.display(), &row[i]))
        };
        let ok = &row[status] == "ok";
        out.push(Record {
            scenario: int(scenario)?,
            plant: plant_name(&row[model])?,
            plumbing: Plumbing::from_slug(&row[plumbing])?,
            law: Law::from_slug(&row[law])?,
            rank: int(rank)?,
            rmse: num(rmse).filter(|_| ok),
            overshoot: num(overshoot).filter(|_| ok),
            settling_time: num(settling).filter(|_| ok),
            command_tv: num(tv).filter(|_| ok),
        });
    }
    Ok(out)
}

/// Per scenario: the shipped gains' cost (infinite for a failure) and the seed spread (max -
/// min over the seeded tunes that did not fail).
fn costs(records: &[&Record]) -> BTreeMap<usize, (f64, f64)> {
    let mut by: BTreeMap<usize, (f64, Vec<f64>)> = BTreeMap::new();
    for r in records {
        let e = by.entry(r.scenario).or_insert((f64::INFINITY, Vec::new()));
        if r.rank == 0 {
            e.0 = r.rmse.unwrap_or(f64::INFINITY);
        }
        if let Some(x) = r.rmse {
            e.1.push(x);
        }
    }
    by.into_iter()
        .map(|(s, (cost, all))| {
            let lo = all.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (s, (cost, if all.len() > 1 { hi - lo } else { 0.0 }))
        })
        .collect()
}

/// A pair's outcome on one scenario: a difference within the larger seed spread is a tie; a
/// failure loses to a finished run and ties with another failure.
fn outcome(a: (f64, f64), b: (f64, f64)) -> std::cmp::Ordering {
    use std::cmp::Ordering::*;
    match (a.0.is_finite(), b.0.is_finite()) {
        (false, false) => Equal,
        (false, true) => Greater,
        (true, false) => Less,
        (true, true) => {
            let d = a.0 - b.0;
            if d.abs() <= a.1.max(b.1) {
                Equal
            } else if d < 0.0 {
                Less
            } else {
                Greater
            }
        }
    }
}

/// A summary row.
#[derive(Clone, Debug)]
pub struct SummaryRow {
    pub plant: String,
    pub plumbing: Plumbing,
    pub law: Law,
    pub scenarios: usize,
    pub mean_cost: Option<f64>,
    pub ci: Option<(f64, f64)>,
    pub failures: usize,
    pub mean_overshoot: Option<f64>,
    pub median_settling_time: Option<f64>,
    pub median_command_tv: Option<f64>,
}

/// A pairs row: law_a against law_b on one plant and plumbing.
#[derive(Clone, Debug)]
pub struct PairRow {
    pub plant: String,
    pub plumbing: Plumbing,
    pub law_a: Law,
    pub law_b: Law,
    pub wins_a: usize,
    pub wins_b: usize,
    pub ties: usize,
    pub wilcoxon_p: Option<f64>,
}

/// The bootstrap seed of summary row `i`: fixed, so the report is reproducible.
pub fn bootstrap_seed(i: usize) -> u64 {
    0xB007 + i as u64
}

pub fn summarize(records: &[Record]) -> (Vec<SummaryRow>, Vec<PairRow>) {
    let mut summary = Vec::new();
    let mut pairs = Vec::new();
    for (plant, _) in PLANTS {
        for &plumbing in Plumbing::ALL {
            let of = |law: Law| -> Vec<&Record> {
                records
                    .iter()
                    .filter(|r| r.plant == plant && r.plumbing == plumbing && r.law == law)
                    .collect()
            };
            for &law in Law::ALL {
                let rs = of(law);
                if rs.is_empty() {
                    continue;
                }
                let shipped: Vec<&Record> = rs.iter().copied().filter(|r| r.rank == 0).collect();
                let ok: Vec<f64> = shipped.iter().filter_map(|r| r.rmse).collect();
                let pick = |f: fn(&Record) -> Option<f64>| -> Vec<f64> {
                    shipped.iter().filter_map(|r| f(r)).collect()
                };
                summary.push(SummaryRow {
                    plant: plant.into(),
                    plumbing,
                    law,
                    scenarios: shipped.len(),
                    mean_cost: stats::mean(&ok),
                    ci: stats::bootstrap_mean_ci(&ok, bootstrap_seed(summary.len())),
                    failures: shipped.len() - ok.len(),
                    mean_overshoot: stats::mean(&pick(|r| r.overshoot)),
                    median_settling_time: stats::median(&pick(|r| r.settling_time)),
                    median_command_tv: stats::median(&pick(|r| r.command_tv)),
                });
            }
            for (i, &a) in Law::ALL.iter().enumerate() {
                for &b in &Law::ALL[i + 1..] {
                    let (ca, cb) = (costs(&of(a)), costs(&of(b)));
                    let common: Vec<usize> =
                        ca.keys().filter(|s| cb.contains_key(s)).copied().collect();
                    if common.is_empty() {
                        continue;
                    }
                    let mut counts = [0usize; 3];
                    for s in &common {
                        counts[match outcome(ca[s], cb[s]) {
                            std::cmp::Ordering::Less => 0,
                            std::cmp::Ordering::Greater => 1,
                            std::cmp::Ordering::Equal => 2,
                        }] += 1;
                    }
                    let xa: Vec<f64> = common.iter().map(|s| ca[s].0).collect();
                    let xb: Vec<f64> = common.iter().map(|s| cb[s].0).collect();
                    pairs.push(PairRow {
                        plant: plant.into(),
                        plumbing,
                        law_a: a,
                        law_b: b,
                        wins_a: counts[0],
                        wins_b: counts[1],
                        ties: counts[2],
                        wilcoxon_p: stats::wilcoxon(&xa, &xb),
                    });
                }
            }
        }
    }
    (summary, pairs)
}

fn field(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v}"))
}

/// The columns of summary.csv.
const SUMMARY_COLUMNS: [Column<SummaryRow>; 11] = [
    ("plant", |r| r.plant.clone()),
    ("plumbing", |r| r.plumbing.slug().into()),
    ("law", |r| r.law.slug().into()),
    ("scenarios", |r| r.scenarios.to_string()),
    ("mean_cost", |r| field(r.mean_cost)),
    ("ci95_low", |r| field(r.ci.map(|c| c.0))),
    ("ci95_high", |r| field(r.ci.map(|c| c.1))),
    ("failures", |r| r.failures.to_string()),
    ("mean_overshoot", |r| field(r.mean_overshoot)),
    ("median_settling_time", |r| field(r.median_settling_time)),
    ("median_command_tv", |r| field(r.median_command_tv)),
];

/// The columns of pairs.csv.
const PAIR_COLUMNS: [Column<PairRow>; 8] = [
    ("plant", |p| p.plant.clone()),
    ("plumbing", |p| p.plumbing.slug().into()),
    ("law_a", |p| p.law_a.slug().into()),
    ("law_b", |p| p.law_b.slug().into()),
    ("wins_a", |p| p.wins_a.to_string()),
    ("wins_b", |p| p.wins_b.to_string()),
    ("ties", |p| p.ties.to_string()),
    ("wilcoxon_p", |p| field(p.wilcoxon_p)),
];

/// The columns of scenarios.csv, each with how it is read off a scenario.
const SCENARIO_COLUMNS: [Column<Scenario>; 20] = [
    ("scenario", |s| s.index.to_string()),
    ("mass", |s| format!("{}", s.mass)),
    ("lift_scale", |s| format!("{}", s.lift_scale)),
    ("actuator_time_constant", |s| {
        format!("{}", s.actuator_time_constant)
    }),
    ("flap_frequency", |s| format!("{}", s.flap_frequency)),
    ("gust_peak", |s| format!("{}", s.gust_peak)),
    ("gust_axis", |s| s.gust_axis.into()),
    ("gust_time", |s| format!("{}", s.gust_time)),
    ("gust_duration", |s| format!("{}", s.gust_duration)),
    ("noise", |s| format!("{}", s.noise)),
    ("payload", |s| format!("{}", s.payload)),
    ("payload_time", |s| format!("{}", s.payload_time)),
    ("reference_shape", |s| s.reference.shape.name().into()),
    ("reference_end", |s| format!("{}", s.reference.end)),
    ("reference_time", |s| format!("{}", s.reference.time)),
    ("reference_duration", |s| {
        format!("{}", s.reference.duration)
    }),
    ("reference_amplitude", |s| {
        format!("{}", s.reference.amplitude)
    }),
    ("reference_frequency", |s| {
        format!("{}", s.reference.frequency)
    }),
    ("climb_rate_limit", |s| format!("{}", s.limits.climb_rate)),
    ("acceleration_limit", |s| {
        format!("{}", s.limits.acceleration)
    }),
];

fn load_spec(path: &Path) -> anyhow::Result<crate::sweep::spec::Spec> {
    let shipped = crate::fmus::plant_and_controller();
    crate::sweep::spec::Spec::load(
        path,
        &shipped.plant.description,
        &shipped.controller.description,
    )
}

/// The sweep spec of the step table on one plant.
fn step_spec(model: i32, steps: &[f64]) -> String {
    let list = |v: &[String]| v.join(", ");
    format!(
        "# Written by `fwmav benchmark`: RMSE against the communication step.\n\
         duration = {:?}\n\n[grid]\n\"plant.model\" = [{model}]\n\"master.step\" = [{}]\n\
         plumbing = [{}]\nlaw = [{}]\n\n[zip]\n\
         \"reference.shape\" = [\"step\", \"sine\"]\n\"reference.end\" = [2.0, 0.0]\n\
         \"reference.time\" = [1.0, 0.0]\n\"reference.amplitude\" = [0.0, 0.5]\n\
         \"reference.frequency\" = [0.0, 0.2]\n",
        scenarios::DURATION,
        list(&steps.iter().map(|h| format!("{h:?}")).collect::<Vec<_>>()),
        list(
            &Plumbing::ALL
                .iter()
                .map(|p| format!("{:?}", p.slug()))
                .collect::<Vec<_>>()
        ),
        list(
            &Law::ALL
                .iter()
                .map(|l| format!("{:?}", l.slug()))
                .collect::<Vec<_>>()
        ),
    )
}

/// The two references of the step table, by `reference.shape`.
pub const STEP_REFERENCES: [(&str, &str); 2] = [
    ("step", "step 0 -> 2 m at 1 s"),
    ("sine", "sine 0.5 m, 0.2 Hz"),
];

/// A row of steps.csv: one law's RMSE on one reference at one communication step, as the
/// sweep wrote them (text), sorted in this order of fields.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct StepRow {
    plant: String,
    plumbing: String,
    law: String,
    /// The reference's `reference.shape`.
    reference: String,
    step: String,
    /// Empty for a failed run.
    rmse: String,
}

impl StepRow {
    const COLUMNS: [&'static str; 6] = ["plant", "plumbing", "law", "reference", "step", "rmse"];

    fn fields(&self) -> [&str; 6] {
        [
            &self.plant,
            &self.plumbing,
            &self.law,
            &self.reference,
            &self.step,
            &self.rmse,
        ]
    }
}

fn run_steps(dist: &Path, opts: &Options) -> anyhow::Result<String> {
    let mut rows: Vec<StepRow> = Vec::new();
    for (plant, model) in PLANTS {
        // The identified model runs at its 0.01 s sample time: only whole multiples of it.
        let steps: Vec<f64> = STEPS
            .iter()
            .copied()
            .filter(|&h| model == 0 || h >= 0.01)
            .collect();
        let dir = opts.out.join("steps").join(plant);
        std::fs::create_dir_all(&dir)
            .map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
        let spec_path = dir.join("spec.toml");
        let text = step_spec(model, &steps);
        claim(&dir, &text, dist)?;
        std::fs::write(&spec_path, &text)
            .map_err(|e| anyhow!("cannot write {}: {e}", spec_path.display()))?;
        let spec = load_spec(&spec_path)?;
        crate::sweep::run(&spec, dist, &sweep_options(&dir, opts))?;
        let mut r = csv::Reader::from_path(dir.join("runs.csv"))?;
        let headers = r.headers()?.clone();
        let col = |n: &str| headers.iter().position(|h| h == n).unwrap_or(usize::MAX);
        let (c_law, c_plumbing, c_step, c_shape, c_rmse, c_status) = (
            col("law"),
            col("plumbing"),
            col("master.step"),
            col("reference.shape"),
            col("rmse"),
            col("status"),
        );
        for row in r.records() {
            let row = row?;
            let get = |i: usize| row.get(i).unwrap_or("").to_string();
            let rmse = if get(c_status) == "ok" {
                get(c_rmse)
            } else {
                String::new()
            };
            rows.push(StepRow {
                plant: plant.to_string(),
                plumbing: get(c_plumbing),
                law: get(c_law),
                reference: get(c_shape),
                step: get(c_step),
                rmse,
            });
        }
    }
    rows.sort();
    crate::csv_file::write(
        &opts.out.join("steps.csv"),
        &StepRow::COLUMNS,
        rows.iter().map(StepRow::fields),
    )?;
    let mut table = String::from(
        "\nRMSE (m) against the communication step h (s); ratio = RMSE(0.05) / RMSE(0.01)\n",
    );
    for (plant, _) in PLANTS {
        for (shape, name) in STEP_REFERENCES {
            let _ = writeln!(
                table,
                "\n{plant} plant, {name}\n{:<22}{}     ratio",
                "",
                STEPS.iter().map(|h| format!("{h:>9}")).collect::<String>()
            );
            for &plumbing in Plumbing::ALL {
                for &law in Law::ALL {
                    let at = |h: f64| {
                        rows.iter()
                            .find(|r| {
                                r.plant == plant
                                    && r.plumbing == plumbing.slug()
                                    && r.law == law.slug()
                                    && r.reference == shape
                                    && r.step.parse::<f64>().ok() == Some(h)
                            })
                            .and_then(|r| r.rmse.parse::<f64>().ok())
                    };
                    let cells: String = STEPS
                        .iter()
                        .map(|&h| at(h).map_or(format!("{:>9}", "-"), |x| format!("{x:>9.4}")))
                        .collect();
                    let ratio = at(0.05)
                        .zip(at(0.01))
                        .map_or("-".into(), |(a, b)| format!("{:.2}", a / b));
                    let _ = writeln!(
                        table,
                        "{:<22}{cells}  {ratio:>6}",
                        format!("{law}/{plumbing}")
                    );
                }
            }
        }
    }
    Ok(table)
}

/// FNV-1a, 64 bits: a stable fingerprint of what a results directory was made from.
fn fingerprint(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for &b in *part {
            h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
        h = (h ^ 0xff).wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Resuming reuses the runs already in `dir`: only when they come from the same spec and the
/// same FMU files. `dir/made_from` records that; another spec or a rebuilt FMU is refused.
fn claim(dir: &Path, spec: &str, dist: &Path) -> anyhow::Result<()> {
    let mut files = Vec::new();
    for name in ["FWMAVPlant.fmu", "FWMAVController.fmu"] {
        let path = dist.join(name);
        files.push(
            std::fs::read(&path).map_err(|e| anyhow!("cannot read {}: {e}", path.display()))?,
        );
    }
    let mut parts: Vec<&[u8]> = vec![spec.as_bytes()];
    parts.extend(files.iter().map(Vec::as_slice));
    let stamp = format!("{:016x}\n", fingerprint(&parts));
    let path = dir.join("made_from");
    match std::fs::read_to_string(&path) {
        Ok(old) if old == stamp => Ok(()),
        Ok(_) if dir.join("runs.csv").exists() => Err(anyhow!(
            "{} holds runs of another benchmark (other scenarios, gains or FMUs): remove it or use another --out",
            dir.display()
        )),
        _ => std::fs::write(&path, stamp)
            .map_err(|e| anyhow!("cannot write {}: {e}", path.display())),
    }
}

fn sweep_options(out: &Path, opts: &Options) -> crate::sweep::Options {
    crate::sweep::Options {
        out: out.to_path_buf(),
        jobs: opts.jobs,
        plots: false,
        progress: opts.progress,
        runs: None,
        summarize: false,
    }
}

pub fn run(dist: &Path, opts: &Options) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    std::fs::create_dir_all(&opts.out)
        .map_err(|e| anyhow!("cannot create {}: {e}", opts.out.display()))?;
    let nominal = scenarios::limits(&mav_physics::PlantParams::default())?;
    let scenarios = scenarios::generate(opts.scenarios, opts.seed)?;
    let (climb, accel): (Vec<f64>, Vec<f64>) = scenarios
        .iter()
        .map(|s| (s.limits.climb_rate, s.limits.acceleration))
        .unzip();
    let range = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!("{lo:.2}..{hi:.2}")
    };
    println!(
        "{} scenarios (seed {}): the nominal vehicle climbs at up to {:.2} m/s and accelerates up at {:.2} m/s^2; \
         the scenario vehicles with their payload {} m/s and {} m/s^2; references ask for at most {:.0} % of their own",
        scenarios.len(),
        opts.seed,
        nominal.climb_rate,
        nominal.acceleration,
        range(&climb),
        range(&accel),
        100.0 * scenarios::FEASIBLE_FRACTION
    );
    write_table(
        &opts.out.join("scenarios.csv"),
        &SCENARIO_COLUMNS,
        &scenarios,
    )?;
    let ranks = scenarios::ranks();
    let spec_path = opts.out.join("spec.toml");
    let text = scenarios::spec(&scenarios, ranks);
    claim(&opts.out, &text, dist)?;
    std::fs::write(&spec_path, &text)
        .map_err(|e| anyhow!("cannot write {}: {e}", spec_path.display()))?;
    let spec = load_spec(&spec_path)?;
    crate::sweep::run(&spec, dist, &sweep_options(&opts.out, opts))?;
    let records = read_runs(&opts.out.join("runs.csv"))?;
    let (summary, pairs) = summarize(&records);
    write_table(&opts.out.join("summary.csv"), &SUMMARY_COLUMNS, &summary)?;
    write_table(&opts.out.join("pairs.csv"), &PAIR_COLUMNS, &pairs)?;
    print!("{}", report(&summary, &pairs, ranks));
    if opts.plots {
        for (plant, _) in PLANTS {
            let groups: Vec<(String, Vec<f64>)> = Plumbing::ALL
                .iter()
                .flat_map(|&p| Law::ALL.iter().map(move |&l| (p, l)))
                .map(|(p, l)| {
                    let v = records
                        .iter()
                        .filter(|r| {
                            r.plant == plant && r.plumbing == p && r.law == l && r.rank == 0
                        })
                        .filter_map(|r| r.rmse)
                        .collect();
                    (format!("{}/{}", l.slug(), p.slug()), v)
                })
                .collect();
            crate::plot::boxes(
                &opts.out.join(format!("{plant}.png")),
                &format!(
                    "RMSE over {} scenarios, {plant} plant (shipped gains)",
                    scenarios.len()
                ),
                "RMSE (m)",
                &groups,
            )?;
        }
    }
    if opts.steps {
        print!("{}", run_steps(dist, opts)?);
    }
    println!(
        "\nbenchmark: {:.0} s on {} worker(s); wrote {}",
        started.elapsed().as_secs_f64(),
        opts.jobs,
        opts.out.display()
    );
    Ok(())
}

/// The summary and the pairs as text.
fn report(summary: &[SummaryRow], pairs: &[PairRow], ranks: usize) -> String {
    let mut t = String::new();
    let opt = |x: Option<f64>, w: usize, p: usize| {
        x.map_or(format!("{:>w$}", "-"), |v| format!("{v:>w$.p$}"))
    };
    for (plant, _) in PLANTS {
        for &plumbing in Plumbing::ALL {
            let _ = writeln!(
                t,
                "\n{plant} plant, {plumbing} plumbing: RMSE (m), shipped gains; overshoot (m), settling (s), command variation (deg/s)\n\
                 {:<16}{:>8} {:>17} {:>5} {:>9} {:>8} {:>8}",
                "law", "mean", "95 % CI", "fail", "overshoot", "settling", "TV"
            );
            for r in summary
                .iter()
                .filter(|r| r.plant == plant && r.plumbing == plumbing)
            {
                let ci =
                    r.ci.map_or("-".into(), |(lo, hi)| format!("[{lo:.4}, {hi:.4}]"));
                let _ = writeln!(
                    t,
                    "{:<16}{} {ci:>17} {:>5} {} {} {}",
                    r.law.slug(),
                    opt(r.mean_cost, 8, 4),
                    r.failures,
                    opt(r.mean_overshoot, 9, 3),
                    opt(r.median_settling_time, 8, 2),
                    opt(r.median_command_tv, 8, 1)
                );
            }
            for p in pairs
                .iter()
                .filter(|p| p.plant == plant && p.plumbing == plumbing)
            {
                let _ = writeln!(
                    t,
                    "  {} vs {}: {} wins, {} losses, {} ties (within the spread of {ranks} seeds), Wilcoxon p = {}",
                    p.law_a,
                    p.law_b,
                    p.wins_a,
                    p.wins_b,
                    p.ties,
                    p.wilcoxon_p.map_or("-".into(), |x| format!("{x:.3e}"))
                );
            }
        }
    }
    t
}
