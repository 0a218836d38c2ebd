//! `swarm-ppl run SCENARIO`: one or more runs of one algorithm on a robot
//! scenario, written under `--out`.

use crate::demonstrator::WorldDemonstrator;
use crate::results::{RunFiles, RunSummary};
use crate::shutdown::Shutdown;
use crate::transport::{Agents, LocalAgents};
use crate::world::World;
use anyhow::{bail, Result};
use std::path::{Path, PathBuf};
use swarm_ppl_shared::agent::AgentConfig;
use swarm_ppl_shared::expert::{Expert, Outcome, EXACT, MAZE_TIE};
use swarm_ppl_shared::ppl::{self, Algorithm, RunSpec};
use swarm_ppl_shared::rng::{derive_seed, Role};
use swarm_ppl_shared::scenario::{RobotScenario, Task};
use swarm_ppl_shared::teacher::Teacher;

/// How the orchestrator reaches the agents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TransportKind {
    /// Agents called in order from the step loop (one thread).
    Local,
    /// One thread per agent.
    Threads,
    /// One `robot-agent` process per robot over iceoryx2 (the default).
    Processes,
}

/// The agent flags `run` and `sweep` share.
#[derive(Debug, Clone, clap::Args)]
pub struct AgentFlags {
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
}

impl AgentFlags {
    /// What `--transport` and `--in-process` ask for together: an explicit
    /// transport wins; `--in-process` means agent threads; the default is
    /// one process per robot.
    pub fn transport_kind(&self) -> TransportKind {
        match (self.transport, self.in_process) {
            (Some(t), _) => t,
            (None, true) => TransportKind::Threads,
            (None, false) => TransportKind::Processes,
        }
    }
}

/// A scenario to run: where it came from and what it says.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The scenario.
    pub scenario: RobotScenario,
    /// Its TOML text (recorded in run.json so a run can be replayed).
    pub text: String,
}

/// Load a scenario file, or the embedded default when `path` is None.
pub fn load_scenario(path: Option<&Path>, robots: Option<usize>) -> Result<LoadedScenario> {
    let (text, origin) = match path {
        Some(p) => (
            std::fs::read_to_string(p).map_err(|e| swarm_ppl_shared::Error::io(p, e))?,
            p.display().to_string(),
        ),
        None => (
            swarm_ppl_shared::scenario::TWO_ROBOT_TOML.to_string(),
            "<embedded two-robot.toml>".to_string(),
        ),
    };
    let mut scenario = swarm_ppl_shared::scenario::parse(&text, &origin)?;
    if let Some(n) = robots {
        scenario = scenario.with_robots(n, &origin)?;
    }
    Ok(LoadedScenario { scenario, text })
}

/// The scripted expert of a task (DESIGN §6).
pub fn expert_for(task: Task) -> Expert {
    match task {
        Task::Maze => MAZE_TIE,
        Task::TwoRobot | Task::Swarm => EXACT,
    }
}

/// One run to make.
#[derive(Debug, Clone)]
pub struct RunRequest<'a> {
    /// The scenario.
    pub loaded: &'a LoadedScenario,
    /// The algorithm.
    pub algorithm: Algorithm,
    /// Its seed.
    pub seed: u64,
    /// Expert calls.
    pub queries: usize,
    /// Output directory of this run.
    pub dir: PathBuf,
    /// Transport to the agents.
    pub transport: TransportKind,
    /// Counts expert calls as they happen (sweep progress), if given.
    pub calls: Option<std::sync::Arc<std::sync::atomic::AtomicU64>>,
}

/// Seed of run `index` of a batch started with `seed` (a single run uses
/// `seed` itself).
pub fn run_seed(seed: u64, index: usize, runs: usize) -> u64 {
    if runs == 1 {
        seed
    } else {
        derive_seed(seed, Role::Sweep, index as u64)
    }
}

/// Make one run and write its files.
pub fn run_one(req: &RunRequest<'_>, shutdown: &Shutdown) -> Result<RunSummary> {
    run_one_with(req, shutdown, None)
}

/// [`run_one`] asking `teacher` (a person, say) instead of the task's
/// scripted expert when one is given.
pub fn run_one_with(
    req: &RunRequest<'_>,
    shutdown: &Shutdown,
    teacher: Option<&mut Teacher>,
) -> Result<RunSummary> {
    let scenario = &req.loaded.scenario;
    let span = tracing::info_span!("run", scenario = %scenario.name, algorithm = %req.algorithm, seed = req.seed);
    let _enter = span.enter();
    let world = World::new(scenario, scenario.lanes)?;
    let config = AgentConfig {
        epsilon: scenario.learning.epsilon,
        horizon: scenario.horizon,
        knn: scenario.learning.knn,
    };
    let robots = world.robots();
    match req.transport {
        TransportKind::Local => drive(
            WorldDemonstrator::new(world, LocalAgents::new(robots, config), req.seed),
            req,
            shutdown,
            teacher,
        ),
        TransportKind::Threads => {
            let agents = crate::transport::ThreadAgents::new(robots, config)?;
            drive(
                WorldDemonstrator::new(world, agents, req.seed),
                req,
                shutdown,
                teacher,
            )
        }
        TransportKind::Processes => {
            let log_dir = req.dir.join("agent-logs");
            crate::results::create_dir(&log_dir)?;
            let options = process_options(log_dir)?;
            let agents =
                crate::transport::ProcessAgents::spawn(robots, config, scenario.lanes, options)?;
            drive(
                WorldDemonstrator::new(world, agents, req.seed),
                req,
                shutdown,
                teacher,
            )
        }
    }
}

fn drive<A: Agents>(
    mut demo: WorldDemonstrator<A>,
    req: &RunRequest<'_>,
    shutdown: &Shutdown,
    teacher: Option<&mut Teacher>,
) -> Result<RunSummary> {
    let scenario = &req.loaded.scenario;
    let spec = RunSpec {
        algorithm: req.algorithm,
        params: scenario.learning,
        queries: req.queries,
        seed: req.seed,
        expert: expert_for(scenario.task),
        protocol: scenario.expert.protocol,
    };
    let mut scripted;
    let teacher = match teacher {
        Some(t) => t,
        None => {
            scripted = Teacher::scripted(spec.expert, spec.protocol);
            &mut scripted
        }
    };
    let run_json = serde_json::json!({
        "swarm_ppl_version": env!("CARGO_PKG_VERSION"),
        "seed": req.seed,
        "algorithm": req.algorithm.name(),
        "queries": req.queries,
        "protocol": spec.protocol.name(),
        "scenario_name": scenario.name,
        "scenario": req.loaded.text,
        "robots": demo.world().robots(),
    });
    let mut files = RunFiles::create(&req.dir, &run_json)?;
    let started = std::time::Instant::now();
    let mut observer =
        |r: &ppl::CallRecord, shown: &ppl::Archived| -> swarm_ppl_shared::Result<()> {
            tracing::info!(
                call = r.call,
                true_return = r.true_return,
                best = r.best_so_far,
                alpha = r.alpha,
                objective = r.fit_objective,
                fit_ms = r.fit_seconds * 1e3,
                pairs = r.pairs,
                "expert call"
            );
            if r.fit_at_pass_limit {
                tracing::warn!(
                    call = r.call,
                    pairs = r.pairs,
                    objective = r.fit_objective,
                    "RankSVM refit ran out of passes before its gap certificate; \
                     going on with its last iterate (counted in summary.json)"
                );
            }
            if let Some(calls) = &req.calls {
                calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            files.record(r, shown).map_err(|e| {
                swarm_ppl_shared::Error::new(swarm_ppl_shared::ErrorKind::Io, format!("{e:#}"))
            })?;
            if shutdown.is_requested() {
                return Err(swarm_ppl_shared::Error::input(format!(
                    "interrupted after expert call {}; results so far are in {}",
                    r.call,
                    req.dir.display()
                )));
            }
            Ok(())
        };
    let result = ppl::run_with(&mut demo, &spec, teacher, &mut observer)?;
    let wall = started.elapsed().as_secs_f64();
    let last = result.records.last();
    let summary = RunSummary {
        algorithm: req.algorithm.name().to_string(),
        seed: req.seed,
        expert_calls: result.records.len(),
        expert_calls_to_goal: result
            .archive
            .iter()
            .find(|a| {
                matches!(
                    a.outcome,
                    Outcome::Reach {
                        arrival: Some(_),
                        ..
                    }
                )
            })
            .map(|a| a.call),
        final_best_return: last.map_or(f64::NAN, |r| r.best_so_far),
        bvr_states: last.map_or(0, |r| r.bvr_states),
        robot_steps: last.map_or(0, |r| r.robot_steps),
        robot_steps_per_second: last.map_or(0.0, |r| r.robot_steps as f64) / wall.max(1e-9),
        wall_seconds: wall,
        rank_fits_at_pass_limit: result
            .records
            .iter()
            .filter(|r| r.fit_at_pass_limit)
            .count(),
        stopped_early: result.stopped_early.clone(),
    };
    if let Some(why) = &result.stopped_early {
        tracing::warn!(
            calls = summary.expert_calls,
            queries = req.queries,
            "run stopped early, its calls so far are kept: {why}"
        );
    }
    files.finish(&summary)?;
    tracing::info!(
        best = summary.final_best_return,
        wall_s = wall,
        "run finished"
    );
    Ok(summary)
}

/// Set in an agent process's environment when the orchestrator's own
/// executable stands in for a missing `robot-agent` binary.
pub const AS_AGENT_ENV: &str = "SWARM_PPL_AS_AGENT";

/// Options of the agent processes: the `robot-agent` binary when there is
/// one; otherwise this executable in agent mode ([`AS_AGENT_ENV`]), so
/// `cargo run -p orchestrator` works without building robot-agent first.
/// Either way every robot is its own OS process.
pub fn process_options(log_dir: PathBuf) -> Result<crate::transport::ProcessOptions> {
    let mut options = crate::transport::ProcessOptions {
        log_dir: Some(log_dir),
        ..Default::default()
    };
    if crate::transport::process::find_agent_binary(None).is_err() {
        options.agent_bin = Some(std::env::current_exe()?);
        options.env.push((AS_AGENT_ENV.into(), "1".into()));
        tracing::info!("no robot-agent binary found: the agents run this executable in agent mode");
    }
    Ok(options)
}

/// Parse an algorithm name with the accepted values in the error.
pub fn parse_algorithm(s: &str) -> Result<Algorithm> {
    match Algorithm::parse(s) {
        Some(a) => Ok(a),
        None => bail!(
            "unknown algorithm {s:?}; accepted: {}",
            Algorithm::ALL
                .iter()
                .map(|a| a.name())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
