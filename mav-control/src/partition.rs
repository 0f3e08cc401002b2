//! Placement of the membership functions by FCM clustering of (e, de/dt) data.
//!
//! Where the data comes from: it is produced deterministically at construction, not
//! recorded. It is the error trajectory the altitude loop is meant to follow: the nominal
//! loop, a double integrator whose acceleration K (f(e) + de/dt) is clipped to the
//! actuator's level-attitude range (K = output_scale rate_scale, f the closing-speed
//! demand), flown from rest at the initial errors in [`DATA_INITIAL_ERRORS`] (both signs)
//! until six time constants 1 / k after the shortest possible transfer, sampled and scaled
//! and clipped exactly like the controller's inputs. So the sets sit where the closed loop
//! spends its time (dense near the origin, sparse at large errors), which is what the
//! paper's FCM over the controller's own (e, de/dt) data achieves, without needing a
//! recorded run or a plant at construction.
//!
//! FCM (the workspace's `fuzzy` crate, m = `fcm_exponent`, fixed seed and restarts) finds five
//! clusters in the 2-D scaled space; each cluster gives one set per input, as MATLAB's genfis3
//! does: the centre is the cluster centre's coordinate, and sigma is the membership-weighted
//! spread sqrt(sum u^m (x - v)^2 / sum u^m) (the fuzzy covariance projected on the axis, better
//! conditioned than genfis3's inversion of the Gaussian). Sigmas are multiplied by
//! `width_scale` (FCM measures how tight the clusters are; a smooth control surface wants more
//! overlap). The five sets of each input are then sorted, kept at least [`MIN_SEPARATION`]
//! apart and their widths clamped to the configured range; the 25 rules are the full grid.

use std::sync::Mutex;

use nalgebra::DMatrix;

use crate::closing::ClosingCurve;
use crate::rule_base::SETS;

/// Initial altitude errors (m) of the synthetic trajectories; each is used with both signs.
pub const DATA_INITIAL_ERRORS: [f64; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
/// Samples per trajectory.
pub const DATA_SAMPLES_PER_TRAJECTORY: usize = 120;
/// Smallest gap between neighbouring centres of one input, scaled units.
pub const MIN_SEPARATION: f64 = 0.05;

/// Inputs of the placement (a subset of the fuzzy configuration).
#[derive(Clone, Copy, Debug)]
pub struct PartitionSpec {
    pub curve: ClosingCurve,
    pub rate_scale: f64,
    /// 1/s, gain K of the nominal loop.
    pub loop_gain: f64,
    /// Net vertical acceleration range (lo, hi), m/s^2.
    pub acceleration_range: (f64, f64),
    pub fcm_exponent: f64,
    pub fcm_seed: u64,
    pub width_scale: f64,
    pub width_min: f64,
    pub width_max: f64,
}

impl PartitionSpec {
    /// Every input of the placement, bit for bit.
    fn key(&self) -> SpecKey {
        let b = f64::to_bits;
        let (lo, hi) = self.acceleration_range;
        [
            b(self.curve.gain),
            b(self.curve.brake_climbing),
            b(self.curve.brake_descending),
            b(self.rate_scale),
            b(self.loop_gain),
            b(lo),
            b(hi),
            b(self.fcm_exponent),
            self.fcm_seed,
            b(self.width_scale),
            b(self.width_min),
            b(self.width_max),
        ]
    }
}

type SpecKey = [u64; 12];

/// Placements already made in this process: a ring of the last [`PLACED_CAPACITY`]
/// specs. The placement is deterministic and takes about 20 ms (FCM with restarts), while
/// every controller of one configuration places the same sets: `fwmav paper` instantiates
/// 36, and the tuner's compass steps on a learning rate leave the placement unchanged. A
/// fixed array, not a heap allocation, so a binary unloaded and loaded again (as FMI masters
/// do per instance) leaks nothing.
static PLACED: Mutex<Placed> = Mutex::new(Placed {
    entries: [None; PLACED_CAPACITY],
    next: 0,
});
const PLACED_CAPACITY: usize = 16;

struct Placed {
    entries: [Option<(SpecKey, Partition)>; PLACED_CAPACITY],
    /// Slot the next new placement overwrites.
    next: usize,
}

/// Result of the placement: centres and widths per input, and how they were obtained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Partition {
    pub centres: [[f64; SETS]; 2],
    pub widths: [[f64; SETS]; 2],
    /// False when FCM failed or collapsed and the uniform grid was used instead.
    pub from_fcm: bool,
}

/// Integration steps of the nominal loop per recorded sample.
const DATA_SUBSTEPS: usize = 10;

/// The scaled (x_e, x_r) samples FCM clusters.
pub fn synthetic_data(spec: &PartitionSpec) -> Vec<[f64; 2]> {
    let n = DATA_SAMPLES_PER_TRAJECTORY;
    let (lo, hi) = spec.acceleration_range;
    let weakest = hi.min(-lo);
    let k = spec.rate_scale;
    let mut out = Vec::with_capacity(2 * DATA_INITIAL_ERRORS.len() * n);
    for &e0 in &DATA_INITIAL_ERRORS {
        // Bang-bang transfer time on the weaker authority, then six closing time constants.
        let horizon = 2.0 * (e0 / weakest).sqrt() + 6.0 / spec.curve.gain;
        let h = horizon / (n * DATA_SUBSTEPS) as f64;
        for sign in [1.0, -1.0] {
            let target = sign * e0;
            let (mut z, mut v) = (0.0f64, 0.0f64);
            for _ in 0..n {
                let e = target - z;
                out.push([
                    (k * spec.curve.demand(e)).clamp(-1.0, 1.0),
                    (-k * v).clamp(-1.0, 1.0),
                ]);
                for _ in 0..DATA_SUBSTEPS {
                    let e = target - z;
                    // Implicit in v for the linear part: stable for every loop gain the tuner
                    // may try.
                    let kh = spec.loop_gain * h;
                    let a =
                        (spec.loop_gain * (spec.curve.demand(e) - v) / (1.0 + kh)).clamp(lo, hi);
                    v += h * a;
                    z += h * v;
                }
            }
        }
    }
    out
}

/// Five evenly spread sets per input: the fallback when FCM gives no usable partition.
pub fn uniform_partition(spec: &PartitionSpec) -> Partition {
    let c = [-1.0, -0.5, 0.0, 0.5, 1.0];
    let w = 0.25f64.clamp(spec.width_min, spec.width_max);
    Partition {
        centres: [c, c],
        widths: [[w; SETS]; 2],
        from_fcm: false,
    }
}

/// The FCM placement for `spec`, computed once per process while the spec is among the
/// last few placed.
pub fn place(spec: &PartitionSpec) -> Partition {
    let key = spec.key();
    // Entries are written whole, so a cache whose lock a panic poisoned is still valid.
    let placed = || PLACED.lock().unwrap_or_else(|e| e.into_inner());
    let hit = placed()
        .entries
        .iter()
        .flatten()
        .find(|(k, _)| *k == key)
        .map(|(_, p)| *p);
    if let Some(p) = hit {
        return p;
    }
    let p = compute(spec);
    let mut cache = placed();
    let slot = cache.next;
    cache.entries[slot] = Some((key, p));
    cache.next = (slot + 1) % PLACED_CAPACITY;
    p
}

fn compute(spec: &PartitionSpec) -> Partition {
    let data = synthetic_data(spec);
    let n = data.len();
    let mat = DMatrix::from_fn(n, 2, |r, c| data[r][c]);
    let mut opts = fuzzy::FcmOptions::new(SETS);
    opts.m = spec.fcm_exponent;
    opts.seed = spec.fcm_seed;
    opts.restarts = 3;
    opts.tol = 1e-7;
    opts.max_iter = 500;
    let res = match fuzzy::fcm(&mat, &opts) {
        Ok(r) if r.collapse.status == fuzzy::Collapse::None => r,
        _ => return uniform_partition(spec),
    };
    let mut centres = [[0.0; SETS]; 2];
    let mut widths = [[0.0; SETS]; 2];
    for k in 0..2 {
        let mut sets = cluster_sets(&data, &res, k, spec.fcm_exponent, spec.width_scale);
        symmetrise_and_normalise(&mut sets);
        for set in sets.iter_mut() {
            set.1 = set.1.clamp(spec.width_min, spec.width_max);
        }
        spread(&mut sets);
        for (i, (c, s)) in sets.into_iter().enumerate() {
            centres[k][i] = c;
            widths[k][i] = s;
        }
    }
    Partition {
        centres,
        widths,
        from_fcm: true,
    }
}

/// The sets of input `k` an FCM result gives, as MATLAB's genfis3 takes them: (centre,
/// sigma) per cluster, sorted by centre, the centre the cluster centre's coordinate and sigma
/// `width_scale` times the membership-weighted spread sqrt(sum u^m (x - v)^2 / sum u^m).
pub fn cluster_sets(
    data: &[[f64; 2]],
    res: &fuzzy::FcmResult,
    k: usize,
    m: f64,
    width_scale: f64,
) -> [(f64, f64); SETS] {
    let mut sets = [(0.0, 0.0); SETS];
    for (i, set) in sets.iter_mut().enumerate() {
        let v = res.centres[(i, k)];
        let (mut num, mut den) = (0.0, 0.0);
        for (r, sample) in data.iter().enumerate() {
            let um = res.memberships[(r, i)].powf(m);
            num += um * (sample[k] - v).powi(2);
            den += um;
        }
        let sigma = if den > 0.0 { (num / den).sqrt() } else { 0.0 };
        *set = (v, width_scale * sigma);
    }
    sets.sort_by(|a, b| a.0.total_cmp(&b.0));
    sets
}

/// Mirrors the sorted sets about zero (set i and set 4 - i get the mean of their distances
/// and widths, the middle set sits at 0) and stretches them so the outer centres are at
/// +/-1, widths stretched alike. FCM decides the relative spacing (dense where the loop
/// spends its time); the symmetry makes the PD-like surface exactly 0 at zero error and
/// rate, so the fixed controller holds the trim, and the stretch lets the surface reach its
/// full value at the edge of the input range, which data clustered near the origin would
/// otherwise never place a set at.
fn symmetrise_and_normalise(sets: &mut [(f64, f64); SETS]) {
    for i in 0..SETS / 2 {
        let j = SETS - 1 - i;
        let c = 0.5 * (sets[j].0 - sets[i].0);
        let w = 0.5 * (sets[i].1 + sets[j].1);
        sets[i] = (-c, w);
        sets[j] = (c, w);
    }
    if SETS % 2 == 1 {
        sets[SETS / 2].0 = 0.0;
    }
    let outer = sets[SETS - 1].0;
    if outer > 0.0 {
        for set in sets.iter_mut() {
            *set = (set.0 / outer, set.1 / outer);
        }
    }
}

/// Pushes sorted centres apart to at least MIN_SEPARATION, symmetrically about the middle
/// of each crowded pair, and keeps them inside [-1, 1]: two sets projected onto the same
/// coordinate would make their rules indistinguishable on that input.
pub fn spread(sets: &mut [(f64, f64); SETS]) {
    for _ in 0..SETS * 4 {
        let mut moved = false;
        for i in 0..SETS - 1 {
            let gap = sets[i + 1].0 - sets[i].0;
            if gap < MIN_SEPARATION - 1e-12 {
                let mid = 0.5 * (sets[i].0 + sets[i + 1].0);
                sets[i].0 = mid - 0.5 * MIN_SEPARATION;
                sets[i + 1].0 = mid + 0.5 * MIN_SEPARATION;
                moved = true;
            }
        }
        for s in sets.iter_mut() {
            s.0 = s.0.clamp(-1.0, 1.0);
        }
        if !moved {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::ControllerConfig;

    #[test]
    fn a_cached_placement_is_the_computed_one_and_specs_do_not_share_entries() {
        let config = ControllerConfig::default();
        let spec = config.fuzzy.partition_spec(
            &crate::closing::ClosingCurve::linear(config.fuzzy.closing_gain),
            config.lift_law().acceleration_range(1.0),
        );
        let first = place(&spec);
        assert!(first.from_fcm);
        assert_eq!(place(&spec), first);
        assert_eq!(compute(&spec), first);
        let mut narrower = spec;
        narrower.width_scale *= 0.5;
        let other = place(&narrower);
        assert_ne!(other.widths, first.widths);
        assert_eq!(other, compute(&narrower));
        assert_eq!(place(&spec), first);
    }
}
