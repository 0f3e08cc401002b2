//! The 5 x 5 Gaussian rule base and its inference (the paper's eq. 7).
//!
//! Inputs x = (x_e, x_r), the scaled error and error rate, each in [-1, 1]. Input k has five
//! Gaussian sets mu_ki(x_k) = exp(-(x_k - c_ki)^2 / (2 s_ki^2)); rule j = 5 a + b fires with
//! the product w_j = mu_0a(x_e) mu_1b(x_r) and the output is the weighted average
//! u = sum_j w_j theta_j / sum_j w_j.

use serde::{Deserialize, Serialize};

/// Sets per input.
pub const SETS: usize = 5;
/// Rules (full grid of the two inputs' sets).
pub const RULES: usize = SETS * SETS;

/// Antecedent and consequent parameters: with the shared output offset, the whole learned
/// state of a fuzzy controller.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RuleBase {
    /// `centres[k][i]`: set i of input k (0 the error's closing-speed demand, 1 the error
    /// rate), scaled units.
    pub centres: [[f64; SETS]; 2],
    /// `widths[k][i]`: Gaussian sigma, scaled units.
    pub widths: [[f64; SETS]; 2],
    /// `consequents[5 a + b]`: output of the rule (error set a, rate set b), a net vertical
    /// acceleration, m/s^2.
    pub consequents: [f64; RULES],
}

/// Intermediate values of one inference, reused by the adaptation law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inference {
    pub x: [f64; 2],
    pub mu: [[f64; SETS]; 2],
    /// Normalised firing strengths w_j / sum w.
    pub wbar: [f64; RULES],
    pub u: f64,
}

impl RuleBase {
    pub fn infer(&self, x: [f64; 2]) -> Inference {
        let mut mu = [[0.0; SETS]; 2];
        for (k, mu_k) in mu.iter_mut().enumerate() {
            for (i, m) in mu_k.iter_mut().enumerate() {
                let d = (x[k] - self.centres[k][i]) / self.widths[k][i];
                *m = (-0.5 * d * d).exp();
            }
        }
        let mut wbar = [0.0; RULES];
        let mut sum = 0.0;
        for a in 0..SETS {
            for b in 0..SETS {
                let w = mu[0][a] * mu[1][b];
                wbar[a * SETS + b] = w;
                sum += w;
            }
        }
        let mut u = 0.0;
        // A subnormal sum would overflow 1 / sum.
        if sum.is_normal() {
            let inv = 1.0 / sum;
            for (w, th) in wbar.iter_mut().zip(&self.consequents) {
                *w *= inv;
                u += *w * th;
            }
        } else {
            // Every product underflowed: the input sits more than about 27 widths from
            // every set (exp(-0.5 d^2) < 1e-308 per factor pair). Only narrow sets allow it
            // (the paper's law can crowd its sets where the last window's data was); the
            // nearest rule takes over so the output never becomes NaN.
            let near = |k: usize| {
                (0..SETS)
                    .min_by(|&i, &j| {
                        let di = (x[k] - self.centres[k][i]).abs() / self.widths[k][i];
                        let dj = (x[k] - self.centres[k][j]).abs() / self.widths[k][j];
                        di.total_cmp(&dj)
                    })
                    .unwrap_or(0)
            };
            let j = near(0) * SETS + near(1);
            wbar[j] = 1.0;
            u = self.consequents[j];
        }
        Inference { x, mu, wbar, u }
    }

    pub fn is_finite(&self) -> bool {
        self.centres.iter().flatten().all(|v| v.is_finite())
            && self.widths.iter().flatten().all(|v| v.is_finite())
            && self.consequents.iter().all(|v| v.is_finite())
    }
}
