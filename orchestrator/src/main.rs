//! `swarm-ppl`: parse the command line, install signal handlers, run.

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = orchestrator::cli::Cli::parse();
    let shutdown = orchestrator::Shutdown::new();
    if let Err(e) = shutdown.install_signal_handlers() {
        eprintln!("warning: no Ctrl-C handler ({e}); Ctrl-C will stop without cleanup");
    }
    match orchestrator::run(cli, shutdown) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
