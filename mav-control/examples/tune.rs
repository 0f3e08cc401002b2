//! Tunes PID and adaptive fuzzy over the training set (never the paper's references) on the
//! physics plant (cycle-averaged) and on the identified model, both coupled as the FMUs are
//! in `fwmav paper` (hover-trim start, commands one step late), with the same budget, in two
//! stages: one search per seed over `space_for`, the lowest training cost kept, then a
//! compass refinement of that result over `space_for` plus `refinement_params` with a third of
//! the budget. Then reports the training costs of PID, adaptive fuzzy and fixed fuzzy, and the
//! six paper references as a held-out check.
//!
//! cargo run --release -p mav-control --example tune [budget] [seeds] [fuzzy|pid]
//! (`seeds` is a comma-separated list; `fuzzy` or `pid` tunes that law alone, keeping the
//! other's stored defaults)

#[path = "../tests/common/mod.rs"]
mod common;

use common::{print_paper_table, training_cases};
use mav_control::tuning::{case_stats, refine, refinement_params, space_for, tune_best_of};
use mav_control::{Algorithm, ControllerConfig};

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
    c.fuzzy.closing_gain = 1.5;
    c.fuzzy.braking_fraction = 0.5;
    c.fuzzy.rate_scale = 0.25;
    c.fuzzy.output_scale = 40.0;
    c.fuzzy.derivative_time_constant = 0.001;
    c.fuzzy.width_scale = 1.0;
    c.fuzzy.observer_bandwidth = 10.0;
    c.fuzzy.rate_consequent = 0.5;
    c.fuzzy.rate_centre = 0.2;
    c.fuzzy.rate_width = 0.1;
    c.fuzzy.rate_bias = 0.5;
    c.fuzzy.bias_limit = 5.0;
    c.fuzzy.leakage = 1e-4;
    c.fuzzy.teach_limit = 1.0;
    c.fuzzy.far_gain = 0.0;
    c
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: tune [budget >= 3] [seed,seed,...] [fuzzy|pid]";
    let budget: usize = match args.get(1).map(|s| s.parse::<usize>()) {
        None => 200,
        Some(Ok(b)) if b >= 3 => b,
        Some(_) => {
            eprintln!("budget must be an integer >= 3, got {:?}; {usage}", args[1]);
            std::process::exit(2);
        }
    };
    let seeds: Vec<u64> = match args.get(2) {
        Some(list) => match list.split(',').map(str::parse).collect() {
            Ok(seeds) => seeds,
            Err(e) => {
                eprintln!("seeds must be a comma-separated list of integers, got {list:?}: {e}");
                std::process::exit(2);
            }
        },
        None => vec![2024],
    };
    let cases = training_cases(ControllerConfig::default().hover_amplitude_deg);
    let base = start_config();
    // Each law's tuned part over the stored defaults of the other.
    let mut combined = ControllerConfig::default();
    let algs: Vec<Algorithm> = match args.get(3).map(String::as_str) {
        Some("fuzzy") => vec![Algorithm::AdaptiveFuzzy],
        Some("pid") => vec![Algorithm::Pid],
        None => vec![Algorithm::Pid, Algorithm::AdaptiveFuzzy],
        Some(other) => {
            eprintln!("unknown law {other:?}: give fuzzy or pid, or nothing for both; {usage}");
            std::process::exit(2);
        }
    };
    for alg in algs {
        let mut start = base.clone();
        start.algorithm = alg;
        let t0 = std::time::Instant::now();
        let runs = tune_best_of(&start, &space_for(alg), &cases, budget, &seeds, DT);
        for (seed, r) in &runs {
            println!(
                "{} seed {seed}: cost {:.4} -> {:.6} in {} evaluations",
                alg.name(),
                r.initial_cost,
                r.cost,
                r.evaluations
            );
        }
        let (seed, first) = &runs[0];
        println!(
            "{}: kept seed {seed}, cost {:.6} ({:.1} s for {} searches)",
            alg.name(),
            first.cost,
            t0.elapsed().as_secs_f64(),
            runs.len()
        );
        let mut space = space_for(alg);
        space.extend(refinement_params(alg));
        let t1 = std::time::Instant::now();
        let r = refine(&first.config, &space, &cases, budget / 3, DT);
        println!(
            "{}: refined to cost {:.6} in {} evaluations ({:.1} s)",
            alg.name(),
            r.cost,
            r.evaluations,
            t1.elapsed().as_secs_f64()
        );
        for (n, v) in &r.values {
            println!("    {n} = {v:.6}");
        }
        if alg == Algorithm::Pid {
            combined.pid = r.config.pid.clone();
        } else {
            combined.fuzzy = r.config.fuzzy.clone();
        }
    }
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
    print_paper_table(&combined);
    println!(
        "\nconfig (JSON):\n{}",
        serde_json::to_string_pretty(&combined).unwrap_or_default()
    );
}
