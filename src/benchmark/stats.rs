//! The benchmark's statistics: the paired two-sided Wilcoxon signed-rank test as
//! `scipy.stats.wilcoxon` computes it with its defaults, a percentile bootstrap confidence
//! interval of a mean, and medians. `tests/python/test_benchmark.py` checks them against
//! scipy and numpy on the benchmark's own pairs.

use fuzzy::SplitMix64;

/// Average ranks (1-based) of `x`, ties sharing the mean of their positions (scipy's
/// `rankdata`, method "average"), and the sizes of the tie groups.
pub fn ranks(x: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut groups = Vec::new();
    let mut i = 0;
    while i < order.len() {
        let mut j = i + 1;
        while j < order.len() && x[order[j]] == x[order[i]] {
            j += 1;
        }
        let mean = (i + 1 + j) as f64 / 2.0;
        for &k in &order[i..j] {
            r[k] = mean;
        }
        groups.push(j - i);
        i = j;
    }
    (r, groups)
}

/// Most pairs the exact null distribution is used for (scipy's `method="auto"` switches to
/// the normal approximation above this, and whenever there are ties).
pub const EXACT_MAX: usize = 50;

/// Two-sided p-value of the Wilcoxon signed-rank test of the paired samples `a` and `b`
/// (zero differences discarded, no continuity correction). Infinite values, a failed run's
/// cost, rank above every finite one; a pair of equal values (two failures) is a zero
/// difference. None when every difference is zero.
pub fn wilcoxon(a: &[f64], b: &[f64]) -> Option<f64> {
    let d: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(x, y)| if x == y { 0.0 } else { x - y })
        .filter(|&d| d != 0.0)
        .collect();
    let n = d.len();
    if n == 0 {
        return None;
    }
    let magnitude: Vec<f64> = d.iter().map(|v| v.abs()).collect();
    let (r, groups) = ranks(&magnitude);
    let r_plus: f64 = r
        .iter()
        .zip(&d)
        .filter(|(_, d)| **d > 0.0)
        .map(|(r, _)| r)
        .sum();
    let r_minus: f64 = r
        .iter()
        .zip(&d)
        .filter(|(_, d)| **d < 0.0)
        .map(|(r, _)| r)
        .sum();
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let tied = groups.iter().any(|&t| t > 1);
    if n <= EXACT_MAX && !tied {
        let pmf = signed_rank_pmf(n);
        let r_plus = r_plus.round() as usize;
        if r_plus == (pmf.len() - 1) / 2 {
            return Some(1.0);
        }
        let less: f64 = pmf[..=r_plus].iter().sum();
        let greater: f64 = pmf[r_plus..].iter().sum();
        return Some((2.0 * less.min(greater)).min(1.0));
    }
    let correction: f64 = groups
        .iter()
        .map(|&t| {
            let t = t as f64;
            t * (t * t - 1.0)
        })
        .sum();
    let se = ((nf * (nf + 1.0) * (2.0 * nf + 1.0) - 0.5 * correction) / 24.0).sqrt();
    let z = (r_plus.min(r_minus) - mean) / se;
    Some(2.0 * normal_sf(z.abs()))
}

/// The null distribution of the positive rank sum of n untied differences: P(R+ = k),
/// k = 0..=n(n+1)/2, by counting the subsets of {1..n} with each sum.
fn signed_rank_pmf(n: usize) -> Vec<f64> {
    let top = n * (n + 1) / 2;
    let mut count = vec![0.0f64; top + 1];
    count[0] = 1.0;
    for rank in 1..=n {
        for s in (rank..=top).rev() {
            count[s] += count[s - rank];
        }
    }
    let total = 2f64.powi(n as i32);
    count.into_iter().map(|c| c / total).collect()
}

/// P(Z > z) for a standard normal Z.
fn normal_sf(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// The complementary error function: 1 - erf by erf's Taylor series below 2, where it
/// converges fast, and Lentz's evaluation of the continued fraction above, where the series
/// would cancel; better than 1e-12 relative (the tests compare with known values).
fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 2.0 {
        let mut term = x;
        let mut sum = x;
        let x2 = x * x;
        let mut k = 0.0;
        while term.abs() > 1e-17 * sum.abs() {
            k += 1.0;
            term *= -x2 / k;
            sum += term / (2.0 * k + 1.0);
        }
        1.0 - 2.0 / std::f64::consts::PI.sqrt() * sum
    } else {
        let mut f = x;
        let mut c = x;
        let mut d = 0.0;
        for i in 1..500 {
            let a = i as f64 / 2.0;
            d = x + a * d;
            d = 1.0 / d;
            c = x + a / c;
            let delta = c * d;
            f *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (-x * x).exp() / (f * std::f64::consts::PI.sqrt())
    }
}

/// Resamples of the percentile bootstrap.
pub const BOOTSTRAP_RESAMPLES: usize = 4000;

/// The 95 % percentile bootstrap interval of the mean of `x`: `BOOTSTRAP_RESAMPLES`
/// resamples with replacement drawn by SplitMix64 from `seed` (index `below(n)` per draw),
/// their means' 2.5 % and 97.5 % quantiles with numpy's linear interpolation.
pub fn bootstrap_mean_ci(x: &[f64], seed: u64) -> Option<(f64, f64)> {
    if x.is_empty() {
        return None;
    }
    let mut rng = SplitMix64::new(seed);
    let n = x.len();
    let mut means: Vec<f64> = (0..BOOTSTRAP_RESAMPLES)
        .map(|_| (0..n).map(|_| x[rng.below(n)]).sum::<f64>() / n as f64)
        .collect();
    means.sort_by(f64::total_cmp);
    Some((quantile(&means, 0.025), quantile(&means, 0.975)))
}

/// The `q` quantile of sorted `x`, numpy's default ("linear") definition.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, frac) = (pos.floor() as usize, pos - pos.floor());
    match sorted.get(lo + 1) {
        Some(&hi) => sorted[lo] + frac * (hi - sorted[lo]),
        None => sorted[lo],
    }
}

pub fn median(x: &[f64]) -> Option<f64> {
    if x.is_empty() {
        return None;
    }
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    Some(quantile(&s, 0.5))
}

pub fn mean(x: &[f64]) -> Option<f64> {
    (!x.is_empty()).then(|| x.iter().sum::<f64>() / x.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_average_ties() {
        let (r, g) = ranks(&[3.0, 1.0, 3.0, 2.0]);
        assert_eq!(r, [3.5, 1.0, 3.5, 2.0]);
        assert_eq!(g, [1, 1, 2]);
    }

    #[test]
    fn exact_distribution_sums_to_one_and_is_symmetric() {
        let p = signed_rank_pmf(10);
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for k in 0..p.len() {
            assert_eq!(p[k], p[p.len() - 1 - k]);
        }
    }

    #[test]
    fn erfc_matches_known_values() {
        // Python's math.erfc.
        for (x, want) in [
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_13),
            (1.99, 0.004_888_586_800_383_003),
            (2.01, 0.004_475_150_644_751_763),
            (3.0, 2.209_049_699_858_543_8e-5),
            (-1.0, 1.842_700_792_949_715),
        ] {
            assert!((erfc(x) - want).abs() < 1e-12 * want, "{x}: {}", erfc(x));
        }
    }

    #[test]
    fn wilcoxon_small_exact_and_large_approximate_cases() {
        // scipy.stats.wilcoxon([1, 2, 3, 4, 5], [0, 0, 0, 0, 0]) = 0.0625 (exact: 2 / 32).
        let p = wilcoxon(&[1.0, 2.0, 3.0, 4.0, 5.0], &[0.0; 5]).unwrap();
        assert!((p - 0.0625).abs() < 1e-15, "{p}");
        // All zero differences: undefined.
        assert_eq!(wilcoxon(&[1.0, 2.0], &[1.0, 2.0]), None);
        // Symmetric differences: no evidence either way.
        let p = wilcoxon(&[1.0, -1.0, 2.0, -2.0], &[0.0; 4]).unwrap();
        assert!(p > 0.5, "{p}");
        // A failure (infinite cost) is the largest difference.
        let a = [1.0, 2.0, f64::INFINITY];
        let b = [0.5, 1.0, 1.0];
        assert!(wilcoxon(&a, &b).is_some());
    }

    #[test]
    fn bootstrap_interval_brackets_the_mean_and_is_reproducible() {
        let x: Vec<f64> = (0..50).map(|i| (i as f64 * 0.37).sin() + 1.0).collect();
        let m = mean(&x).unwrap();
        let (lo, hi) = bootstrap_mean_ci(&x, 7).unwrap();
        assert!(lo < m && m < hi, "{lo} {m} {hi}");
        assert_eq!(bootstrap_mean_ci(&x, 7), Some((lo, hi)));
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), Some(2.5));
    }
}
