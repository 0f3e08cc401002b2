//! Tunes every law on every plumbing the same way: over the training set (never the paper's
//! references) on the physics plant (cycle-averaged) and on the identified model, both coupled
//! as the FMUs are in `fwmav paper` (hover-trim start, commands one step late), with the same
//! budget and seeds. Per law and plumbing: one search per seed over `tuning::space` from the
//! hand-placed starting point (`ControllerConfig::untuned`), each result refined by a compass
//! search with a third of the budget; the runs sorted by training cost. Prints every run's
//! cost and the paper references as a held-out check, with the spread over the seeds;
//! `--write` stores the runs in `mav-control/tuned.json` (the shipped gains are rank 0).
//!
//! cargo run --release -p mav-control --example tune -- [--budget N] [--seeds 1,2,3,2024]
//!     [--law L,L,..] [--plumbing P,P] [--write] [--table PATH]
//! (`--table` reads and writes another table than the shipped one, e.g. to tune two sets of
//! laws at once and merge them)

#[path = "../tests/common/mod.rs"]
mod common;

use std::collections::BTreeMap;
use std::time::Instant;

use anyhow::{bail, Context};
use common::{paper_rmse, training_cases};
use mav_control::tuned::{TunedCombination, TunedRun, TunedTable, FORMAT, VERSION};
use mav_control::tuning::{refine, space, tune_best_of};
use mav_control::{ControllerConfig, Law, Plumbing, PAPER_REFERENCE_NAMES};

const DT: f64 = 0.01;
const TABLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tuned.json");

struct Args {
    budget: usize,
    seeds: Vec<u64>,
    laws: Vec<Law>,
    plumbings: Vec<Plumbing>,
    write: bool,
    table: String,
}

fn parse_list<T>(text: &str, one: impl Fn(&str) -> anyhow::Result<T>) -> anyhow::Result<Vec<T>> {
    text.split(',').map(|s| one(s.trim())).collect()
}

fn parse_args() -> anyhow::Result<Args> {
    let mut a = Args {
        budget: 1500,
        seeds: vec![1, 2, 3, 2024],
        laws: Law::ALL.to_vec(),
        plumbings: Plumbing::ALL.to_vec(),
        write: false,
        table: TABLE.to_string(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().with_context(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--budget" => {
                a.budget = value()?
                    .parse()
                    .ok()
                    .filter(|&b| b >= 3)
                    .context("--budget must be an integer >= 3")?
            }
            "--seeds" => {
                a.seeds = parse_list(&value()?, |s| {
                    s.parse().with_context(|| format!("seed {s:?}"))
                })?
            }
            "--law" => a.laws = parse_list(&value()?, |s| Ok(Law::from_slug(s)?))?,
            "--plumbing" => a.plumbings = parse_list(&value()?, |s| Ok(Plumbing::from_slug(s)?))?,
            "--write" => a.write = true,
            "--table" => a.table = value()?,
            other => bail!("unknown argument {other:?}"),
        }
    }
    if a.seeds.is_empty() {
        bail!("--seeds needs at least one seed");
    }
    Ok(a)
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!(
                "tune: {e:#}\nusage: tune [--budget N] [--seeds 1,2,3] [--law pid,adrc] [--plumbing plain,shared] [--write]"
            );
            std::process::exit(2);
        }
    };
    let hover = ControllerConfig::default().hover_amplitude_deg;
    let cases = training_cases(hover);
    let mut table = std::fs::read_to_string(&args.table)
        .ok()
        .and_then(|t| TunedTable::parse(&t).ok())
        .unwrap_or_else(|| TunedTable {
            format: FORMAT.into(),
            version: VERSION,
            command: String::new(),
            step: DT,
            budget: args.budget,
            seeds: args.seeds.clone(),
            combinations: Vec::new(),
        });
    let started = Instant::now();
    for &plumbing in &args.plumbings {
        for &law in &args.laws {
            let t0 = Instant::now();
            let start = ControllerConfig::untuned(law, plumbing);
            let params = space(law, plumbing);
            let first = tune_best_of(&start, &params, &cases, args.budget, &args.seeds, DT);
            let refined: Vec<(u64, ControllerConfig, f64)> = std::thread::scope(|scope| {
                let handles: Vec<_> = first
                    .iter()
                    .map(|(seed, r)| {
                        let (cases, params) = (&cases, &params);
                        scope.spawn(move || {
                            let f = refine(&r.config, params, cases, args.budget / 3, DT);
                            (*seed, f.config, f.cost)
                        })
                    })
                    .collect();
                handles
                    .into_iter()
                    .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                    .collect()
            });
            let mut runs: Vec<TunedRun> = refined
                .into_iter()
                .map(|(seed, config, cost)| TunedRun {
                    seed,
                    cost,
                    knobs: params
                        .iter()
                        .map(|p| (p.path.to_string(), (p.get)(&config)))
                        .collect::<BTreeMap<_, _>>(),
                })
                .collect();
            runs.sort_by(|a, b| a.cost.total_cmp(&b.cost));
            println!(
                "{law}/{plumbing}: {} knobs, {:.0} s; training cost by seed: {}",
                params.len(),
                t0.elapsed().as_secs_f64(),
                runs.iter()
                    .map(|r| format!("{} {:.5}", r.seed, r.cost))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            print_spread(law, plumbing, &runs);
            table
                .combinations
                .retain(|c| !(c.law == law && c.plumbing == plumbing));
            table.combinations.push(TunedCombination {
                law,
                plumbing,
                runs,
            });
            // Written after every combination: a tune of all ten takes hours, and a stopped
            // one keeps what it finished.
            if args.write {
                write_table(&mut table, &args);
            }
        }
    }
    println!("all tunes: {:.0} s", started.elapsed().as_secs_f64());
}

fn write_table(table: &mut TunedTable, args: &Args) {
    table
        .combinations
        .sort_by_key(|c| (c.plumbing.code(), c.law.code()));
    table.command = format!(
        "cargo run --release -p mav-control --example tune -- --budget {} --seeds {} --write",
        args.budget,
        args.seeds
            .iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(",")
    );
    table.budget = args.budget;
    table.seeds = args.seeds.clone();
    table.step = DT;
    let text = serde_json::to_string_pretty(&table).expect("a table serialises") + "\n";
    let path = &args.table;
    let checked = TunedTable::parse(&text).map_err(anyhow::Error::from);
    if let Err(e) = checked
        .and_then(|_| std::fs::write(path, text).with_context(|| format!("cannot write {path}")))
    {
        eprintln!("tune: {e:#}");
        std::process::exit(1);
    }
    println!("wrote {path}");
}

/// The paper references with each seed's result: the shipped (rank 0) RMSE and the spread.
fn print_spread(law: Law, plumbing: Plumbing, runs: &[TunedRun]) {
    let per_run: Vec<_> = runs
        .iter()
        .map(|r| {
            let mut c = ControllerConfig::untuned(law, plumbing);
            r.apply(&mut c).expect("tuned knobs exist");
            paper_rmse(&c)
        })
        .collect();
    for p in 0..per_run[0].len() {
        let cells: Vec<String> = (0..PAPER_REFERENCE_NAMES.len())
            .map(|i| {
                let xs: Vec<f64> = per_run.iter().map(|r| r[p].1[i]).collect();
                let (lo, hi) = xs
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                        (a.min(x), b.max(x))
                    });
                format!("{:.4} (±{:.4})", xs[0], 0.5 * (hi - lo))
            })
            .collect();
        println!("    {:10} {}", per_run[0][p].0, cells.join("  "));
    }
}
