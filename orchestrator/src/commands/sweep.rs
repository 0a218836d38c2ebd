//! `swarm-ppl sweep SCENARIO`: every (algorithm, run) pair, J at a time.
//! The flags become a [`SweepRequest`]; planning, resuming, repairing and
//! the worker pool are the runner's ([`crate::runner::sweep`]), what each
//! algorithm's runs were made with is `ALG/sweep.json`
//! ([`crate::results::sweep_manifest`]), `--shard I/N`'s share is
//! [`crate::runner::shard`]; `merge` joins shards made in separate
//! directories.

use crate::flags::{parse_algorithm, RobotRunFlags, DEFAULT_ROBOT_QUERIES};
use crate::results::integrity::Need;
use crate::runner::load_scenario;
use crate::runner::shard::Shard;
use crate::runner::sweep::{sweep, Finished, SweepRequest};
use crate::shutdown::Shutdown;
use anyhow::Result;
use std::path::PathBuf;
use swarm_ppl_shared::ppl::Algorithm;

/// Arguments of `sweep`.
#[derive(Debug, Clone, clap::Args)]
pub struct SweepArgs {
    /// A scenario TOML file.
    pub scenario: PathBuf,
    /// Comma-separated algorithms: ppl-bvr, ppl-param, expert-only, novelty,
    /// ppl-noinit, ppl-bvr-no-exploration, ppl-param-no-exploration (α ≡ 0).
    /// Expert-Only's counting is a scenario key: `--set
    /// expert.counting=per-iteration` (one call per ES iteration) or
    /// per-candidate (the default).
    #[arg(
        long,
        default_value = "ppl-bvr,ppl-param,expert-only,novelty,ppl-noinit"
    )]
    pub algorithms: String,
    /// Runs per algorithm.
    #[arg(long, default_value_t = 41)]
    pub runs: usize,
    /// Expert calls per run.
    #[arg(long, default_value_t = DEFAULT_ROBOT_QUERIES)]
    pub queries: usize,
    /// The sweep's seed; run r's seed derives from it.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Agents, telemetry (of every run) and scenario overrides.
    #[command(flatten)]
    pub robot: RobotRunFlags,
    /// Threads and cluster shards.
    #[command(flatten, next_help_heading = "Spreading the runs")]
    pub spread: Spread,
    /// What to do with the runs already in --out.
    #[command(flatten, next_help_heading = "Runs already made")]
    pub existing: ExistingRuns,
}

/// How a sweep's runs are spread: over threads, and over a cluster's
/// machines.
#[derive(Debug, Clone, clap::Args)]
pub struct Spread {
    /// Runs at once, 1 or more (default: the number of online cores).
    #[arg(long, value_parser = parse_jobs)]
    pub jobs: Option<usize>,
    /// Make only shard I of N of the (algorithm, run) pairs (docs/CLUSTER.md);
    /// shards may share --out or each have their own (then `merge`).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
}

/// `--jobs N`: a whole number of runs at once, 1 or more (was: 0 taken
/// silently as 1).
fn parse_jobs(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) | Err(_) => Err(format!(
            "{text:?}: accepted a whole number of runs at once, 1 or more (default: the \
             number of online cores)"
        )),
        Ok(n) => Ok(n),
    }
}

/// What a sweep started again does with the runs already in its directory.
#[derive(Debug, Clone, clap::Args)]
pub struct ExistingRuns {
    /// Move each broken finished run (files that no longer match its
    /// summary.json, or no summary.json) aside to run-XXX.broken-N/ and
    /// make it again; without it a broken run stops the sweep.
    #[arg(long)]
    pub repair: bool,
    /// Count a run that holds only its published files (calls.csv and
    /// summary.json, as scripts/export-results.sh copies them into
    /// docs/results/) as finished when they match its summary.json: resume
    /// a published sweep on another machine without making its runs again.
    #[arg(long)]
    pub keep_published: bool,
}

impl ExistingRuns {
    /// What the sweep does with them: the files a finished run must hold,
    /// whole, to be skipped, and whether a broken one is made again.
    fn finished(&self) -> Finished {
        let need = if self.keep_published {
            Need::Calls
        } else {
            Need::Whole
        };
        if self.repair {
            Finished::Repair(need)
        } else {
            Finished::Keep(need)
        }
    }
}

/// The algorithms of `--algorithms`, each once.
fn parse_algorithms(list: &str) -> Result<Vec<Algorithm>> {
    let mut algorithms: Vec<Algorithm> = Vec::new();
    for name in list.split(',') {
        let algorithm = parse_algorithm(name.trim()).map_err(anyhow::Error::msg)?;
        if algorithms.contains(&algorithm) {
            return Err(swarm_ppl_shared::Error::input(format!(
                "--algorithms {list}: {algorithm} is given twice (its runs would be made twice \
                 at once, into the same directories)"
            ))
            .with_hint("name each algorithm once")
            .into());
        }
        algorithms.push(algorithm);
    }
    Ok(algorithms)
}

/// Execute `sweep`.
pub fn execute(args: &SweepArgs, shutdown: &Shutdown) -> Result<()> {
    let algorithms = parse_algorithms(&args.algorithms)?;
    let loaded = load_scenario(
        Some(&args.scenario),
        args.robot.agents.robots,
        &args.robot.sets.set,
    )?;
    let req = SweepRequest {
        loaded: &loaded,
        algorithms,
        runs: args.runs,
        queries: args.queries,
        seed: args.seed,
        out: args.out.clone(),
        transport: args.robot.agents.transport_kind(),
        telemetry: args.robot.telemetry.clone(),
        jobs: args.spread.jobs,
        shard: args.spread.shard,
        finished: args.existing.finished(),
    };
    let done = sweep(&req, shutdown)?;
    crate::stdout::line(serde_json::json!({
        "out": args.out,
        "shard": done.shard.to_string(),
        "runs_done": done.runs_done,
        "runs_skipped": done.runs_skipped
    }))?;
    Ok(())
}
