//! Where a run's telemetry is: its iceoryx2 domain and service names.

use crate::wire::ipc;
use crate::{Error, Result};
use iceoryx2::prelude::Config;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The file in a telemetry domain's root that names the run it belongs to
/// (how `swarm-ppl watch` lists running runs).
pub const TELEMETRY_FILE: &str = "telemetry.json";

/// A run's telemetry: enough for a subscriber to open its services. Kept
/// in `run.json` under `telemetry` and in the domain's [`TELEMETRY_FILE`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TelemetryInfo {
    /// The iceoryx2 domain's name (also the owner's pid and start time).
    pub domain: String,
    /// Its `global.prefix`.
    pub prefix: String,
    /// Its root path (`global.root_path`).
    pub root: PathBuf,
    /// The per-call service.
    pub calls_service: String,
    /// The pose service.
    pub poses_service: String,
    /// The event service.
    pub events_service: String,
    /// A pose sample every this many world steps (0: at most every
    /// [`TelemetryInfo::min_interval_ms`]).
    pub pose_every: u32,
    /// Least time between pose samples when `pose_every` is 0, ms.
    pub min_interval_ms: u32,
    /// The run's directory.
    pub run_dir: PathBuf,
}

impl TelemetryInfo {
    /// The iceoryx2 configuration to open the services with.
    pub fn config(&self) -> Result<Config> {
        ipc::config(&self.prefix, &self.root)
    }

    /// The `telemetry` entry of `run_dir/run.json`. Errs naming the file
    /// when it is missing, not JSON, or was written without telemetry.
    pub fn from_run_dir(run_dir: &Path) -> Result<Self> {
        let path = run_dir.join("run.json");
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        let json: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| Error::input(format!("{}: not JSON: {e}", path.display())))?;
        let entry = json.get("telemetry").filter(|t| !t.is_null()).ok_or_else(|| {
            Error::input(format!(
                "{}: no telemetry (the run was started with --no-telemetry, or by an older swarm-ppl)",
                path.display()
            ))
        })?;
        serde_json::from_value(entry.clone())
            .map_err(|e| Error::input(format!("{}: field telemetry: {e}", path.display())))
    }
}
