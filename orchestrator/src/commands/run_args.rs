//! `swarm-ppl run TARGET …`: TARGET is a scenario file, or `riverswim2d`.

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
    /// Expert calls per run.
    #[arg(long, default_value_t = 40)]
    pub queries: usize,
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
    /// RiverSwim only: the options of the 2-D RiverSwim experiment.
    #[command(flatten)]
    pub riverswim: super::riverswim::RiverSwimOptions,
}

impl RunArgs {
    /// The transport these flags ask for.
    pub fn transport(&self) -> TransportKind {
        match (self.transport, self.in_process) {
            (Some(t), _) => t,
            (None, true) => TransportKind::Threads,
            (None, false) => TransportKind::Processes,
        }
    }
}

/// Execute `run`.
pub fn execute(args: &RunArgs, shutdown: &Shutdown) -> Result<()> {
    if args.target == "riverswim2d" {
        return super::riverswim::run(args);
    }
    let algorithm = parse_algorithm(&args.algorithm)?;
    let loaded = load_scenario(Some(std::path::Path::new(&args.target)), args.robots)?;
    for index in 0..args.runs {
        let dir = if args.runs == 1 { args.out.clone() } else { args.out.join(format!("run-{index:03}")) };
        let req = RunRequest {
            loaded: &loaded,
            algorithm,
            seed: run_seed(args.seed, index, args.runs),
            queries: args.queries,
            dir,
            transport: args.transport(),
            calls: None,
        };
        let summary = run_one(&req, shutdown)?;
        println!("{}", serde_json::to_string(&serde_json::json!({ "dir": req.dir, "summary": summary }))?);
    }
    Ok(())
}
