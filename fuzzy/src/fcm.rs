//! Fuzzy C-Means (Bezdek 1981).
//!
//! J = sum_i sum_k u_ik^m ||x_k - v_i||^2 with sum_i u_ik = 1 for every sample k.
//! Data are N x d (rows = samples); memberships are N x c (rows sum to 1, as in the paper).
//!
//! One iteration, identical to scikit-fuzzy `cmeans` and MATLAB `fcm`:
//! centres V from the current U, distances to V, J(U, V) appended to the history, new U from
//! the distances. The Frobenius rule compares the new U with the one it replaced; the
//! objective rule compares consecutive history entries (absolute change, like MATLAB).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite, Error, Result};
use crate::rng::{restart_seed, SplitMix64};

/// Squared distances are floored here so a sample sitting on a centre gets u = 1 (to rounding) for that
/// centre (1 / 1e-300 swamps every other term; equal shares if it sits on several) instead
/// of 0/0.
const MIN_D2: f64 = 1e-300;

/// Samples per block: the block's distances and memberships stay in L1 while its columns of
/// the data are read once for distances and once for the next centres.
const BLOCK: usize = 128;

/// Samples per register-blocked distance chunk (BLOCK is a multiple of it).
const DCH: usize = 16;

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
    let (n, d) = data.shape();
    validate(data, opts)?;
    let mut ws = Workspace::new(data.as_slice(), n, d, opts.clusters);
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

/// The two exponent-dependent pieces of an iteration, monomorphised so m = 2 needs no `powf`.
trait Fuzzifier {
    /// u^m
    fn weight(&self, u: f64) -> f64;
    /// Memberships of `len` samples from their squared distances (both cluster-major with
    /// stride BLOCK); `s` is per-sample scratch.
    fn memberships(&self, d2: &[f64], u: &mut [f64], c: usize, len: usize, s: &mut [f64]);
}

struct SquareFuzzifier;

impl Fuzzifier for SquareFuzzifier {
    #[inline(always)]
    fn weight(&self, u: f64) -> f64 {
        u * u
    }

    #[inline(always)]
    fn memberships(&self, d2: &[f64], u: &mut [f64], c: usize, len: usize, s: &mut [f64]) {
        // u_ik = (1/d2_ik) / sum_j (1/d2_jk) = q_ik / sum_j q_jk with q_ik = prod_{j != i} d2_jk:
        // one division per sample instead of c + 1 (divisions dominated the sweep). The
        // products are built from prefix and suffix products; if they under- or overflow
        // (a sample on two centres at once, extreme c) the block is redone with reciprocals.
        let (_, tot) = s.split_at_mut(BLOCK);
        let tot = &mut tot[..len];
        tot.fill(0.0);
        for i in 0..c {
            let di = &d2[i * BLOCK..i * BLOCK + len];
            let ui = &mut u[i * BLOCK..i * BLOCK + len];
            for ((tv, uv), &dv) in tot.iter_mut().zip(ui.iter_mut()).zip(di) {
                let inv = 1.0 / dv;
                *uv = inv;
                *tv += inv;
            }
        }
        scale_by_inverse(u, c, len, tot);
    }
}

struct PowFuzzifier {
    m: f64,
    /// -1/(m-1): exponent applied to squared distances.
    q: f64,
}

impl PowFuzzifier {
    fn new(m: f64) -> Self {
        Self {
            m,
            q: -1.0 / (m - 1.0),
        }
    }
}

impl Fuzzifier for PowFuzzifier {
    #[inline(always)]
    fn weight(&self, u: f64) -> f64 {
        u.powf(self.m)
    }

    #[inline(always)]
    fn memberships(&self, d2: &[f64], u: &mut [f64], c: usize, len: usize, s: &mut [f64]) {
        // Scaling by the nearest distance keeps every ratio >= 1, so ratio^q lies in (0, 1]
        // and cannot overflow for m close to 1.
        let s = &mut s[..len];
        s.copy_from_slice(&d2[..len]);
        for i in 1..c {
            for (sv, &dv) in s.iter_mut().zip(&d2[i * BLOCK..i * BLOCK + len]) {
                *sv = sv.min(dv);
            }
        }
        for i in 0..c {
            let di = &d2[i * BLOCK..i * BLOCK + len];
            let ui = &mut u[i * BLOCK..i * BLOCK + len];
            for ((uv, &dv), &mn) in ui.iter_mut().zip(di).zip(s.iter()) {
                *uv = (dv / mn).powf(self.q);
            }
        }
        s.fill(0.0);
        for i in 0..c {
            for (sv, &t) in s.iter_mut().zip(&u[i * BLOCK..i * BLOCK + len]) {
                *sv += t;
            }
        }
        scale_by_inverse(u, c, len, s);
    }
}

#[inline(always)]
fn scale_by_inverse(u: &mut [f64], c: usize, len: usize, s: &mut [f64]) {
    for sv in s.iter_mut() {
        *sv = 1.0 / *sv;
    }
    for i in 0..c {
        let ui = &mut u[i * BLOCK..i * BLOCK + len];
        for (uv, &sv) in ui.iter_mut().zip(s.iter()) {
            *uv *= sv;
        }
    }
}

/// Buffers for one clustering problem, reused across restarts so the loop never allocates.
/// Everything is feature- or cluster-major (nalgebra's column-major N x d / N x c), so the
/// inner loops run over contiguous samples.
struct Workspace<'a> {
    x: &'a [f64],
    n: usize,
    d: usize,
    c: usize,
    u: Vec<f64>,
    w: Vec<f64>,
    v: Vec<f64>,
    v_next: Vec<f64>,
    den: Vec<f64>,
    blk_d2: Vec<f64>,
    blk_u: Vec<f64>,
    blk_s: Vec<f64>,
    #[cfg(target_arch = "x86_64")]
    avx2: bool,
}

struct PassStats {
    j_old: f64,
    j_new: f64,
    delta2: f64,
}

impl<'a> Workspace<'a> {
    fn new(x: &'a [f64], n: usize, d: usize, c: usize) -> Self {
        Self {
            x,
            n,
            d,
            c,
            u: vec![0.0; c * n],
            w: vec![0.0; c * n],
            v: vec![0.0; c * d],
            v_next: vec![0.0; c * d],
            den: vec![0.0; c],
            blk_d2: vec![0.0; c * BLOCK],
            blk_u: vec![0.0; c * BLOCK],
            blk_s: vec![0.0; 2 * BLOCK],
            #[cfg(target_arch = "x86_64")]
            avx2: std::arch::is_x86_feature_detected!("avx2"),
        }
    }

    /// w = u^m and the centres of the current U into `v`.
    fn centres_from_u<F: Fuzzifier>(&mut self, f: &F) {
        let (n, d, c) = (self.n, self.d, self.c);
        for (wv, &uv) in self.w.iter_mut().zip(&self.u) {
            *wv = f.weight(uv);
        }
        for i in 0..c {
            let wi = &self.w[i * n..(i + 1) * n];
            let den = sum(wi);
            for j in 0..d {
                self.v[i * d + j] = dot(wi, &self.x[j * n..(j + 1) * n]) / den;
            }
        }
    }

    /// One fused sweep: distances to `v`, J(U, v), new U (and w = U^m), |dU|^2, J(U_new, v)
    /// and the centres of U_new into `v_next`.
    fn pass<F: Fuzzifier>(&mut self, f: &F) -> PassStats {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: the CPU was checked for AVX2 when the workspace was made.
            return unsafe { self.pass_avx2(f) };
        }
        self.pass_impl(f)
    }

    /// The same code compiled for 4-wide vectors; the default x86-64 target only has SSE2's
    /// 2 lanes, and this is where nearly all the time goes.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn pass_avx2<F: Fuzzifier>(&mut self, f: &F) -> PassStats {
        self.pass_impl(f)
    }

    #[inline(always)]
    fn pass_impl<F: Fuzzifier>(&mut self, f: &F) -> PassStats {
        let (n, d, c) = (self.n, self.d, self.c);
        let x = self.x;
        self.v_next.fill(0.0);
        self.den.fill(0.0);
        let mut j_old = 0.0;
        let mut j_new = 0.0;
        let mut delta2 = 0.0;
        let mut k0 = 0;
        while k0 < n {
            let k1 = (k0 + BLOCK).min(n);
            let len = k1 - k0;
            for i in 0..c {
                let di = &mut self.blk_d2[i * BLOCK..i * BLOCK + len];
                let vi = &self.v[i * d..(i + 1) * d];
                // DCH samples at a time with the sums kept in registers across features; DCH
                // independent accumulators hide the latency of the adds.
                let full = len - len % DCH;
                for (ch, dch) in di[..full].chunks_exact_mut(DCH).enumerate() {
                    let kk = k0 + ch * DCH;
                    let mut acc = [0.0; DCH];
                    for (j, &vij) in vi.iter().enumerate() {
                        let xj: &[f64; DCH] = x[j * n + kk..j * n + kk + DCH]
                            .try_into()
                            .expect("chunk of DCH");
                        for l in 0..DCH {
                            let t = xj[l] - vij;
                            acc[l] += t * t;
                        }
                    }
                    for l in 0..DCH {
                        dch[l] = acc[l].max(MIN_D2);
                    }
                }
                for (off, dv) in di.iter_mut().enumerate().skip(full) {
                    let k = k0 + off;
                    let s: f64 = vi
                        .iter()
                        .enumerate()
                        .map(|(j, &vij)| {
                            let t = x[j * n + k] - vij;
                            t * t
                        })
                        .sum();
                    *dv = s.max(MIN_D2);
                }
            }
            f.memberships(&self.blk_d2, &mut self.blk_u, c, len, &mut self.blk_s);
            for i in 0..c {
                let un = &self.blk_u[i * BLOCK..i * BLOCK + len];
                let dd = &self.blk_d2[i * BLOCK..i * BLOCK + len];
                let uo = &mut self.u[i * n + k0..i * n + k1];
                let wo = &mut self.w[i * n + k0..i * n + k1];
                let mut acc_du = [0.0; 8];
                let mut acc_jo = [0.0; 8];
                let mut acc_j = [0.0; 8];
                let mut acc_w = [0.0; 8];
                let mut cu = un.chunks_exact(8);
                let mut cd = dd.chunks_exact(8);
                let mut co = uo.chunks_exact_mut(8);
                let mut cw = wo.chunks_exact_mut(8);
                for (((xu, xd), xo), xw) in (&mut cu).zip(&mut cd).zip(&mut co).zip(&mut cw) {
                    for l in 0..8 {
                        let a = xu[l];
                        let du = a - xo[l];
                        acc_du[l] += du * du;
                        xo[l] = a;
                        acc_jo[l] += xw[l] * xd[l];
                        let wv = f.weight(a);
                        xw[l] = wv;
                        acc_j[l] += wv * xd[l];
                        acc_w[l] += wv;
                    }
                }
                let (mut s_du, mut s_jo, mut s_j, mut s_w) = (
                    acc_du.iter().sum::<f64>(),
                    acc_jo.iter().sum::<f64>(),
                    acc_j.iter().sum::<f64>(),
                    acc_w.iter().sum::<f64>(),
                );
                for (((&a, &dv), o), wr) in cu
                    .remainder()
                    .iter()
                    .zip(cd.remainder())
                    .zip(co.into_remainder())
                    .zip(cw.into_remainder())
                {
                    let du = a - *o;
                    s_du += du * du;
                    *o = a;
                    s_jo += *wr * dv;
                    let wv = f.weight(a);
                    *wr = wv;
                    s_j += wv * dv;
                    s_w += wv;
                }
                delta2 += s_du;
                j_old += s_jo;
                j_new += s_j;
                self.den[i] += s_w;
                let wo = &self.w[i * n + k0..i * n + k1];
                for j in 0..d {
                    self.v_next[i * d + j] += dot(wo, &x[j * n + k0..j * n + k1]);
                }
            }
            k0 = k1;
        }
        for i in 0..c {
            let den = self.den[i];
            for vv in &mut self.v_next[i * d..(i + 1) * d] {
                *vv /= den;
            }
        }
        PassStats {
            j_old,
            j_new,
            delta2,
        }
    }
}

fn run<F: Fuzzifier>(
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
    for _ in 0..opts.max_iter {
        let st = ws.pass(f);
        history.push(st.j_old);
        last_change = st.delta2.sqrt();
        j_final = st.j_new;
        std::mem::swap(&mut ws.v, &mut ws.v_next);
        let done = match opts.stop {
            StopRule::MembershipChange => last_change < opts.tol,
            StopRule::ObjectiveChange => {
                let h = history.len();
                h >= 2 && (history[h - 1] - history[h - 2]).abs() < opts.tol
            }
        };
        if !st.j_old.is_finite() || !st.delta2.is_finite() {
            return Err(Error::Numerical(format!(
                "FCM objective became {} after {} iterations: normalise the data",
                st.j_old,
                history.len()
            )));
        }
        if done {
            converged = true;
            break;
        }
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
fn start_from_centres<F: Fuzzifier>(ws: &mut Workspace<'_>, f: &F) {
    ws.pass(f);
    std::mem::swap(&mut ws.v, &mut ws.v_next);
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
        let mean = sum(col) / n as f64;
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
    let mut ws = Workspace::new(data.as_slice(), n, d, c);
    for i in 0..c {
        for j in 0..d {
            ws.v[i * d + j] = centres[(i, j)];
        }
    }
    if m == 2.0 {
        ws.pass(&SquareFuzzifier);
    } else {
        ws.pass(&PowFuzzifier::new(m));
    }
    Ok(DMatrix::from_column_slice(n, c, &ws.u))
}

/// Partition coefficient sum u^2 / N of an N x c membership matrix.
pub fn partition_coefficient(memberships: &DMatrix<f64>) -> f64 {
    memberships.iter().map(|u| u * u).sum::<f64>() / memberships.nrows() as f64
}

#[inline(always)]
fn sum(a: &[f64]) -> f64 {
    let mut acc = [0.0; 8];
    let mut ch = a.chunks_exact(8);
    for blk in &mut ch {
        for l in 0..8 {
            acc[l] += blk[l];
        }
    }
    let mut s: f64 = acc.iter().sum();
    for &r in ch.remainder() {
        s += r;
    }
    s
}

/// Dot product with sixteen independent accumulators: without them the compiler must keep
/// the sequential order and cannot vectorise the reduction, and with fewer the adds wait on
/// each other's latency.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 16];
    let mut ca = a.chunks_exact(16);
    let mut cb = b.chunks_exact(16);
    for (xa, xb) in (&mut ca).zip(&mut cb) {
        for l in 0..16 {
            acc[l] += xa[l] * xb[l];
        }
    }
    let mut s: f64 = acc.iter().sum();
    for (&ra, &rb) in ca.remainder().iter().zip(cb.remainder()) {
        s += ra * rb;
    }
    s
}
