//! `swarm-ppl`: parse the command line, install signal handlers, run.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Started as an agent by an orchestrator that found no `robot-agent`
    // binary (e.g. after `cargo run -p orchestrator`, which builds only this
    // package): be that agent process.
    if std::env::var_os(orchestrator::runner::AS_AGENT_ENV).is_some() {
        let args = <robot_agent::Args as clap::Parser>::parse();
        return robot_agent::main_with(args, robot_agent::signals::install_shutdown_flag());
    }
    let cli = orchestrator::cli::Cli::parse();
    let shutdown = orchestrator::Shutdown::new();
    if let Err(e) = shutdown.install_signal_handlers() {
        eprintln!("warning: no Ctrl-C handler ({e}); Ctrl-C will stop without cleanup");
    }
    match orchestrator::run(cli, shutdown) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if orchestrator::is_interrupted(&e) {
                ExitCode::from(orchestrator::EXIT_INTERRUPTED)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}
