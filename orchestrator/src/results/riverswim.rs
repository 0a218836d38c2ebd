//! The 2-D RiverSwim experiment's `ALG/run-XXX.csv`: one row per expert
//! call, `call,true_return,best_so_far,alpha,optimal_a,optimal_b` (`alpha`
//! is α_t after the call, empty for Novelty-Search; the flags are 0/1).

use super::csv_fields::{curve_record, flag01, read_flag01, read_rows, writer};
use anyhow::Result;
use serde::Deserialize;
use std::path::Path;
use swarm_ppl_shared::riverswim::experiment;

curve_record! {
/// One row of a 2-D RiverSwim run file (`alpha` is empty for
/// Novelty-Search).
pub struct RiverSwimCallRecord {
    /// Optimal under definition A (DESIGN §7).
    #[serde(serialize_with = "flag01", deserialize_with = "read_flag01")]
    pub optimal_a: bool,
    /// Optimal under definition B.
    #[serde(serialize_with = "flag01", deserialize_with = "read_flag01")]
    pub optimal_b: bool,
}
}

impl RiverSwimCallRecord {
    /// The header of a run file.
    pub const HEADER: [&'static str; 6] = [
        "call",
        "true_return",
        "best_so_far",
        "alpha",
        "optimal_a",
        "optimal_b",
    ];
}

impl From<&experiment::CallRecord> for RiverSwimCallRecord {
    fn from(c: &experiment::CallRecord) -> Self {
        RiverSwimCallRecord {
            call: c.call,
            true_return: c.true_return,
            best_so_far: c.best_so_far,
            alpha: c.alpha,
            optimal_a: c.optimal_a,
            optimal_b: c.optimal_b,
        }
    }
}

/// The bytes of one run's file.
pub fn riverswim_csv(record: &experiment::RunRecord) -> Result<Vec<u8>> {
    let mut w = writer(Vec::new());
    w.write_record(RiverSwimCallRecord::HEADER)?;
    for c in &record.calls {
        w.serialize(RiverSwimCallRecord::from(c))?;
    }
    Ok(w.into_inner().map_err(|e| e.into_error())?)
}

/// Every row of a run file.
pub fn read_riverswim_calls(path: &Path) -> Result<Vec<RiverSwimCallRecord>> {
    read_rows(path)
}

/// The fields of a 2-D RiverSwim experiment's `ALG/summary.json` a reader
/// needs to know each run's seed (the file is written from
/// `experiment::Summary`; the other fields are ignored here).
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
pub struct RiverSwimExperimentHead {
    /// The experiment's seed.
    pub seed: u64,
    /// Its runs; run k's seed is `run_seed(seed, k, runs)`.
    pub runs: usize,
}

impl RiverSwimExperimentHead {
    /// Read `ALG/summary.json`.
    pub fn read(alg_dir: &Path) -> Result<Self> {
        let path = alg_dir.join("summary.json");
        let bytes = std::fs::read(&path).map_err(|e| swarm_ppl_shared::Error::io(&path, e))?;
        serde_json::from_slice(&bytes)
            .map_err(|e| anyhow::anyhow!("{}: not a 2-D RiverSwim summary: {e}", path.display()))
    }

    /// The seed of run `index`.
    pub fn run_seed(&self, index: usize) -> u64 {
        swarm_ppl_shared::rng::run_seed(self.seed, index, self.runs)
    }
}

#[cfg(test)]
mod tests {
    use super::super::csv_fields::serde_header;
    use super::*;

    #[test]
    fn the_header_is_the_serde_names() {
        let row = RiverSwimCallRecord {
            call: 1,
            true_return: 2.0,
            best_so_far: 2.0,
            alpha: None,
            optimal_a: false,
            optimal_b: false,
        };
        assert_eq!(serde_header(&row), RiverSwimCallRecord::HEADER);
    }
}
