//! The command line the orchestrator gives an agent.

use crate::fault::Fault;
use clap::Parser;
use std::path::PathBuf;
pub use swarm_ppl_shared::log_format::LogFormat;

/// One robot's agent: runs its policy net, its own BvR clustering and its
/// own self-assessment, in lockstep with the orchestrator over iceoryx2.
/// Started by `swarm-ppl`; not meant to be run by hand.
#[derive(Debug, Clone, Parser)]
#[command(name = "robot-agent", version)]
pub struct Args {
    /// Agent index (the robot).
    #[arg(long)]
    pub agent: u32,
    /// Incarnation: 0 for the first process of this agent, +1 per respawn.
    #[arg(long, default_value_t = 0)]
    pub incarnation: u32,
    /// The run's iceoryx2 prefix.
    #[arg(long)]
    pub prefix: String,
    /// The run's iceoryx2 root directory.
    #[arg(long)]
    pub root: PathBuf,
    /// Pid of the orchestrator; the agent exits when it is gone.
    #[arg(long)]
    pub parent_pid: u32,
    /// Log to this file (appending) instead of stderr.
    #[arg(long)]
    pub log_file: Option<PathBuf>,
    /// Log format.
    #[arg(long, value_enum, default_value_t = LogFormat::Pretty)]
    pub log_format: LogFormat,
    /// The orchestrator's `-v` count: the log level when `RUST_LOG` is
    /// not set (0: `info` to a file, `warn` to stderr; 1 `info`; 2
    /// `debug`; 3 `trace`).
    #[arg(long, default_value_t = 0)]
    pub verbose: u8,
}

/// What [`crate::run`] needs.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Agent index.
    pub agent: u32,
    /// Incarnation.
    pub incarnation: u32,
    /// iceoryx2 prefix of the run.
    pub prefix: String,
    /// iceoryx2 root of the run.
    pub root: PathBuf,
    /// The orchestrator's pid.
    pub parent_pid: u32,
    /// A fault to inject (tests only).
    pub fault: Option<Fault>,
}

impl Args {
    /// The run configuration, with the fault named by the environment.
    pub fn run_config(&self) -> anyhow::Result<RunConfig> {
        Ok(RunConfig {
            agent: self.agent,
            incarnation: self.incarnation,
            prefix: self.prefix.clone(),
            root: self.root.clone(),
            parent_pid: self.parent_pid,
            fault: Fault::from_env()?,
        })
    }
}
