//! `fwmav paper`: the paper's closed-loop experiment on the packaged FMUs.
//!
//! Protocol: the controller FMU and the plant FMU are connected (same-named variables) at a
//! 0.01 s communication step with Jacobi coupling ([`crate::master`]). Every run starts at
//! t = 0 at rest at altitude 0 m with the wings at the controller's hover trim (`amplitude_0`
//! of the plant = `hover_amplitude` of the controller), and lasts the same time for every
//! reference (40 s by default). RMSE is taken over the whole run: the root mean square of
//! r(t) - z(t) at t = 0, h, ..., T - h.
//!
//! Every column (a law on a plumbing) is flown with the shipped gains and with each other
//! seed's tune ([`mav_control::tuned`]); the spread of those RMSEs is the seed spread, and a
//! difference within it is reported as a tie.

use crate::closed_loop::{closed_loop, controller_starts, hover_trim, rmse, Fmus, LoopSpec, Row};
use crate::master::{Drive, Probe, Side, StartValues};
use crate::plot::{self, Series, COLORS};
use anyhow::anyhow;
use mav_control::{Law, Plumbing};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub const STEP: f64 = 0.01;

/// One line of the paper's Table 2: a reference and the RMSE (m) the paper prints for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperLine {
    pub reference: &'static str,
    pub pid: f64,
    pub adaptive_fuzzy: f64,
}

const fn line(reference: &'static str, pid: f64, adaptive_fuzzy: f64) -> PaperLine {
    PaperLine {
        reference,
        pid,
        adaptive_fuzzy,
    }
}

/// The paper's Table 2, in the order of the controller's built-in references 1..=6.
pub const PAPER: [PaperLine; 6] = [
    line("constant 10 m", 0.6630, 0.5693),
    line("sine 1 m, 1 Hz", 0.2096, 0.0737),
    line("square 1 m, 0.1 Hz", 0.2493, 0.2039),
    line("step 10u(t-20)", 0.4000, 0.4023),
    line("step 5u(t)+5u(t-20)", 0.6701, 0.6266),
    line("step -5u(t)+10u(t-20)", 0.6695, 0.7188),
];

/// A column of the paper table: a law on a plumbing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Column {
    pub law: Law,
    pub plumbing: Plumbing,
}

impl Column {
    /// The table's columns: the project's comparison on the shared plumbing (every law gets
    /// every stage), then the paper's on the plain one (e and de/dt in, degrees out).
    pub const ALL: [Column; 6] = [
        Column::new(Law::Pid, Plumbing::Shared),
        Column::new(Law::AdaptiveFuzzy, Plumbing::Shared),
        Column::new(Law::FixedFuzzy, Plumbing::Shared),
        Column::new(Law::Adrc, Plumbing::Shared),
        Column::new(Law::Pid, Plumbing::Plain),
        Column::new(Law::PaperFuzzy, Plumbing::Plain),
    ];

    pub const fn new(law: Law, plumbing: Plumbing) -> Column {
        Column { law, plumbing }
    }

    pub fn label(self) -> String {
        format!("{} ({})", self.law.label(), self.plumbing)
    }

    pub fn slug(self) -> String {
        format!("{}_{}", self.plumbing, self.law)
    }

    /// The paper's printed RMSE this column is compared with, if any: its PID for a PID,
    /// its adaptive law for the two adaptive fuzzy laws.
    fn paper_value(self, paper: PaperLine) -> Option<f64> {
        match self.law {
            Law::Pid => Some(paper.pid),
            Law::AdaptiveFuzzy | Law::PaperFuzzy => Some(paper.adaptive_fuzzy),
            Law::FixedFuzzy | Law::Adrc => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PlantKind {
    Identified,
    Physics,
}

impl PlantKind {
    pub const ALL: [PlantKind; 2] = [PlantKind::Identified, PlantKind::Physics];

    /// The plant FMU's `model`.
    pub fn kind(self) -> fmu_plant::ModelKind {
        match self {
            PlantKind::Physics => fmu_plant::ModelKind::Physics,
            PlantKind::Identified => fmu_plant::ModelKind::Identified,
        }
    }

    pub fn model(self) -> i32 {
        self.kind().code()
    }

    pub fn name(self) -> &'static str {
        self.kind().name()
    }
}

/// Where the altitude reference comes from.
#[derive(Clone, Debug)]
pub enum ReferenceSource {
    /// The controller FMU's built-in reference 1..=6.
    Paper(usize),
    /// Samples (t, z) from a CSV file, linearly interpolated and fed to `altitude_ref`.
    Table {
        name: String,
        samples: Vec<(f64, f64)>,
    },
}

impl ReferenceSource {
    pub fn name(&self) -> String {
        match self {
            ReferenceSource::Paper(k) => PAPER[k - 1].reference.to_owned(),
            ReferenceSource::Table { name, .. } => name.clone(),
        }
    }

    pub fn slug(&self) -> String {
        match self {
            ReferenceSource::Paper(k) => format!("ref{k}"),
            ReferenceSource::Table { name, .. } => name
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect(),
        }
    }

    /// Read `t,z` rows (a header line is allowed), times strictly increasing.
    pub fn from_csv(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow!("cannot read reference file {}: {e}", path.display()))?;
        let mut samples: Vec<(f64, f64)> = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            let parsed = match fields.as_slice() {
                [t, z] => t.parse::<f64>().ok().zip(z.parse::<f64>().ok()),
                _ => None,
            };
            match parsed {
                Some((t, z)) if t.is_finite() && z.is_finite() => {
                    if samples.last().is_some_and(|&(t0, _)| t <= t0) {
                        return Err(anyhow!(
                            "{}:{}: times must increase strictly",
                            path.display(),
                            i + 1
                        ));
                    }
                    samples.push((t, z));
                }
                None if samples.is_empty() && i == 0 => {} // header
                _ => {
                    return Err(anyhow!(
                    "{}:{}: expected two numbers `t,z` (time in s, altitude in m), got {line:?}",
                    path.display(),
                    i + 1
                ))
                }
            }
        }
        if samples.is_empty() {
            return Err(anyhow!("{} holds no `t,z` samples", path.display()));
        }
        let name = path
            .file_stem()
            .map_or("external".into(), |s| s.to_string_lossy().into_owned());
        Ok(ReferenceSource::Table { name, samples })
    }
}

/// Feeds a sampled reference to the controller's `altitude_ref` input.
pub struct TableReference<'a> {
    pub input: Probe,
    pub samples: &'a [(f64, f64)],
}

impl Drive for TableReference<'_> {
    fn inputs(&mut self, t: f64, out: &mut Vec<(Probe, f64)>) {
        out.push((self.input, interpolate(self.samples, t)));
    }
    fn reference(&self, t: f64) -> Option<f64> {
        Some(interpolate(self.samples, t))
    }
}

pub fn interpolate(samples: &[(f64, f64)], t: f64) -> f64 {
    let i = samples.partition_point(|&(ti, _)| ti <= t);
    match (i.checked_sub(1).map(|j| samples[j]), samples.get(i)) {
        (Some((t0, z0)), Some(&(t1, z1))) => z0 + (z1 - z0) * (t - t0) / (t1 - t0),
        (Some((_, z)), None) | (None, Some(&(_, z))) => z,
        (None, None) => 0.0,
    }
}

/// One closed-loop run's record.
pub struct Run {
    pub plant: PlantKind,
    pub reference: String,
    pub column: Column,
    /// 0 for the shipped gains, k for the k-th next seed's tune.
    pub rank: usize,
    pub rows: Vec<Row>,
    pub rmse: f64,
}

/// The packaged FMUs and the run length.
pub struct Setup {
    pub dist: PathBuf,
    pub duration: f64,
}

/// One run the experiment asks for.
#[derive(Clone, Copy)]
struct Job<'a> {
    plant: PlantKind,
    reference: &'a ReferenceSource,
    column: Column,
    /// 0 for the shipped gains, k for the k-th next seed's tune.
    rank: usize,
}

/// One run of the experiment through the loaded FMUs.
fn fly(fmus: &Fmus, duration: f64, job: Job) -> anyhow::Result<Run> {
    let Job {
        plant,
        reference,
        column,
        rank,
    } = job;
    let controller = &fmus.controller;
    let plant_starts = StartValues {
        integers: vec![("model".into(), plant.model())],
        reals: vec![("amplitude_0".into(), hover_trim(controller)?)],
        ..Default::default()
    };
    let mut ctrl_starts = controller_starts(column.law, column.plumbing, rank)?;
    ctrl_starts.integers.push((
        "reference".into(),
        match reference {
            ReferenceSource::Paper(k) => *k as i32,
            ReferenceSource::Table { .. } => 0,
        },
    ));
    let mut table;
    let mut none = crate::master::NoDrive;
    let drive: &mut dyn Drive = match reference {
        ReferenceSource::Paper(_) => &mut none,
        ReferenceSource::Table { samples, .. } => {
            table = TableReference {
                input: Probe::of(Side::Controller, controller, "altitude_ref")?,
                samples,
            };
            &mut table
        }
    };
    let spec = LoopSpec {
        plant: plant_starts,
        controller: ctrl_starts,
        duration,
        step: STEP,
        drive,
    };
    let rows = closed_loop(&fmus.plant, controller, spec)?;
    Ok(Run {
        plant,
        reference: reference.name(),
        column,
        rank,
        rmse: rmse(&rows),
        rows,
    })
}

pub struct Options {
    pub out: PathBuf,
    pub references: Vec<ReferenceSource>,
    pub columns: Vec<Column>,
    pub plants: Vec<PlantKind>,
    /// Seeded tunes per column (1 = only the shipped gains, no spread).
    pub ranks: usize,
    pub plots: bool,
    pub jobs: usize,
}

fn write_run_csv(dir: &Path, slug: &str, run: &Run) -> anyhow::Result<()> {
    let path = dir.join(format!(
        "{}_{slug}_{}.csv",
        run.plant.name(),
        run.column.slug()
    ));
    crate::csv_file::write_table(&path, &Row::COLUMNS, &run.rows)
}

/// Runs `jobs` on `threads` workers, each with its own loaded FMUs; results in job order.
fn fly_all(
    setup: &Setup,
    jobs: &[Job],
    threads: usize,
) -> anyhow::Result<Vec<anyhow::Result<Run>>> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut results: Vec<Option<anyhow::Result<Run>>> = (0..jobs.len()).map(|_| None).collect();
    let done = std::sync::Mutex::new(&mut results);
    std::thread::scope(|scope| -> anyhow::Result<()> {
        let workers: Vec<_> = (0..threads.clamp(1, jobs.len().max(1)))
            .map(|_| {
                scope.spawn(|| -> anyhow::Result<()> {
                    let fmus = Fmus::load(&setup.dist)?;
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&job) = jobs.get(i) else {
                            return Ok(());
                        };
                        let r = fly(&fmus, setup.duration, job);
                        done.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(r);
                    }
                })
            })
            .collect();
        for w in workers {
            w.join().unwrap_or_else(|e| std::panic::resume_unwind(e))?;
        }
        Ok(())
    })?;
    Ok(results
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(anyhow!("not run"))))
        .collect())
}

/// RMSE of one column on one reference and plant: the shipped gains' and the seed spread
/// (max - min over the seeded tunes; 0 with one).
#[derive(Clone, Copy, Debug)]
struct Cell {
    rmse: f64,
    spread: f64,
    seeds: usize,
}

/// How `a` compares with `b` (lower RMSE wins): a difference within the larger of the two
/// seed spreads is a tie.
fn verdict(a: Cell, b: Cell) -> std::cmp::Ordering {
    let d = a.rmse - b.rmse;
    if d.abs() <= a.spread.max(b.spread) {
        std::cmp::Ordering::Equal
    } else if d < 0.0 {
        std::cmp::Ordering::Less
    } else {
        std::cmp::Ordering::Greater
    }
}

/// A comparison the summary states: `law` against `against` on `plumbing`.
struct Claim {
    plumbing: Plumbing,
    law: Law,
    against: Law,
}

const CLAIMS: [Claim; 4] = [
    Claim {
        plumbing: Plumbing::Shared,
        law: Law::AdaptiveFuzzy,
        against: Law::Pid,
    },
    Claim {
        plumbing: Plumbing::Shared,
        law: Law::AdaptiveFuzzy,
        against: Law::FixedFuzzy,
    },
    Claim {
        plumbing: Plumbing::Shared,
        law: Law::AdaptiveFuzzy,
        against: Law::Adrc,
    },
    Claim {
        plumbing: Plumbing::Plain,
        law: Law::PaperFuzzy,
        against: Law::Pid,
    },
];

/// On how many references a claim's law is below, tied with or above the other.
#[derive(Default)]
struct Tally {
    below: usize,
    tied: usize,
    above: usize,
}

impl Tally {
    fn add(&mut self, verdict: std::cmp::Ordering) {
        match verdict {
            std::cmp::Ordering::Less => self.below += 1,
            std::cmp::Ordering::Equal => self.tied += 1,
            std::cmp::Ordering::Greater => self.above += 1,
        }
    }
}

/// A run's RMSE, for the seed spread of its cell.
struct Scored {
    plant: PlantKind,
    reference: String,
    column: Column,
    rmse: f64,
}

/// The columns of rmse.csv.
pub const RMSE_COLUMNS: [&str; 8] = [
    "reference",
    "plant",
    "plumbing",
    "law",
    "rmse",
    "seed_spread",
    "seeds",
    "paper_rmse",
];

pub fn run(setup: &Setup, opts: &Options) -> anyhow::Result<()> {
    let runs_dir = opts.out.join("runs");
    std::fs::create_dir_all(&runs_dir)
        .map_err(|e| anyhow!("cannot create {}: {e}", runs_dir.display()))?;
    let started = std::time::Instant::now();
    let mut jobs = Vec::new();
    for &plant in &opts.plants {
        for reference in &opts.references {
            for &column in &opts.columns {
                let seeds = mav_control::tuned::shipped()
                    .ok()
                    .and_then(|t| t.combination(column.law, column.plumbing))
                    .map_or(1, |c| c.runs.len().max(1));
                for rank in 0..opts.ranks.min(seeds).max(1) {
                    jobs.push(Job {
                        plant,
                        reference,
                        column,
                        rank,
                    });
                }
            }
        }
    }
    let results = fly_all(setup, &jobs, opts.jobs)?;
    let mut failures = Vec::new();
    let mut simulated = 0usize;
    let mut shipped: Vec<Run> = Vec::new();
    // Every run's RMSE, without its rows: the seed spreads.
    let mut ranked: Vec<Scored> = Vec::new();
    for (job, result) in jobs.iter().zip(results) {
        match result {
            Ok(r) => {
                simulated += r.rows.len();
                ranked.push(Scored {
                    plant: r.plant,
                    reference: r.reference.clone(),
                    column: r.column,
                    rmse: r.rmse,
                });
                if job.rank == 0 {
                    write_run_csv(&runs_dir, &job.reference.slug(), &r)?;
                    shipped.push(r);
                }
            }
            Err(e) => failures.push(format!(
                "{} plant, {}, {} (seed rank {}): {e:#}",
                job.plant.name(),
                job.reference.name(),
                job.column.label(),
                job.rank
            )),
        }
    }
    let cell = |plant: PlantKind, reference: &str, column: Column| -> Option<Cell> {
        let first = shipped
            .iter()
            .find(|r| r.plant == plant && r.reference == reference && r.column == column)?;
        let all: Vec<f64> = ranked
            .iter()
            .filter(|r| r.plant == plant && r.reference == reference && r.column == column)
            .map(|r| r.rmse)
            .collect();
        let (lo, hi) = all
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        Some(Cell {
            rmse: first.rmse,
            spread: hi - lo,
            seeds: all.len(),
        })
    };

    let mut rmse_rows: Vec<[String; 8]> = Vec::new();
    let mut table = String::new();
    let fmt = |c: Option<Cell>| {
        c.map_or(String::new(), |c| {
            format!("{:.4} ({:.4})", c.rmse, c.spread)
        })
    };
    let mut summary = String::new();
    for plumbing in [Plumbing::Shared, Plumbing::Plain] {
        let columns: Vec<Column> = opts
            .columns
            .iter()
            .copied()
            .filter(|c| c.plumbing == plumbing)
            .collect();
        if columns.is_empty() {
            continue;
        }
        let paper_laws = if plumbing == Plumbing::Plain {
            " | paper PID  paper fuzzy"
        } else {
            ""
        };
        let _ = writeln!(
            table,
            "\n{plumbing} plumbing: RMSE (m) and seed spread\n{:<24} {:<11}{}{paper_laws}",
            "reference",
            "plant",
            columns
                .iter()
                .map(|c| format!(" {:>17}", c.law.label()))
                .collect::<String>()
        );
        for &plant in &opts.plants {
            for reference in &opts.references {
                let name = reference.name();
                let paper = match reference {
                    ReferenceSource::Paper(k) => Some(PAPER[k - 1]),
                    ReferenceSource::Table { .. } => None,
                };
                let mut line = format!("{name:<24} {:<11}", plant.name());
                for &column in &columns {
                    let c = cell(plant, &name, column);
                    line += &format!(" {:>17}", fmt(c));
                    if let Some(c) = c {
                        let paper_rmse = paper
                            .and_then(|p| column.paper_value(p))
                            .map_or(String::new(), |x| format!("{x}"));
                        rmse_rows.push([
                            name.clone(),
                            plant.name().into(),
                            plumbing.slug().into(),
                            column.law.slug().into(),
                            format!("{}", c.rmse),
                            format!("{}", c.spread),
                            format!("{}", c.seeds),
                            paper_rmse,
                        ]);
                    }
                }
                if let (Some(p), Plumbing::Plain) = (paper, plumbing) {
                    line += &format!(" | {:>9.4}  {:>11.4}", p.pid, p.adaptive_fuzzy);
                }
                let _ = writeln!(table, "{}", line.trim_end());
            }
        }
    }
    let path = opts.out.join("rmse.csv");
    crate::csv_file::write(&path, &RMSE_COLUMNS, &rmse_rows)?;
    for claim in CLAIMS {
        let (a, b) = (
            Column::new(claim.law, claim.plumbing),
            Column::new(claim.against, claim.plumbing),
        );
        for &plant in &opts.plants {
            let mut tally = Tally::default();
            for reference in &opts.references {
                let name = reference.name();
                if let (Some(x), Some(y)) = (cell(plant, &name, a), cell(plant, &name, b)) {
                    tally.add(verdict(x, y));
                }
            }
            let n = tally.below + tally.tied + tally.above;
            if n > 0 {
                let _ = writeln!(
                    summary,
                    "{} plumbing, {} plant: {} below {} on {}/{n} by more than the seed spread, tied on {}, above on {}",
                    claim.plumbing,
                    plant.name(),
                    claim.law.label(),
                    claim.against.label(),
                    tally.below,
                    tally.tied,
                    tally.above
                );
            }
        }
    }
    if opts.plots {
        for &plant in &opts.plants {
            for reference in &opts.references {
                let runs: Vec<&Run> = shipped
                    .iter()
                    .filter(|r| r.plant == plant && r.reference == reference.name())
                    .collect();
                if !runs.is_empty() {
                    plot_runs(&opts.out, plant, reference, &runs)?;
                }
            }
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    print!("{table}");
    if !summary.is_empty() {
        print!("\n{summary}");
    }
    println!(
        "\n(seed spread: max - min RMSE over the seeded tunes of each law; a difference within it is a tie)\n{} runs, {} communication steps of two FMUs on {} thread(s) in {elapsed:.2} s (including CSV{}); wrote {} and runs/",
        jobs.len(),
        simulated,
        opts.jobs,
        if opts.plots { " and plots" } else { "" },
        path.display()
    );
    if failures.is_empty() {
        Ok(())
    } else {
        Err(anyhow!(
            "{} run(s) failed:\n  {}",
            failures.len(),
            failures.join("\n  ")
        ))
    }
}

fn plot_runs(
    out: &Path,
    plant: PlantKind,
    reference: &ReferenceSource,
    runs: &[&Run],
) -> anyhow::Result<()> {
    let reference_line: Vec<(f64, f64)> = runs[0].rows.iter().map(|r| (r.t, r.reference)).collect();
    let traces: Vec<(String, Vec<(f64, f64)>)> = runs
        .iter()
        .map(|r| {
            let label = format!("{} (RMSE {:.3} m)", r.column.label(), r.rmse);
            (label, r.rows.iter().map(|x| (x.t, x.altitude)).collect())
        })
        .collect();
    let mut series = vec![Series {
        name: "reference",
        points: &reference_line,
        color: COLORS[0],
    }];
    for (i, (label, points)) in traces.iter().enumerate() {
        series.push(Series {
            name: label,
            points,
            color: COLORS[1 + i % (COLORS.len() - 1)],
        });
    }
    let path = out.join(format!("{}_{}.png", plant.name(), reference.slug()));
    plot::lines(
        &path,
        &format!("Altitude, {} plant: {}", plant.name(), reference.name()),
        "time (s)",
        "altitude (m)",
        &series,
    )
}
