//! One robot of swarm-ppl: runs its policy net, its own BvR clustering and
//! its own self-assessment ([`core::AgentCore`]), answers the orchestrator's
//! requests ([`handle::AgentServer`]), in lockstep with it over iceoryx2
//! shared memory.
//!
//! The orchestrator starts one process per robot (see the orchestrator's
//! `transport::process` and docs/TRANSPORT.md); [`run`] is that process.
//! Its in-process transports (agent threads, the single-thread loop) use
//! [`core`] and [`handle`] from this library, so every transport runs the
//! same agent. Dependencies point one way: orchestrator → robot-agent →
//! swarm-ppl-shared.

pub mod args;
pub mod core;
pub mod fault;
pub mod groups;
pub mod handle;
pub mod logging;
pub mod ports;
mod serve;
pub mod signals;

pub use args::{Args, RunConfig};
pub use serve::{run, HEARTBEAT_INTERVAL};

use std::process::ExitCode;
use std::sync::atomic::AtomicBool;

/// Exit status of an agent that could not start or went wrong.
pub const EXIT_FAILURE: u8 = 2;

/// What `main` does once the arguments are parsed: log, run, exit status.
pub fn main_with(args: Args, shutdown: &AtomicBool) -> ExitCode {
    if let Err(e) = logging::init(args.log_file.as_deref(), args.log_format, args.verbose) {
        eprintln!("robot-agent {}: {e:#}", args.agent);
        return ExitCode::from(EXIT_FAILURE);
    }
    let result = args.run_config().and_then(|config| run(&config, shutdown));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tracing::error_span!("agent", id = args.agent).in_scope(|| tracing::error!("{e:#}"));
            if args.log_file.is_some() {
                eprintln!("robot-agent {}: {e:#}", args.agent);
            }
            ExitCode::from(EXIT_FAILURE)
        }
    }
}
