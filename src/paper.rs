//! `fwmav paper`: the paper's closed-loop experiment on the packaged FMUs.
//!
//! Protocol: the controller FMU and the plant FMU are connected (same-named variables) at a
//! 0.01 s communication step with Jacobi coupling ([`crate::master`]). Every run starts at
//! t = 0 at rest at altitude 0 m with the wings at the controller's hover trim (`amplitude_0`
//! of the plant = `hover_amplitude` of the controller), and lasts the same time for every
//! reference (40 s by default). RMSE is taken over the whole run: the root mean square of
//! r(t) - z(t) at t = 0, h, ..., T - h.

use crate::master::{Drive, Fmu, Loop, Probe, StartValues};
use crate::plot::{self, Series, COLORS};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub const STEP: f64 = 0.01;

/// The paper's Table 2: (name, PID RMSE, adaptive fuzzy RMSE).
pub const PAPER: [(&str, f64, f64); 6] = [
    ("constant 10 m", 0.6630, 0.5693),
    ("sine 1 m, 1 Hz", 0.2096, 0.0737),
    ("square 1 m, 0.1 Hz", 0.2493, 0.2039),
    ("step 10u(t-20)", 0.4000, 0.4023),
    ("step 5u(t)+5u(t-20)", 0.6701, 0.6266),
    ("step -5u(t)+10u(t-20)", 0.6695, 0.7188),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Algorithm {
    Pid,
    Fuzzy,
    Fixed,
}

impl Algorithm {
    pub const ALL: [Algorithm; 3] = [Algorithm::Pid, Algorithm::Fuzzy, Algorithm::Fixed];

    /// The controller FMU's `algorithm` parameter.
    pub fn code(self) -> i32 {
        match self {
            Algorithm::Fuzzy => 0,
            Algorithm::Pid => 1,
            Algorithm::Fixed => 2,
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Pid => "PID",
            Algorithm::Fuzzy => "adaptive fuzzy",
            Algorithm::Fixed => "fixed fuzzy",
        }
    }

    pub fn slug(self) -> &'static str {
        match self {
            Algorithm::Pid => "pid",
            Algorithm::Fuzzy => "fuzzy",
            Algorithm::Fixed => "fixed_fuzzy",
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

    pub fn model(self) -> i32 {
        match self {
            PlantKind::Physics => 0,
            PlantKind::Identified => 1,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Physics => "physics",
            PlantKind::Identified => "identified",
        }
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
            ReferenceSource::Paper(k) => PAPER[k - 1].0.to_owned(),
            ReferenceSource::Table { name, .. } => name.clone(),
        }
    }

    fn slug(&self) -> String {
        match self {
            ReferenceSource::Paper(k) => format!("ref{k}"),
            ReferenceSource::Table { name, .. } => name
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect(),
        }
    }

    /// Read `t,z` rows (a header line is allowed), times strictly increasing.
    pub fn from_csv(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read reference file {}: {e}", path.display()))?;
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
                        return Err(format!(
                            "{}:{}: times must increase strictly",
                            path.display(),
                            i + 1
                        ));
                    }
                    samples.push((t, z));
                }
                None if samples.is_empty() && i == 0 => {} // header
                _ => {
                    return Err(format!(
                    "{}:{}: expected two numbers `t,z` (time in s, altitude in m), got {line:?}",
                    path.display(),
                    i + 1
                ))
                }
            }
        }
        if samples.is_empty() {
            return Err(format!("{} holds no `t,z` samples", path.display()));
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
    pub algorithm: Algorithm,
    /// Row per communication point: t, reference, altitude, amp_1..4, roll, pitch.
    pub rows: Vec<[f64; 9]>,
    pub rmse: f64,
}

pub struct Setup {
    pub plant: Fmu,
    pub controller: Fmu,
    pub duration: f64,
}

/// One row per communication point t = 0, h, ..., T - h: t, reference, altitude, amp_1..4,
/// roll, pitch.
pub type Row = [f64; 9];

/// Probes of a [`Row`], in order (the reference and the amplitudes come from the controller).
const ROW_SIGNALS: [(usize, &str); 8] = [
    (1, "reference_value"),
    (0, "altitude"),
    (1, "amp_1"),
    (1, "amp_2"),
    (1, "amp_3"),
    (1, "amp_4"),
    (0, "roll"),
    (0, "pitch"),
];

/// Everything of one closed-loop run but the FMUs: start values, length and what the master
/// drives from outside.
pub struct LoopSpec<'a> {
    pub plant: StartValues,
    pub controller: StartValues,
    pub duration: f64,
    pub drive: &'a mut dyn Drive,
}

/// Run the controller FMU against the plant FMU and return the realigned rows.
pub fn closed_loop(plant: &Fmu, controller: &Fmu, spec: LoopSpec) -> Result<Vec<Row>, String> {
    let mut lp = Loop::new(
        plant,
        &spec.plant,
        controller,
        &spec.controller,
        spec.duration,
    )?;
    let probes = ROW_SIGNALS
        .iter()
        .map(|&(f, n)| lp.probe(f, n))
        .collect::<Result<Vec<_>, _>>()?;
    let steps = (spec.duration / STEP).round() as usize;
    let raw = lp.run_with(STEP, steps, &probes, spec.drive)?;
    // reference_value after the step from t holds r(t): realign it with z(t).
    let rows: Vec<Row> = (0..steps)
        .map(|k| {
            let (now, next) = (&raw[k], &raw[k + 1]);
            [
                k as f64 * STEP,
                next[0],
                now[1],
                now[2],
                now[3],
                now[4],
                now[5],
                now[6],
                now[7],
            ]
        })
        .collect();
    if rows.iter().any(|r| !r[2].is_finite()) {
        return Err("the closed loop diverged (non-finite altitude)".into());
    }
    Ok(rows)
}

pub fn rmse(rows: &[Row]) -> f64 {
    (rows.iter().map(|r| (r[1] - r[2]).powi(2)).sum::<f64>() / rows.len().max(1) as f64).sqrt()
}

/// The plant starts in hover trim: its actuators at the controller's `hover_amplitude`.
pub fn hover_trim(controller: &Fmu) -> Result<f64, String> {
    controller
        .real_start("hover_amplitude")
        .ok_or_else(|| "FWMAVController declares no hover_amplitude start value".to_string())
}

impl Setup {
    pub fn run(
        &self,
        plant: PlantKind,
        reference: &ReferenceSource,
        algorithm: Algorithm,
    ) -> Result<Run, String> {
        let plant_starts = StartValues {
            integers: vec![("model".into(), plant.model())],
            reals: vec![("amplitude_0".into(), hover_trim(&self.controller)?)],
            ..Default::default()
        };
        let builtin = match reference {
            ReferenceSource::Paper(k) => *k as i32,
            ReferenceSource::Table { .. } => 0,
        };
        let ctrl_starts = StartValues {
            integers: vec![
                ("algorithm".into(), algorithm.code()),
                ("reference".into(), builtin),
            ],
            ..Default::default()
        };
        let mut table;
        let mut none = crate::master::NoDrive;
        let drive: &mut dyn Drive = match reference {
            ReferenceSource::Paper(_) => &mut none,
            ReferenceSource::Table { samples, .. } => {
                table = TableReference {
                    input: Probe {
                        fmu: 1,
                        vr: self.controller.vr("altitude_ref")?,
                    },
                    samples,
                };
                &mut table
            }
        };
        let spec = LoopSpec {
            plant: plant_starts,
            controller: ctrl_starts,
            duration: self.duration,
            drive,
        };
        let rows = closed_loop(&self.plant, &self.controller, spec)?;
        Ok(Run {
            plant,
            reference: reference.name(),
            algorithm,
            rmse: rmse(&rows),
            rows,
        })
    }
}

pub struct Options {
    pub out: PathBuf,
    pub references: Vec<ReferenceSource>,
    pub algorithms: Vec<Algorithm>,
    pub plants: Vec<PlantKind>,
    pub duration: f64,
    pub plots: bool,
}

fn write_run_csv(dir: &Path, slug: &str, run: &Run) -> Result<(), String> {
    let mut text = String::from("t,reference,altitude,amp_1,amp_2,amp_3,amp_4,roll,pitch\n");
    for r in &run.rows {
        let fields: Vec<String> = r.iter().map(|x| format!("{x}")).collect();
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    let path = dir.join(format!(
        "{}_{slug}_{}.csv",
        run.plant.name(),
        run.algorithm.slug()
    ));
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

pub fn run(setup: &Setup, opts: &Options) -> Result<(), String> {
    let runs_dir = opts.out.join("runs");
    std::fs::create_dir_all(&runs_dir)
        .map_err(|e| format!("cannot create {}: {e}", runs_dir.display()))?;
    let started = std::time::Instant::now();
    let mut csv = String::from(
        "reference,plant,pid_rmse,fuzzy_rmse,fixed_fuzzy_rmse,paper_pid_rmse,paper_fuzzy_rmse\n",
    );
    let mut table = String::new();
    let _ = writeln!(
        table,
        "{:<24} {:<11} {:>9} {:>9} {:>9} | {:>9} {:>9}",
        "reference", "plant", "PID", "adaptive", "fixed", "paper PID", "paper fuz"
    );
    let mut failures = Vec::new();
    let mut simulated = 0usize;
    let mut summary = String::new();
    for &plant in &opts.plants {
        // (references with all three runs, adaptive below PID, adaptive below fixed fuzzy)
        let mut wins = (0, 0, 0);
        for reference in &opts.references {
            let mut runs = Vec::new();
            for &algorithm in &opts.algorithms {
                match setup.run(plant, reference, algorithm) {
                    Ok(r) => {
                        simulated += r.rows.len();
                        write_run_csv(&runs_dir, &reference.slug(), &r)?;
                        runs.push(r);
                    }
                    Err(e) => failures.push(format!(
                        "{} plant, {}, {}: {e}",
                        plant.name(),
                        reference.name(),
                        algorithm.label()
                    )),
                }
            }
            if runs.is_empty() {
                continue;
            }
            let rmse = |a: Algorithm| runs.iter().find(|r| r.algorithm == a).map(|r| r.rmse);
            if let (Some(p), Some(a), Some(f)) = (
                rmse(Algorithm::Pid),
                rmse(Algorithm::Fuzzy),
                rmse(Algorithm::Fixed),
            ) {
                wins.0 += 1;
                wins.1 += usize::from(a < p);
                wins.2 += usize::from(a < f);
            }
            let fmt = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:.4}"));
            let paper = match reference {
                ReferenceSource::Paper(k) => Some(PAPER[k - 1]),
                ReferenceSource::Table { .. } => None,
            };
            let f = [
                reference.name(),
                plant.name().to_owned(),
                fmt(rmse(Algorithm::Pid)),
                fmt(rmse(Algorithm::Fuzzy)),
                fmt(rmse(Algorithm::Fixed)),
                fmt(paper.map(|p| p.1)),
                fmt(paper.map(|p| p.2)),
            ];
            let _ = writeln!(csv, "{}", f.join(","));
            let _ = writeln!(
                table,
                "{:<24} {:<11} {:>9} {:>9} {:>9} | {:>9} {:>9}",
                f[0], f[1], f[2], f[3], f[4], f[5], f[6]
            );
            if opts.plots {
                plot_runs(&opts.out, plant, reference, &runs)?;
            }
        }
        if wins.0 > 0 {
            let _ = writeln!(
                summary,
                "{} plant: adaptive fuzzy below PID on {}/{n}, below fixed fuzzy on {}/{n} (full precision)",
                plant.name(),
                wins.1,
                wins.2,
                n = wins.0
            );
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    let path = opts.out.join("rmse.csv");
    std::fs::write(&path, csv).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    print!("{table}");
    if !summary.is_empty() {
        print!("\n{summary}");
    }
    println!(
        "\n{} communication steps of two FMUs in {elapsed:.2} s (including CSV{}); wrote {} and runs/",
        simulated,
        if opts.plots { " and plots" } else { "" },
        path.display()
    );
    if failures.is_empty() {
        Ok(())
    } else {
        Err(format!(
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
    runs: &[Run],
) -> Result<(), String> {
    let reference_line: Vec<(f64, f64)> = runs[0].rows.iter().map(|r| (r[0], r[1])).collect();
    let traces: Vec<(String, Vec<(f64, f64)>)> = runs
        .iter()
        .map(|r| {
            let label = format!("{} (RMSE {:.3} m)", r.algorithm.label(), r.rmse);
            (label, r.rows.iter().map(|x| (x[0], x[2])).collect())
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
