//! Find the runs that publish telemetry on this machine: every domain
//! under the iceoryx2 directory with a [`TELEMETRY_FILE`] and a live node.

use iceoryx2::prelude::*;
use std::path::Path;
use swarm_ppl_shared::telemetry::{TelemetryInfo, TELEMETRY_FILE};

/// The telemetry of every running run under `ipc_dir`, by domain name.
pub fn running_runs(ipc_dir: &Path) -> Vec<TelemetryInfo> {
    let Ok(entries) = std::fs::read_dir(ipc_dir) else {
        return Vec::new();
    };
    let mut runs: Vec<TelemetryInfo> = entries
        .flatten()
        .filter_map(|e| {
            let text = std::fs::read_to_string(e.path().join(TELEMETRY_FILE)).ok()?;
            let info: TelemetryInfo = serde_json::from_str(&text).ok()?;
            has_live_node(&info).then_some(info)
        })
        .collect();
    runs.sort_by(|a, b| a.domain.cmp(&b.domain));
    runs
}

/// Whether a node of the domain is alive (the run's own publisher node).
pub fn has_live_node(info: &TelemetryInfo) -> bool {
    let Ok(config) = info.config() else {
        return false;
    };
    let mut alive = false;
    let _ = Node::<ipc::Service>::list(&config, |state| {
        if let NodeState::Alive(_) = state {
            alive = true;
            return CallbackProgression::Stop;
        }
        CallbackProgression::Continue
    });
    alive
}
