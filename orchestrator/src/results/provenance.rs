//! Where a run came from, recorded in `run.json` so a result can be traced
//! to the build, machine and command that made it.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Build, machine and command of a run (`run.json`'s `provenance`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// `git rev-parse HEAD` of the checkout the binary was built from
    /// (null when built without git).
    pub git_commit: Option<String>,
    /// The full command line, program first.
    pub command_line: Vec<String>,
    /// How the orchestrator reached the agents (`local`, `threads`,
    /// `processes`; one process per robot for the last).
    pub transport: String,
    /// `--set` overrides applied to the scenario, in order (its resolved
    /// text is `run.json`'s `scenario`).
    pub overrides: Vec<String>,
    /// Host name of the machine.
    pub host: String,
    /// Online CPU cores of the machine.
    pub cores: usize,
    /// Versions: `swarm-ppl`, and `iceoryx2`, `rapier2d` from Cargo.lock
    /// at build time.
    pub versions: BTreeMap<String, String>,
}

impl Provenance {
    /// This process's provenance for a run on `transport` with `overrides`.
    pub fn here(transport: &str, overrides: &[String]) -> Self {
        let mut versions = BTreeMap::new();
        versions.insert(
            "swarm-ppl".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        );
        for pair in env!("SWARM_PPL_DEP_VERSIONS").split(',') {
            if let Some((name, v)) = pair.split_once('=') {
                versions.insert(name.to_string(), v.to_string());
            }
        }
        let commit = env!("SWARM_PPL_GIT_COMMIT");
        Provenance {
            git_commit: (!commit.is_empty()).then(|| commit.to_string()),
            command_line: std::env::args().collect(),
            transport: transport.to_string(),
            overrides: overrides.to_vec(),
            host: host_name(),
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            versions,
        }
    }
}

/// The machine's host name ("" when the OS does not say).
pub(super) fn host_name() -> String {
    let mut buf = [0u8; 256];
    // SAFETY: the buffer is valid for its length; gethostname writes at
    // most that many bytes.
    let rc = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) };
    if rc != 0 {
        return String::new();
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    String::from_utf8_lossy(&buf[..end]).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_the_build_and_the_machine() {
        let p = Provenance::here("threads", &["learning.epsilon=0.3".to_string()]);
        assert_eq!(p.transport, "threads");
        assert_eq!(p.overrides, ["learning.epsilon=0.3"]);
        assert!(p.cores >= 1);
        assert!(!p.command_line.is_empty());
        assert_eq!(p.versions["iceoryx2"].split('.').count(), 3);
        assert_eq!(p.versions["rapier2d"].split('.').count(), 3);
        if let Some(c) = &p.git_commit {
            assert_eq!(c.len(), 40, "{c}");
        }
    }
}
