//! Times this crate's FCM on data and a start U read from files, printing one JSON object.
//!
//! fcm_bench --data X --u0 U0 --clusters C [--m 2] [--tol 1e-5] [--max-iter 1000]
//!           [--stop membership|objective] [--repeat 3] [--rows N --cols D]
//!
//! Files ending in `.csv` are comma/whitespace separated, one sample per line; any other file is
//! raw little-endian f64, row-major, which then needs --rows and --cols (U0 is rows x clusters).

use std::time::Instant;

use anyhow::{anyhow, bail, Context};
use fuzzy::{fcm, FcmOptions, Init, StopRule};
use nalgebra::DMatrix;

fn main() {
    if let Err(e) = real_main() {
        eprintln!("fcm_bench: {e:#}");
        std::process::exit(2);
    }
}

fn real_main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |name: &str| -> Option<String> {
        args.iter()
            .position(|a| a == name)
            .and_then(|p| args.get(p + 1).cloned())
    };
    let num = |name: &str, default: Option<f64>| -> anyhow::Result<f64> {
        match get(name) {
            Some(s) => s
                .parse()
                .with_context(|| format!("{name}: not a number: {s}")),
            None => default.ok_or_else(|| anyhow!("{name} is required")),
        }
    };
    let data_path = get("--data").context("--data is required")?;
    let u0_path = get("--u0");
    let c = num("--clusters", None)? as usize;
    let rows = get("--rows").map(|s| s.parse::<usize>()).transpose();
    let cols = get("--cols").map(|s| s.parse::<usize>()).transpose();
    let rows = rows.context("--rows")?;
    let cols = cols.context("--cols")?;

    let data = read_matrix(&data_path, rows, cols)?;
    let mut opts = FcmOptions::new(c);
    opts.m = num("--m", Some(2.0))?;
    opts.tol = num("--tol", Some(1e-5))?;
    opts.max_iter = num("--max-iter", Some(1000.0))? as usize;
    opts.seed = num("--seed", Some(0.0))? as u64;
    opts.stop = match get("--stop").as_deref() {
        None | Some("membership") => StopRule::MembershipChange,
        Some("objective") => StopRule::ObjectiveChange,
        Some(s) => bail!("--stop: unknown rule {s}"),
    };
    if let Some(p) = u0_path {
        let u0 = read_matrix(&p, Some(data.nrows()), Some(c))?;
        opts.init = Init::Membership(u0);
    }
    let repeat = num("--repeat", Some(3.0))?.max(1.0) as usize;

    let mut best_s = f64::INFINITY;
    let mut res = None;
    for _ in 0..repeat {
        let t0 = Instant::now();
        let r = fcm(&data, &opts)?;
        best_s = best_s.min(t0.elapsed().as_secs_f64());
        res = Some(r);
    }
    let r = res.expect("repeat >= 1");
    let out = serde_json::json!({
        "rows": data.nrows(),
        "cols": data.ncols(),
        "clusters": c,
        "m": opts.m,
        "tol": opts.tol,
        "objective": r.objective,
        "final_objective": r.final_objective,
        "objective_first": r.objective_history[0],
        "iterations": r.iterations,
        "converged": r.converged,
        "last_membership_change": r.last_membership_change,
        "fpc": r.fpc,
        "collapse": r.collapse,
        "total_s": best_s,
        "ms_per_iter": best_s * 1e3 / r.iterations as f64,
        "repeat": repeat,
        "centres": (0..c).map(|i| r.centres.row(i).iter().copied().collect::<Vec<_>>()).collect::<Vec<_>>(),
    });
    println!("{out}");
    Ok(())
}

fn read_matrix(
    path: &str,
    rows: Option<usize>,
    cols: Option<usize>,
) -> anyhow::Result<DMatrix<f64>> {
    if path.ends_with(".csv") {
        let text = std::fs::read_to_string(path).with_context(|| path.to_owned())?;
        let mut values = Vec::new();
        let mut ncols = None;
        let mut nrows = 0;
        for line in text.lines().filter(|l| !l.trim().is_empty()) {
            let row: Result<Vec<f64>, _> = line
                .split(|ch: char| ch == ',' || ch.is_whitespace())
                .filter(|s| !s.is_empty())
                .map(|s| s.parse::<f64>())
                .collect();
            let row = row.with_context(|| format!("{path}: line {}", nrows + 1))?;
            if *ncols.get_or_insert(row.len()) != row.len() {
                bail!("{path}: line {} has {} values", nrows + 1, row.len());
            }
            values.extend(row);
            nrows += 1;
        }
        let ncols = ncols.with_context(|| format!("{path}: empty"))?;
        Ok(DMatrix::from_row_slice(nrows, ncols, &values))
    } else {
        let bytes = std::fs::read(path).with_context(|| path.to_owned())?;
        let (r, c) = match (rows, cols) {
            (Some(r), Some(c)) => (r, c),
            _ => bail!("{path}: raw f64 needs --rows and --cols"),
        };
        if bytes.len() != r * c * 8 {
            bail!("{path}: {} bytes, expected {r} x {c} f64", bytes.len());
        }
        let values: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect();
        Ok(DMatrix::from_row_slice(r, c, &values))
    }
}
