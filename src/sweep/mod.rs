//! `fwmav sweep SPEC --out DIR`: many closed-loop runs over references, controllers, plant
//! parameters and disturbances, on all cores, through the same FMU path as `paper`.
//!
//! Nothing is lost: each finished run is appended to `DIR/runs.csv` at once, so an
//! interrupted sweep resumes where it stopped (runs already done there are not redone); a run
//! that fails is recorded with its error (and what the FMU logged), the sweep goes on, and the
//! command fails saying how many did; a later resume does those runs again.
//!
//! For a cluster: `--runs` does a part of the spec's runs (positions in its expansion order),
//! so that parts done anywhere merge into the whole; `--plan` prints what is still to do, and
//! `--summarize` writes the summary once every run is in (scripts/sweep.py on Dask uses them).

mod drive;
pub mod metrics;
pub mod spec;

use crate::closed_loop::{self, Fmus, LoopSpec, Row};
use crate::master::StartValues;
use crate::paper::ReferenceSource;
use crate::plot::{self, Series, COLORS};
use anyhow::anyhow;
use drive::{Disturbances, Fed};
use mav_control::{Law, Plumbing};
use metrics::{measure, Measures};
use spec::{run_id, Spec, Value};
use std::collections::{BTreeMap, HashSet};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

pub const MEASURES: [&str; 8] = [
    "rmse",
    "iae",
    "max_error",
    "overshoot",
    "settling_time",
    "saturation_fraction",
    "command_tv",
    "status",
];

/// The communication step of a run: `master.step`, or the spec's `step`.
fn step_of(spec: &Spec, run: &BTreeMap<String, Value>) -> f64 {
    number(run, "master.step", spec.step)
}

/// The run's number at `key`, or `default`.
fn number(run: &BTreeMap<String, Value>, key: &str, default: f64) -> f64 {
    match run.get(key) {
        Some(Value::Number(x)) => *x,
        _ => default,
    }
}

/// One run of the spec through the packaged FMUs.
fn simulate(fmus: &Fmus, spec: &Spec, run: &BTreeMap<String, Value>) -> anyhow::Result<Vec<Row>> {
    let Fmus { plant, controller } = fmus;
    let mut p = StartValues {
        reals: vec![("amplitude_0".into(), closed_loop::hover_trim(controller)?)],
        ..Default::default()
    };
    let text = |key: &str| match run.get(key) {
        Some(Value::Text(s)) => Some(s.as_str()),
        _ => None,
    };
    let law = text("law").map_or(Ok(Law::default()), Law::from_slug)?;
    let plumbing = text("plumbing").map_or(Ok(Plumbing::default()), Plumbing::from_slug)?;
    let mut c =
        closed_loop::controller_starts(law, plumbing, number(run, "gains_rank", 0.0) as usize)?;
    let table = match run.get("reference") {
        Some(Value::Text(file)) => match ReferenceSource::from_csv(&spec.base.join(file))? {
            ReferenceSource::Table { samples, .. } => Some(samples),
            ReferenceSource::Paper(_) => None,
        },
        _ => None,
    };
    let shaped = spec::shaped_reference(run)?;
    c.integers.push((
        "reference".into(),
        if table.is_some() || shaped.is_some() {
            0
        } else {
            number(run, "reference", 1.0) as i32
        },
    ));
    for (key, value) in run {
        let Some((fmu, name)) = key.split_once('.') else {
            continue;
        };
        let (starts, description) = match fmu {
            "plant" => (&mut p, plant),
            "controller" => (&mut c, controller),
            _ => continue,
        };
        // An Enumeration is an Integer at the C API.
        let is_integer = description.import_variable(name).is_some_and(|v| {
            matches!(
                v.elem,
                fmi::fmi2::schema::ScalarVariableElement::Integer(_)
                    | fmi::fmi2::schema::ScalarVariableElement::Enumeration
            )
        });
        match value {
            Value::Number(x) if is_integer => {
                starts.integers.retain(|(n, _)| n != name);
                starts.integers.push((name.into(), *x as i32));
            }
            Value::Number(x) => {
                starts.reals.retain(|(n, _)| n != name);
                starts.reals.push((name.into(), *x));
            }
            Value::Text(s) => starts.strings.push((name.into(), s.clone())),
            Value::Switch(b) => starts.booleans.push((name.into(), *b)),
        }
    }
    let fed = match (&table, shaped) {
        (Some(samples), _) => Some(Fed::Table(samples.as_slice())),
        (None, Some(r)) => Some(Fed::Shape(r)),
        (None, None) => None,
    };
    let mut drive = Disturbances::of(run, fmus, fed)?;
    closed_loop::closed_loop(
        plant,
        controller,
        LoopSpec {
            plant: p,
            controller: c,
            duration: spec.duration,
            step: step_of(spec, run),
            drive: &mut drive,
        },
    )
}

/// The fields of a run's row before its measures: its id and its value of each axis.
fn row_start(spec: &Spec, run: &BTreeMap<String, Value>) -> Vec<String> {
    let mut fields = vec![run_id(run)];
    fields.extend(spec.axes.iter().map(|axis| run[axis].to_string()));
    fields
}

/// A run's row of runs.csv: [`row_start`], then its measures and `ok`, or no measures and
/// the error.
fn row(
    spec: &Spec,
    run: &BTreeMap<String, Value>,
    result: &anyhow::Result<Measures>,
) -> Vec<String> {
    let mut fields = row_start(spec, run);
    match result {
        Ok(m) => {
            for x in [m.rmse, m.iae, m.max_error, m.overshoot] {
                fields.push(format!("{x}"));
            }
            fields.push(m.settling_time.map_or(String::new(), |x| format!("{x}")));
            fields.push(format!("{}", m.saturation_fraction));
            fields.push(format!("{}", m.command_tv));
            fields.push("ok".into());
        }
        Err(e) => {
            fields.extend(std::iter::repeat_n(String::new(), MEASURES.len() - 1));
            // One line per run, so that runs.csv can be read (and resumed) line by line.
            let one_line = format!("{e:#}").lines().collect::<Vec<_>>().join(" | ");
            fields.push(format!("error: {one_line}"));
        }
    }
    fields
}

/// The columns of runs.csv: the run's id, its axes, its measures and its status.
fn header(spec: &Spec) -> Vec<String> {
    let mut cols = vec![RUN_ID.to_string()];
    cols.extend(spec.axes.iter().cloned());
    cols.extend(MEASURES.iter().map(|s| s.to_string()));
    cols
}

const RUN_ID: &str = "run_id";
const STATUS: &str = "status";

/// The records of a runs.csv text, the header first; rows of any length are read (a row of
/// the wrong length is a run to do again, not a reason to stop).
fn records(text: &str, path: &Path) -> anyhow::Result<Vec<csv::StringRecord>> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes())
        .into_records()
        .collect::<Result<_, _>>()
        .map_err(|e| anyhow!("cannot read {}: {e}", path.display()))
}

/// What runs.csv already holds.
struct Done {
    /// Ids of the runs that succeeded.
    ok: HashSet<String>,
    /// Failed runs dropped from the file, to be done again.
    dropped: usize,
}

/// Make `path` ready to take more runs of `spec` (checked to be from a sweep with the same
/// columns): a line cut off by an interruption and the runs that failed are removed, so that
/// they are done again; the header is written to a new file.
fn prepare(path: &Path, spec: &Spec) -> anyhow::Result<Done> {
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(anyhow!("cannot read {}: {e}", path.display())),
    };
    let head = header(spec);
    // A last line without its newline was cut off mid-write.
    let complete = &text[..text.rfind('\n').map_or(0, |i| i + 1)];
    let mut rows = records(complete, path)?.into_iter();
    if rows
        .next()
        .is_some_and(|h| !h.iter().eq(head.iter().map(String::as_str)))
    {
        return Err(anyhow!(
            "{} holds runs of another sweep (its columns differ): use another --out directory",
            path.display()
        ));
    }
    let status = head.len() - 1;
    let mut kept = csv::Writer::from_writer(Vec::new());
    let fail = |e: &dyn std::fmt::Display| anyhow!("cannot rewrite {}: {e}", path.display());
    kept.write_record(&head).map_err(|e| fail(&e))?;
    let (mut ok, mut dropped) = (HashSet::new(), 0);
    for row in rows {
        if row.len() == head.len() && &row[status] == "ok" {
            ok.insert(row[0].to_owned());
            kept.write_record(&row).map_err(|e| fail(&e))?;
        } else {
            dropped += 1;
        }
    }
    let kept = kept.into_inner().map_err(|e| fail(&e))?;
    if kept != text.as_bytes() {
        // Beside the file and renamed over it, so that an interruption loses nothing.
        let tmp = path.with_extension("csv.tmp");
        std::fs::write(&tmp, &kept)
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(|e| fail(&e))?;
    }
    Ok(Done { ok, dropped })
}

/// Parse `--runs`: positions in the spec's expansion order (from 0), as `0-9,20` (ranges
/// inclusive), each checked against the number of runs `n`; sorted, without repeats.
pub fn parse_runs(text: &str, n: usize) -> anyhow::Result<Vec<usize>> {
    let last = n.checked_sub(1);
    let position = |s: &str| -> anyhow::Result<usize> {
        let i: usize = s.trim().parse().map_err(|_| {
            anyhow!("--runs {text:?}: {s:?} is not a run position (use e.g. 0-9,20)")
        })?;
        match last {
            Some(last) if i <= last => Ok(i),
            _ => Err(anyhow!(
                "--runs {text:?}: run {i} is not in the spec, which has {n} runs (0-{})",
                n.saturating_sub(1)
            )),
        }
    };
    let mut runs = Vec::new();
    for part in text.split(',').filter(|p| !p.trim().is_empty()) {
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (position(a)?, position(b)?);
                if a > b {
                    return Err(anyhow!("--runs {text:?}: the range {part:?} is empty"));
                }
                runs.extend(a..=b);
            }
            None => runs.push(position(part)?),
        }
    }
    runs.sort_unstable();
    runs.dedup();
    Ok(runs)
}

pub struct Options {
    pub out: PathBuf,
    pub jobs: usize,
    pub plots: bool,
    pub progress: bool,
    /// Only these runs (positions in the spec), and no summary: see [`parse_runs`].
    pub runs: Option<Vec<usize>>,
    /// Write summary.csv and print the per-axis means when the sweep is whole (the benchmark
    /// has its own report).
    pub summarize: bool,
}

/// The positions of the spec's runs still to do in `out`, after [`prepare`].
fn to_do(spec: &Spec, out: &Path) -> anyhow::Result<(Vec<usize>, Done)> {
    std::fs::create_dir_all(out).map_err(|e| anyhow!("cannot create {}: {e}", out.display()))?;
    let done = prepare(&out.join("runs.csv"), spec)?;
    let todo = (0..spec.runs.len())
        .filter(|&i| !done.ok.contains(&run_id(&spec.runs[i])))
        .collect();
    Ok((todo, done))
}

fn value_json(v: &Value) -> serde_json::Value {
    match v {
        Value::Number(x) => serde_json::json!(x),
        Value::Text(s) => serde_json::json!(s),
        Value::Switch(b) => serde_json::json!(b),
    }
}

/// `--plan`: prepare `out` as a run would, and print (JSON lines) what is still to do: first
/// the sweep (runs, done, header, duration, step, and the files the runs name relative to the
/// spec, which a remote worker needs beside it), then one line per run to do (its position,
/// the start of its runs.csv row, its settings). Nothing runs.
pub fn plan(spec: &Spec, out: &Path) -> anyhow::Result<()> {
    let (todo, done) = to_do(spec, out)?;
    let mut files: Vec<&str> = spec
        .runs
        .iter()
        .flat_map(|run| run.values())
        .filter_map(|v| match v {
            Value::Text(s) if Path::new(s).is_relative() && spec.base.join(s).is_file() => {
                Some(s.as_str())
            }
            _ => None,
        })
        .collect();
    files.sort_unstable();
    files.dedup();
    let mut text = serde_json::json!({
        "runs": spec.runs.len(),
        "done": done.ok.len(),
        "redo": done.dropped,
        "header": crate::csv_file::line(header(spec)),
        "duration": spec.duration,
        "step": spec.step,
        "files": files,
    })
    .to_string();
    text.push('\n');
    for i in todo {
        let run = &spec.runs[i];
        let settings: serde_json::Map<String, serde_json::Value> = run
            .iter()
            .map(|(k, v)| (k.clone(), value_json(v)))
            .collect();
        let prefix = crate::csv_file::line(row_start(spec, run));
        let line = serde_json::json!({"index": i, "prefix": prefix, "settings": settings});
        let _ = writeln!(text, "{line}");
    }
    std::io::stdout()
        .write_all(text.as_bytes())
        .map_err(|e| anyhow!("cannot write the plan: {e}"))
}

pub fn run(spec: &Spec, dist: &Path, opts: &Options) -> anyhow::Result<()> {
    let runs_path = opts.out.join("runs.csv");
    let (mut todo_all, done) = to_do(spec, &opts.out)?;
    if let Some(selected) = &opts.runs {
        todo_all.retain(|i| selected.binary_search(i).is_ok());
    }
    let todo: Vec<&BTreeMap<String, Value>> = todo_all.iter().map(|&i| &spec.runs[i]).collect();
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&runs_path)
        .map_err(|e| anyhow!("cannot open {}: {e}", runs_path.display()))?;
    let mut file = csv::Writer::from_writer(file);
    let cannot_write =
        |e: &dyn std::fmt::Display| anyhow!("cannot write {}: {e}", runs_path.display());
    let redo = match done.dropped {
        0 => String::new(),
        n => format!(" ({n} failed runs dropped from it, to do again)"),
    };
    let part = match &opts.runs {
        Some(selected) => format!(" ({} selected by --runs)", selected.len()),
        None => String::new(),
    };
    println!(
        "{} runs in the spec{part}, {} already in {}{redo}, {} to do on {} worker(s)",
        spec.runs.len(),
        done.ok.len(),
        runs_path.display(),
        todo.len(),
        opts.jobs
    );
    let started = std::time::Instant::now();
    let bar = indicatif::ProgressBar::new(todo.len() as u64);
    if opts.progress {
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {per_sec}, {eta} left",
            )
            .expect("a valid template"),
        );
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(usize, anyhow::Result<Measures>)>();
    let mut failures = 0;
    std::thread::scope(|scope| -> anyhow::Result<()> {
        for _ in 0..opts.jobs.max(1) {
            let tx = tx.clone();
            let (todo, next) = (&todo, &next);
            scope.spawn(move || {
                let fmus = Fmus::load(dist);
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= todo.len() {
                        break;
                    }
                    let result = match &fmus {
                        Ok(fmus) => simulate(fmus, spec, todo[i])
                            .map(|rows| measure(&rows, step_of(spec, todo[i]))),
                        Err(e) => Err(anyhow!("{e:#}")),
                    };
                    if tx.send((i, result)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        for (i, result) in rx {
            failures += usize::from(result.is_err());
            // Written and flushed one run at a time, so that an interruption loses no run.
            file.write_record(row(spec, todo[i], &result))
                .map_err(|e| cannot_write(&e))?;
            file.flush().map_err(|e| cannot_write(&e))?;
            bar.inc(1);
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    println!(
        "{} runs in {seconds:.2} s ({:.1} runs/s), {failures} failed; wrote {}",
        todo.len(),
        todo.len() as f64 / seconds.max(1e-9),
        runs_path.display()
    );
    if !opts.summarize {
        // The caller reads runs.csv itself, failed runs included (the benchmark counts them).
        return Ok(());
    }
    if opts.runs.is_none() {
        return finish(spec, &opts.out, opts.plots);
    }
    println!(
        "summary.csv not written: --runs did a part of the spec (`fwmav sweep SPEC --out {} \
         --summarize` writes it once every run is in)",
        opts.out.display()
    );
    match failures {
        0 => Ok(()),
        n => Err(anyhow!(
            "{n} of {} runs failed; their status in {} says why",
            todo.len(),
            runs_path.display()
        )),
    }
}

/// `--summarize`, and the end of a whole sweep: write summary.csv (and the plots) when every
/// run of the spec is in runs.csv and at least one succeeded; fail, saying how many, when runs
/// failed or are missing. A summary of failures alone, or of a part of the spec, is not
/// written (and an old one, which no longer describes runs.csv, is removed).
pub fn finish(spec: &Spec, out: &Path, plots: bool) -> anyhow::Result<()> {
    let runs_path = out.join("runs.csv");
    let runs = Runs::read(&runs_path)?;
    let statuses: BTreeMap<&str, &str> = runs
        .rows
        .iter()
        .filter_map(|r| Some((runs.field(r, RUN_ID), runs.get(r, STATUS)?)))
        .collect();
    let (mut missing, mut failed, mut first_error) = (0, 0, None);
    for run in &spec.runs {
        match statuses.get(run_id(run).as_str()).copied() {
            None => missing += 1,
            Some("ok") => {}
            Some(s) => {
                failed += 1;
                first_error.get_or_insert(s.strip_prefix("error: ").unwrap_or(s));
            }
        }
    }
    let n = spec.runs.len();
    let summary = out.join("summary.csv");
    let first = first_error.map_or(String::new(), |e| format!("; the first says: {e}"));
    if missing > 0 {
        let _ = std::fs::remove_file(&summary);
        return Err(anyhow!(
            "{missing} of {n} runs of the spec are not in {} yet: summary.csv not written \
             (run the sweep again to do them)",
            runs_path.display()
        ));
    }
    if failed == n {
        let _ = std::fs::remove_file(&summary);
        return Err(anyhow!(
            "all {n} runs failed, so there is no result: summary.csv not written \
             (the status column of {} says why{first})",
            runs_path.display()
        ));
    }
    summarize(spec, out, plots)?;
    match failed {
        0 => Ok(()),
        k => Err(anyhow!(
            "{k} of {n} runs failed (summary.csv counts them in its `failed` column; the \
             status column of {} says why{first}); run the same command again to redo them",
            runs_path.display()
        )),
    }
}

/// Mean measures per value of each axis and controller (law/plumbing), from everything in
/// runs.csv.
fn summarize(spec: &Spec, out: &Path, plots: bool) -> anyhow::Result<()> {
    let runs = Runs::read(&out.join("runs.csv"))?;
    // A key's value in a row: its column if it is an axis, else the spec's fixed value.
    let value_of = |r: &csv::StringRecord, key: &str, default: &str| -> String {
        spec.axes
            .contains(&key.to_string())
            .then(|| runs.field(r, key).to_owned())
            .or_else(|| {
                spec.runs
                    .first()
                    .and_then(|run| run.get(key))
                    .map(ToString::to_string)
            })
            .unwrap_or_else(|| default.into())
    };
    let algorithm_of = |r: &csv::StringRecord| -> String {
        format!(
            "{}/{}",
            value_of(r, "law", Law::default().slug()),
            value_of(r, "plumbing", Plumbing::default().slug())
        )
    };
    let mut summary: Vec<[String; 9]> = Vec::new();
    let mut table = String::new();
    for axis in spec.axes.iter().filter(|a| *a != "law" && *a != "plumbing") {
        let mut groups: BTreeMap<(String, String), Vec<&csv::StringRecord>> = BTreeMap::new();
        for r in &runs.rows {
            groups
                .entry((runs.field(r, axis).to_owned(), algorithm_of(r)))
                .or_default()
                .push(r);
        }
        let mut lines: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
        for ((value, algorithm), group) in &groups {
            let ok: Vec<_> = group
                .iter()
                .filter(|r| runs.field(r, STATUS) == "ok")
                .collect();
            let mean = |m: &str| {
                let xs: Vec<f64> = ok
                    .iter()
                    .filter_map(|r| runs.field(r, m).parse().ok())
                    .collect();
                if xs.is_empty() {
                    f64::NAN
                } else {
                    xs.iter().sum::<f64>() / xs.len() as f64
                }
            };
            let rmse = mean("rmse");
            summary.push([
                axis.clone(),
                value.clone(),
                algorithm.clone(),
                group.len().to_string(),
                (group.len() - ok.len()).to_string(),
                format!("{rmse}"),
                format!("{}", mean("iae")),
                format!("{}", mean("max_error")),
                format!("{}", mean("overshoot")),
            ]);
            let _ = writeln!(
                table,
                "{axis:<28} {value:<16} {algorithm:<22} runs {:>4}  mean RMSE {rmse:.4}",
                group.len()
            );
            if let Ok(x) = value.parse::<f64>() {
                lines.entry(algorithm.clone()).or_default().push((x, rmse));
            }
        }
        if plots && lines.values().any(|l| l.len() > 1) {
            let series: Vec<Series> = lines
                .iter()
                .enumerate()
                .map(|(i, (name, points))| Series {
                    name,
                    points,
                    color: COLORS[1 + i % (COLORS.len() - 1)],
                })
                .collect();
            let file = axis.replace(['.', '/'], "_");
            plot::lines(
                &out.join(format!("{file}.png")),
                &format!("Mean RMSE over {axis}"),
                axis,
                "mean RMSE (m)",
                &series,
            )?;
        }
    }
    let path = out.join("summary.csv");
    crate::csv_file::write(&path, &SUMMARY_COLUMNS, &summary)?;
    print!("{table}");
    println!("wrote {}", path.display());
    Ok(())
}

/// The columns of summary.csv: per axis value and controller, the runs, the failed ones and
/// the mean measures of the others.
pub const SUMMARY_COLUMNS: [&str; 9] = [
    "axis",
    "value",
    "controller",
    "runs",
    "failed",
    "mean_rmse",
    "mean_iae",
    "mean_max_error",
    "mean_overshoot",
];

/// runs.csv as read back, its fields looked up by column name.
struct Runs {
    columns: std::collections::HashMap<String, usize>,
    rows: Vec<csv::StringRecord>,
}

impl Runs {
    fn read(path: &Path) -> anyhow::Result<Runs> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow!("cannot read {}: {e}", path.display()))?;
        let mut rows = records(&text, path)?.into_iter();
        let header = rows.next().unwrap_or_default();
        let columns: std::collections::HashMap<String, usize> = header
            .iter()
            .enumerate()
            .map(|(i, h)| (h.to_owned(), i))
            .collect();
        if let Some(name) = [RUN_ID, STATUS]
            .into_iter()
            .find(|n| !columns.contains_key(*n))
        {
            return Err(anyhow!("{} has no column {name:?}", path.display()));
        }
        Ok(Runs {
            columns,
            rows: rows.collect(),
        })
    }

    /// The field of `row` in the column `name`, if the row reaches it.
    fn get<'r>(&self, row: &'r csv::StringRecord, name: &str) -> Option<&'r str> {
        self.columns.get(name).and_then(|&i| row.get(i))
    }

    /// [`Runs::get`], empty when the row is short of the column.
    fn field<'r>(&self, row: &'r csv::StringRecord, name: &str) -> &'r str {
        self.get(row, name).unwrap_or("")
    }
}
