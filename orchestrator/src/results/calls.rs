//! `calls.csv` (deterministic: one row per expert call) and `timing.csv`
//! (its wall times), one record type each.

use super::csv_fields::{curve_record, display_f64, display_opt_f64, read_rows};
use anyhow::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;
use swarm_ppl_shared::ppl;

curve_record! {
/// One row of `calls.csv`: what the learner's [`ppl::CallRecord`] holds
/// that the same seed reproduces (no times).
pub struct CallRecord {
    /// σ of the ES after this call.
    #[serde(serialize_with = "display_f64")]
    pub sigma: f64,
    /// States in the robots' tables (summed over robots).
    pub bvr_states: u64,
    /// Robot-steps simulated since the run began.
    pub robot_steps: u64,
    /// Objective of (P) after the refit (empty without a refit).
    #[serde(serialize_with = "display_opt_f64")]
    pub fit_objective: Option<f64>,
    /// Pairs in (P) after the refit.
    pub pairs: usize,
}
}

impl CallRecord {
    /// The header of `calls.csv`: the field names, in order.
    pub const HEADER: [&'static str; 9] = [
        "call",
        "true_return",
        "best_so_far",
        "alpha",
        "sigma",
        "bvr_states",
        "robot_steps",
        "fit_objective",
        "pairs",
    ];
}

impl From<&ppl::CallRecord> for CallRecord {
    fn from(r: &ppl::CallRecord) -> Self {
        CallRecord {
            call: r.call,
            true_return: r.true_return,
            best_so_far: r.best_so_far,
            alpha: r.alpha,
            sigma: r.sigma,
            bvr_states: r.bvr_states,
            robot_steps: r.robot_steps,
            fit_objective: r.fit_objective,
            pairs: r.pairs,
        }
    }
}

/// One row of `timing.csv`. Its column names carry their units; the wall
/// time's column says it is cumulative (schema 3; before, `wall_seconds`,
/// the same values, which is still read).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimingRecord {
    /// Expert call number (1-based).
    pub call: usize,
    /// Seconds since the run began, at the end of this call (cumulative).
    #[serde(
        rename = "wall_seconds_cumulative",
        alias = "wall_seconds",
        serialize_with = "display_f64"
    )]
    pub wall_seconds: f64,
    /// Seconds the RankSVM refit of this call took (this call only).
    #[serde(serialize_with = "display_f64")]
    pub fit_seconds: f64,
}

impl TimingRecord {
    /// The header of `timing.csv`.
    pub const HEADER: [&'static str; 3] = ["call", "wall_seconds_cumulative", "fit_seconds"];
}

impl From<&ppl::CallRecord> for TimingRecord {
    fn from(r: &ppl::CallRecord) -> Self {
        TimingRecord {
            call: r.call,
            wall_seconds: r.wall_seconds,
            fit_seconds: r.fit_seconds,
        }
    }
}

/// Every row of a `calls.csv`.
pub fn read_calls(path: &Path) -> Result<Vec<CallRecord>> {
    read_rows(path)
}

/// Every row of a `timing.csv`.
pub fn read_timing(path: &Path) -> Result<Vec<TimingRecord>> {
    read_rows(path)
}

#[cfg(test)]
mod tests {
    use super::super::csv_fields::serde_header;
    use super::*;

    /// `HEADER` (written first, so an empty file has one) and the names
    /// serde writes and reads are one definition: a rename in one place
    /// and not the other fails here.
    #[test]
    fn headers_are_the_serde_names() {
        let call = CallRecord {
            call: 1,
            true_return: 0.0,
            best_so_far: 0.0,
            alpha: None,
            sigma: 1.0,
            bvr_states: 0,
            robot_steps: 0,
            fit_objective: None,
            pairs: 0,
        };
        assert_eq!(serde_header(&call), CallRecord::HEADER);
        let timing = TimingRecord {
            call: 1,
            wall_seconds: 0.5,
            fit_seconds: 0.1,
        };
        assert_eq!(serde_header(&timing), TimingRecord::HEADER);
    }
}
