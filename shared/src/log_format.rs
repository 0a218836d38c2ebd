//! How a process writes its log lines: the one definition the orchestrator,
//! its `--log-format` flag, the agents' `--log-format` flag and the
//! transport that passes it on all share. With the `clap` feature it is a
//! `clap::ValueEnum`, so neither binary declares its own copy.

use serde::{Deserialize, Serialize};

/// Output format of a log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum LogFormat {
    /// Human-readable lines.
    #[default]
    Pretty,
    /// One JSON object per line (for machines).
    Json,
}

crate::named_enum! { LogFormat: Pretty = "pretty", Json = "json" }

/// Open the `--log-file` `path` for appending (created if missing): both
/// binaries' `--log-file` open it the same way, so a run's orchestrator
/// and agents can share one file without truncating each other.
pub fn open_log_file(path: &std::path::Path) -> crate::Result<std::fs::File> {
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|e| crate::Error::io(path, e))
}
