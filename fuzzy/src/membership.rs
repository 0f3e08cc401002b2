//! Gaussian membership functions and rule antecedents (product AND).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite, Error, Result};
use crate::fcm::{fcm, FcmOptions};

/// mu(x) = exp(-(x - centre)^2 / (2 sigma^2))
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GaussianMf {
    pub centre: f64,
    pub sigma: f64,
}

impl GaussianMf {
    pub fn eval(&self, x: f64) -> f64 {
        let t = (x - self.centre) / self.sigma;
        (-0.5 * t * t).exp()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WidthMethod {
    /// MATLAB genfis3: sigma_ij = mean_k sqrt(-(x_kj - c_ij)^2 / (2 ln u_ik)), i.e. the width at
    /// which the 1-D Gaussian would give each sample its FCM membership. Samples with
    /// u_ik > 1 - 1e-9 (ln u ~ 0, no information) are left out of the mean.
    Genfis3,
    /// Fuzzy standard deviation: sigma_ij = sqrt(sum_k u_ik^m (x_kj - c_ij)^2 / sum_k u_ik^m),
    /// the diagonal of the fuzzy covariance (Gustafson-Kessel / Babuska projection). Smoother
    /// and never driven by single samples.
    FuzzyStd,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WidthOptions {
    pub method: WidthMethod,
    /// Lower bound on every sigma, in the units of the (normalised) data: a near-zero width
    /// makes a rule fire only on its centre and the local least squares singular.
    pub floor: f64,
}

impl Default for WidthOptions {
    fn default() -> Self {
        Self {
            method: WidthMethod::Genfis3,
            floor: 1e-3,
        }
    }
}

/// Rule antecedents over n inputs: rule i fires with w_i(x) = prod_j mu_ij(x_j).
#[derive(Debug, Clone, PartialEq)]
pub struct Antecedent {
    n_rules: usize,
    n_inputs: usize,
    /// Row-major n_rules x n_inputs.
    centres: Vec<f64>,
    sigmas: Vec<f64>,
}

impl Antecedent {
    /// `centres[i][j]`, `sigmas[i][j]`: rule i, input j.
    pub fn new(centres: Vec<Vec<f64>>, sigmas: Vec<Vec<f64>>) -> Result<Self> {
        let n_rules = centres.len();
        if n_rules == 0 || sigmas.len() != n_rules {
            return Err(Error::Dimension(format!(
                "{} centre rows and {} sigma rows (need the same, at least 1)",
                n_rules,
                sigmas.len()
            )));
        }
        let n_inputs = centres[0].len();
        if n_inputs == 0
            || centres.iter().any(|r| r.len() != n_inputs)
            || sigmas.iter().any(|r| r.len() != n_inputs)
        {
            return Err(Error::Dimension(format!(
                "every rule needs {n_inputs} (> 0) centres and sigmas"
            )));
        }
        let a = Self {
            n_rules,
            n_inputs,
            centres: centres.concat(),
            sigmas: sigmas.concat(),
        };
        a.validate()?;
        Ok(a)
    }

    fn validate(&self) -> Result<()> {
        check_finite("MF centres", &self.centres)?;
        if self.sigmas.iter().any(|&s| !(s > 0.0 && s.is_finite())) {
            return Err(Error::InvalidData(
                "every MF sigma must be finite and > 0".into(),
            ));
        }
        Ok(())
    }

    /// Rules from FCM clusters: `x` is N x n (the antecedent variables, in the space the
    /// memberships were computed for or a projection of it), `memberships` N x c, `centres`
    /// c x n (the cluster centres restricted to those variables). `m` is used by
    /// [`WidthMethod::FuzzyStd`] only.
    pub fn from_clusters(
        x: &DMatrix<f64>,
        memberships: &DMatrix<f64>,
        centres: &DMatrix<f64>,
        m: f64,
        width: &WidthOptions,
    ) -> Result<Self> {
        let (n, d) = x.shape();
        let c = centres.nrows();
        if memberships.shape() != (n, c) || centres.ncols() != d {
            return Err(Error::Dimension(format!(
                "x is {n} x {d}, memberships {:?}, centres {:?}",
                memberships.shape(),
                centres.shape()
            )));
        }
        if !(width.floor > 0.0 && width.floor.is_finite()) {
            return Err(Error::InvalidSetting(format!(
                "width floor must be finite and > 0, got {}",
                width.floor
            )));
        }
        let mut sig = vec![0.0; c * d];
        for i in 0..c {
            for j in 0..d {
                let cij = centres[(i, j)];
                let s = match width.method {
                    WidthMethod::Genfis3 => {
                        let mut acc = 0.0;
                        let mut cnt = 0usize;
                        for k in 0..n {
                            let u = memberships[(k, i)].max(1e-300);
                            if u > 1.0 - 1e-9 {
                                continue;
                            }
                            let t = x[(k, j)] - cij;
                            acc += (-(t * t) / (2.0 * u.ln())).sqrt();
                            cnt += 1;
                        }
                        if cnt > 0 {
                            acc / cnt as f64
                        } else {
                            0.0
                        }
                    }
                    WidthMethod::FuzzyStd => {
                        let mut num = 0.0;
                        let mut den = 0.0;
                        for k in 0..n {
                            let w = memberships[(k, i)].powf(m);
                            let t = x[(k, j)] - cij;
                            num += w * t * t;
                            den += w;
                        }
                        if den > 0.0 {
                            (num / den).sqrt()
                        } else {
                            0.0
                        }
                    }
                };
                sig[i * d + j] = if s.is_finite() {
                    s.max(width.floor)
                } else {
                    width.floor
                };
            }
        }
        let a = Self {
            n_rules: c,
            n_inputs: d,
            centres: (0..c * d).map(|q| centres[(q / d, q % d)]).collect(),
            sigmas: sig,
        };
        a.validate()?;
        Ok(a)
    }

    /// All combinations of per-input MFs (grid partition: 5 x 5 MFs give 25 rules). Rule order:
    /// the last input varies fastest.
    pub fn grid(per_input: &[Vec<GaussianMf>]) -> Result<Self> {
        if per_input.is_empty() || per_input.iter().any(|v| v.is_empty()) {
            return Err(Error::InvalidSetting(
                "grid needs at least one MF on every input".into(),
            ));
        }
        let n_inputs = per_input.len();
        let n_rules: usize = per_input.iter().map(Vec::len).product();
        let mut centres = Vec::with_capacity(n_rules * n_inputs);
        let mut sigmas = Vec::with_capacity(n_rules * n_inputs);
        for r in 0..n_rules {
            let mut rem = r;
            let mut idx = vec![0; n_inputs];
            for j in (0..n_inputs).rev() {
                idx[j] = rem % per_input[j].len();
                rem /= per_input[j].len();
            }
            for j in 0..n_inputs {
                let mf = per_input[j][idx[j]];
                centres.push(mf.centre);
                sigmas.push(mf.sigma);
            }
        }
        let a = Self {
            n_rules,
            n_inputs,
            centres,
            sigmas,
        };
        a.validate()?;
        Ok(a)
    }

    pub fn n_rules(&self) -> usize {
        self.n_rules
    }

    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    pub fn centre(&self, rule: usize, input: usize) -> f64 {
        self.centres[rule * self.n_inputs + input]
    }

    pub fn sigma(&self, rule: usize, input: usize) -> f64 {
        self.sigmas[rule * self.n_inputs + input]
    }

    pub fn mf(&self, rule: usize, input: usize) -> GaussianMf {
        GaussianMf {
            centre: self.centre(rule, input),
            sigma: self.sigma(rule, input),
        }
    }

    /// Row-major n_rules x n_inputs, for online tuning (adaptive control).
    pub fn centres_mut(&mut self) -> &mut [f64] {
        &mut self.centres
    }

    /// Row-major n_rules x n_inputs; keep them > 0 (apply a minimum width when tuning).
    pub fn sigmas_mut(&mut self) -> &mut [f64] {
        &mut self.sigmas
    }

    pub fn centres_rows(&self) -> Vec<Vec<f64>> {
        self.centres
            .chunks(self.n_inputs)
            .map(<[f64]>::to_vec)
            .collect()
    }

    pub fn sigmas_rows(&self) -> Vec<Vec<f64>> {
        self.sigmas
            .chunks(self.n_inputs)
            .map(<[f64]>::to_vec)
            .collect()
    }

    /// Sum over inputs of (x_j - c_ij)^2 / (2 s_ij^2) = -ln w_i(x).
    fn neg_log_strength(&self, rule: usize, x: &[f64]) -> f64 {
        let c = &self.centres[rule * self.n_inputs..(rule + 1) * self.n_inputs];
        let s = &self.sigmas[rule * self.n_inputs..(rule + 1) * self.n_inputs];
        x.iter()
            .zip(c)
            .zip(s)
            .map(|((&xv, &cv), &sv)| {
                let t = (xv - cv) / sv;
                0.5 * t * t
            })
            .sum()
    }

    /// Raw firing strengths w_i = prod_j mu_ij(x_j) into `out` (len n_rules). They can all
    /// underflow to 0 far from the data; use [`Antecedent::normalised_strengths`] for inference.
    pub fn strengths(&self, x: &[f64], out: &mut [f64]) {
        debug_assert_eq!(x.len(), self.n_inputs);
        for (i, o) in out.iter_mut().enumerate().take(self.n_rules) {
            *o = (-self.neg_log_strength(i, x)).exp();
        }
    }

    /// Normalised firing strengths w_i / sum_j w_j into `out` (len n_rules).
    ///
    /// Computed from the log strengths relative to the strongest rule, so the result is
    /// defined everywhere: far from all rules it tends to the nearest rule (in the width-scaled
    /// metric) instead of 0/0.
    pub fn normalised_strengths(&self, x: &[f64], out: &mut [f64]) {
        debug_assert_eq!(x.len(), self.n_inputs);
        let mut min_q = f64::INFINITY;
        for (i, o) in out.iter_mut().enumerate().take(self.n_rules) {
            let q = self.neg_log_strength(i, x);
            *o = q;
            min_q = min_q.min(q);
        }
        let mut s = 0.0;
        for o in out.iter_mut().take(self.n_rules) {
            *o = (min_q - *o).exp();
            s += *o;
        }
        for o in out.iter_mut().take(self.n_rules) {
            *o /= s;
        }
    }

    /// N x n_rules normalised firing strengths of the rows of `x`.
    pub fn normalised_strengths_matrix(&self, x: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        if x.ncols() != self.n_inputs {
            return Err(Error::Dimension(format!(
                "antecedent has {} inputs, data {}",
                self.n_inputs,
                x.ncols()
            )));
        }
        let n = x.nrows();
        let mut out = DMatrix::zeros(n, self.n_rules);
        let mut row = vec![0.0; self.n_inputs];
        let mut w = vec![0.0; self.n_rules];
        for k in 0..n {
            for (j, r) in row.iter_mut().enumerate() {
                *r = x[(k, j)];
            }
            self.normalised_strengths(&row, &mut w);
            for i in 0..self.n_rules {
                out[(k, i)] = w[i];
            }
        }
        Ok(out)
    }
}

/// Gaussian MFs on one variable placed by 1-D FCM (e.g. on recorded e or de/dt of a
/// controller), sorted by centre. Returns the MFs and the FCM collapse status so a caller can
/// refuse a degenerate placement.
pub fn mfs_from_fcm_1d(
    values: &[f64],
    opts: &FcmOptions,
    width: &WidthOptions,
) -> Result<(Vec<GaussianMf>, crate::fcm::FcmResult)> {
    let x = DMatrix::from_column_slice(values.len(), 1, values);
    let res = fcm(&x, opts)?;
    let ant = Antecedent::from_clusters(&x, &res.memberships, &res.centres, opts.m, width)?;
    let mut mfs: Vec<GaussianMf> = (0..ant.n_rules()).map(|i| ant.mf(i, 0)).collect();
    mfs.sort_by(|a, b| a.centre.total_cmp(&b.centre));
    Ok((mfs, res))
}
