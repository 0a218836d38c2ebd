//! `swarm-ppl run TARGET …`: TARGET is a scenario file, or `riverswim2d`.

use super::riverswim::RiverSwimOptions;
use crate::cli::values::{parse_algorithm, AgentFlags};
use crate::runner::riverswim::RiverSwimRequest;
use crate::runner::{load_scenario, run_one, run_seed, RunRequest, RunTarget};
use crate::shutdown::Shutdown;
use anyhow::Result;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::ppl::Algorithm;

/// Arguments of `run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// A scenario TOML file, or `riverswim2d`.
    pub target: RunTarget,
    /// ppl-bvr, ppl-param, expert-only, novelty or ppl-noinit.
    #[arg(long, default_value = "ppl-bvr", value_parser = parse_algorithm)]
    pub algorithm: Algorithm,
    /// The seed: same seed, same numbers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Expert calls per run (default: 40 on a scenario, 100 on riverswim2d).
    #[arg(long)]
    pub queries: Option<usize>,
    /// Independent runs (seeds derived from --seed).
    #[arg(long, default_value_t = 1)]
    pub runs: usize,
    /// Output directory.
    #[arg(long, default_value = "results/run")]
    pub out: PathBuf,
    /// Where the agents run, and how many robots.
    #[command(flatten)]
    pub agents: AgentFlags,
    /// Live telemetry.
    #[command(flatten)]
    pub telemetry: crate::telemetry::TelemetryFlags,
    /// riverswim2d only: the learner's settings.
    #[command(flatten, next_help_heading = "riverswim2d only")]
    pub riverswim: RiverSwimOptions,
}

/// Expert calls of a robot run when `--queries` is not given.
pub const DEFAULT_ROBOT_QUERIES: usize = 40;

/// Execute `run`.
pub fn execute(args: &RunArgs, shutdown: &Shutdown) -> Result<()> {
    match &args.target {
        RunTarget::RiverSwim2d => super::riverswim::run(&riverswim_request(args)),
        RunTarget::Scenario(path) => run_scenario(args, path, shutdown),
    }
}

/// `--runs` runs of a robot scenario, one line of JSON per run.
fn run_scenario(args: &RunArgs, path: &Path, shutdown: &Shutdown) -> Result<()> {
    let loaded = load_scenario(Some(path), args.agents.robots)?;
    for index in 0..args.runs {
        let dir = if args.runs == 1 {
            args.out.clone()
        } else {
            args.out.join(format!("run-{index:03}"))
        };
        let req = RunRequest {
            loaded: &loaded,
            algorithm: args.algorithm,
            seed: run_seed(args.seed, index, args.runs),
            queries: args.queries.unwrap_or(DEFAULT_ROBOT_QUERIES),
            dir,
            transport: args.agents.transport_kind(),
            calls: None,
            telemetry: args.telemetry.clone(),
        };
        let summary = run_one(&req, shutdown)?;
        println!(
            "{}",
            serde_json::to_string(&serde_json::json!({ "dir": req.dir, "summary": summary }))?
        );
    }
    Ok(())
}

/// The 2-D RiverSwim experiment `run riverswim2d …` asks for.
pub fn riverswim_request(args: &RunArgs) -> RiverSwimRequest {
    args.riverswim.request(
        args.algorithm,
        args.queries
            .unwrap_or(swarm_ppl_shared::riverswim::experiment::DEFAULT_QUERIES),
        args.runs,
        args.seed,
        args.out.clone(),
    )
}
