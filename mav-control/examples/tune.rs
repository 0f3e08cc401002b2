//! Tunes PID and adaptive fuzzy on the physics plant (cycle-averaged) over the training set
//! (never the paper's references) with the same budget, then reports the training costs of
//! PID, adaptive fuzzy and fixed fuzzy, and the six paper references as a held-out check.
//!
//! cargo run --release -p mav-control --example tune [budget] [seed]

#[path = "../tests/common/mod.rs"]
mod common;

use common::{PhysicsPlant, TRAINING_PAYLOAD};
use mav_control::tuning::{case_stats, space_for, training_set, tune};
use mav_control::{
    run, Algorithm, AltitudeController, ControllerConfig, Reference, PAPER_REFERENCE_NAMES,
};

const DT: f64 = 0.01;

/// The hand-placed starting point of the search (not the stored defaults, so the command
/// reproduces them).
fn start_config() -> ControllerConfig {
    let mut c = ControllerConfig::default();
    c.pid.kp = 20.0;
    c.pid.ki = 2.0;
    c.pid.kd = 15.0;
    c.pid.integral_limit_deg = 30.0;
    c.pid.derivative_time_constant = 0.05;
    c.fuzzy.error_scale = 0.5;
    c.fuzzy.rate_scale = 0.4;
    c.fuzzy.output_scale = 30.0;
    c.fuzzy.derivative_time_constant = 0.05;
    c.fuzzy.width_scale = 1.0;
    c.fuzzy.lambda = 1.5;
    c.fuzzy.rate_consequent = 20.0;
    c.fuzzy.rate_centre = 0.2;
    c.fuzzy.rate_width = 0.1;
    c.fuzzy.leakage = 0.002;
    c
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let budget: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(200);
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2024);
    let cases = training_set(|payload| {
        let p = PhysicsPlant::cycle_averaged();
        if payload {
            p.with_payload(TRAINING_PAYLOAD)
        } else {
            p
        }
    });
    let base = start_config();
    let mut tuned = Vec::new();
    for alg in [Algorithm::Pid, Algorithm::AdaptiveFuzzy] {
        let mut start = base.clone();
        start.algorithm = alg;
        let t0 = std::time::Instant::now();
        let r = tune(&start, &space_for(alg), &cases, budget, seed, DT);
        println!(
            "{}: cost {:.4} -> {:.4} in {} evaluations ({:.1} s)",
            alg.name(),
            r.initial_cost,
            r.cost,
            r.evaluations,
            t0.elapsed().as_secs_f64()
        );
        for (n, v) in &r.values {
            println!("    {n} = {v:.6}");
        }
        tuned.push(r.config);
    }
    let mut combined = tuned[1].clone();
    combined.pid = tuned[0].pid.clone();
    println!("\ntraining set RMSE per case (tuned defaults):");
    for alg in Algorithm::ALL {
        let mut c = combined.clone();
        c.algorithm = alg;
        let stats = case_stats(&c, &cases, DT).unwrap_or_default();
        let n = stats.len().max(1) as f64;
        let mean = stats.iter().map(|s| s.rmse).sum::<f64>() / n;
        let slew = stats.iter().map(|s| s.mean_abs_slew).sum::<f64>() / n;
        let list: Vec<String> = stats.iter().map(|s| format!("{:.4}", s.rmse)).collect();
        println!(
            "  {:15} mean RMSE {:.4} m, mean slew {:.0} deg/s  [{}]",
            alg.name(),
            mean,
            slew,
            list.join(", ")
        );
    }
    println!("\npaper references (held out), RMSE over 60 s:");
    for (i, name) in PAPER_REFERENCE_NAMES.iter().enumerate() {
        let r = Reference::paper(i).expect("six references");
        let mut line = format!("  {name:20}");
        for alg in Algorithm::ALL {
            let mut c = combined.clone();
            c.algorithm = alg;
            let mut ctl = AltitudeController::new(c).expect("valid");
            let mut plant = PhysicsPlant::cycle_averaged();
            let s = run(&mut ctl, &mut plant, &r, 60.0, DT, None, |_, _, _, _| {});
            line += &format!("  {}: {:.4}", alg.name(), s.rmse);
        }
        println!("{line}");
    }
    println!(
        "\nconfig (JSON):\n{}",
        serde_json::to_string_pretty(&combined).unwrap_or_default()
    );
}
