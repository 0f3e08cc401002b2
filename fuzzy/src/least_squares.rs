//! Consequent estimation for affine TS rules (Babuska's product-space method).
//!
//! Every problem is solved as min ||A theta - b||^2 + ridge ||theta without biases||^2 by
//! Householder QR of A followed by an SVD of the small R factor; singular values below
//! max(sv) * max(rows, cols) * eps count as zero, so rank-deficient problems (a rule that
//! never fires, collinear regressors) get the minimum-norm solution instead of an error.
//!
//! Prior knowledge of one point of the map (an equilibrium) enters as an equality constraint
//! (Babuska, Fuzzy Modeling for Control, 1998, ch. 5): the fit is the least-squares solution
//! among those that reproduce that point exactly. Where the point depends on parameters the
//! data leaves undetermined (the null space of H = A^T A + ridge P) it moves only those, at
//! no cost; otherwise the unconstrained solution moves along H^+ g, so the directions the data
//! pins down move least.

use nalgebra::{DMatrix, DVector, Dyn, SVD};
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

/// A point the fitted map must reproduce exactly: y(x) = y.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactPoint {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl ExactPoint {
    fn check(&self, inputs: usize, outputs: usize) -> Result<()> {
        if self.x.len() != inputs || self.y.len() != outputs {
            return Err(Error::Dimension(format!(
                "exact point has {} inputs and {} outputs, the map {inputs} and {outputs}",
                self.x.len(),
                self.y.len()
            )));
        }
        check_finite("exact point", &self.x)?;
        check_finite("exact point", &self.y)
    }

    /// [x 1]: the affine regressor at the point.
    fn affine_row(&self) -> impl Iterator<Item = f64> + '_ {
        self.x.iter().copied().chain(std::iter::once(1.0))
    }
}

/// The QR-reduced problem: the SVD of R (R^T R = A^T A + ridge P), Q^T b and the rank cutoff.
struct Reduced {
    svd: SVD<f64, Dyn, Dyn>,
    qtb: DMatrix<f64>,
    cutoff: f64,
}

impl Reduced {
    fn new(a: &DMatrix<f64>, b: &DMatrix<f64>, ridge: f64, penalised: &[bool]) -> Result<Self> {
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
        let cutoff = svd.singular_values.max() * (total.max(cols) as f64) * f64::EPSILON;
        Ok(Self { svd, qtb, cutoff })
    }

    fn solve(&self) -> Result<DMatrix<f64>> {
        let theta = self
            .svd
            .solve(&self.qtb, self.cutoff)
            .map_err(|e| Error::Numerical(format!("least squares: {e}")))?;
        if theta.iter().any(|v| !v.is_finite()) {
            return Err(Error::Numerical(
                "least-squares solution is not finite".into(),
            ));
        }
        Ok(theta)
    }

    /// How this problem's solution can move to meet a constraint g^T theta = y.
    fn direction(&self, g: DVector<f64>) -> Direction {
        let v_t = self.svd.v_t.as_ref().expect("SVD computed with V");
        let kept = |s: f64| s > self.cutoff;
        let mut c = v_t * &g;
        let mut on_range = c.clone();
        for ((ci, ri), &s) in c
            .iter_mut()
            .zip(on_range.iter_mut())
            .zip(self.svd.singular_values.iter())
        {
            *ci = if kept(s) { *ci / (s * s) } else { 0.0 };
            if !kept(s) {
                *ri = 0.0;
            }
        }
        let mut free = &g - v_t.tr_mul(&on_range);
        // What is left of g on the range is rounding; a real null-space part is O(|g|).
        if free.norm() <= 1e-8 * g.norm() {
            free.fill(0.0);
        }
        Direction {
            costly: v_t.tr_mul(&c),
            free,
            g,
        }
    }
}

/// The moves of one problem's solution that change the point's prediction g^T theta:
/// `costly` = H^+ g, the least-cost move within what the data determines, and `free`, the
/// part of g in the null space of H, which changes the prediction at no cost.
struct Direction {
    g: DVector<f64>,
    costly: DVector<f64>,
    free: DVector<f64>,
}

/// Solves min ||a theta - b||^2 + ridge * sum over `penalised` columns of theta^2.
pub fn solve_ls(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    ridge: f64,
    penalised: &[bool],
) -> Result<DMatrix<f64>> {
    Reduced::new(a, b, ridge, penalised)?.solve()
}

/// Moves the problems' solutions `thetas` (coupled only through the constraint) by the least
/// costly amount that makes sum g^T theta = y in every output column: the Lagrange solution,
/// or, where the point depends on undetermined parameters, a move of those alone.
fn impose(thetas: &mut [DMatrix<f64>], directions: &[Direction], y: &[f64]) -> Result<()> {
    let free: f64 = directions.iter().map(|d| d.free.norm_squared()).sum();
    let reach: f64 = directions.iter().map(|d| d.g.dot(&d.costly)).sum();
    for (o, &target) in y.iter().enumerate() {
        let miss: f64 = thetas
            .iter()
            .zip(directions)
            .map(|(th, d)| d.g.dot(&th.column(o)))
            .sum::<f64>()
            - target;
        let (step, along): (f64, fn(&Direction) -> &DVector<f64>) = if free > 0.0 {
            (-miss / free, |d| &d.free)
        } else if reach > 0.0 {
            (-miss / reach, |d| &d.costly)
        } else if miss == 0.0 {
            continue;
        } else {
            return Err(Error::InvalidData(
                "the exact point cannot be imposed: no parameter moves its prediction".into(),
            ));
        };
        for (th, d) in thetas.iter_mut().zip(directions) {
            th.column_mut(o).axpy(step, along(d), 1.0);
        }
    }
    if thetas
        .iter()
        .flat_map(|th| th.iter())
        .any(|v| !v.is_finite())
    {
        return Err(Error::Numerical(
            "the solution through the exact point is not finite".into(),
        ));
    }
    Ok(())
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

/// The weighted affine design sqrt(w) [x 1], targets sqrt(w) y, and which columns the ridge
/// penalises (the slopes, not the bias).
fn weighted_affine_design(
    x: &DMatrix<f64>,
    w: &[f64],
    y: &DMatrix<f64>,
    ridge: f64,
) -> Result<Reduced> {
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
    Reduced::new(&a, &b, ridge, &pen)
}

/// Weighted affine LS: theta ((n+1) x p, last row = bias) minimising
/// sum_k w_k ||y_k - [x_k 1] theta||^2 + ridge ||slopes||^2.
pub fn weighted_affine_ls(
    x: &DMatrix<f64>,
    w: &[f64],
    y: &DMatrix<f64>,
    ridge: f64,
) -> Result<DMatrix<f64>> {
    weighted_affine_design(x, w, y, ridge)?.solve()
}

/// Consequents of a TS model with the given antecedents fitted to (x, y), N x n and N x p.
/// The weights are the model's own normalised firing strengths, so the fitted model is the
/// one that inference evaluates. With `through`, the model reproduces that point exactly.
pub fn estimate_consequents(
    antecedent: &Antecedent,
    x: &DMatrix<f64>,
    y: &DMatrix<f64>,
    opts: &LsOptions,
    through: Option<&ExactPoint>,
) -> Result<TsModel> {
    check_xy(x, y)?;
    let (n, d) = x.shape();
    let c = antecedent.n_rules();
    let p = y.ncols();
    if let Some(point) = through {
        point.check(d, p)?;
    }
    let wbar = antecedent.normalised_strengths_matrix(x)?;
    let q = d + 1;
    // One problem per rule (local) or one for all rules (global); stacked in order, their
    // solutions' rows are rule 0's q coefficients, then rule 1's, and so on.
    let problems = match opts.method {
        LsMethod::Local => (0..c)
            .map(|i| {
                let w: Vec<f64> = wbar.column(i).iter().copied().collect();
                weighted_affine_design(x, &w, y, opts.ridge)
            })
            .collect::<Result<Vec<_>>>()?,
        LsMethod::Global => {
            let a = DMatrix::from_fn(n, c * q, |k, col| {
                let (i, j) = (col / q, col % q);
                let xv = if j < d { x[(k, j)] } else { 1.0 };
                wbar[(k, i)] * xv
            });
            let pen: Vec<bool> = (0..c * q).map(|col| col % q != d).collect();
            vec![Reduced::new(&a, y, opts.ridge, &pen)?]
        }
    };
    let mut thetas = problems
        .iter()
        .map(Reduced::solve)
        .collect::<Result<Vec<_>>>()?;
    if let Some(point) = through {
        // The point's prediction is sum_i wbar_i(x) [x 1] theta_i.
        let mut w = vec![0.0; c];
        antecedent.normalised_strengths(&point.x, &mut w);
        let row: Vec<f64> = point.affine_row().collect();
        let g_rows = |first_rule: usize, rows: usize| {
            DVector::from_fn(rows, |r, _| {
                let r = first_rule * q + r;
                w[r / q] * row[r % q]
            })
        };
        let directions: Vec<Direction> = problems
            .iter()
            .zip(&thetas)
            .enumerate()
            .map(|(k, (problem, th))| problem.direction(g_rows(k, th.nrows())))
            .collect();
        impose(&mut thetas, &directions, &point.y)?;
    }
    let mut flat = Vec::with_capacity(p * c * q);
    for o in 0..p {
        for th in &thetas {
            flat.extend(th.column(o).iter());
        }
    }
    Ok(TsModel::from_flat(antecedent.clone(), p, flat))
}

/// y = A x + b by (ridge) LS on the rows of (x, y); with `through`, the line through that point.
pub fn fit_affine(
    x: &DMatrix<f64>,
    y: &DMatrix<f64>,
    ridge: f64,
    through: Option<&ExactPoint>,
) -> Result<AffineModel> {
    if let Some(point) = through {
        point.check(x.ncols(), y.ncols())?;
    }
    let w = vec![1.0; x.nrows()];
    let problem = weighted_affine_design(x, &w, y, ridge)?;
    let mut th = [problem.solve()?];
    if let Some(point) = through {
        let g = DVector::from_iterator(x.ncols() + 1, point.affine_row());
        impose(&mut th, &[problem.direction(g)], &point.y)?;
    }
    let [th] = th;
    let coefs = (0..y.ncols())
        .map(|o| th.column(o).iter().copied().collect())
        .collect();
    AffineModel::new(coefs)
}
