//! `run.json`: what a run was asked to do, enough to replay it.

use super::schema::{read_json, to_json_bytes, unversioned, SCHEMA_VERSION};
use anyhow::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;
use swarm_ppl_shared::teacher::Protocol;

/// A run's `run.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunInfo {
    /// Version of this file's fields ([`SCHEMA_VERSION`]).
    #[serde(default = "unversioned")]
    pub schema_version: u32,
    /// The swarm-ppl version that made the run.
    pub swarm_ppl_version: String,
    /// The run's seed.
    pub seed: u64,
    /// The algorithm's name (`ppl-bvr`, …).
    pub algorithm: String,
    /// Expert calls asked for.
    pub queries: usize,
    /// How the expert was asked (all-pairs when the file predates
    /// protocols).
    #[serde(default)]
    pub protocol: Protocol,
    /// The scenario's name.
    pub scenario_name: String,
    /// The scenario's TOML text, as given.
    pub scenario: String,
    /// Robots of the run (differs from the scenario's when `--robots`
    /// overrode it).
    pub robots: usize,
}

impl RunInfo {
    /// A `run.json` of this build's schema (all-pairs: set `protocol` for
    /// another).
    pub fn new(
        seed: u64,
        algorithm: &str,
        queries: usize,
        scenario_name: &str,
        scenario: &str,
        robots: usize,
    ) -> Self {
        RunInfo {
            schema_version: SCHEMA_VERSION,
            swarm_ppl_version: env!("CARGO_PKG_VERSION").to_string(),
            seed,
            algorithm: algorithm.to_string(),
            queries,
            protocol: Protocol::default(),
            scenario_name: scenario_name.to_string(),
            scenario: scenario.to_string(),
            robots,
        }
    }

    /// `DIR/run.json`.
    pub fn path(dir: &Path) -> std::path::PathBuf {
        dir.join("run.json")
    }

    /// Write `DIR/run.json` atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        super::write_atomic(&Self::path(dir), &to_json_bytes(self)?)
    }

    /// Read `DIR/run.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        read_json(&Self::path(dir), |i: &Self| i.schema_version)
    }
}
