//! `swarm-ppl run TARGET …`: TARGET is a scenario file, or `riverswim2d`.

use super::riverswim::{AlphaRuleArg, CConventionArg, RiverSwimAlgorithm, RiverSwimRunArgs};
use super::run::{load_scenario, parse_algorithm, run_one, run_seed, RunRequest, TransportKind};
use crate::shutdown::Shutdown;
use anyhow::Result;
use std::path::PathBuf;

/// Arguments of `run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// A scenario TOML file, or `riverswim2d`.
    pub target: String,
    /// ppl-bvr, ppl-param, expert-only, novelty or ppl-noinit.
    #[arg(long, default_value = "ppl-bvr")]
    pub algorithm: String,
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
    /// Run the agents in this process (one thread per agent) instead of
    /// one robot-agent process per robot.
    #[arg(long)]
    pub in_process: bool,
    /// The transport explicitly (overrides --in-process).
    #[arg(long, value_enum)]
    pub transport: Option<TransportKind>,
    /// Robots (swarm scenarios).
    #[arg(long)]
    pub robots: Option<usize>,
    /// riverswim2d only: no exploration term (α ≡ 0).
    #[arg(long)]
    pub no_exploration: bool,
    /// riverswim2d only: when α grows.
    #[arg(long, value_enum, default_value = "beats-all")]
    pub alpha_rule: AlphaRuleArg,
    /// riverswim2d only: how C is scaled.
    #[arg(long, value_enum, default_value = "svmrank")]
    pub c_convention: CConventionArg,
    /// riverswim2d only: C of problem (P).
    #[arg(long, default_value_t = swarm_ppl_shared::rank::DEFAULT_C)]
    pub c: f64,
    /// riverswim2d only: relative duality gap at which each RankSVM fit stops.
    #[arg(long, default_value_t = swarm_ppl_shared::rank::DEFAULT_TOLERANCE)]
    pub rank_tolerance: f64,
    /// riverswim2d only: worker threads (the output does not depend on it).
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
}

/// Expert calls of a robot run when `--queries` is not given.
pub const DEFAULT_ROBOT_QUERIES: usize = 40;

impl RunArgs {
    /// The transport these flags ask for.
    pub fn transport(&self) -> TransportKind {
        TransportKind::from_flags(self.transport, self.in_process)
    }
}

/// Execute `run`.
pub fn execute(args: &RunArgs, shutdown: &Shutdown) -> Result<()> {
    if args.target == "riverswim2d" {
        return super::riverswim::run(riverswim_args(args)?);
    }
    let algorithm = parse_algorithm(&args.algorithm)?;
    let loaded = load_scenario(Some(std::path::Path::new(&args.target)), args.robots)?;
    for index in 0..args.runs {
        let dir = if args.runs == 1 {
            args.out.clone()
        } else {
            args.out.join(format!("run-{index:03}"))
        };
        let req = RunRequest {
            loaded: &loaded,
            algorithm,
            seed: run_seed(args.seed, index, args.runs),
            queries: args.queries.unwrap_or(DEFAULT_ROBOT_QUERIES),
            dir,
            transport: args.transport(),
            calls: None,
        };
        let summary = run_one(&req, shutdown)?;
        println!(
            "{}",
            serde_json::to_string(&serde_json::json!({ "dir": req.dir, "summary": summary }))?
        );
    }
    Ok(())
}

/// The 2-D RiverSwim experiment's arguments from `run riverswim2d …`.
fn riverswim_args(args: &RunArgs) -> Result<RiverSwimRunArgs> {
    use clap::ValueEnum;
    let algorithm = RiverSwimAlgorithm::from_str(&args.algorithm, true).map_err(|_| {
        anyhow::anyhow!(
            "riverswim2d has no algorithm {:?}; accepted: ppl-bvr, novelty, ppl-noinit",
            args.algorithm
        )
    })?;
    Ok(RiverSwimRunArgs {
        algorithm,
        no_exploration: args.no_exploration,
        alpha_rule: args.alpha_rule,
        c_convention: args.c_convention,
        c: args.c,
        rank_tolerance: args.rank_tolerance,
        runs: args.runs,
        queries: args
            .queries
            .unwrap_or(swarm_ppl_shared::riverswim::experiment::DEFAULT_QUERIES),
        seed: args.seed,
        out: args.out.clone(),
        threads: args.threads,
    })
}
