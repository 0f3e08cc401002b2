//! Fit measures, per output column.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

fn mean(a: &[f64]) -> f64 {
    a.iter().sum::<f64>() / a.len() as f64
}

/// Population variance (ddof = 0).
fn var(a: &[f64]) -> f64 {
    let m = mean(a);
    a.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / a.len() as f64
}

fn check(y: &[f64], yhat: &[f64]) -> Result<()> {
    if y.len() != yhat.len() || y.is_empty() {
        return Err(Error::Dimension(format!(
            "measured has {} samples, predicted {}",
            y.len(),
            yhat.len()
        )));
    }
    Ok(())
}

/// sqrt(mean((y - yhat)^2))
pub fn rmse(y: &[f64], yhat: &[f64]) -> Result<f64> {
    check(y, yhat)?;
    let s: f64 = y.iter().zip(yhat).map(|(a, b)| (a - b) * (a - b)).sum();
    Ok((s / y.len() as f64).sqrt())
}

/// rmse / std(y), std of the measured signal (ddof = 0). NaN when y is constant.
pub fn nrmse(y: &[f64], yhat: &[f64]) -> Result<f64> {
    let r = rmse(y, yhat)?;
    let sd = var(y).sqrt();
    Ok(if sd > 0.0 { r / sd } else { f64::NAN })
}

/// Variance accounted for, (1 - var(y - yhat) / var(y)) * 100 %. A constant offset does not
/// lower it (it compares variances, not mean squares). NaN when y is constant.
pub fn vaf(y: &[f64], yhat: &[f64]) -> Result<f64> {
    check(y, yhat)?;
    let vy = var(y);
    let e: Vec<f64> = y.iter().zip(yhat).map(|(a, b)| a - b).collect();
    Ok(if vy > 0.0 {
        (1.0 - var(&e) / vy) * 100.0
    } else {
        f64::NAN
    })
}

/// The three measures for every output column; `None` where undefined (constant measured signal).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub samples: usize,
    pub rmse: Vec<Option<f64>>,
    /// rmse divided by the std of the measured signal.
    pub nrmse: Vec<Option<f64>>,
    /// Percent.
    pub vaf: Vec<Option<f64>>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl Metrics {
    /// Measures of `yhat` against `y` (both N x p) over rows `from..`.
    pub fn compute(y: &DMatrix<f64>, yhat: &DMatrix<f64>, from: usize) -> Result<Self> {
        if y.shape() != yhat.shape() {
            return Err(Error::Dimension(format!(
                "measured is {:?}, predicted {:?}",
                y.shape(),
                yhat.shape()
            )));
        }
        if from >= y.nrows() {
            return Err(Error::InvalidData(format!(
                "no samples to score: start {from} of {}",
                y.nrows()
            )));
        }
        let p = y.ncols();
        let mut m = Metrics {
            samples: y.nrows() - from,
            rmse: Vec::with_capacity(p),
            nrmse: Vec::with_capacity(p),
            vaf: Vec::with_capacity(p),
        };
        for o in 0..p {
            let a: Vec<f64> = y.column(o).iter().skip(from).copied().collect();
            let b: Vec<f64> = yhat.column(o).iter().skip(from).copied().collect();
            m.rmse.push(finite(rmse(&a, &b)?));
            m.nrmse.push(finite(nrmse(&a, &b)?));
            m.vaf.push(finite(vaf(&a, &b)?));
        }
        Ok(m)
    }

    /// Smallest VAF over the outputs (None if any is undefined).
    pub fn min_vaf(&self) -> Option<f64> {
        self.vaf
            .iter()
            .try_fold(f64::INFINITY, |acc, v| v.map(|x| acc.min(x)))
    }
}
