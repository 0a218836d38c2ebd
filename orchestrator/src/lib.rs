//! The orchestrator of swarm-ppl: hosts the physics world, steps it, feeds
//! the agents their sensors and applies their motors, runs the ES, plays
//! the expert and fits the RankSVM.
//!
//! `main` is thin: it parses the [`cli::Cli`] and calls [`run`] with a
//! [`Shutdown`] it sets on Ctrl-C.

// A command's output goes through `stdout::line`, whose closed pipe is an
// error `main` can branch on; `println!` would panic instead.
#![deny(clippy::print_stdout)]

pub mod bench;
pub mod cli;
pub mod commands;
pub mod demonstrator;
pub mod flags;
mod iox;
pub mod logging;
pub mod plotting;
pub mod progress;
pub mod results;
pub mod runner;
pub mod shutdown;
mod stdout;
pub mod teach;
pub mod telemetry;
#[cfg(feature = "test-support")]
pub mod test_support;
pub mod transport;
pub mod watch;
pub mod world;

pub use shutdown::Shutdown;

use anyhow::Result;
use cli::{Cli, Command, RankCommand, ScenarioCommand};
use swarm_ppl_shared::ErrorKind;

/// Exit status of a run stopped by Ctrl-C / SIGTERM (128 + SIGINT, as
/// shells report it), so scripts can tell an interrupt from a failure.
pub const EXIT_INTERRUPTED: u8 = 130;

/// Did `e` come from a requested shutdown ([`ErrorKind::Interrupted`]
/// anywhere in its chain) rather than a failure?
pub fn is_interrupted(e: &anyhow::Error) -> bool {
    e.chain().any(|cause| {
        cause
            .downcast_ref::<swarm_ppl_shared::Error>()
            .is_some_and(|e| e.kind() == ErrorKind::Interrupted)
    })
}

/// Expert calls of the default experiment (small enough for a first try).
pub const DEFAULT_QUERIES: usize = 20;

/// Run what the command line asks for.
pub fn run(cli: Cli, shutdown: Shutdown) -> Result<()> {
    logging::init(cli.log_format, cli.log_file.as_deref(), cli.verbose)?;
    if cli.command.as_ref().is_some_and(stops_at_once) {
        shutdown.stop_at_once();
    }
    match cli.command {
        None => default_experiment(&shutdown),
        Some(Command::Run(args)) => commands::run::execute(&args, &shutdown),
        Some(Command::Rank(RankCommand::Fit(args))) => commands::rank::fit(&args, &shutdown),
        Some(Command::Enumerate(cmd)) => commands::enumerate::enumerate(cmd.args),
        Some(Command::Scenario(ScenarioCommand::Check(args))) => commands::scenario::check(args),
        Some(Command::Render(args)) => commands::render::render(args),
        Some(Command::Sweep(args)) => commands::sweep::execute(&args, &shutdown),
        Some(Command::Merge(args)) => commands::merge::execute(&args),
        Some(Command::Plot(args)) => commands::plot::execute(&args),
        Some(Command::Bench(args)) => commands::bench::execute(&args, &shutdown),
        Some(Command::Watch(args)) => commands::watch::execute(&args),
        Some(Command::Logs(args)) => commands::logs::execute(&args),
        Some(Command::Export(args)) => commands::export::execute(&args),
        Some(Command::Teach(args)) => commands::teach::execute(&args, &shutdown),
    }
}

/// Commands with nothing to finish or keep when a signal comes (no agents,
/// no results directory being written): a signal ends them at once, exit
/// 130, rather than each of their loops checking the flag.
fn stops_at_once(command: &Command) -> bool {
    matches!(
        command,
        Command::Scenario(ScenarioCommand::Check(_))
            | Command::Render(_)
            | Command::Plot(_)
            | Command::Enumerate(_)
            | Command::Logs(_)
    )
}

/// The default experiment: PPL_BvR on the embedded two-robot task, two
/// robot-agent processes, results under `results/default`.
fn default_experiment(shutdown: &Shutdown) -> Result<()> {
    use runner::{load_scenario, run_one, RunRequest};
    use transport::TransportKind;
    let loaded = load_scenario(None, None, &[])?;
    let dir = std::path::PathBuf::from("results/default");
    results::create_dir(&dir)?;
    let _owner = results::OutputLock::exclusive(&dir)?;
    // Before the bar starts: a line printed beside it would tear it.
    eprintln!(
"swarm-ppl: PPL_BvR on the two-robot task ({} expert calls, one robot-agent process per robot)",
        DEFAULT_QUERIES
);
    let req = RunRequest {
        loaded: &loaded,
        algorithm: swarm_ppl_shared::ppl::Algorithm::PplBvr,
        seed: 1,
        queries: DEFAULT_QUERIES,
        dir: dir.clone(),
        transport: TransportKind::Processes,
        progress: Some(progress::Progress::start(1, DEFAULT_QUERIES as u64)),
        telemetry: Default::default(),
    };
    let summary = run_one(&req, shutdown)?;
    drop(req);
    crate::stdout::line(format_args!("results in {}/ (calls.csv, archive.jsonl, summary.json): best return {} after {} expert calls",
        dir.display(),
        summary.final_best_return.unwrap_or(f64::NAN),
        summary.expert_calls))?;
    Ok(())
}
