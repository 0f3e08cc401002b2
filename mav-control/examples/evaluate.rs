//! What-if check of controller configurations in a few seconds: the tuner's training cost
//! (with its RMSE and actuator-activity parts, and the activity without sensor noise) and the
//! six paper references on both plants, for each law on each plumbing, from the shipped gains
//! with the given changes.
//!
//! cargo run --release -p mav-control --example evaluate -- [--law L,..] [--plumbing P,..]
//!     [--untuned] [--cases] [KEY=VALUE | KEY*=FACTOR]...
//! KEY is a knob path (`pid.kp`, `stages.observer_bandwidth`; an unknown key lists them);
//! `--untuned` starts from the tuner's starting point instead of the shipped gains; `--cases`
//! adds the per-case figures.

#[path = "../tests/common/mod.rs"]
mod common;

use anyhow::{bail, Context};
use common::{print_paper_table, training_cases};
use mav_control::tuning::{case_stats, cost_of, SLEW_LIMIT_DEG_PER_S};
use mav_control::{knob, AltitudeController, ControllerConfig, Law, Plumbing};

const DT: f64 = 0.01;

fn apply(config: &mut ControllerConfig, change: &str) -> anyhow::Result<()> {
    let (key, value, scale) = if let Some((k, v)) = change.split_once("*=") {
        (k, v, true)
    } else if let Some((k, v)) = change.split_once('=') {
        (k, v, false)
    } else {
        bail!("{change:?}: write KEY=VALUE or KEY*=FACTOR, e.g. fuzzy.rate_centre=1");
    };
    let x: f64 = value
        .parse()
        .with_context(|| format!("{change:?}: {value:?} is not a number"))?;
    let old = (knob::by_path(key)?.get)(config);
    config
        .set(key, if scale { old * x } else { x })
        .with_context(|| format!("{change:?}"))
}

struct Args {
    laws: Vec<Law>,
    plumbings: Vec<Plumbing>,
    untuned: bool,
    per_case: bool,
    changes: Vec<String>,
}

fn parse_args() -> anyhow::Result<Args> {
    let mut a = Args {
        laws: Law::ALL.to_vec(),
        plumbings: Plumbing::ALL.to_vec(),
        untuned: false,
        per_case: false,
        changes: Vec::new(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = || it.next().with_context(|| format!("{arg} needs a value"));
        match arg.as_str() {
            "--law" => {
                a.laws = value()?
                    .split(',')
                    .map(Law::from_slug)
                    .collect::<Result<_, _>>()?
            }
            "--plumbing" => {
                a.plumbings = value()?
                    .split(',')
                    .map(Plumbing::from_slug)
                    .collect::<Result<_, _>>()?
            }
            "--untuned" => a.untuned = true,
            "--cases" => a.per_case = true,
            _ => a.changes.push(arg),
        }
    }
    Ok(a)
}

fn configs(a: &Args) -> anyhow::Result<Vec<ControllerConfig>> {
    let mut out = Vec::new();
    for &plumbing in &a.plumbings {
        for &law in &a.laws {
            let mut c = if a.untuned {
                ControllerConfig::untuned(law, plumbing)
            } else {
                ControllerConfig::tuned(law, plumbing)
            };
            for change in &a.changes {
                apply(&mut c, change)?;
            }
            AltitudeController::new(c.clone()).with_context(|| format!("{law}/{plumbing}"))?;
            out.push(c);
        }
    }
    Ok(out)
}

fn main() {
    let (args, configs) = match parse_args().and_then(|a| configs(&a).map(|c| (a, c))) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("evaluate: {e:#}");
            std::process::exit(2);
        }
    };
    let cases = training_cases(configs[0].hover_amplitude_deg);
    let mut quiet = cases.clone();
    for case in &mut quiet {
        case.noise = None;
    }
    println!(
        "training cost = mean RMSE + (mean slew / {SLEW_LIMIT_DEG_PER_S} - 1 if positive); slew in deg/s"
    );
    for c in &configs {
        let name = format!("{}/{}", c.law, c.plumbing);
        let t0 = std::time::Instant::now();
        let (Some(noisy), Some(clean)) = (case_stats(c, &cases, DT), case_stats(c, &quiet, DT))
        else {
            println!("{name:22} failed: a training run went non-finite");
            continue;
        };
        let ms = t0.elapsed().as_secs_f64() * 500.0;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let rmse: Vec<f64> = noisy.iter().map(|s| s.rmse).collect();
        let slew: Vec<f64> = noisy.iter().map(|s| s.mean_abs_slew).collect();
        let clean_slew: Vec<f64> = clean.iter().map(|s| s.mean_abs_slew).collect();
        println!(
            "{name:22} cost {:.4}  mean RMSE {:.4}  slew {:.0} ({:.0} without noise)  {ms:.0} ms per evaluation",
            cost_of(&noisy),
            mean(&rmse),
            mean(&slew),
            mean(&clean_slew)
        );
        if args.per_case {
            for ((case, n), q) in cases.iter().zip(&noisy).zip(&clean) {
                println!(
                    "    {:52} RMSE {:.4}  slew {:4.0} ({:4.0})",
                    case.name, n.rmse, n.mean_abs_slew, q.mean_abs_slew
                );
            }
        }
    }
    print_paper_table(&configs);
}
