//! `run.json`: what a run was asked to do, enough to replay it.

use super::provenance::Provenance;
use super::schema::{read_json, to_json_bytes, unversioned, SCHEMA_VERSION};
use super::AlgorithmName;
use anyhow::Result;
use serde::{Deserialize, Serialize};
use std::path::Path;
use swarm_ppl_shared::ppl::Selection;
use swarm_ppl_shared::teacher::Protocol;

/// A run's `run.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// Version of this file's fields ([`SCHEMA_VERSION`]).
    #[serde(default = "unversioned")]
    pub schema_version: u32,
    /// The swarm-ppl version that made the run.
    pub swarm_ppl_version: String,
    /// The run's seed.
    pub seed: u64,
    /// The algorithm (`ppl-bvr`, …; a newer build's name kept as written).
    pub algorithm: AlgorithmName,
    /// Expert calls asked for.
    pub queries: usize,
    /// How the expert was asked (all-pairs when the file predates
    /// protocols).
    #[serde(default)]
    pub protocol: Protocol,
    /// The scenario's name.
    pub scenario_name: String,
    /// The scenario's TOML text, as given (after `--set` overrides: the
    /// text the run parsed).
    pub scenario: String,
    /// Robots of the run (differs from the scenario's when `--robots`
    /// overrode it).
    pub robots: usize,
    /// Where the run's live telemetry is published (absent with
    /// `--no-telemetry`, and in runs made before telemetry existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub telemetry: Option<TelemetryEntry>,
    /// The scenario as the run used it, every parameter resolved (defaults
    /// filled in, `--set` and `--robots` applied); null in older files.
    #[serde(default)]
    pub parameters: Option<serde_json::Value>,
    /// Build, machine and command line; null in files before schema 2.
    #[serde(default)]
    pub provenance: Option<Provenance>,
}

/// The `telemetry` entry of `run.json`: the service names and the
/// decimation, the same for identical runs; the per-process domain is in
/// the run directory's file named by `domain_in` (docs/TELEMETRY.md).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct TelemetryEntry {
    /// Per-call records.
    pub calls_service: String,
    /// Decimated poses.
    pub poses_service: String,
    /// Run events.
    pub events_service: String,
    /// A pose sample every this many world steps.
    pub pose_every: u32,
    /// At least this many ms between pose samples.
    pub min_interval_ms: u32,
    /// The file of the run directory that names the domain.
    pub domain_in: String,
}

impl RunInfo {
    /// A `run.json` of this build's schema (all-pairs: set `protocol` for
    /// another).
    pub fn new(
        seed: u64,
        algorithm: impl Into<AlgorithmName>,
        queries: usize,
        scenario_name: &str,
        scenario: &str,
        robots: usize,
    ) -> Self {
        RunInfo {
            schema_version: SCHEMA_VERSION,
            swarm_ppl_version: env!("CARGO_PKG_VERSION").to_string(),
            seed,
            algorithm: algorithm.into(),
            queries,
            protocol: Protocol::default(),
            scenario_name: scenario_name.to_string(),
            scenario: scenario.to_string(),
            robots,
            telemetry: None,
            parameters: None,
            provenance: None,
        }
    }

    /// This run.json with the resolved `parameters` and `provenance`.
    pub fn with_provenance(
        mut self,
        parameters: serde_json::Value,
        provenance: Provenance,
    ) -> Self {
        self.parameters = Some(parameters);
        self.provenance = Some(provenance);
        self
    }

    /// The selection rule the run used (DESIGN §13): `learning.selection`
    /// of `parameters`, the default where that leaves it out, which also
    /// holds a `teach --selection` the scenario text does not; None when
    /// the file predates `parameters` (its scenario text says it) or names
    /// a rule this build does not know.
    pub fn selection(&self) -> Option<Selection> {
        let parameters = self.parameters.as_ref()?;
        match parameters.get("learning").and_then(|l| l.get("selection")) {
            None => Some(Selection::default()),
            Some(name) => name.as_str().and_then(Selection::parse),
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
