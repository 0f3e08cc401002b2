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
use mav_control::tuning::{case_stats, cost_of, SLEW_LIMIT_DEG_PER_S};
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
        let Some(slot) = json.pointer_mut(&pointer) else {
            return Err(format!(
                "{change:?}: no field {key:?}; the number fields are: {}",
                number_fields(
                    &serde_json::to_value(config).map_err(|e| e.to_string())?,
                    ""
                )
                .join(", ")
            ));
        };
        let old = slot
            .as_f64()
            .ok_or_else(|| format!("{change:?}: {key:?} is not a number field"))?;
        let new = if scale { old * x } else { x };
        if !new.is_finite() {
            return Err(format!(
                "{change:?}: {key:?} would be {new}, not a finite number"
            ));
        }
        *slot = if slot.is_u64() {
            if new < 0.0 || new.fract() != 0.0 {
                return Err(format!(
                    "{change:?}: {key:?} takes a whole number >= 0, got {new}"
                ));
            }
            Value::from(new as u64)
        } else {
            Value::from(new)
        };
    }
    let c: ControllerConfig =
        serde_json::from_value(json).map_err(|e| format!("the changed configuration: {e}"))?;
    AltitudeController::new(c.clone())?;
    Ok(c)
}

/// The dotted paths of every number in `value`.
fn number_fields(value: &Value, prefix: &str) -> Vec<String> {
    match value {
        Value::Object(map) => map
            .iter()
            .flat_map(|(k, v)| {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                number_fields(v, &path)
            })
            .collect(),
        Value::Number(_) => vec![prefix.to_string()],
        _ => Vec::new(),
    }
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
    let cases = training_cases(config.hover_amplitude_deg);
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
        let (Some(noisy), Some(clean)) = (case_stats(&c, &cases, DT), case_stats(&c, &quiet, DT))
        else {
            println!("{:15} failed: a training run went non-finite", alg.name());
            continue;
        };
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let rmse: Vec<f64> = noisy.iter().map(|s| s.rmse).collect();
        let slew: Vec<f64> = noisy.iter().map(|s| s.mean_abs_slew).collect();
        let clean_slew: Vec<f64> = clean.iter().map(|s| s.mean_abs_slew).collect();
        println!(
            "{:15} cost {:.4}  mean RMSE {:.4}  slew {:.0} ({:.0} without noise)",
            alg.name(),
            cost_of(&noisy),
            mean(&rmse),
            mean(&slew),
            mean(&clean_slew)
        );
        if per_case {
            for ((case, n), q) in cases.iter().zip(&noisy).zip(&clean) {
                println!(
                    "    {:52} RMSE {:.4}  slew {:4.0} ({:4.0})",
                    case.name, n.rmse, n.mean_abs_slew, q.mean_abs_slew
                );
            }
        }
    }
    print_paper_table(&config);
}
