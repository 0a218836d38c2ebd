//! `swarm-ppl sweep SCENARIO`: every (algorithm, run) pair, J at a time.
//!
//! Run r of every algorithm uses the same seed (common random numbers),
//! derived from `--seed`. Each run is written into `ALG/run-XXX.partial/`
//! and renamed to `ALG/run-XXX/` when it finishes, so a finished run is
//! whole by construction; a sweep started again with the same command skips
//! finished runs and redoes unfinished ones — the results are identical to
//! an uninterrupted sweep because each run depends on its seed alone.
//! `ALG/sweep.json` records each algorithm's parameters, so one directory
//! can hold algorithms swept with different `--queries`, and a resume with
//! other parameters is refused (`results/sweep_manifest.rs`). `--shard I/N` makes
//! only one share of the pairs (`shard.rs`), for clusters; `merge` joins
//! shards made in separate directories.
//!
//! A sweep owns its directory while it runs (`results/lock.rs`): a whole
//! sweep alone, the shards of one sweep together (the lock shared), each
//! run written under its own lock, so a second identical sweep is refused
//! instead of interleaving its files. A finished run is checked against
//! the checksums of its `summary.json` before it is skipped; a broken one
//! (or a `run-XXX/` without `summary.json`) stops the resume, naming it,
//! and `--repair` moves it aside to `run-XXX.broken-N/` and makes it again.

use super::shard::Shard;
use crate::flags::{parse_algorithm, RobotRunFlags};
use crate::progress::Progress;
use crate::results::integrity::{set_aside, verify, BrokenRun, Need};
use crate::results::sweep_manifest::{check_or_write, Manifest};
use crate::results::{create_dir, run_dir, OutputLock};
use crate::runner::{load_scenario, run_one, run_seed, RunRequest};
use crate::shutdown::Shutdown;
use crate::transport::process::online_cores;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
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
    #[arg(long, default_value_t = super::run_args::DEFAULT_ROBOT_QUERIES)]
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
    /// Runs at once (default: the number of online cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Make only shard I of N of the (algorithm, run) pairs (docs/CLUSTER.md);
    /// shards may share --out or each have their own (then `merge`).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
}

impl Spread {
    /// The share of the pairs this sweep makes.
    fn shard(&self) -> Shard {
        self.shard.unwrap_or(Shard::WHOLE)
    }

    /// Ownership of `out` for the whole sweep: the shards of one sweep
    /// share the directory, anyone else is refused.
    fn own(&self, out: &Path) -> Result<OutputLock, swarm_ppl_shared::Error> {
        match self.shard {
            Some(_) => OutputLock::shared(out),
            None => OutputLock::exclusive(out),
        }
    }

    /// Worker threads for `total` runs.
    fn workers(&self, total: usize) -> usize {
        self.jobs
            .unwrap_or_else(online_cores)
            .clamp(1, total.max(1))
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
    /// The files a finished run must hold, whole, to be skipped.
    fn need(&self) -> Need {
        if self.keep_published {
            Need::Calls
        } else {
            Need::Whole
        }
    }
}

/// One (algorithm, run) job.
#[derive(Debug, Clone)]
struct Job {
    algorithm: Algorithm,
    index: usize,
    dir: PathBuf,
}

fn partial(dir: &Path) -> PathBuf {
    let mut s = dir.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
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
    let transport = args.robot.agents.transport_kind();
    create_dir(&args.out)?;
    let _owner = args.spread.own(&args.out)?; // held to the end
    let scenario = serde_json::to_value(&loaded.scenario)?;
    for &algorithm in &algorithms {
        let manifest = Manifest {
            algorithm: algorithm.into(),
            queries: args.queries,
            seed: args.seed,
            runs: args.runs,
            scenario: scenario.clone(),
        };
        check_or_write(&args.out.join(algorithm.name()), &manifest)?;
    }
    let shard = args.spread.shard();
    let need = args.existing.need();
    let mut jobs = Vec::new();
    let mut broken = Vec::new();
    let mut skipped = 0;
    for &algorithm in &algorithms {
        // Another shard's pairs (and their `.partial` directories) are not ours.
        for index in (0..args.runs).filter(|&r| shard.owns(&algorithms, algorithm, r)) {
            let dir = run_dir(&args.out, algorithm, index);
            if dir.exists() {
                match verify(&dir, need) {
                    Ok(_) => {
                        skipped += 1;
                        continue;
                    }
                    Err(b) if !args.existing.repair => broken.push(b),
                    Err(_) => {} // moved aside when its job starts
                }
            }
            jobs.push(Job {
                algorithm,
                index,
                dir,
            });
        }
    }
    if !broken.is_empty() {
        let all: Vec<String> = broken.iter().map(BrokenRun::to_string).collect();
        return Err(swarm_ppl_shared::Error::new(
            swarm_ppl_shared::ErrorKind::Corrupt,
            format!(
                "{} finished run{} broken, nothing was run: {}",
                broken.len(),
                if broken.len() == 1 { " is" } else { "s are" },
                all.join("; ")
            ),
        )
        .with_hint(REPAIR_HINT)
        .into());
    }
    let total = jobs.len();
    let workers = args.spread.workers(total);
    tracing::info!(total, skipped, workers, shard = %shard, "sweep starting");
    if skipped > 0 {
        tracing::info!(skipped, "resuming: finished runs are skipped");
    }
    let progress = Progress::start(total, (total * args.queries) as u64);
    let queue = Mutex::new(jobs.into_iter());
    let first_error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    let stop = shutdown.clone();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                if stop.is_requested() {
                    return;
                }
                let Some(job) = queue.lock().expect("queue").next() else {
                    return;
                };
                // The run is ours alone while we write it (shards that
                // overlap are refused here).
                let owned = match claim(&job, args.existing.repair, need) {
                    Ok(owned) => owned,
                    Err(e) => {
                        first_error.lock().expect("error slot").get_or_insert(e);
                        stop.request();
                        return;
                    }
                };
                let Some(_run_lock) = owned else {
                    progress.run_done(job.algorithm.name(), job.index); // finished meanwhile by a shard
                    continue;
                };
                let req = RunRequest {
                    loaded: &loaded,
                    algorithm: job.algorithm,
                    seed: run_seed(args.seed, job.index, args.runs),
                    queries: args.queries,
                    dir: partial(&job.dir),
                    transport,
                    progress: Some(progress.clone()),
                    telemetry: args.robot.telemetry.clone(),
                };
                let outcome = run_one(&req, &stop).and_then(|_| {
                    std::fs::rename(&req.dir, &job.dir).with_context(|| {
                        format!("moving {} to {}", req.dir.display(), job.dir.display())
                    })
                });
                match outcome {
                    Ok(()) => progress.run_done(job.algorithm.name(), job.index),
                    Err(e) => {
                        let e = e.context(format!(
                            "{} run {} ({})",
                            job.algorithm,
                            job.index,
                            job.dir.display()
                        ));
                        first_error.lock().expect("error slot").get_or_insert(e);
                        stop.request();
                        return;
                    }
                }
            });
        }
    });
    drop(progress);
    if let Some(e) = first_error.into_inner().expect("error slot") {
        return Err(e.context(
            "the sweep stopped; finished runs are kept — run the same command again to resume",
        ));
    }
    if shutdown.is_requested() {
        return Err(swarm_ppl_shared::Error::interrupted(
            "interrupted; finished runs are kept — run the same command again to resume",
        )
        .into());
    }
    crate::stdout::line(serde_json::json!({
        "out": args.out,
        "shard": shard.to_string(),
        "runs_done": total,
        "runs_skipped": skipped
    }))?;
    Ok(())
}

/// Take `job`'s run lock and make way for it: with `repair`, move a broken
/// run aside; remove the unfinished `.partial` a killed sweep left. The
/// run is checked again under the lock: `None` when it was finished
/// meanwhile (by an overlapping shard, or its repair).
fn claim(job: &Job, repair: bool, need: Need) -> Result<Option<OutputLock>> {
    let lock = OutputLock::run(&job.dir)?;
    if job.dir.exists() {
        match verify(&job.dir, need) {
            Ok(_) => return Ok(None),
            Err(broken) if repair => {
                let to = set_aside(&job.dir)?;
                tracing::warn!(
                    run = %job.dir.display(),
                    moved_to = %to.display(),
                    "repairing a broken run ({broken}): moved aside, making it again"
                );
            }
            Err(broken) => return Err(broken.into_error(REPAIR_HINT).into()),
        }
    }
    let stale = partial(&job.dir);
    if stale.exists() {
        std::fs::remove_dir_all(&stale)
            .with_context(|| format!("removing the unfinished run {}", stale.display()))?;
    }
    Ok(Some(lock))
}

/// What to do about broken runs found by a resume.
const REPAIR_HINT: &str = "run the same command with --repair: each broken run is moved aside \
     to run-XXX.broken-N/ (kept, not deleted) and made again";
