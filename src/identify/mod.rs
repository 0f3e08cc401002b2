//! `fwmav identify`: the paper's first half. Fly the physics plant with a designed excitation,
//! fit a Takagi-Sugeno NARX model with FCM (and a linear ARX baseline on the same regressors),
//! validate both on a held-out run with a different excitation, and write the metrics, the
//! models and the plots.

pub mod climb;
pub mod config;
pub mod flight;

use crate::plot::{self, Series, COLORS};
use anyhow::anyhow;
use config::Config;
use flight::{fly, fly_model, Flight, ModelInputs, Signal, INPUTS, OUTPUTS};
use fmu_plant::identified::{Layout, PlantModel};
use fuzzy::{
    Collapse, FcmOptions, LsOptions, Metrics, NarxModel, NarxStructure, NormKind, SignalNames,
    TsFitOptions,
};
use std::path::{Path, PathBuf};

/// Where `--install` puts the model that the plant FMU ships as its default `model = 1`.
pub fn installed_model_path() -> PathBuf {
    crate::dist::workspace_root().join("fmu-plant/resources/identified_model.json")
}

/// The configuration, relative to the workspace, whose TS model the plant FMU ships: the
/// physics' regressors, the one that climbs and turns like the vehicle (docs/identification.md).
/// The default configuration is the paper's setting, which does not.
pub const SHIPPED_CONFIG: &str = "examples/identify/products.toml";

/// The identified plant: one MISO NARX model per output, each on its own past and the four
/// amplitudes. Cross-output regressors made the coupled MIMO free run unstable (the lateral
/// velocities integrate the attitude, which no output measures), so each output stands alone.
pub struct Identified {
    pub ts: PlantModel,
    pub arx: PlantModel,
    /// One line per FCM setting tried, saying whether it collapsed.
    pub clustering_notes: Vec<String>,
    pub rows: Vec<MetricRow>,
    pub validation: Flight,
    pub ts_free_run: nalgebra::DMatrix<f64>,
    pub arx_free_run: nalgebra::DMatrix<f64>,
    /// The validation flight of each model flown by the safety pilot.
    pub ts_closed_loop: Flight,
    pub arx_closed_loop: Flight,
}

/// How well one model predicts one output on one run (a row of metrics.csv).
#[derive(Clone, Debug, PartialEq)]
pub struct MetricRow {
    pub output: String,
    /// `ts` or `arx`.
    pub model: &'static str,
    /// `training` or `validation`.
    pub split: &'static str,
    /// `one-step`, `free-run` (driven by the recorded amplitudes) or `closed-loop` (flown by
    /// the safety pilot on the same excitation as the physics plant).
    pub mode: &'static str,
    /// None where the measure is undefined (a constant output).
    pub rmse: Option<f64>,
    pub nrmse: Option<f64>,
    /// Variance accounted for, %.
    pub vaf: Option<f64>,
}

impl MetricRow {
    pub const COLUMNS: [&'static str; 7] =
        ["output", "model", "split", "mode", "rmse", "nrmse", "vaf"];

    fn fields(&self) -> [String; 7] {
        let number = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
        [
            self.output.clone(),
            self.model.into(),
            self.split.into(),
            self.mode.into(),
            number(self.rmse),
            number(self.nrmse),
            number(self.vaf),
        ]
    }
}

fn ts_options(config: &Config, m: f64) -> TsFitOptions {
    let s = &config.model;
    let mut opts = TsFitOptions::new(s.clusters);
    opts.fcm = FcmOptions {
        m,
        tol: s.tolerance,
        max_iter: s.max_iterations,
        seed: config.seed,
        restarts: s.restarts,
        ..FcmOptions::new(s.clusters)
    };
    opts.cluster_space = s.cluster_space;
    opts.ls = LsOptions {
        method: s.least_squares,
        ridge: s.ridge,
    };
    opts
}

fn describe_fcm(m: f64, f: &fuzzy::FcmResult, clusters: usize) -> String {
    let verdict = match f.collapse.status {
        Collapse::None => "clusters are distinct".to_string(),
        Collapse::Trivial => format!("COLLAPSED to the trivial solution (FPC {:.4} = 1/c)", f.fpc),
        Collapse::CoincidentCentres => "COLLAPSED: centres coincide".to_string(),
    };
    format!(
        "FCM c = {clusters}, m = {m}: FPC {:.4} (1/c = {:.4}), {} iterations, J = {:.6e}: {verdict}",
        f.fpc,
        1.0 / clusters as f64,
        f.iterations,
        f.objective
    )
}

/// The paper clusters one MIMO product space: all six outputs and four inputs at k, and the
/// six outputs at k + 1 (16 dimensions). Report what FCM does there with the paper's m = 2
/// and with the configured m, before the per-output models are fitted.
fn paper_setting_check(config: &Config, train: &Flight) -> anyhow::Result<Vec<String>> {
    let structure = NarxStructure::uniform(OUTPUTS.len(), 1, INPUTS.len(), 1);
    let mut notes = Vec::new();
    let mut ms = vec![2.0];
    if config.model.m != 2.0 {
        ms.push(config.model.m);
    }
    for m in ms {
        let (_, f) = NarxModel::fit_ts(
            &train.u,
            &train.y,
            structure.clone(),
            SignalNames::new(INPUTS, OUTPUTS),
            NormKind::ZScore,
            &ts_options(config, m),
            None,
        )?;
        notes.push(format!(
            "paper's MIMO product space (16-D): {}",
            describe_fcm(m, &f, config.model.clusters)
        ));
    }
    Ok(notes)
}

fn column(m: &nalgebra::DMatrix<f64>, o: usize) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_column_slice(m.nrows(), 1, m.column(o).as_slice())
}

pub fn identify(config: &Config) -> anyhow::Result<Identified> {
    config.validate()?;
    let e = &config.excitation;
    let train = fly(Signal::Sweep(e), config.duration, config.step)?;
    let validation = fly(
        Signal::RandomSteps(e, config.seed),
        config.duration,
        config.step,
    )?;
    let s = &config.model;
    let n = validation.y.nrows();
    let mut ts_free_run = nalgebra::DMatrix::zeros(n, OUTPUTS.len());
    let mut arx_free_run = nalgebra::DMatrix::zeros(n, OUTPUTS.len());
    let (mut ts_models, mut arx_models, mut rows) = (Vec::new(), Vec::new(), Vec::new());
    let mut clustering_notes = paper_setting_check(config, &train)?;
    for (o, name) in OUTPUTS.iter().enumerate() {
        let listed = |list: &[String]| list.iter().any(|a| a == name);
        let takes = ModelInputs {
            lift: listed(&s.lift_inputs),
            attitude: listed(&s.attitude_inputs),
            damping: listed(&s.damping_inputs),
            products: s.product_inputs.get(*name).cloned().unwrap_or_default(),
            actuator_time_constant: s.actuator_time_constant,
            sample_time: config.step,
        };
        let inputs = takes.names();
        let structure = NarxStructure::uniform(1, s.output_lags, inputs.len(), s.input_lags);
        let names = || SignalNames::new(inputs.iter().cloned(), [name.to_string()]);
        let at_rest = fuzzy::SteadyState {
            u: takes.at_rest(train.hover)?,
            y: vec![0.0],
        };
        let steady = s.rest_at_trim.then_some(&at_rest);
        let y = column(&train.y, o);
        let train_u = train.inputs(o, &takes)?;
        let (mut ts, f) = NarxModel::fit_ts(
            &train_u,
            &y,
            structure.clone(),
            names(),
            NormKind::ZScore,
            &ts_options(config, s.m),
            steady,
        )?;
        let note = format!("{name}: {}", describe_fcm(s.m, &f, s.clusters));
        if f.collapse.status != Collapse::None {
            return Err(anyhow!(
                "{note}: lower model.m (1.2-1.5 works on this data) or change model.clusters"
            ));
        }
        clustering_notes.push(note);
        let mut arx = NarxModel::fit_arx(
            &train_u,
            &y,
            structure.clone(),
            names(),
            NormKind::ZScore,
            s.ridge,
            steady,
        )?;
        for (label, model, free) in [
            ("ts", &mut ts, &mut ts_free_run),
            ("arx", &mut arx, &mut arx_free_run),
        ] {
            for (split, flight) in [("training", &train), ("validation", &validation)] {
                // The attitude, where a model takes it, is the recorded one here: only the
                // closed loop below feeds back the model's own.
                let measured = column(&flight.y, o);
                let mut ev = model.evaluate(&flight.inputs(o, &takes)?, &measured)?;
                if takes.feeds_back(o)? {
                    // Its own output in those inputs too, or the free run would be partly a
                    // one-step prediction.
                    let y = fed_back_free_run(model, flight, o, &takes)?;
                    ev.free_run = Metrics::compute(&measured, &y, 1)?;
                    ev.free_run_prediction.y = y;
                }
                for (mode, m) in [("one-step", &ev.one_step), ("free-run", &ev.free_run)] {
                    rows.push(MetricRow {
                        output: name.to_string(),
                        model: label,
                        split,
                        mode,
                        rmse: m.rmse[0],
                        nrmse: m.nrmse[0],
                        vaf: m.vaf[0],
                    });
                    model.metrics.insert(format!("{split}_{mode}"), m.clone());
                }
                if split == "validation" {
                    free.set_column(o, &ev.free_run_prediction.y.column(0));
                }
            }
        }
        ts_models.push(ts);
        arx_models.push(arx);
    }
    let plant = |models| PlantModel {
        sample_time: config.step,
        models,
        actuator_time_constant: s.actuator_time_constant,
    };
    let (ts, arx) = (plant(ts_models), plant(arx_models));
    let mut closed_loop = Vec::new();
    for (label, plant) in [("ts", &ts), ("arx", &arx)] {
        for (split, signal, flight) in [
            ("training", Signal::Sweep(e), &train),
            (
                "validation",
                Signal::RandomSteps(e, config.seed),
                &validation,
            ),
        ] {
            let flown = fly_model(plant, signal, config.duration, config.step)?;
            // Scored from the first sample a model predicts, as the free run is.
            let m = Metrics::compute(&flight.y, &flown.y, 1)?;
            for (o, name) in OUTPUTS.iter().enumerate() {
                rows.push(MetricRow {
                    output: name.to_string(),
                    model: label,
                    split,
                    mode: "closed-loop",
                    rmse: m.rmse[o],
                    nrmse: m.nrmse[o],
                    vaf: m.vaf[o],
                });
            }
            if split == "validation" {
                closed_loop.push(flown);
            }
        }
    }
    let arx_closed_loop = closed_loop.pop().expect("flown above");
    let ts_closed_loop = closed_loop.pop().expect("flown above");
    // Rows grouped as the CSV reads best: by model, split, mode, then output.
    let mode = |m: &str| {
        ["one-step", "free-run", "closed-loop"]
            .iter()
            .position(|x| *x == m)
    };
    let order = |r: &MetricRow| (r.model != "ts", r.split != "training", mode(r.mode));
    rows.sort_by_key(|r| order(r));
    Ok(Identified {
        ts,
        arx,
        clustering_notes,
        rows,
        validation,
        ts_free_run,
        arx_free_run,
        ts_closed_loop,
        arx_closed_loop,
    })
}

/// The free run of the model of output `o` that takes its own output at k among its inputs,
/// from the measured output at 0 with its own output fed back into them (as the plant FMU
/// runs it); the other outputs and the attitude in them are the recorded ones.
fn fed_back_free_run(
    model: &NarxModel,
    flight: &Flight,
    o: usize,
    takes: &ModelInputs,
) -> anyhow::Result<nalgebra::DMatrix<f64>> {
    let layout = Layout::of(&takes.names()).map_err(anyhow::Error::msg)?;
    let samples = flight.samples(takes);
    let mut u = Vec::new();
    let mut y = nalgebra::DMatrix::zeros(samples.len(), 1);
    y[0] = flight.y[(0, o)];
    layout.evaluate(o, &samples[0], &mut u);
    let mut sim = fuzzy::NarxSimulator::new(model.clone(), &[y[0]], &u)?;
    for k in 0..samples.len() - 1 {
        let mut own = samples[k];
        own.outputs[o] = y[k];
        layout.evaluate(o, &own, &mut u);
        y[k + 1] = sim.step(&u)[0];
    }
    Ok(y)
}

fn fmt(x: Option<f64>, digits: usize) -> String {
    x.map_or("undefined".into(), |v| format!("{v:.digits$}"))
}

pub fn run(config: &Config, out: &Path, install: bool, plots: bool) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    let id = identify(config)?;
    std::fs::create_dir_all(out).map_err(|e| anyhow!("cannot create {}: {e}", out.display()))?;
    crate::csv_file::write(
        &out.join("metrics.csv"),
        &MetricRow::COLUMNS,
        id.rows.iter().map(MetricRow::fields),
    )?;
    let write = |name: &str, text: &str| {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| anyhow!("cannot write {}: {e}", p.display()))
    };
    let ts_json = fmu_plant::identified::bundle(&id.ts).map_err(anyhow::Error::msg)?;
    write("ts_model.json", &ts_json)?;
    let arx_json = fmu_plant::identified::bundle(&id.arx).map_err(anyhow::Error::msg)?;
    write("arx_model.json", &arx_json)?;
    let trims = hover_trims(&id)?;
    crate::csv_file::write(
        &out.join("trim.csv"),
        &["model", "hover_amplitude_deg"],
        trims.iter().map(|(model, a)| {
            [
                model.to_string(),
                a.map_or(String::new(), |v| format!("{v}")),
            ]
        }),
    )?;
    let climbs = climbs(&id)?;
    let physics = climbs[0].1;
    crate::csv_file::write(
        &out.join("climb.csv"),
        &[
            "model",
            "top_climb_rate",
            "altitude_2s",
            "top_rate_ratio",
            "altitude_2s_ratio",
        ],
        climbs.iter().map(|(model, c)| {
            [
                model.to_string(),
                format!("{}", c.top_rate),
                format!("{}", c.altitude_2s),
                format!("{}", c.top_rate / physics.top_rate),
                format!("{}", c.altitude_2s / physics.altitude_2s),
            ]
        }),
    )?;
    if install {
        let path = installed_model_path();
        std::fs::write(&path, &ts_json)
            .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
        println!("installed the TS model as {}", path.display());
    }
    if plots {
        plot_outputs(out, &id, config.step)?;
    }

    for note in &id.clustering_notes {
        println!("{note}");
    }
    println!(
        "\n{:<6} {:<5} {:<10} {:<11} {:>10} {:>8} {:>9}",
        "output", "model", "split", "mode", "rmse", "nrmse", "vaf %"
    );
    for r in &id.rows {
        println!(
            "{:<6} {:<5} {:<10} {:<11} {:>10} {:>8} {:>9}",
            r.output,
            r.model,
            r.split,
            r.mode,
            fmt(r.rmse, 5),
            fmt(r.nrmse, 4),
            fmt(r.vaf, 2)
        );
    }
    let shown: Vec<String> = trims
        .iter()
        .map(|(m, a)| format!("{m} {}", fmt(*a, 2)))
        .collect();
    println!(
        "\nhover trim (equal amplitude holding altitude), deg: {}",
        shown.join(", ")
    );
    println!("\nfull-amplitude climb from hover:");
    for (m, c) in &climbs {
        println!(
            "  {m:<8} top climb rate {:.3} m/s ({:+.1} %), altitude after 2 s {:.3} m ({:+.1} %)",
            c.top_rate,
            100.0 * (c.top_rate / physics.top_rate - 1.0),
            c.altitude_2s,
            100.0 * (c.altitude_2s / physics.altitude_2s - 1.0)
        );
    }
    println!(
        "\nwrote {}/metrics.csv, trim.csv, climb.csv, ts_model.json, arx_model.json{} in {:.1} s",
        out.display(),
        if plots { " and the plots" } else { "" },
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The full-amplitude climb of the physics plant and of both identified models.
pub fn climbs(id: &Identified) -> anyhow::Result<Vec<(&'static str, climb::Climb)>> {
    let mut out = vec![("physics", climb::physics(id.ts.sample_time)?)];
    for (name, model) in [("ts", &id.ts), ("arx", &id.arx)] {
        out.push((name, climb::model(model)?));
    }
    Ok(out)
}

/// The hover trim of the physics plant the data came from and of both identified models.
pub fn hover_trims(id: &Identified) -> anyhow::Result<Vec<(&'static str, Option<f64>)>> {
    let physics = mav_physics::hover_amplitude_cycle_averaged(&mav_physics::PlantParams::default());
    let mut out = vec![("physics", Some(physics))];
    for (name, model) in [("ts", &id.ts), ("arx", &id.arx)] {
        out.push((
            name,
            model
                .hover_amplitude(0.0, 90.0)
                .map_err(anyhow::Error::msg)?,
        ));
    }
    Ok(out)
}

/// Like the paper's Figs. 4-5: each output on the validation run, measured on the physics plant
/// against both models, one PNG per output and mode in `<out>/<mode>/<output>.png`: the free
/// run driven by the recorded amplitudes, and the closed loop flown by the safety pilot.
fn plot_outputs(out: &Path, id: &Identified, h: f64) -> anyhow::Result<()> {
    let runs = [
        (
            "free-run",
            "free run on the recorded amplitudes",
            &id.ts_free_run,
            &id.arx_free_run,
        ),
        (
            "closed-loop",
            "closed loop, flown by the safety pilot",
            &id.ts_closed_loop.y,
            &id.arx_closed_loop.y,
        ),
    ];
    for (mode, says, ts, arx) in runs {
        let dir = out.join(mode);
        std::fs::create_dir_all(&dir)
            .map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
        for (o, name) in OUTPUTS.iter().enumerate() {
            let series = |m: &nalgebra::DMatrix<f64>| -> Vec<(f64, f64)> {
                (0..m.nrows()).map(|k| (k as f64 * h, m[(k, o)])).collect()
            };
            let (truth, ts, arx) = (series(&id.validation.y), series(ts), series(arx));
            plot::lines(
                &dir.join(format!("{name}.png")),
                &format!("{name}: validation flight, {says}"),
                "time (s)",
                &format!("{name} ({})", unit(name)),
                &[
                    Series {
                        name: "physics plant (measured)",
                        points: &truth,
                        color: COLORS[0],
                    },
                    Series {
                        name: "TS fuzzy model",
                        points: &ts,
                        color: COLORS[1],
                    },
                    Series {
                        name: "linear ARX",
                        points: &arx,
                        color: COLORS[2],
                    },
                ],
            )?;
        }
    }
    Ok(())
}

fn unit(output: &str) -> &'static str {
    if output.starts_with('v') {
        "m/s"
    } else {
        "rad/s"
    }
}
