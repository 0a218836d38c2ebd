//! `summary.json`: how a run ended. Written last and atomically, so its
//! presence marks a finished run.

use super::file_check::FileCheck;
use super::schema::{read_json, to_json_bytes, unversioned};
use super::AlgorithmName;
use anyhow::Result;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::teacher::NoiseCounts;

/// The end-of-run summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Version of this file's fields ([`super::SCHEMA_VERSION`]).
    #[serde(default = "unversioned")]
    pub schema_version: u32,
    /// The algorithm (a newer build's name kept as written).
    pub algorithm: AlgorithmName,
    /// The scenario's name (absent before schema 2).
    #[serde(default)]
    pub scenario_name: Option<String>,
    /// Run seed.
    pub seed: u64,
    /// Expert calls made.
    pub expert_calls: usize,
    /// First call whose shown policy reached the goal (reach tasks), else null.
    pub expert_calls_to_goal: Option<usize>,
    /// Best true return shown (null when no call was made).
    pub final_best_return: Option<f64>,
    /// States in the robots' tables at the end (summed over robots).
    pub bvr_states: u64,
    /// Robot-steps simulated.
    pub robot_steps: u64,
    /// Robot-steps per second of wall time.
    pub robot_steps_per_second: f64,
    /// Wall time of the run.
    pub wall_seconds: f64,
    /// Expert calls whose RankSVM refit ran out of passes (J_t is then the
    /// solver's last iterate; see the warnings in the log). Absent, and 0,
    /// in files written before the solver had a pass limit.
    #[serde(default)]
    pub rank_fits_at_pass_limit: usize,
    /// Why the run ended before its budget of expert calls (the ES
    /// diverged), or null when it made them all (absent in older files).
    #[serde(default)]
    pub stopped_early: Option<String>,
    /// What the scripted expert's noise did (DESIGN §6): absent for the
    /// honest expert and a person, so their files are as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<NoiseCounts>,
    /// Questions the expert was asked at each call, in call order (entry
    /// k is call k + 1): the teacher's count, [`Teacher::asked`]. Absent in
    /// runs made before it was recorded (those plot against calls only).
    /// Here and not in `calls.csv`, whose bytes the published results and
    /// the golden files pin.
    ///
    /// [`Teacher::asked`]: swarm_ppl_shared::teacher::Teacher::asked
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub questions_per_call: Option<Vec<usize>>,
    /// Size, lines and SHA-256 of each deterministic file (`calls.csv`,
    /// `archive.jsonl`), checked by every reader (`integrity.rs`); absent
    /// before schema 3.
    #[serde(default)]
    pub files: BTreeMap<String, FileCheck>,
}

impl RunSummary {
    /// `DIR/summary.json`.
    pub fn path(dir: &Path) -> PathBuf {
        dir.join("summary.json")
    }

    /// Is there a finished run in `dir`?
    pub fn exists(dir: &Path) -> bool {
        Self::path(dir).is_file()
    }

    /// Write `DIR/summary.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        super::write_atomic(&Self::path(dir), &to_json_bytes(self)?)
    }

    /// Read `DIR/summary.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        read_json(&Self::path(dir), |s: &Self| s.schema_version)
    }
}
