//! FCM-based Takagi-Sugeno identification of a static map x -> y (genfis3 / Babuska).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::fcm::{fcm, FcmOptions, FcmResult};
use crate::least_squares::{estimate_consequents, ExactPoint, LsOptions};
use crate::membership::{Antecedent, WidthOptions};
use crate::ts::TsModel;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClusterSpace {
    /// Cluster [x y] together (genfis3, Babuska's product space): clusters follow the shape of
    /// the map, not only the input density. MF centres are the x part of the cluster centres.
    Product,
    /// Cluster x only.
    Input,
}

#[derive(Debug, Clone, PartialEq)]
pub struct TsFitOptions {
    /// `fcm.clusters` is the number of rules.
    pub fcm: FcmOptions,
    pub cluster_space: ClusterSpace,
    pub width: WidthOptions,
    pub ls: LsOptions,
}

impl TsFitOptions {
    /// Product-space FCM with FcmOptions::new(rules), genfis3 widths, local LS without ridge.
    pub fn new(rules: usize) -> Self {
        Self {
            fcm: FcmOptions::new(rules),
            cluster_space: ClusterSpace::Product,
            width: WidthOptions::default(),
            ls: LsOptions::default(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct TsFit {
    pub model: TsModel,
    /// The clustering the antecedents came from (check `fcm.collapse`).
    pub fcm: FcmResult,
}

/// Fits a TS model y ~ f(x) on rows of x (N x n) and y (N x p), reproducing `through` exactly
/// if given. Scale the columns first (see `Normaliser`): FCM distances mix all columns.
pub fn fit_ts(
    x: &DMatrix<f64>,
    y: &DMatrix<f64>,
    opts: &TsFitOptions,
    through: Option<&ExactPoint>,
) -> Result<TsFit> {
    if x.nrows() != y.nrows() {
        return Err(Error::Dimension(format!(
            "x has {} rows, y {}",
            x.nrows(),
            y.nrows()
        )));
    }
    let n_in = x.ncols();
    let res = match opts.cluster_space {
        ClusterSpace::Input => fcm(x, &opts.fcm)?,
        ClusterSpace::Product => {
            let mut z = DMatrix::zeros(x.nrows(), n_in + y.ncols());
            z.columns_mut(0, n_in).copy_from(x);
            z.columns_mut(n_in, y.ncols()).copy_from(y);
            fcm(&z, &opts.fcm)?
        }
    };
    let centres_x = res.centres.columns(0, n_in).into_owned();
    let ant = Antecedent::from_clusters(x, &res.memberships, &centres_x, opts.fcm.m, &opts.width)?;
    let model = estimate_consequents(&ant, x, y, &opts.ls, through)?;
    Ok(TsFit { model, fcm: res })
}
