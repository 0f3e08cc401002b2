//! Takagi-Sugeno inference with first-order (affine) consequents:
//! y_o(x) = sum_i wbar_i(x) (a_oi . x + b_oi), wbar the normalised firing strengths.
//! MIMO = one MISO model per output over shared antecedents.

use nalgebra::DMatrix;

use crate::error::{check_finite, Error, Result};
use crate::membership::Antecedent;

#[derive(Debug, Clone, PartialEq)]
pub struct TsModel {
    pub antecedent: Antecedent,
    n_outputs: usize,
    /// [output][rule][a_1 .. a_n, b], flattened.
    consequents: Vec<f64>,
}

impl TsModel {
    /// `consequents[o][i]` = [a_1, ..., a_n, b] of output o in rule i (n = antecedent inputs).
    pub fn new(antecedent: Antecedent, consequents: Vec<Vec<Vec<f64>>>) -> Result<Self> {
        let (r, n) = (antecedent.n_rules(), antecedent.n_inputs());
        if consequents.is_empty()
            || consequents
                .iter()
                .any(|o| o.len() != r || o.iter().any(|t| t.len() != n + 1))
        {
            return Err(Error::Dimension(format!(
                "consequents must be [outputs >= 1][{r} rules][{} coefficients]",
                n + 1
            )));
        }
        let n_outputs = consequents.len();
        let flat: Vec<f64> = consequents.into_iter().flatten().flatten().collect();
        check_finite("consequents", &flat)?;
        Ok(Self {
            antecedent,
            n_outputs,
            consequents: flat,
        })
    }

    pub(crate) fn from_flat(antecedent: Antecedent, n_outputs: usize, flat: Vec<f64>) -> Self {
        debug_assert_eq!(
            flat.len(),
            n_outputs * antecedent.n_rules() * (antecedent.n_inputs() + 1)
        );
        Self {
            antecedent,
            n_outputs,
            consequents: flat,
        }
    }

    pub fn n_inputs(&self) -> usize {
        self.antecedent.n_inputs()
    }

    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    pub fn n_rules(&self) -> usize {
        self.antecedent.n_rules()
    }

    /// [a_1, ..., a_n, b] of output `o` in rule `rule`.
    pub fn consequent(&self, o: usize, rule: usize) -> &[f64] {
        let p = self.n_inputs() + 1;
        let start = (o * self.n_rules() + rule) * p;
        &self.consequents[start..start + p]
    }

    /// Flattened `[output][rule][a_1 .. a_n, b]`, for online tuning.
    pub fn consequents_mut(&mut self) -> &mut [f64] {
        &mut self.consequents
    }

    pub fn consequents_nested(&self) -> Vec<Vec<Vec<f64>>> {
        (0..self.n_outputs)
            .map(|o| {
                (0..self.n_rules())
                    .map(|i| self.consequent(o, i).to_vec())
                    .collect()
            })
            .collect()
    }

    /// Outputs for input `x` into `out` (len n_outputs); `wbar` is scratch of len n_rules and
    /// holds the normalised firing strengths afterwards. Does not allocate.
    pub fn eval_into(&self, x: &[f64], wbar: &mut [f64], out: &mut [f64]) {
        let n = self.n_inputs();
        self.antecedent.normalised_strengths(x, wbar);
        for (o, yo) in out.iter_mut().enumerate().take(self.n_outputs) {
            let mut acc = 0.0;
            for (i, &w) in wbar.iter().enumerate().take(self.n_rules()) {
                let th = self.consequent(o, i);
                let local: f64 = th[..n].iter().zip(x).map(|(a, b)| a * b).sum::<f64>() + th[n];
                acc += w * local;
            }
            *yo = acc;
        }
    }

    pub fn eval(&self, x: &[f64]) -> Result<Vec<f64>> {
        if x.len() != self.n_inputs() {
            return Err(Error::Dimension(format!(
                "model has {} inputs, got {}",
                self.n_inputs(),
                x.len()
            )));
        }
        let mut w = vec![0.0; self.n_rules()];
        let mut out = vec![0.0; self.n_outputs];
        self.eval_into(x, &mut w, &mut out);
        Ok(out)
    }

    /// Outputs (N x n_outputs) for the rows of `x` (N x n_inputs).
    pub fn predict(&self, x: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        predict_rows(
            x,
            self.n_inputs(),
            self.n_outputs,
            self.n_rules(),
            |r, w, o| self.eval_into(r, w, o),
        )
    }
}

/// y = A x + b: the ARX baseline, equivalent to a TS model with a single rule.
#[derive(Debug, Clone, PartialEq)]
pub struct AffineModel {
    n_inputs: usize,
    n_outputs: usize,
    /// [output][a_1 .. a_n, b], flattened.
    coefficients: Vec<f64>,
}

impl AffineModel {
    /// `coefficients[o]` = [a_1, ..., a_n, b].
    pub fn new(coefficients: Vec<Vec<f64>>) -> Result<Self> {
        let n_outputs = coefficients.len();
        let p = coefficients.first().map_or(0, Vec::len);
        if n_outputs == 0 || p < 1 || coefficients.iter().any(|c| c.len() != p) {
            return Err(Error::Dimension(
                "affine coefficients must be [outputs >= 1][inputs + 1]".into(),
            ));
        }
        let flat = coefficients.concat();
        check_finite("affine coefficients", &flat)?;
        Ok(Self {
            n_inputs: p - 1,
            n_outputs,
            coefficients: flat,
        })
    }

    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    pub fn n_outputs(&self) -> usize {
        self.n_outputs
    }

    /// [a_1, ..., a_n, b] of output `o`.
    pub fn coefficients(&self, o: usize) -> &[f64] {
        let p = self.n_inputs + 1;
        &self.coefficients[o * p..(o + 1) * p]
    }

    pub fn coefficients_nested(&self) -> Vec<Vec<f64>> {
        (0..self.n_outputs)
            .map(|o| self.coefficients(o).to_vec())
            .collect()
    }

    pub fn eval_into(&self, x: &[f64], out: &mut [f64]) {
        let n = self.n_inputs;
        for (o, yo) in out.iter_mut().enumerate().take(self.n_outputs) {
            let th = self.coefficients(o);
            *yo = th[..n].iter().zip(x).map(|(a, b)| a * b).sum::<f64>() + th[n];
        }
    }

    pub fn predict(&self, x: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        predict_rows(x, self.n_inputs, self.n_outputs, 0, |r, _, o| {
            self.eval_into(r, o)
        })
    }
}

/// The static map inside a dynamic model.
#[derive(Debug, Clone, PartialEq)]
pub enum StaticMap {
    Ts(TsModel),
    Affine(AffineModel),
}

impl StaticMap {
    pub fn n_inputs(&self) -> usize {
        match self {
            StaticMap::Ts(m) => m.n_inputs(),
            StaticMap::Affine(m) => m.n_inputs(),
        }
    }

    pub fn n_outputs(&self) -> usize {
        match self {
            StaticMap::Ts(m) => m.n_outputs(),
            StaticMap::Affine(m) => m.n_outputs(),
        }
    }

    /// Scratch length `eval_into` needs.
    pub fn scratch_len(&self) -> usize {
        match self {
            StaticMap::Ts(m) => m.n_rules(),
            StaticMap::Affine(_) => 0,
        }
    }

    pub fn eval_into(&self, x: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        match self {
            StaticMap::Ts(m) => m.eval_into(x, scratch, out),
            StaticMap::Affine(m) => m.eval_into(x, out),
        }
    }

    pub fn predict(&self, x: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        match self {
            StaticMap::Ts(m) => m.predict(x),
            StaticMap::Affine(m) => m.predict(x),
        }
    }
}

fn predict_rows(
    x: &DMatrix<f64>,
    n_in: usize,
    n_out: usize,
    scratch: usize,
    mut f: impl FnMut(&[f64], &mut [f64], &mut [f64]),
) -> Result<DMatrix<f64>> {
    if x.ncols() != n_in {
        return Err(Error::Dimension(format!(
            "model has {n_in} inputs, data {}",
            x.ncols()
        )));
    }
    let mut out = DMatrix::zeros(x.nrows(), n_out);
    let mut row = vec![0.0; n_in];
    let mut w = vec![0.0; scratch];
    let mut y = vec![0.0; n_out];
    for k in 0..x.nrows() {
        for (j, r) in row.iter_mut().enumerate() {
            *r = x[(k, j)];
        }
        f(&row, &mut w, &mut y);
        for (o, &v) in y.iter().enumerate() {
            out[(k, o)] = v;
        }
    }
    Ok(out)
}
