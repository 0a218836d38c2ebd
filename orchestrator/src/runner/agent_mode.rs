//! The agents' processes: the `robot-agent` binary when there is one, else
//! this executable in agent mode.

use anyhow::Result;
use std::path::PathBuf;

/// Set in an agent process's environment when the orchestrator's own
/// executable stands in for a missing `robot-agent` binary (`main` reads it).
pub const AS_AGENT_ENV: &str = "SWARM_PPL_AS_AGENT";

/// Options of the agent processes: the `robot-agent` binary when there is
/// one; otherwise this executable in agent mode ([`AS_AGENT_ENV`]), so
/// `cargo run -p orchestrator` works without building robot-agent first.
/// Either way every robot is its own OS process. A binary named by
/// `SWARM_PPL_AGENT_BIN` that does not exist is an error, never replaced.
pub fn process_options(log_dir: PathBuf) -> Result<crate::transport::ProcessOptions> {
    let mut options = crate::transport::ProcessOptions {
        log_dir: Some(log_dir),
        // JSON lines, like the run's own log: `swarm-ppl logs` merges them.
        log_format: crate::transport::process::LogFormat::Json,
        log_verbosity: crate::logging::verbosity(),
        ..Default::default()
    };
    // A binary named by the environment must be there: falling back to
    // another one would run agents the user did not ask for.
    if std::env::var_os(crate::transport::process::AGENT_BIN_ENV).is_some() {
        crate::transport::process::find_agent_binary(None)?;
    } else if crate::transport::process::find_agent_binary(None).is_err() {
        options.agent_bin = Some(std::env::current_exe()?);
        options.env.push((AS_AGENT_ENV.into(), "1".into()));
        tracing::info!("no robot-agent binary found: the agents run this executable in agent mode");
    }
    Ok(options)
}
