//! `fwmav sweep SPEC --out DIR`: many closed-loop runs over references, controllers, plant
//! parameters and disturbances, on all cores, through the same FMU path as `paper`.
//!
//! Nothing is lost: each finished run is appended to `DIR/runs.csv` at once, so an
//! interrupted sweep resumes where it stopped (runs already there are not redone); a run
//! that fails is recorded with its error and the sweep goes on.

pub mod metrics;
pub mod spec;

use crate::master::{Drive, Fmu, Probe, StartValues};
use crate::paper::{self, LoopSpec, ReferenceSource, Row};
use crate::plot::{self, Series, COLORS};
use fuzzy::SplitMix64;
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

/// What the master feeds `altitude_ref`: samples from a file or a shaped reference.
enum Fed<'a> {
    Table(&'a [(f64, f64)]),
    Shape(mav_control::Reference),
}

/// Disturbances, sensor noise and a fed reference, applied by the master.
struct Disturbances<'a> {
    payload: Option<(Probe, f64, f64)>,
    gust: Option<(Probe, f64, f64, f64)>,
    noise: Option<(f64, SplitMix64)>,
    reference: Option<(Probe, Fed<'a>)>,
}

impl Drive for Disturbances<'_> {
    fn inputs(&mut self, t: f64, out: &mut Vec<(Probe, f64)>) {
        if let Some((p, kg, at)) = self.payload {
            out.push((p, if t >= at { kg } else { 0.0 }));
        }
        if let Some((p, peak, at, length)) = self.gust {
            let phase = (t - at) / length;
            let w = if (0.0..=1.0).contains(&phase) {
                0.5 * peak * (1.0 - (std::f64::consts::TAU * phase).cos())
            } else {
                0.0
            };
            out.push((p, w));
        }
        match &self.reference {
            Some((p, Fed::Table(samples))) => out.push((*p, paper::interpolate(samples, t))),
            Some((p, Fed::Shape(r))) => out.push((*p, r.value(t))),
            None => {}
        }
    }

    fn transfer(&mut self, name: &str, value: f64) -> f64 {
        match (&mut self.noise, name) {
            (Some((sigma, rng)), "altitude") => value + *sigma * rng.normal(),
            _ => value,
        }
    }
}

/// The communication step of a run: `master.step`, or the spec's `step`.
fn step_of(spec: &Spec, run: &BTreeMap<String, Value>) -> f64 {
    number(run, "master.step", spec.step)
}

fn number(run: &BTreeMap<String, Value>, key: &str, default: f64) -> f64 {
    match run.get(key) {
        Some(Value::Number(x)) => *x,
        _ => default,
    }
}

/// One run of the spec through the packaged FMUs.
fn simulate(
    plant: &Fmu,
    controller: &Fmu,
    spec: &Spec,
    run: &BTreeMap<String, Value>,
) -> Result<Vec<Row>, String> {
    let mut p = StartValues {
        reals: vec![("amplitude_0".into(), paper::hover_trim(controller)?)],
        ..Default::default()
    };
    let text = |key: &str| match run.get(key) {
        Some(Value::Text(s)) => Some(s.as_str()),
        _ => None,
    };
    let law = text("law").map_or(Ok(Law::default()), Law::from_slug)?;
    let plumbing = text("plumbing").map_or(Ok(Plumbing::default()), Plumbing::from_slug)?;
    let mut c = paper::controller_starts(law, plumbing, number(run, "gains_rank", 0.0) as usize)?;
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
        let is_integer = description.import_variable(name).is_some_and(|v| {
            matches!(v.elem, fmi::fmi2::schema::ScalarVariableElement::Integer(_))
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
        }
    }
    let probe = |fmu: &Fmu, index, name: &str| fmu.vr(name).map(|vr| Probe { fmu: index, vr });
    let payload = number(run, "disturbance.payload", 0.0);
    let gust = number(run, "disturbance.gust", 0.0);
    let noise = number(run, "noise.altitude", 0.0);
    let mut drive = Disturbances {
        payload: (payload > 0.0)
            .then(|| {
                probe(plant, 0, "payload")
                    .map(|p| (p, payload, number(run, "disturbance.payload_time", 0.0)))
            })
            .transpose()?,
        gust: (gust > 0.0)
            .then(|| {
                let axis = match run.get("disturbance.gust_axis") {
                    Some(Value::Text(a)) => a.clone(),
                    _ => "x".to_string(),
                };
                probe(plant, 0, &format!("wind_{axis}")).map(|p| {
                    (
                        p,
                        gust,
                        number(run, "disturbance.gust_time", 10.0),
                        number(run, "disturbance.gust_duration", 2.0).max(1e-3),
                    )
                })
            })
            .transpose()?,
        noise: (noise > 0.0).then(|| {
            (
                noise,
                SplitMix64::new(number(run, "noise.seed", 0.0) as u64),
            )
        }),
        reference: match (&table, shaped) {
            (Some(samples), _) => Some((
                probe(controller, 1, "altitude_ref")?,
                Fed::Table(samples.as_slice()),
            )),
            (None, Some(r)) => Some((probe(controller, 1, "altitude_ref")?, Fed::Shape(r))),
            (None, None) => None,
        },
    };
    paper::closed_loop(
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

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

fn row_text(
    spec: &Spec,
    run: &BTreeMap<String, Value>,
    result: &Result<Measures, String>,
) -> String {
    let mut fields = vec![csv_field(&run_id(run))];
    for axis in &spec.axes {
        fields.push(csv_field(&run[axis].to_string()));
    }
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
            fields.push(csv_field(&format!("error: {e}")));
        }
    }
    fields.join(",")
}

fn header(spec: &Spec) -> String {
    let mut cols = vec!["run_id".to_string()];
    cols.extend(spec.axes.iter().cloned());
    cols.extend(MEASURES.iter().map(|s| s.to_string()));
    cols.join(",")
}

/// Split one CSV line (quotes as written by [`csv_field`]).
fn split_csv(line: &str) -> Vec<String> {
    let (mut fields, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    fields.push(cur);
    fields
}

/// The run ids already in runs.csv (checked to be from a sweep with the same columns).
fn done(path: &Path, spec: &Spec) -> Result<HashSet<String>, String> {
    let Ok(mut text) = std::fs::read_to_string(path) else {
        return Ok(HashSet::new());
    };
    if !text.is_empty() && !text.ends_with('\n') {
        // A line cut off by an interruption: drop it, so that run is done again.
        text.truncate(text.rfind('\n').map_or(0, |i| i + 1));
        std::fs::write(path, &text)
            .map_err(|e| format!("cannot repair {}: {e}", path.display()))?;
    }
    let mut lines = text.lines();
    match lines.next() {
        None => return Ok(HashSet::new()),
        Some(h) if h == header(spec) => {}
        Some(_) => {
            return Err(format!(
                "{} holds runs of another sweep (its columns differ): use another --out directory",
                path.display()
            ))
        }
    }
    Ok(lines
        .filter(|l| !l.is_empty())
        .map(|l| split_csv(l)[0].clone())
        .collect())
}

pub struct Options {
    pub out: PathBuf,
    pub jobs: usize,
    pub plots: bool,
    pub progress: bool,
    /// Write summary.csv and print the per-axis means (the benchmark has its own report).
    pub summarize: bool,
}

pub fn run(spec: &Spec, dist: &Path, opts: &Options) -> Result<(), String> {
    std::fs::create_dir_all(&opts.out)
        .map_err(|e| format!("cannot create {}: {e}", opts.out.display()))?;
    let runs_path = opts.out.join("runs.csv");
    let finished = done(&runs_path, spec)?;
    let todo: Vec<&BTreeMap<String, Value>> = spec
        .runs
        .iter()
        .filter(|r| !finished.contains(&run_id(r)))
        .collect();
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&runs_path)
        .map_err(|e| format!("cannot open {}: {e}", runs_path.display()))?;
    if finished.is_empty() && std::fs::metadata(&runs_path).map_or(true, |m| m.len() == 0) {
        writeln!(file, "{}", header(spec)).map_err(|e| e.to_string())?;
    }
    println!(
        "{} runs in the spec, {} already in {}, {} to do on {} worker(s)",
        spec.runs.len(),
        finished.len(),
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
    let (tx, rx) = mpsc::channel::<(usize, Result<Measures, String>)>();
    let plant_path = dist.join("FWMAVPlant.fmu");
    let controller_path = dist.join("FWMAVController.fmu");
    let mut failures = 0;
    std::thread::scope(|scope| -> Result<(), String> {
        for _ in 0..opts.jobs.max(1) {
            let tx = tx.clone();
            let (todo, next) = (&todo, &next);
            let (plant_path, controller_path) = (&plant_path, &controller_path);
            scope.spawn(move || {
                let fmus =
                    Fmu::load(plant_path).and_then(|p| Fmu::load(controller_path).map(|c| (p, c)));
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= todo.len() {
                        break;
                    }
                    let result = match &fmus {
                        Ok((p, c)) => simulate(p, c, spec, todo[i])
                            .map(|rows| measure(&rows, step_of(spec, todo[i]))),
                        Err(e) => Err(e.clone()),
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
            writeln!(file, "{}", row_text(spec, todo[i], &result)).map_err(|e| e.to_string())?;
            file.flush().map_err(|e| e.to_string())?;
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
    if opts.summarize {
        summarize(spec, &opts.out, opts.plots)
    } else {
        Ok(())
    }
}

/// Mean measures per value of each axis and controller (law/plumbing), from everything in
/// runs.csv.
fn summarize(spec: &Spec, out: &Path, plots: bool) -> Result<(), String> {
    let text = std::fs::read_to_string(out.join("runs.csv")).map_err(|e| e.to_string())?;
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip(1)
        .filter(|l| !l.is_empty())
        .map(split_csv)
        .collect();
    let col = |name: &str| {
        1 + spec
            .axes
            .iter()
            .position(|a| a == name)
            .unwrap_or(usize::MAX - 1)
    };
    let measure_col =
        |m: &str| 1 + spec.axes.len() + MEASURES.iter().position(|x| *x == m).expect("a measure");
    // A key's value in a row: its column if it is an axis, else the spec's fixed value.
    let value_of = |r: &Vec<String>, key: &str, default: &str| -> String {
        spec.axes
            .iter()
            .position(|a| a == key)
            .map(|i| r[1 + i].clone())
            .or_else(|| {
                spec.runs
                    .first()
                    .and_then(|run| run.get(key))
                    .map(ToString::to_string)
            })
            .unwrap_or_else(|| default.into())
    };
    let algorithm_of = |r: &Vec<String>| -> String {
        format!(
            "{}/{}",
            value_of(r, "law", Law::default().slug()),
            value_of(r, "plumbing", Plumbing::default().slug())
        )
    };
    let mut csv = String::from(
        "axis,value,controller,runs,failed,mean_rmse,mean_iae,mean_max_error,mean_overshoot\n",
    );
    let mut table = String::new();
    for axis in spec.axes.iter().filter(|a| *a != "law" && *a != "plumbing") {
        let mut groups: BTreeMap<(String, String), Vec<&Vec<String>>> = BTreeMap::new();
        for r in &rows {
            groups
                .entry((r[col(axis)].clone(), algorithm_of(r)))
                .or_default()
                .push(r);
        }
        let mut lines: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
        for ((value, algorithm), group) in &groups {
            let ok: Vec<_> = group
                .iter()
                .filter(|r| r[measure_col("status")] == "ok")
                .collect();
            let mean = |m: &str| {
                let xs: Vec<f64> = ok
                    .iter()
                    .filter_map(|r| r[measure_col(m)].parse().ok())
                    .collect();
                if xs.is_empty() {
                    f64::NAN
                } else {
                    xs.iter().sum::<f64>() / xs.len() as f64
                }
            };
            let rmse = mean("rmse");
            let _ = writeln!(
                csv,
                "{axis},{},{algorithm},{},{},{rmse},{},{},{}",
                csv_field(value),
                group.len(),
                group.len() - ok.len(),
                mean("iae"),
                mean("max_error"),
                mean("overshoot")
            );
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
    std::fs::write(out.join("summary.csv"), csv).map_err(|e| e.to_string())?;
    print!("{table}");
    println!("wrote {}", out.join("summary.csv").display());
    Ok(())
}
