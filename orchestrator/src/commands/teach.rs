//! `swarm-ppl teach SCENARIO`: a person ranks the robot's demonstrations in
//! a browser; `swarm-ppl teach --review DIR` shows a finished run.

use crate::flags::DEFAULT_ROBOT_QUERIES;
use crate::flags::{one_of, parse_algorithm, AgentFlags};
use crate::shutdown::Shutdown;
use crate::teach::session::{review, teach, SessionPlan};
use anyhow::{bail, Result};
use std::net::SocketAddr;
use std::path::PathBuf;
use swarm_ppl_shared::ppl::{Algorithm, Selection};
use swarm_ppl_shared::teacher::Protocol;

/// Arguments of `teach`.
#[derive(Debug, Clone, clap::Args)]
pub struct TeachArgs {
    /// A scenario TOML file (not with --review).
    pub scenario: Option<PathBuf>,
    /// ppl-bvr, ppl-param, expert-only, novelty, ppl-noinit,
    /// ppl-bvr-no-exploration or ppl-param-no-exploration (α ≡ 0).
    #[arg(long, default_value = "ppl-bvr", value_parser = parse_algorithm)]
    pub algorithm: Algorithm,
    /// The seed: same seed and answers, same numbers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Expert calls.
    #[arg(long, default_value_t = DEFAULT_ROBOT_QUERIES)]
    pub queries: usize,
    /// The run directory (answers.jsonl, calls.csv, archive.jsonl, …); the
    /// same command with the same --out resumes an interrupted session.
    #[arg(long, default_value = "results/teach")]
    pub out: PathBuf,
    /// all-pairs, insertion or versus-best (default: the scenario's expert.protocol).
    #[arg(long, value_parser = one_of("protocol", &Protocol::ALL))]
    pub protocol: Option<Protocol>,
    /// Which demonstration the learner shows: ppl, aeus or ensemble
    /// (default: the scenario's learning.selection; DESIGN §13).
    #[arg(long, value_parser = one_of("selection", &Selection::ALL))]
    pub selection: Option<Selection>,
    /// Where the page is served: loopback only unless told otherwise.
    #[arg(long, default_value = "127.0.0.1:7878")]
    pub listen: SocketAddr,
    /// Show a finished run (scripted or taught) instead of teaching.
    #[arg(long, conflicts_with = "scenario")]
    pub review: Option<PathBuf>,
    /// Where the agents run, and how many robots.
    #[command(flatten)]
    pub agents: AgentFlags,
}

/// Execute `teach`.
pub fn execute(args: &TeachArgs, shutdown: &Shutdown) -> Result<()> {
    if let Some(dir) = &args.review {
        return review(dir, args.listen, shutdown);
    }
    let Some(scenario) = args.scenario.clone() else {
        bail!("teach needs a scenario file (or --review DIR for a finished run)");
    };
    let plan = SessionPlan {
        scenario,
        algorithm: args.algorithm,
        seed: args.seed,
        queries: args.queries,
        out: args.out.clone(),
        protocol: args.protocol,
        selection: args.selection,
        listen: args.listen,
        agents: args.agents.clone(),
    };
    teach(&plan, shutdown)
}
