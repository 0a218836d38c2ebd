//! `robot-agent`: one robot of a swarm-ppl run, started by the orchestrator.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = robot_agent::Args::parse();
    let shutdown = robot_agent::signals::install_shutdown_flag();
    robot_agent::main_with(args, shutdown)
}
