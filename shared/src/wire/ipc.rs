//! Where the messages travel: iceoryx2 service names and the per-run
//! iceoryx2 configuration both sides build from the same two strings.
//!
//! Isolation (DESIGN §10): every run has its own iceoryx2 domain — its own
//! `global.prefix` (the names of its shared-memory segments) and its own
//! root path (its node and service files) — so two runs on one machine,
//! or tests running in parallel, never see each other's services.
//!
//! Topology: downstream services are per agent (one publisher, the
//! orchestrator; one subscriber, the agent), upstream services are shared
//! by all agents (N publishers, one subscriber, the orchestrator).

use crate::{Error, Result};
use iceoryx2::prelude::{Config, FileName, SemanticString, ServiceName};

/// Sensor batches to agent `agent` (hot path).
pub fn sensors_service(agent: usize) -> String {
    format!("swarm-ppl/agent/{agent}/sensors")
}

/// Control requests to agent `agent`.
pub fn requests_service(agent: usize) -> String {
    format!("swarm-ppl/agent/{agent}/requests")
}

/// Event that wakes agent `agent` when it parked.
pub fn agent_wake_service(agent: usize) -> String {
    format!("swarm-ppl/agent/{agent}/wake")
}

/// Motor batches of all agents (hot path).
pub const MOTORS_SERVICE: &str = "swarm-ppl/motors";

/// Control replies and notes of all agents.
pub const REPLIES_SERVICE: &str = "swarm-ppl/replies";

/// Event that wakes the orchestrator when it parked.
pub const ORCHESTRATOR_WAKE_SERVICE: &str = "swarm-ppl/wake";

/// Keep iceoryx2's own log to errors unless `IOX2_LOG_LEVEL` says
/// otherwise: its warnings (e.g. while removing a dead node's resources)
/// are expected events here and reported through `tracing` instead.
pub fn quiet_iceoryx_logs() {
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Error);
}

/// The iceoryx2 service name `name`.
pub fn service_name(name: &str) -> Result<ServiceName> {
    ServiceName::new(name)
        .map_err(|e| Error::input(format!("invalid iceoryx2 service name {name:?}: {e:?}")))
}

/// The iceoryx2 configuration of one run: default settings with the run's
/// own `prefix` (a file-name-safe string) and root directory `root`.
pub fn config(prefix: &str, root: &std::path::Path) -> Result<Config> {
    let mut config = Config::default();
    config.global.prefix = FileName::new(prefix.as_bytes()).map_err(|e| {
        Error::input(format!(
            "invalid iceoryx2 prefix {prefix:?} ({e:?}): use letters, digits, '-' and '_'"
        ))
    })?;
    let mut root = root.to_string_lossy().into_owned();
    if !root.ends_with('/') {
        root.push('/');
    }
    let path = iceoryx2::prelude::Path::new(root.as_bytes())
        .map_err(|e| Error::input(format!("invalid iceoryx2 root path {root:?}: {e:?}")))?;
    config.global.set_root_path(&path);
    Ok(config)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_config_are_valid() {
        for a in [0, 7, 63] {
            service_name(&sensors_service(a)).unwrap();
            service_name(&requests_service(a)).unwrap();
            service_name(&agent_wake_service(a)).unwrap();
        }
        service_name(MOTORS_SERVICE).unwrap();
        let c = config("sp12x0_", std::path::Path::new("/tmp/swarm-ppl-test/run")).unwrap();
        assert_eq!(c.global.prefix.as_bytes(), b"sp12x0_");
        assert_eq!(
            c.global.root_path().as_bytes(),
            b"/tmp/swarm-ppl-test/run/".as_slice()
        );
        assert!(config("no/slash", std::path::Path::new("/tmp")).is_err());
    }
}
