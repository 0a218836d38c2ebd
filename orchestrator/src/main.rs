//! `swarm-ppl`: parse the command line, install signal handlers, run.

use std::process::ExitCode;

fn main() -> ExitCode {
    // Started as an agent by an orchestrator that found no `robot-agent`
    // binary (e.g. after `cargo run -p orchestrator`, which builds only this
    // package): be that agent process.
    if std::env::var_os(orchestrator::runner::AS_AGENT_ENV).is_some() {
        let args = <robot_agent::Args as clap::Parser>::parse();
        return robot_agent::main_with(args, robot_agent::signals::install_shutdown_flag());
    }
    let cli = orchestrator::cli::parse();
    let shutdown = orchestrator::Shutdown::new();
    if let Err(e) = shutdown.install_signal_handlers() {
        eprintln!("warning: no Ctrl-C handler ({e}); Ctrl-C will stop without cleanup");
    }
    // Every command stopped by a signal exits 130 (README), whether it
    // returned an interrupt, another error on its way out, or `Ok` with its
    // work cut short (`bench`, `teach --review`).
    let interrupted = ExitCode::from(orchestrator::EXIT_INTERRUPTED);
    match orchestrator::run(cli, shutdown.clone()) {
        Ok(()) if shutdown.signalled() => interrupted,
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if orchestrator::is_interrupted(&e) || shutdown.signalled() {
                interrupted
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

/// Did `e` come from writing to a closed pipe (`swarm-ppl … | head -1`)?
/// A reader that stops reading is not an error: the output it wanted was
/// written. Commands print through `stdout::line` (or a locked stdout), so
/// the closed pipe comes back here as an error of kind `BrokenPipe`.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            || c.downcast_ref::<swarm_ppl_shared::Error>()
                .is_some_and(|e| e.io_kind() == Some(std::io::ErrorKind::BrokenPipe))
    })
}
