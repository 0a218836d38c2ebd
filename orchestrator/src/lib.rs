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
    logging::init(cli.log.format, cli.log.file.as_deref(), cli.log.verbose)?;
    stdout::decide(cli.json);
    if cli.command.as_ref().is_some_and(stops_at_once) {
        shutdown.stop_at_once();
    }
    match cli.command {
        None => default_experiment(&shutdown),
        Some(Command::Run(args)) => commands::run::execute(&args, &shutdown),
        Some(Command::Rank(RankCommand::Fit(args))) => commands::rank::fit(&args, &shutdown),
        Some(Command::Enumerate(cmd)) => commands::enumerate::enumerate(cmd.args),
        Some(Command::Scenario(ScenarioCommand::Check(args))) => commands::scenario::check(args),
        Some(Command::Scenario(ScenarioCommand::List(args))) => commands::scenario::list(&args),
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
        Command::Scenario(ScenarioCommand::Check(_) | ScenarioCommand::List(_))
            | Command::Render(_)
            | Command::Plot(_)
            | Command::Enumerate(_)
            | Command::Logs(_)
    )
}

/// Where the default experiment writes: its run is
/// `results/default/ppl-bvr/run-000/`, the layout of every other command.
pub const DEFAULT_OUT: &str = "results/default";

/// The default experiment: `run two-robot --queries 20 --out
/// results/default --force` — PPL_BvR on the embedded two-robot task, one
/// robot-agent process per robot, printed like any `run`. It replaces its
/// own last run (it is the first thing a newcomer runs, again and again).
fn default_experiment(shutdown: &Shutdown) -> Result<()> {
    #[derive(clap::Parser)]
    struct DefaultRun {
        #[command(flatten)]
        args: commands::RunArgs,
    }
    let queries = DEFAULT_QUERIES.to_string();
    let argv = [
        "run",
        "two-robot",
        "--queries",
        &queries,
        "--out",
        DEFAULT_OUT,
        "--force",
    ];
    let args = <DefaultRun as clap::Parser>::try_parse_from(argv)?.args;
    // Before the bar starts: a line printed beside it would tear it.
    eprintln!(
        "swarm-ppl: the default experiment, PPL_BvR on the two-robot task ({DEFAULT_QUERIES} \
         expert calls, one robot-agent process per robot): `swarm-ppl --help` lists the commands"
    );
    commands::run::execute(&args, shutdown)
}
