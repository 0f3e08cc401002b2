//! Fuzzy C-Means (Bezdek 1981).
//!
//! J = sum_i sum_k u_ik^m ||x_k - v_i||^2 with sum_i u_ik = 1 for every sample k.
//! Data are N x d (rows = samples); memberships are N x c (rows sum to 1, as in the paper).
//!
//! One iteration, identical to scikit-fuzzy `cmeans` and MATLAB `fcm`:
//! centres V from the current U, distances to V, J(U, V) appended to the history, new U from
//! the distances. The Frobenius rule compares the new U with the one it replaced; the
//! objective rule compares consecutive history entries (absolute change, like MATLAB).
//!
//! Large problems sweep the data on several threads ([`FcmOptions::threads`]); the sums are
//! formed per fixed segment of samples and added in segment order, so the results are bit for
//! bit the same whatever the thread count.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite, Error, Result};
use crate::rng::{restart_seed, SplitMix64};

#[cfg(target_arch = "x86_64")]
mod fma;
mod sweep;

use sweep::{thread_count, Cpu, PowFuzzifier, SquareFuzzifier, Workspace};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopRule {
    /// Frobenius norm of (U_new - U_old) below tol (scikit-fuzzy `cmeans`).
    MembershipChange,
    /// |J_t - J_{t-1}| below tol (MATLAB `fcm`); needs at least two iterations.
    ObjectiveChange,
}

/// Where an FCM run starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Init {
    /// Uniform random memberships, each row normalised to sum 1 (the paper's start).
    RandomMembership,
    /// c distinct data rows picked at random as centres (Forgy).
    RandomCentres,
    /// k-means++ seeding (D^2 sampling) of the centres.
    KMeansPlusPlus,
    /// A given N x c membership matrix; rows are normalised to sum 1. Restarts are ignored.
    Membership(DMatrix<f64>),
    /// Given c x d centres; the start U is the membership of the data to them. Restarts are ignored.
    Centres(DMatrix<f64>),
}

impl Init {
    pub fn name(&self) -> &'static str {
        match self {
            Init::RandomMembership => "random_membership",
            Init::RandomCentres => "random_centres",
            Init::KMeansPlusPlus => "kmeans_plus_plus",
            Init::Membership(_) => "given_membership",
            Init::Centres(_) => "given_centres",
        }
    }

    fn is_random(&self) -> bool {
        matches!(
            self,
            Init::RandomMembership | Init::RandomCentres | Init::KMeansPlusPlus
        )
    }
}

/// Thresholds of the collapse check (see [`CollapseCheck`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CollapseThresholds {
    /// Normalised partition coefficient (FPC - 1/c) / (1 - 1/c) below this = trivial partition.
    pub min_normalised_fpc: f64,
    /// Two centres closer than this fraction of the data's RMS spread
    /// (sqrt of the summed column variances) count as one.
    pub min_centre_separation: f64,
}

impl Default for CollapseThresholds {
    fn default() -> Self {
        Self {
            min_normalised_fpc: 0.01,
            min_centre_separation: 0.02,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct FcmOptions {
    pub clusters: usize,
    /// Weighting exponent m > 1. m = 2 has a fast path; other values cost two `powf` per
    /// membership per iteration.
    pub m: f64,
    pub tol: f64,
    pub max_iter: usize,
    pub stop: StopRule,
    pub init: Init,
    pub seed: u64,
    /// Independent random starts; the run with the lowest final objective is returned.
    pub restarts: usize,
    pub collapse: CollapseThresholds,
    /// Threads for the sweeps; 0 = automatic: as many as the problem size pays for, at most
    /// the environment variable FWMAV_FCM_THREADS (if set) or the available parallelism.
    /// Results do not depend on it: the samples are summed in fixed segments, in fixed order.
    pub threads: usize,
}

impl FcmOptions {
    /// m = 2, tol = 1e-5 on the Frobenius change of U, 1000 iterations, one random-membership start, seed 0.
    pub fn new(clusters: usize) -> Self {
        Self {
            clusters,
            m: 2.0,
            tol: 1e-5,
            max_iter: 1000,
            stop: StopRule::MembershipChange,
            init: Init::RandomMembership,
            seed: 0,
            restarts: 1,
            collapse: CollapseThresholds::default(),
            threads: 0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Collapse {
    /// Distinct centres and a partition clearly crisper than uniform.
    None,
    /// FPC at (or within the threshold of) 1/c: every sample belongs equally to every
    /// cluster, the centres sit at the data mean. The result carries no structure.
    Trivial,
    /// The partition is not uniform but some centres coincide: fewer effective clusters than c.
    CoincidentCentres,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CollapseCheck {
    pub status: Collapse,
    /// (FPC - 1/c) / (1 - 1/c): 0 for the uniform partition, 1 for a crisp one.
    pub normalised_fpc: f64,
    /// Smallest distance between two centres divided by the data's RMS spread.
    pub min_centre_separation: f64,
    /// Pairs (a, b), a < b, closer than the threshold.
    pub coincident_pairs: Vec<(usize, usize)>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RestartSummary {
    pub seed: u64,
    pub objective: f64,
    pub iterations: usize,
    pub converged: bool,
    pub fpc: f64,
    pub collapse: Collapse,
}

#[derive(Debug, Clone, PartialEq)]
pub struct FcmResult {
    /// c x d centres: the ones the final memberships were computed from.
    pub centres: DMatrix<f64>,
    /// N x c memberships, rows sum to 1.
    pub memberships: DMatrix<f64>,
    /// J(U_t, V(U_t)) per iteration, before the update (scikit-fuzzy `jm`, MATLAB `obj_fcn`).
    pub objective_history: Vec<f64>,
    /// Last entry of the history (the value compared across restarts).
    pub objective: f64,
    /// J of the returned pair (memberships, centres); at most `objective`.
    pub final_objective: f64,
    pub iterations: usize,
    /// False when `max_iter` ran out before the stopping rule held.
    pub converged: bool,
    /// Frobenius norm of the last change of U.
    pub last_membership_change: f64,
    /// Partition coefficient sum u^2 / N, in [1/c, 1].
    pub fpc: f64,
    pub collapse: CollapseCheck,
    /// Seed of the returned run (the base seed when the start is not random).
    pub seed: u64,
    pub best_restart: usize,
    pub restarts: Vec<RestartSummary>,
}

/// Clusters the rows of `data` (N x d).
pub fn fcm(data: &DMatrix<f64>, opts: &FcmOptions) -> Result<FcmResult> {
    fcm_on(data, opts, Cpu::detect())
}

fn fcm_on(data: &DMatrix<f64>, opts: &FcmOptions, cpu: Cpu) -> Result<FcmResult> {
    let (n, d) = data.shape();
    validate(data, opts)?;
    let c = opts.clusters;
    let threads = thread_count(opts.threads, n, d, c);
    let mut ws = Workspace::new(data.as_slice(), n, d, c, threads, cpu);
    let runs = if opts.init.is_random() {
        opts.restarts
    } else {
        1
    };
    let mut best: Option<FcmResult> = None;
    let mut summaries = Vec::with_capacity(runs);
    for r in 0..runs {
        let seed = if opts.init.is_random() {
            restart_seed(opts.seed, r)
        } else {
            opts.seed
        };
        let res = if opts.m == 2.0 {
            run(&mut ws, &SquareFuzzifier, opts, seed)?
        } else {
            run(&mut ws, &PowFuzzifier::new(opts.m), opts, seed)?
        };
        summaries.push(RestartSummary {
            seed,
            objective: res.objective,
            iterations: res.iterations,
            converged: res.converged,
            fpc: res.fpc,
            collapse: res.collapse.status,
        });
        let better = best.as_ref().is_none_or(|b| res.objective < b.objective);
        if better {
            best = Some(FcmResult {
                best_restart: r,
                ..res
            });
        }
    }
    let mut best = best.expect("at least one run");
    best.restarts = summaries;
    Ok(best)
}

fn validate(data: &DMatrix<f64>, opts: &FcmOptions) -> Result<()> {
    let (n, d) = data.shape();
    if n == 0 || d == 0 {
        return Err(Error::InvalidData(format!(
            "FCM needs at least one sample and one feature, got {n} x {d}"
        )));
    }
    check_finite("FCM data", data.as_slice())?;
    let c = opts.clusters;
    if c < 2 {
        return Err(Error::InvalidSetting(format!(
            "FCM needs at least 2 clusters, got c = {c}"
        )));
    }
    if c > n {
        return Err(Error::InvalidSetting(format!(
            "FCM cannot place c = {c} clusters on N = {n} samples (c > N)"
        )));
    }
    if !(opts.m > 1.0 && opts.m.is_finite()) {
        return Err(Error::InvalidSetting(format!(
            "weighting exponent m must be finite and > 1, got {}",
            opts.m
        )));
    }
    if !(opts.tol > 0.0 && opts.tol.is_finite()) {
        return Err(Error::InvalidSetting(format!(
            "tolerance must be finite and > 0, got {}",
            opts.tol
        )));
    }
    if opts.max_iter == 0 {
        return Err(Error::InvalidSetting("max_iter must be at least 1".into()));
    }
    if opts.restarts == 0 {
        return Err(Error::InvalidSetting("restarts must be at least 1".into()));
    }
    match &opts.init {
        Init::Membership(u) => {
            if u.shape() != (n, c) {
                return Err(Error::Dimension(format!(
                    "initial membership matrix is {} x {}, expected N x c = {n} x {c}",
                    u.nrows(),
                    u.ncols()
                )));
            }
            check_finite("initial membership matrix", u.as_slice())?;
            if u.iter().any(|&x| x < 0.0) {
                return Err(Error::InvalidData(
                    "initial membership matrix has negative entries".into(),
                ));
            }
            if let Some(k) = (0..n).find(|&k| u.row(k).sum() <= 0.0) {
                return Err(Error::InvalidData(format!(
                    "initial membership row {k} sums to zero"
                )));
            }
        }
        Init::Centres(v) => {
            if v.shape() != (c, d) {
                return Err(Error::Dimension(format!(
                    "initial centres are {} x {}, expected c x d = {c} x {d}",
                    v.nrows(),
                    v.ncols()
                )));
            }
            check_finite("initial centres", v.as_slice())?;
        }
        _ => {}
    }
    let t = &opts.collapse;
    if !(t.min_normalised_fpc >= 0.0 && t.min_centre_separation >= 0.0) {
        return Err(Error::InvalidSetting(
            "collapse thresholds must be non-negative".into(),
        ));
    }
    Ok(())
}

fn run<F: sweep::Fuzzifier>(
    ws: &mut Workspace<'_>,
    f: &F,
    opts: &FcmOptions,
    seed: u64,
) -> Result<FcmResult> {
    let (n, d, c) = (ws.n, ws.d, ws.c);
    let mut rng = SplitMix64::new(seed);
    match &opts.init {
        Init::RandomMembership => {
            for k in 0..n {
                let mut s = 0.0;
                for i in 0..c {
                    let r = rng.open01();
                    ws.u[i * n + k] = r;
                    s += r;
                }
                for i in 0..c {
                    ws.u[i * n + k] /= s;
                }
            }
            ws.centres_from_u(f);
        }
        Init::Membership(u0) => {
            for k in 0..n {
                let s: f64 = u0.row(k).sum();
                for i in 0..c {
                    ws.u[i * n + k] = u0[(k, i)] / s;
                }
            }
            ws.centres_from_u(f);
        }
        Init::Centres(v0) => {
            for i in 0..c {
                for j in 0..d {
                    ws.v[i * d + j] = v0[(i, j)];
                }
            }
            start_from_centres(ws, f);
        }
        Init::RandomCentres => {
            pick_distinct_rows(ws, &mut rng);
            start_from_centres(ws, f);
        }
        Init::KMeansPlusPlus => {
            kmeans_pp(ws, &mut rng);
            start_from_centres(ws, f);
        }
    }

    let mut history = Vec::with_capacity(opts.max_iter.min(4096));
    let mut converged = false;
    let mut last_change = f64::NAN;
    let mut j_final = f64::NAN;
    let mut blown_up = None;
    ws.sweeps(f, |st| {
        history.push(st.j_old);
        last_change = st.delta2.sqrt();
        j_final = st.j_new;
        if !st.j_old.is_finite() || !st.delta2.is_finite() {
            blown_up = Some(st.j_old);
            return false;
        }
        let done = match opts.stop {
            StopRule::MembershipChange => last_change < opts.tol,
            StopRule::ObjectiveChange => {
                let h = history.len();
                h >= 2 && (history[h - 1] - history[h - 2]).abs() < opts.tol
            }
        };
        converged = done;
        !done && history.len() < opts.max_iter
    });
    if let Some(j) = blown_up {
        return Err(Error::Numerical(format!(
            "FCM objective became {j} after {} iterations: normalise the data",
            history.len()
        )));
    }
    // `v` now holds the centres of the final U; the returned centres are the ones the final
    // U was computed from (scikit-fuzzy's `cntr`), which were swapped into `v_next`.
    let centres = DMatrix::from_fn(c, d, |i, j| ws.v_next[i * d + j]);
    let memberships = DMatrix::from_column_slice(n, c, &ws.u);
    let fpc = ws.u.iter().map(|u| u * u).sum::<f64>() / n as f64;
    let collapse = collapse_check(ws, &centres, fpc, &opts.collapse);
    let iterations = history.len();
    Ok(FcmResult {
        centres,
        memberships,
        objective: *history.last().expect("max_iter >= 1"),
        objective_history: history,
        final_objective: j_final,
        iterations,
        converged,
        last_membership_change: last_change,
        fpc,
        collapse,
        seed,
        best_restart: 0,
        restarts: Vec::new(),
    })
}

/// Turns the centres in `v` into the start U (one membership sweep, not counted as an
/// iteration) and leaves the centres of that U in `v`.
fn start_from_centres<F: sweep::Fuzzifier>(ws: &mut Workspace<'_>, f: &F) {
    ws.sweeps(f, |_| false);
}

fn row_d2(ws: &Workspace<'_>, k: usize, centre: &[f64]) -> f64 {
    let n = ws.n;
    centre
        .iter()
        .enumerate()
        .map(|(j, &cj)| {
            let t = ws.x[j * n + k] - cj;
            t * t
        })
        .sum()
}

fn copy_row_to_centre(ws: &mut Workspace<'_>, k: usize, i: usize) {
    let (n, d) = (ws.n, ws.d);
    for j in 0..d {
        ws.v[i * d + j] = ws.x[j * n + k];
    }
}

fn pick_distinct_rows(ws: &mut Workspace<'_>, rng: &mut SplitMix64) {
    let (n, d, c) = (ws.n, ws.d, ws.c);
    for i in 0..c {
        // Duplicate rows would start two centres on the same point, which FCM never separates;
        // retry a few times, then accept (data with fewer than c distinct rows).
        let mut k = rng.below(n);
        for _ in 0..64 {
            let dup = (0..i).any(|p| row_d2(ws, k, &ws.v[p * d..(p + 1) * d]) == 0.0);
            if !dup {
                break;
            }
            k = rng.below(n);
        }
        copy_row_to_centre(ws, k, i);
    }
}

fn kmeans_pp(ws: &mut Workspace<'_>, rng: &mut SplitMix64) {
    let (n, d, c) = (ws.n, ws.d, ws.c);
    let first = rng.below(n);
    copy_row_to_centre(ws, first, 0);
    // `w` is free before the first iteration: use its first column as the D^2 table.
    for k in 0..n {
        ws.w[k] = row_d2(ws, k, &ws.v[0..d]);
    }
    for i in 1..c {
        let total: f64 = ws.w[..n].iter().sum();
        let k = if total > 0.0 {
            let mut target = rng.open01() * total;
            let mut pick = n - 1;
            for k in 0..n {
                target -= ws.w[k];
                if target <= 0.0 {
                    pick = k;
                    break;
                }
            }
            pick
        } else {
            rng.below(n)
        };
        copy_row_to_centre(ws, k, i);
        for kk in 0..n {
            let dn = row_d2(ws, kk, &ws.v[i * d..(i + 1) * d]);
            if dn < ws.w[kk] {
                ws.w[kk] = dn;
            }
        }
    }
}

fn collapse_check(
    ws: &Workspace<'_>,
    centres: &DMatrix<f64>,
    fpc: f64,
    th: &CollapseThresholds,
) -> CollapseCheck {
    let (n, d, c) = (ws.n, ws.d, ws.c);
    let cf = c as f64;
    let normalised_fpc = (fpc - 1.0 / cf) / (1.0 - 1.0 / cf);
    let mut var_total = 0.0;
    for j in 0..d {
        let col = &ws.x[j * n..(j + 1) * n];
        let mean = sweep::sum(col) / n as f64;
        var_total += col.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
    }
    let spread = var_total.sqrt();
    let mut min_sep = f64::INFINITY;
    let mut pairs = Vec::new();
    for a in 0..c {
        for b in a + 1..c {
            let dist = (centres.row(a) - centres.row(b)).norm();
            // Constant data has no spread: any two centres then coincide.
            let rel = if spread > 0.0 { dist / spread } else { 0.0 };
            min_sep = min_sep.min(rel);
            if rel < th.min_centre_separation {
                pairs.push((a, b));
            }
        }
    }
    let status = if normalised_fpc < th.min_normalised_fpc {
        Collapse::Trivial
    } else if !pairs.is_empty() {
        Collapse::CoincidentCentres
    } else {
        Collapse::None
    };
    CollapseCheck {
        status,
        normalised_fpc,
        min_centre_separation: min_sep,
        coincident_pairs: pairs,
    }
}

/// Memberships of the rows of `data` to fixed centres (the FCM update formula); N x c.
pub fn memberships_to_centres(
    data: &DMatrix<f64>,
    centres: &DMatrix<f64>,
    m: f64,
) -> Result<DMatrix<f64>> {
    let (n, d) = data.shape();
    let c = centres.nrows();
    if centres.ncols() != d {
        return Err(Error::Dimension(format!(
            "centres have {} columns, data {d}",
            centres.ncols()
        )));
    }
    if c == 0 || n == 0 {
        return Err(Error::InvalidData("no centres or no samples".into()));
    }
    if !(m > 1.0 && m.is_finite()) {
        return Err(Error::InvalidSetting(format!(
            "weighting exponent m must be finite and > 1, got {m}"
        )));
    }
    check_finite("data", data.as_slice())?;
    let threads = thread_count(0, n, d, c);
    let mut ws = Workspace::new(data.as_slice(), n, d, c, threads, Cpu::detect());
    for i in 0..c {
        for j in 0..d {
            ws.v[i * d + j] = centres[(i, j)];
        }
    }
    if m == 2.0 {
        ws.sweeps(&SquareFuzzifier, |_| false);
    } else {
        ws.sweeps(&PowFuzzifier::new(m), |_| false);
    }
    Ok(DMatrix::from_column_slice(n, c, &ws.u))
}

/// Partition coefficient sum u^2 / N of an N x c membership matrix.
pub fn partition_coefficient(memberships: &DMatrix<f64>) -> f64 {
    memberships.iter().map(|u| u * u).sum::<f64>() / memberships.nrows() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Smooth, clustered data in `d` dimensions (three lobes plus a wobble), reproducible.
    fn lobes(n: usize, d: usize, seed: u64) -> DMatrix<f64> {
        let mut rng = SplitMix64::new(seed);
        DMatrix::from_fn(n, d, |k, j| {
            let lobe = (k % 3) as f64;
            lobe * (1.0 + j as f64 * 0.3)
                + (0.1 * k as f64 + j as f64).sin() * 0.4
                + 0.3 * (rng.open01() - 0.5)
        })
    }

    #[test]
    fn vector_kernel_matches_portable_kernel() {
        // n leaves tails of every length the vector kernel handles apart (8-sample chunks,
        // 4-sample centre sums) and a partial last block and segment.
        for (c, d, n) in [(2, 3, 1003), (3, 10, 1205), (4, 5, 517), (3, 1, 7)] {
            let x = lobes(n, d, 7 + c as u64);
            let mut o = FcmOptions::new(c);
            o.seed = 3;
            o.tol = 1e-9;
            o.threads = 1;
            let fast = fcm_on(&x, &o, Cpu::detect()).unwrap();
            let plain = fcm_on(&x, &o, Cpu::portable()).unwrap();
            assert_eq!(fast.iterations, plain.iterations, "c = {c}");
            let rel = (fast.objective - plain.objective).abs() / plain.objective;
            // Measured at 640f6fa (AVX2/FMA host), largest over the four cases: objective 1.4e-16,
            // memberships 4.4e-16, centres 3.6e-15 (0 on a host without the vector kernel).
            assert!(rel < 5e-16, "c = {c}: objective differs by {rel:e}");
            let du = (&fast.memberships - &plain.memberships).abs().max();
            assert!(du < 1.5e-15, "c = {c}: memberships differ by {du:e}");
            let dv = (&fast.centres - &plain.centres).abs().max();
            assert!(dv < 1e-14, "c = {c}: centres differ by {dv:e}");
        }
    }

    #[test]
    fn thread_count_does_not_change_results() {
        let x = lobes(5000, 4, 11);
        for m in [2.0, 1.7] {
            let mut o = FcmOptions::new(3);
            o.m = m;
            o.threads = 1;
            let one = fcm(&x, &o).unwrap();
            for t in [2, 3, 7] {
                o.threads = t;
                assert_eq!(fcm(&x, &o).unwrap(), one, "m = {m}, {t} threads");
            }
        }
        // The size threshold keeps small problems on one thread; an explicit count is taken.
        assert_eq!(thread_count(0, 100, 2, 3), 1);
        assert_eq!(thread_count(2, 5000, 4, 3), 2);
        assert_eq!(thread_count(64, 5000, 4, 3), 5000usize.div_ceil(sweep::SEG));
    }

    #[test]
    fn product_form_falls_back_on_coincident_centres() {
        // Two centres on the same point: a sample there has both distances at the floor, their
        // product underflows and the vector kernel must switch to reciprocals (equal halves).
        let mut x = DMatrix::from_fn(16, 2, |k, j| (k * (j + 2)) as f64 * 0.1);
        x[(3, 0)] = 0.5;
        x[(3, 1)] = 0.5;
        let v = DMatrix::from_row_slice(3, 2, &[0.5, 0.5, 0.5, 0.5, 2.0, 1.0]);
        let u = memberships_to_centres(&x, &v, 2.0).unwrap();
        assert!((u[(3, 0)] - 0.5).abs() <= f64::EPSILON);
        assert!((u[(3, 1)] - 0.5).abs() <= f64::EPSILON);
        assert!(u[(3, 2)] < 1e-299);
        for k in 0..16 {
            assert!((u.row(k).sum() - 1.0).abs() < 1e-15, "row {k}");
            assert!(u.row(k).iter().all(|p| p.is_finite() && *p >= 0.0));
        }
        let plain = {
            let mut ws = Workspace::new(x.as_slice(), 16, 2, 3, 1, Cpu::portable());
            ws.v.copy_from_slice(&[0.5, 0.5, 0.5, 0.5, 2.0, 1.0]);
            ws.sweeps(&SquareFuzzifier, |_| false);
            DMatrix::from_column_slice(16, 3, &ws.u)
        };
        // measured 1.1e-16 at 640f6fa
        assert!((u - plain).abs().max() < 4e-16);
        // All three on one point: every product underflows to 0, 0/0 without the fallback.
        let v = DMatrix::from_row_slice(3, 2, &[0.5, 0.5, 0.5, 0.5, 0.5, 0.5]);
        let u = memberships_to_centres(&x, &v, 2.0).unwrap();
        for i in 0..3 {
            assert!((u[(3, i)] - 1.0 / 3.0).abs() <= f64::EPSILON);
        }
    }
}
