//! Consequent estimation for affine TS rules (Babuska's product-space method).
//!
//! Every problem is solved as min ||A theta - b||^2 + ridge ||theta without biases||^2 by
//! Householder QR of A followed by an SVD of the small R factor; singular values below
//! max(sv) * max(rows, cols) * eps count as zero, so rank-deficient problems (a rule that
//! never fires, collinear regressors) get the minimum-norm solution instead of an error.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite, Error, Result};
use crate::membership::Antecedent;
use crate::ts::{AffineModel, TsModel};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LsMethod {
    /// Per-rule weighted LS theta_i = (X^T W_i X)^-1 X^T W_i y, W_i = diag(wbar_i): each rule
    /// is a local linearisation (interpretable), the sum is not the best global fit.
    Local,
    /// One LS on [W_1 X ... W_c X]: the best fit of the model output, local models may lose
    /// their meaning; can be ill-conditioned (use a small ridge).
    Global,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LsOptions {
    pub method: LsMethod,
    /// Ridge weight on the slope coefficients (biases are not penalised); 0 = plain LS.
    pub ridge: f64,
}

impl Default for LsOptions {
    fn default() -> Self {
        Self {
            method: LsMethod::Local,
            ridge: 0.0,
        }
    }
}

/// Solves min ||a theta - b||^2 + ridge * sum over `penalised` columns of theta^2.
pub fn solve_ls(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    ridge: f64,
    penalised: &[bool],
) -> Result<DMatrix<f64>> {
    let (rows, cols) = a.shape();
    if b.nrows() != rows || penalised.len() != cols {
        return Err(Error::Dimension(format!(
            "design {rows} x {cols}, targets {} rows, {} penalty flags",
            b.nrows(),
            penalised.len()
        )));
    }
    if !(ridge >= 0.0 && ridge.is_finite()) {
        return Err(Error::InvalidSetting(format!(
            "ridge must be finite and >= 0, got {ridge}"
        )));
    }
    check_finite("least-squares design", a.as_slice())?;
    check_finite("least-squares targets", b.as_slice())?;
    let n_pen = if ridge > 0.0 {
        penalised.iter().filter(|&&p| p).count()
    } else {
        0
    };
    // Ridge as extra rows sqrt(ridge) * e_j with target 0.
    let total = rows + n_pen;
    let mut aa = DMatrix::zeros(total, cols);
    aa.view_mut((0, 0), (rows, cols)).copy_from(a);
    let mut bb = DMatrix::zeros(total, b.ncols());
    bb.view_mut((0, 0), (rows, b.ncols())).copy_from(b);
    let sr = ridge.sqrt();
    for (r, j) in penalised
        .iter()
        .enumerate()
        .filter(|(_, &p)| p && n_pen > 0)
        .map(|(j, _)| j)
        .enumerate()
    {
        aa[(rows + r, j)] = sr;
    }
    let (r_mat, qtb) = if total > cols {
        let qr = aa.qr();
        let r = qr.r();
        qr.q_tr_mul(&mut bb);
        let k = r.nrows();
        (r, bb.rows(0, k).into_owned())
    } else {
        (aa, bb)
    };
    let svd = r_mat.svd(true, true);
    let smax = svd.singular_values.max();
    let eps = smax * (total.max(cols) as f64) * f64::EPSILON;
    let theta = svd
        .solve(&qtb, eps)
        .map_err(|e| Error::Numerical(format!("least squares: {e}")))?;
    if theta.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical(
            "least-squares solution is not finite".into(),
        ));
    }
    Ok(theta)
}

fn check_xy(x: &DMatrix<f64>, y: &DMatrix<f64>) -> Result<()> {
    if x.nrows() != y.nrows() || x.nrows() == 0 || y.ncols() == 0 {
        return Err(Error::Dimension(format!(
            "regressors {:?} and targets {:?} must have the same (non-zero) number of rows",
            x.shape(),
            y.shape()
        )));
    }
    Ok(())
}

/// Weighted affine LS: theta ((n+1) x p, last row = bias) minimising
/// sum_k w_k ||y_k - [x_k 1] theta||^2 + ridge ||slopes||^2.
pub fn weighted_affine_ls(
    x: &DMatrix<f64>,
    w: &[f64],
    y: &DMatrix<f64>,
    ridge: f64,
) -> Result<DMatrix<f64>> {
    check_xy(x, y)?;
    let (n, d) = x.shape();
    if w.len() != n || w.iter().any(|&v| !(v >= 0.0 && v.is_finite())) {
        return Err(Error::InvalidData(format!(
            "need {n} finite non-negative weights, got {}",
            w.len()
        )));
    }
    let a = DMatrix::from_fn(n, d + 1, |k, j| {
        let s = w[k].sqrt();
        if j < d {
            s * x[(k, j)]
        } else {
            s
        }
    });
    let b = DMatrix::from_fn(n, y.ncols(), |k, o| w[k].sqrt() * y[(k, o)]);
    let mut pen = vec![true; d + 1];
    pen[d] = false;
    solve_ls(&a, &b, ridge, &pen)
}

/// Consequents of a TS model with the given antecedents fitted to (x, y), N x n and N x p.
/// The weights are the model's own normalised firing strengths, so the fitted model is the
/// one that inference evaluates.
pub fn estimate_consequents(
    antecedent: &Antecedent,
    x: &DMatrix<f64>,
    y: &DMatrix<f64>,
    opts: &LsOptions,
) -> Result<TsModel> {
    check_xy(x, y)?;
    let (n, d) = x.shape();
    let c = antecedent.n_rules();
    let p = y.ncols();
    let wbar = antecedent.normalised_strengths_matrix(x)?;
    let q = d + 1;
    let mut flat = vec![0.0; p * c * q];
    match opts.method {
        LsMethod::Local => {
            for i in 0..c {
                let w: Vec<f64> = wbar.column(i).iter().copied().collect();
                let th = weighted_affine_ls(x, &w, y, opts.ridge)?;
                for o in 0..p {
                    for j in 0..q {
                        flat[(o * c + i) * q + j] = th[(j, o)];
                    }
                }
            }
        }
        LsMethod::Global => {
            let a = DMatrix::from_fn(n, c * q, |k, col| {
                let (i, j) = (col / q, col % q);
                let xv = if j < d { x[(k, j)] } else { 1.0 };
                wbar[(k, i)] * xv
            });
            let pen: Vec<bool> = (0..c * q).map(|col| col % q != d).collect();
            let th = solve_ls(&a, y, opts.ridge, &pen)?;
            for o in 0..p {
                for col in 0..c * q {
                    flat[o * c * q + col] = th[(col, o)];
                }
            }
        }
    }
    Ok(TsModel::from_flat(antecedent.clone(), p, flat))
}

/// y = A x + b by (ridge) LS on the rows of (x, y).
pub fn fit_affine(x: &DMatrix<f64>, y: &DMatrix<f64>, ridge: f64) -> Result<AffineModel> {
    let w = vec![1.0; x.nrows()];
    let th = weighted_affine_ls(x, &w, y, ridge)?;
    let coefs = (0..y.ncols())
        .map(|o| th.column(o).iter().copied().collect())
        .collect();
    AffineModel::new(coefs)
}
