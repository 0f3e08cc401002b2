//! Per-column scaling, fitted once and stored with a model so the same map is applied to new
//! data and undone on predictions.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite, Error, Result};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NormKind {
    /// (x - mean) / std (population std, ddof = 0).
    ZScore,
    /// (x - min) / (max - min), onto [0, 1].
    MinMax,
    /// No scaling (offset 0, scale 1); keeps the model file shape uniform.
    Identity,
}

/// z = (x - offset) / scale per column. A constant column gets scale 1, so it maps to 0
/// (z-score) or stays at x - min = 0 (min-max) instead of dividing by zero.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Normaliser {
    pub kind: NormKind,
    pub offset: Vec<f64>,
    pub scale: Vec<f64>,
}

impl Normaliser {
    pub fn fit(kind: NormKind, data: &DMatrix<f64>) -> Result<Self> {
        let (n, d) = data.shape();
        if n == 0 || d == 0 {
            return Err(Error::InvalidData(format!(
                "cannot fit a normalisation on {n} x {d} data"
            )));
        }
        check_finite("data to normalise", data.as_slice())?;
        let mut offset = vec![0.0; d];
        let mut scale = vec![1.0; d];
        for j in 0..d {
            let col = data.column(j);
            let (o, s) = match kind {
                NormKind::Identity => (0.0, 1.0),
                NormKind::ZScore => {
                    let mean = col.sum() / n as f64;
                    let var = col.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
                    (mean, var.sqrt())
                }
                NormKind::MinMax => {
                    let lo = col.min();
                    (lo, col.max() - lo)
                }
            };
            offset[j] = o;
            scale[j] = if s > 0.0 && s.is_finite() { s } else { 1.0 };
        }
        Ok(Self {
            kind,
            offset,
            scale,
        })
    }

    pub fn identity(d: usize) -> Self {
        Self {
            kind: NormKind::Identity,
            offset: vec![0.0; d],
            scale: vec![1.0; d],
        }
    }

    pub fn dim(&self) -> usize {
        self.offset.len()
    }

    pub fn apply_value(&self, col: usize, x: f64) -> f64 {
        (x - self.offset[col]) / self.scale[col]
    }

    pub fn invert_value(&self, col: usize, z: f64) -> f64 {
        z * self.scale[col] + self.offset[col]
    }

    pub fn apply_row(&self, x: &[f64], out: &mut [f64]) {
        for (j, (o, &v)) in out.iter_mut().zip(x).enumerate() {
            *o = self.apply_value(j, v);
        }
    }

    pub fn invert_row(&self, z: &[f64], out: &mut [f64]) {
        for (j, (o, &v)) in out.iter_mut().zip(z).enumerate() {
            *o = self.invert_value(j, v);
        }
    }

    pub fn apply(&self, data: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        self.check(data)?;
        Ok(DMatrix::from_fn(data.nrows(), data.ncols(), |k, j| {
            self.apply_value(j, data[(k, j)])
        }))
    }

    pub fn invert(&self, data: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        self.check(data)?;
        Ok(DMatrix::from_fn(data.nrows(), data.ncols(), |k, j| {
            self.invert_value(j, data[(k, j)])
        }))
    }

    fn check(&self, data: &DMatrix<f64>) -> Result<()> {
        if data.ncols() != self.dim() {
            return Err(Error::Dimension(format!(
                "normalisation has {} columns, data {}",
                self.dim(),
                data.ncols()
            )));
        }
        Ok(())
    }

    pub(crate) fn validate(&self, what: &str) -> Result<()> {
        if self.offset.len() != self.scale.len() {
            return Err(Error::Format(format!(
                "{what}: {} offsets but {} scales",
                self.offset.len(),
                self.scale.len()
            )));
        }
        if self
            .offset
            .iter()
            .chain(&self.scale)
            .any(|v| !v.is_finite())
            || self.scale.iter().any(|&s| s <= 0.0)
        {
            return Err(Error::Format(format!(
                "{what}: offsets must be finite and scales finite and > 0"
            )));
        }
        Ok(())
    }
}
