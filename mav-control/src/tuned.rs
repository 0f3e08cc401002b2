//! The shipped gains: for every law on every plumbing, the results of the seeded tunes
//! (`tuned.json` at the crate root, written by `cargo run --release -p mav-control --example
//! tune -- --write`), best first. Rank 0 is what [`ControllerConfig::tuned`] and the FMU ship;
//! the other ranks are the other seeds' results, which measure how much a result depends on
//! the tuning seed.

use std::collections::BTreeMap;
use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::controller::ControllerConfig;
use crate::error::ConfigError;
use crate::knob;
use crate::law::{Law, Plumbing};

pub const FORMAT: &str = "fwmav-tuned-gains";
pub const VERSION: u32 = 1;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TunedTable {
    pub format: String,
    pub version: u32,
    /// The command that wrote the table.
    pub command: String,
    /// s, the control step every candidate was flown at.
    pub step: f64,
    /// Evaluations of the training set per seed (first stage).
    pub budget: usize,
    pub seeds: Vec<u64>,
    pub combinations: Vec<TunedCombination>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TunedCombination {
    pub law: Law,
    pub plumbing: Plumbing,
    /// One per seed, lowest training cost first.
    pub runs: Vec<TunedRun>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TunedRun {
    pub seed: u64,
    /// Training cost, m (see [`crate::tuning::cost`]).
    pub cost: f64,
    /// The tuned knobs by path (`pid.kp`); the others keep their defaults.
    pub knobs: BTreeMap<String, f64>,
}

impl TunedTable {
    pub fn parse(text: &str) -> Result<TunedTable, ConfigError> {
        let t: TunedTable =
            serde_json::from_str(text).map_err(|e| ConfigError::TableSyntax(e.to_string()))?;
        if t.format != FORMAT || t.version != VERSION {
            return Err(ConfigError::TableFormat {
                found_format: t.format,
                found_version: t.version,
            });
        }
        for c in &t.combinations {
            for r in &c.runs {
                let mut config = ControllerConfig::untuned(c.law, c.plumbing);
                r.apply(&mut config)?;
                config.validate().map_err(|e| ConfigError::TunedRun {
                    law: c.law,
                    plumbing: c.plumbing,
                    error: Box::new(e),
                })?;
            }
        }
        Ok(t)
    }

    pub fn combination(&self, law: Law, plumbing: Plumbing) -> Option<&TunedCombination> {
        self.combinations
            .iter()
            .find(|c| c.law == law && c.plumbing == plumbing)
    }

    /// The `rank`-th best run of a combination.
    pub fn run(&self, law: Law, plumbing: Plumbing, rank: usize) -> Option<&TunedRun> {
        self.combination(law, plumbing)?.runs.get(rank)
    }
}

impl TunedRun {
    pub fn apply(&self, config: &mut ControllerConfig) -> Result<(), ConfigError> {
        for (path, &v) in &self.knobs {
            (knob::by_path(path)?.set)(config, v);
        }
        Ok(())
    }
}

static SHIPPED: LazyLock<Result<TunedTable, ConfigError>> =
    LazyLock::new(|| TunedTable::parse(include_str!("../tuned.json")));

/// The table compiled into the crate. A test keeps it parseable and complete; were it not,
/// every configuration would fall back to the untuned starting point.
pub fn shipped() -> Result<&'static TunedTable, &'static ConfigError> {
    SHIPPED.as_ref()
}

/// The control step the shipped gains were tuned at, s.
pub fn tuned_step() -> f64 {
    shipped().map_or(0.01, |t| t.step)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_table_tunes_every_law_on_every_plumbing_with_every_seed() {
        let table = shipped().expect("tuned.json parses");
        assert!(table.seeds.len() >= 4, "seeds {:?}", table.seeds);
        for &law in Law::ALL {
            for &plumbing in Plumbing::ALL {
                let c = table
                    .combination(law, plumbing)
                    .unwrap_or_else(|| panic!("{law}/{plumbing} is not in tuned.json"));
                let mut seeds: Vec<u64> = c.runs.iter().map(|r| r.seed).collect();
                seeds.sort_unstable();
                let mut want = table.seeds.clone();
                want.sort_unstable();
                assert_eq!(seeds, want, "{law}/{plumbing}: one run per seed");
                assert!(
                    c.runs.windows(2).all(|w| w[0].cost <= w[1].cost),
                    "{law}/{plumbing}: runs sorted by cost"
                );
                // The shipped gains are the tune's, not the starting point's.
                let shipped = ControllerConfig::tuned(law, plumbing);
                assert_ne!(
                    shipped,
                    ControllerConfig::untuned(law, plumbing),
                    "{law}/{plumbing}"
                );
            }
        }
    }
}
