#![allow(dead_code)]

use fuzzy::SplitMix64;
use nalgebra::DMatrix;

/// Standard normal by Box-Muller.
pub fn normal(rng: &mut SplitMix64) -> f64 {
    let u1 = rng.open01();
    let u2 = rng.open01();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// `per` samples around each centre with isotropic noise `sd`; rows grouped by blob.
pub fn blobs(centres: &[[f64; 2]], per: usize, sd: f64, seed: u64) -> DMatrix<f64> {
    let mut rng = SplitMix64::new(seed);
    let n = centres.len() * per;
    let mut m = DMatrix::zeros(n, 2);
    for (b, c) in centres.iter().enumerate() {
        for k in 0..per {
            let r = b * per + k;
            m[(r, 0)] = c[0] + sd * normal(&mut rng);
            m[(r, 1)] = c[1] + sd * normal(&mut rng);
        }
    }
    m
}

/// Multi-sine plus noise excitation in roughly [-amp, amp].
pub fn excitation(n: usize, amp: f64, seed: u64) -> Vec<f64> {
    let mut rng = SplitMix64::new(seed);
    let f: Vec<f64> = (0..4).map(|_| 0.002 + 0.05 * rng.open01()).collect();
    let ph: Vec<f64> = (0..4)
        .map(|_| std::f64::consts::TAU * rng.open01())
        .collect();
    (0..n)
        .map(|k| {
            let s: f64 = (0..4)
                .map(|i| (2.0 * std::f64::consts::PI * f[i] * k as f64 + ph[i]).sin())
                .sum::<f64>()
                / 4.0;
            amp * (0.8 * s + 0.2 * (2.0 * rng.open01() - 1.0))
        })
        .collect()
}
