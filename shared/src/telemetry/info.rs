//! Where a run's telemetry is: its iceoryx2 domain and service names.

use super::RecordLayout;
use crate::wire::ipc;
use crate::{Error, Result};
use iceoryx2::prelude::Config;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a run's [`TelemetryInfo`] is written: in the run's directory (how
/// a subscriber finds the run's domain) and in the domain's root (how
/// `swarm-ppl watch` lists running runs). It is not in `run.json`, which
/// stays byte-identical across identical runs: the domain is per process.
pub const TELEMETRY_FILE: &str = "telemetry.json";

/// A run's telemetry: enough for a subscriber to open its services.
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
    /// The C layout of every record the services carry
    /// ([`super::record_layouts`]): a reader in another language builds its
    /// structures from these. Empty in files written before they were
    /// added.
    #[serde(default)]
    pub layouts: Vec<RecordLayout>,
}

impl TelemetryInfo {
    /// The iceoryx2 configuration to open the services with.
    pub fn config(&self) -> Result<Config> {
        ipc::config(&self.prefix, &self.root)
    }

    /// The [`TELEMETRY_FILE`] of the run in `run_dir`. Errs naming the
    /// file when it is missing (telemetry off, or the run has not started)
    /// or not a telemetry description.
    pub fn from_run_dir(run_dir: &Path) -> Result<Self> {
        let path = run_dir.join(TELEMETRY_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            Error::io(&path, e).with_hint(
                "the run has not started yet, or was started with --no-telemetry \
                 (see telemetry in its run.json)",
            )
        })?;
        serde_json::from_str(&text).map_err(|e| {
            Error::input(format!(
                "{}: not a telemetry description: {e}",
                path.display()
            ))
        })
    }
}
