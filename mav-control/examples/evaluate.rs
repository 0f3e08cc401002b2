//! What-if check of a controller configuration in a few seconds: the tuner's training cost
//! (with its RMSE and actuator-activity parts, and the activity without sensor noise) and the
//! six paper references on both plants, for each law, from the stored defaults with the
//! given changes.
//!
//! cargo run --release -p mav-control --example evaluate -- [--cases] [KEY=VALUE | KEY*=FACTOR]...
//! KEY is a field of `ControllerConfig` as in its JSON form, e.g. `fuzzy.rate_centre=1` or
//! `pid.kp*=1.2`; `--cases` adds the per-case figures. A change that breaks the training cost
//! without touching the paper figures usually shows up as activity above the bound
//! (`tuning::SLEW_LIMIT_DEG_PER_S`).

#[path = "../tests/common/mod.rs"]
mod common;

use common::{print_paper_table, training_cases};
use mav_control::tuning::{case_stats, cost, SLEW_LIMIT_DEG_PER_S};
use mav_control::{Algorithm, AltitudeController, ControllerConfig};
use serde_json::Value;

const DT: f64 = 0.01;

fn apply(config: &ControllerConfig, changes: &[String]) -> Result<ControllerConfig, String> {
    let mut json = serde_json::to_value(config).map_err(|e| e.to_string())?;
    for change in changes {
        let (key, value, scale) = if let Some((k, v)) = change.split_once("*=") {
            (k, v, true)
        } else if let Some((k, v)) = change.split_once('=') {
            (k, v, false)
        } else {
            return Err(format!(
                "{change:?}: write KEY=VALUE or KEY*=FACTOR, e.g. fuzzy.rate_centre=1"
            ));
        };
        let x: f64 = value
            .parse()
            .map_err(|e| format!("{change:?}: {value:?} is not a number ({e})"))?;
        let pointer = format!("/{}", key.replace('.', "/"));
        let slot = json.pointer_mut(&pointer).ok_or_else(|| {
            format!("{change:?}: no field {key:?} in the controller configuration (see the tune example's JSON output for the names)")
        })?;
        let old = slot
            .as_f64()
            .ok_or_else(|| format!("{change:?}: {key:?} is not a number field"))?;
        *slot = Value::from(if scale { old * x } else { x });
    }
    let c: ControllerConfig = serde_json::from_value(json).map_err(|e| e.to_string())?;
    AltitudeController::new(c.clone())?;
    Ok(c)
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let per_case = args.iter().any(|a| a == "--cases");
    args.retain(|a| a != "--cases");
    let config = match apply(&ControllerConfig::default(), &args) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("evaluate: {e}");
            std::process::exit(2);
        }
    };
    let cases = training_cases();
    let mut quiet = cases.clone();
    for case in &mut quiet {
        case.noise = None;
    }
    println!(
        "training cost = mean RMSE + (mean slew / {SLEW_LIMIT_DEG_PER_S} - 1 if positive); slew in deg/s"
    );
    for alg in Algorithm::ALL {
        let mut c = config.clone();
        c.algorithm = alg;
        let noisy = case_stats(&c, &cases, DT).unwrap_or_default();
        let clean = case_stats(&c, &quiet, DT).unwrap_or_default();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let rmse: Vec<f64> = noisy.iter().map(|s| s.rmse).collect();
        let slew: Vec<f64> = noisy.iter().map(|s| s.mean_abs_slew).collect();
        let clean_slew: Vec<f64> = clean.iter().map(|s| s.mean_abs_slew).collect();
        println!(
            "{:15} cost {:.4}  mean RMSE {:.4}  slew {:.0} ({:.0} without noise)",
            alg.name(),
            cost(&c, &cases, DT),
            mean(&rmse),
            mean(&slew),
            mean(&clean_slew)
        );
        if per_case {
            for (i, case) in cases.iter().enumerate() {
                println!(
                    "    {:52} RMSE {:.4}  slew {:4.0} ({:4.0})",
                    case.name,
                    rmse.get(i).copied().unwrap_or(f64::NAN),
                    slew.get(i).copied().unwrap_or(f64::NAN),
                    clean_slew.get(i).copied().unwrap_or(f64::NAN)
                );
            }
        }
    }
    print_paper_table(&config);
}
