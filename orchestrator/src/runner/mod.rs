//! The application layer: what a command asks for, done. Load a scenario
//! once, choose the transport and the scenario's scripted expert (or the
//! teacher given, `teach`'s person), drive the PPL loop and write the run's files through [`crate::results`]; or run the
//! 2-D RiverSwim experiment. The `commands/` turn arguments into these
//! requests and print what comes back.

mod agent_mode;
mod drive;
pub mod overrides;
pub mod pool;
pub mod riverswim;
pub(crate) mod scenario;
pub mod shard;
pub mod sweep;
mod target;

pub use agent_mode::{process_options, AS_AGENT_ENV};
pub use overrides::Override;
pub use scenario::{embedded_names, embedded_text, load_scenario, LoadedScenario};
pub use swarm_ppl_shared::rng::run_seed;
pub use target::RunTarget;

use crate::demonstrator::WorldDemonstrator;
use crate::results::RunSummary;
use crate::shutdown::Shutdown;
use crate::transport::LocalAgents;
use crate::transport::TransportKind;
use crate::world::World;
use anyhow::Result;
use std::path::PathBuf;
use swarm_ppl_shared::ppl::Algorithm;
use swarm_ppl_shared::teacher::Teacher;

/// One robot run to make.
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
    /// The process's progress display, told of each expert call, if any.
    pub progress: Option<crate::progress::Progress>,
    /// Live telemetry (on unless `--no-telemetry`).
    pub telemetry: crate::telemetry::TelemetryFlags,
}

/// Make one run on the transport it asks for and write its files.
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
    crate::results::create_dir(&req.dir)?;
    let _log = crate::logging::RunLog::start(&req.dir)?;
    let world = World::new(scenario, scenario.lanes)?;
    let config = scenario.agent_config();
    let robots = world.robots();
    match req.transport {
        TransportKind::Local => drive::drive(
            WorldDemonstrator::new(world, LocalAgents::new(robots, config), req.seed)?,
            req,
            shutdown,
            teacher,
        ),
        TransportKind::Threads => {
            let agents = crate::transport::ThreadAgents::new(robots, config)?;
            drive::drive(
                WorldDemonstrator::new(world, agents, req.seed)?,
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
            drive::drive(
                WorldDemonstrator::new(world, agents, req.seed)?,
                req,
                shutdown,
                teacher,
            )
        }
    }
}
