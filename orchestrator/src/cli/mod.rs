//! The command line (clap). `main` parses it and hands it to [`crate::run`].
//! Each subcommand's arguments live with its command in `commands/`; the
//! values several commands take are declared once in [`crate::flags`].

mod suggest;

use crate::commands;
use clap::{CommandFactory, Parser, Subcommand};
use std::path::PathBuf;
use swarm_ppl_shared::log_format::LogFormat;

/// swarm-ppl: teach simulated robots a behaviour by ranking what they show
/// you (Preference-based Policy Learning).
///
/// With no command, runs the default experiment: two robots learn to
/// explore together from 20 rankings by a scripted expert (PPL_BvR on the
/// embedded two-robot task), results in results/default/ppl-bvr/run-000/.
///
/// At a terminal, commands print a short summary; with --json, or when
/// stdout is not a terminal, one JSON object per line.
#[derive(Debug, Parser)]
#[command(name = "swarm-ppl", version, about, long_about)]
pub struct Cli {
    /// Print results as JSON lines even at a terminal (off a terminal they
    /// always are).
    #[arg(long, global = true, help_heading = "Output")]
    pub json: bool,
    /// Logging (every command).
    #[command(flatten, next_help_heading = "Logging")]
    pub log: LogFlags,
    /// What to do (default: the default experiment).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Where log lines go and how many: every command takes these. Their
/// clap ids are spelled out: a global flag whose id equals a
/// subcommand's argument (`file`, `format`) takes that argument's value
/// (`scenario check FILE` opened FILE as the log file).
#[derive(Debug, Clone, clap::Args)]
pub struct LogFlags {
    /// Log format on stderr (or in --log-file).
    #[arg(id = "log_format", long = "log-format", value_enum, default_value_t = LogFormat::Pretty, global = true)]
    pub format: LogFormat,
    /// Write logs to this file instead of stderr.
    #[arg(id = "log_file", long = "log-file", global = true)]
    pub file: Option<PathBuf>,
    /// More log lines: -v one per expert call (the default off a
    /// terminal), -vv debug. RUST_LOG, when set, decides instead.
    #[arg(id = "log_verbose", short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run an algorithm on a scenario file (or `riverswim2d`).
    Run(commands::RunArgs),
    /// RankSVM tools.
    #[command(subcommand)]
    Rank(RankCommand),
    /// Enumerate a problem's policies (`riverswim2d`).
    Enumerate(EnumerateCommand),
    /// Scenario tools.
    #[command(subcommand)]
    Scenario(ScenarioCommand),
    /// Draw an arena (and a run's best trajectories) to SVG or PNG.
    Render(commands::render::RenderArgs),
    /// Every (algorithm, run) pair of a scenario, J at a time; resumable.
    Sweep(commands::sweep::SweepArgs),
    /// Join the shards of one sweep (`sweep --shard I/N`) into one directory.
    Merge(commands::merge::MergeArgs),
    /// Curves and summary.csv of results directories (any level, overlaid).
    Plot(commands::plot::PlotArgs),
    /// One long, tidy CSV of every run under results directories.
    Export(commands::export::ExportArgs),
    /// Robot-steps/s in-process vs multi-process on the same workload.
    Bench(commands::bench::BenchArgs),
    /// Follow a running run live (or list running runs).
    Watch(commands::watch::WatchArgs),
    /// A run's orchestrator and agent logs merged in time order.
    Logs(commands::logs::LogsArgs),
    /// A person as the expert: rank the robot's demonstrations in a browser.
    Teach(commands::teach::TeachArgs),
}

/// `swarm-ppl rank …`
#[derive(Debug, Subcommand)]
pub enum RankCommand {
    /// Fit a RankSVM on an SVM^rank training file; prints one JSON object.
    Fit(commands::rank::RankFitArgs),
}

/// `swarm-ppl scenario …`
#[derive(Debug, Subcommand)]
pub enum ScenarioCommand {
    /// Validate a scenario file; prints one JSON object.
    Check(commands::scenario::ScenarioCheckArgs),
    /// The scenarios `run NAME` knows (embedded) and those in scenarios/:
    /// task, robots, description.
    List(commands::scenario::ScenarioListArgs),
}

/// Problems `enumerate` knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EnumerableProblem {
    /// The 2-D RiverSwim (DESIGN §7).
    Riverswim2d,
}

/// `swarm-ppl enumerate PROBLEM …`
#[derive(Debug, clap::Args)]
pub struct EnumerateCommand {
    /// The problem.
    #[arg(value_enum)]
    pub problem: EnumerableProblem,
    /// Its options.
    #[command(flatten)]
    pub args: commands::enumerate::EnumerateArgs,
}

/// The command line of this process, or the exit clap's error asks for
/// (help, version, a usage error), with an unknown command answered by
/// the nearest command names (`cli/suggest.rs`) rather than clap's guess.
pub fn parse() -> Cli {
    match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => match suggest::unknown_command(&e, &Cli::command()) {
            Some(text) => {
                eprintln!("{text}");
                std::process::exit(2); // clap's status for a usage error
            }
            None => e.exit(),
        },
    }
}
