//! Fuzzy C-Means clustering, Gaussian membership functions and Takagi-Sugeno models.
//!
//! Conventions: data matrices are N x d with one sample per row; membership matrices are
//! N x c with rows summing to 1. Models work on normalised data and carry their
//! normalisation.
//!
//! - [`fcm`](mod@fcm): Fuzzy C-Means with restarts, two stopping rules and collapse detection.
//! - [`membership`]: Gaussian MFs, product-AND antecedents, widths from clusters.
//! - [`ts`]: TS inference with affine consequents, and the affine (ARX) map.
//! - [`least_squares`]: local (weighted) and global consequent estimation.
//! - [`identify`]: FCM -> antecedents -> consequents for a static map.
//! - [`narx`]: dynamic NARX/ARX models, one-step and free-run evaluation, a step simulator.
//! - [`model_file`]: the versioned JSON format.

pub mod error;
pub mod fcm;
pub mod identify;
pub mod least_squares;
pub mod membership;
pub mod metrics;
pub mod model_file;
pub mod narx;
pub mod normalise;
pub mod rng;
pub mod ts;

pub use error::{Error, Result};
pub use fcm::{
    fcm, memberships_to_centres, partition_coefficient, Collapse, CollapseCheck,
    CollapseThresholds, FcmOptions, FcmResult, Init, RestartSummary, StopRule,
};
pub use identify::{fit_ts, ClusterSpace, TsFit, TsFitOptions};
pub use least_squares::{
    estimate_consequents, fit_affine, solve_ls, weighted_affine_ls, ExactPoint, LsMethod, LsOptions,
};
pub use membership::{mfs_from_fcm_1d, Antecedent, GaussianMf, WidthMethod, WidthOptions};
pub use metrics::{nrmse, rmse, vaf, Metrics};
pub use model_file::{ClusteringInfo, TrainingInfo, FORMAT_NAME, FORMAT_VERSION};
pub use narx::{
    Evaluation, ModelKind, NarxModel, NarxSimulator, NarxStructure, Prediction, SignalNames,
    SteadyState,
};
pub use normalise::{NormKind, Normaliser};
pub use rng::{restart_seed, SplitMix64};
pub use ts::{AffineModel, StaticMap, TsModel};

/// The examples of README.md, run as doctests so that they stay true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
