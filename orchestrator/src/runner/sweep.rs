//! A sweep, planned and made: every (algorithm, run) pair of a share of
//! it, J at a time on the [`super::pool`].
//!
//! Run r of every algorithm uses the same seed (common random numbers),
//! derived from the sweep's seed. Each run is written into
//! `ALG/run-XXX.partial/` and renamed to `ALG/run-XXX/` when it finishes,
//! so a finished run is whole by construction; a sweep started again with
//! the same request skips finished runs and redoes unfinished ones — the
//! results are identical to an uninterrupted sweep because each run depends
//! on its seed alone. `ALG/sweep.json` ([`crate::results::sweep_manifest`])
//! records each algorithm's parameters, so one directory can hold
//! algorithms swept with different budgets, and a resume with other
//! parameters is refused. A shard ([`super::shard`]) makes only its share
//! of the pairs.
//!
//! A sweep owns its directory while it runs (`results/lock.rs`): a whole
//! sweep alone, the shards of one sweep together (the lock shared), each
//! run written under its own lock, so a second identical sweep is refused
//! instead of interleaving its files. A finished run is checked against
//! the rule of `results/select.rs` before it is skipped — its files against
//! the checksums of its `summary.json`, its seed against the one
//! [`Manifest::run_seed`] gives its index (the seed it is made with), its
//! index within the recorded runs. A broken one (or a `run-XXX/` without
//! `summary.json`, or a copy of another run, or a run past the recorded
//! runs) stops the resume, naming it, unless the request repairs: then it
//! is moved aside to `run-XXX.broken-N/` and made again (a run past the
//! recorded runs is only moved aside).

use super::shard::Shard;
use super::{run_one, LoadedScenario, RunRequest};
use crate::progress::Progress;
use crate::results::integrity::{set_aside, BrokenRun, Damage, Need};
use crate::results::select::check_run;
use crate::results::sweep_manifest::{check_or_write, Manifest};
use crate::results::{create_dir, run_dir, OutputLock};
use crate::shutdown::Shutdown;
use crate::telemetry::TelemetryFlags;
use crate::transport::process::online_cores;
use crate::transport::{busy_cores, TransportChoice, TransportKind};
use anyhow::{Context, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::ppl::Algorithm;

/// One sweep (or one shard of it) to make.
#[derive(Debug, Clone)]
pub struct SweepRequest<'a> {
    /// The scenario every run uses.
    pub loaded: &'a LoadedScenario,
    /// The algorithms, each once.
    pub algorithms: Vec<Algorithm>,
    /// Runs per algorithm: run r of every algorithm has the same seed
    /// (common random numbers).
    pub runs: usize,
    /// Expert calls per run.
    pub queries: usize,
    /// The sweep's seed: run r's derives from it and r alone
    /// ([`Manifest::run_seed`]), so adding runs extends the same
    /// experiment.
    pub seed: u64,
    /// The share of the pairs to make (`None`: all of them, owning the
    /// directory alone).
    pub shard: Option<Shard>,
    /// Runs at once (default: the number of online cores; the results do
    /// not depend on it).
    pub jobs: Option<usize>,
    /// What is done with the finished runs already there.
    pub finished: Finished,
    /// Output directory, `OUT/ALG/run-XXX/` ([`crate::results::layout`]).
    pub out: PathBuf,
    /// Transport to every run's agents; `auto` is resolved once the
    /// sweep knows how many runs it keeps busy at once.
    pub transport: TransportChoice,
    /// Every run's live telemetry (on unless `--no-telemetry`).
    pub telemetry: TelemetryFlags,
}

/// What a sweep does with a finished run already in its directory: it is
/// skipped when it holds the files [`Need`] asks for, whole; a broken one
/// either stops the sweep before anything runs, or is repaired.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Finished {
    /// A broken run stops the sweep, naming it.
    Keep(Need),
    /// A broken run is moved aside to `run-XXX.broken-N/` and made again.
    Repair(Need),
}

impl Finished {
    /// What a finished run must hold, whole, to be skipped.
    fn need(self) -> Need {
        match self {
            Finished::Keep(need) | Finished::Repair(need) => need,
        }
    }

    /// Whether broken runs are made again.
    fn repairs(self) -> bool {
        matches!(self, Finished::Repair(_))
    }
}

/// What a sweep did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOutcome {
    /// The share made.
    pub shard: Shard,
    /// Runs made now.
    pub runs_done: usize,
    /// Finished runs found whole and skipped.
    pub runs_skipped: usize,
    /// Runs made at once.
    pub jobs: usize,
    /// The transport every run used (recorded in each run.json).
    pub transport: TransportKind,
}

/// One (algorithm, run) job.
#[derive(Debug, Clone)]
struct Job {
    algorithm: Algorithm,
    index: usize,
    dir: PathBuf,
    /// Its seed ([`Manifest::run_seed`]).
    seed: u64,
    /// The sweep's record of its algorithm, to check a run found in place.
    manifest: Manifest,
}

/// The jobs left to make and what was found already made.
struct Plan {
    jobs: Vec<Job>,
    skipped: usize,
    broken: Vec<BrokenRun>,
    /// Runs past the recorded run count, to move aside when repairing.
    strays: Vec<PathBuf>,
}

/// Make the sweep `req` asks for.
pub fn sweep(req: &SweepRequest<'_>, shutdown: &Shutdown) -> Result<SweepOutcome> {
    create_dir(&req.out)?;
    let _owner = match req.shard {
        Some(_) => OutputLock::shared(&req.out),
        None => OutputLock::exclusive(&req.out),
    }?; // held to the end
    let manifests = write_manifests(req)?;
    let shard = req.shard.unwrap_or(Shard::WHOLE);
    let Plan {
        jobs,
        skipped,
        broken,
        strays,
    } = plan(req, shard, &manifests)?;
    if !broken.is_empty() {
        return Err(broken_runs(&broken).into());
    }
    for stray in strays {
        let _lock = OutputLock::run(&stray)?;
        if stray.exists() {
            let to = set_aside(&stray)?;
            tracing::warn!(
                run = %stray.display(),
                moved_to = %to.display(),
                "repairing: a run beyond the sweep's runs moved aside"
            );
        }
    }
    let total = jobs.len();
    if req.jobs == Some(0) {
        anyhow::bail!("--jobs 0: accepted 1 or more runs at once (default: the online cores)");
    }
    let workers = req.jobs.unwrap_or_else(online_cores).clamp(1, total.max(1));
    let transport = choose_transport(req, workers);
    tracing::info!(total, skipped, workers, shard = %shard, transport = %transport, "sweep starting");
    if skipped > 0 {
        tracing::info!(skipped, "resuming: finished runs are skipped");
    }
    let progress = Progress::start(total, (total * req.queries) as u64);
    let stop = shutdown.clone();
    let made = super::pool::run_jobs(jobs, workers, &stop, |job| {
        make(req, transport, &job, &progress, &stop)
    });
    drop(progress);
    if let Err(e) = made {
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
    Ok(SweepOutcome {
        shard,
        runs_done: total,
        runs_skipped: skipped,
        jobs: workers,
        transport,
    })
}

/// The transport of every run of the sweep, `auto` resolved for `workers`
/// runs at once on this machine's cores, said on stderr when auto chose
/// (before the progress bar starts: a line beside it would tear it).
fn choose_transport(req: &SweepRequest<'_>, workers: usize) -> TransportKind {
    let robots = req.loaded.scenario.robots;
    let cores = online_cores();
    let transport = req.transport.resolve(workers, robots, cores);
    if req.transport == TransportChoice::Auto {
        let busy = busy_cores(workers, robots);
        eprintln!(
            "sweep: transport {transport} (auto: {workers} job{} × ({robots} robot{} + 1) = {busy}              processes {} {cores} online core{})",
            if workers == 1 { "" } else { "s" },
            if robots == 1 { "" } else { "s" },
            if busy <= cores { "≤" } else { ">" },
            if cores == 1 { "" } else { "s" },
        );
    }
    transport
}

/// Check each algorithm's `sweep.json` against this request, or write it;
/// the manifests in effect, by algorithm.
fn write_manifests(req: &SweepRequest<'_>) -> Result<HashMap<Algorithm, Manifest>> {
    let scenario = serde_json::to_value(&req.loaded.scenario)?;
    let mut out = HashMap::new();
    for &algorithm in &req.algorithms {
        let manifest = Manifest {
            algorithm: algorithm.into(),
            queries: req.queries,
            seed: req.seed,
            runs: req.runs,
            scenario: scenario.clone(),
        };
        out.insert(
            algorithm,
            check_or_write(&req.out.join(algorithm.name()), &manifest)?,
        );
    }
    Ok(out)
}

/// The pairs of `shard` still to make: finished runs that pass the rule of
/// `results/select.rs` (files, seed, index) are skipped, the others listed
/// (or, when repairing, made again); runs past the recorded run count are
/// listed too (or, when repairing, moved aside).
fn plan(
    req: &SweepRequest<'_>,
    shard: Shard,
    manifests: &HashMap<Algorithm, Manifest>,
) -> Result<Plan> {
    let mut plan = Plan {
        jobs: Vec::new(),
        skipped: 0,
        broken: Vec::new(),
        strays: Vec::new(),
    };
    for &algorithm in &req.algorithms {
        let manifest = &manifests[&algorithm];
        // Another shard's pairs (and their `.partial` directories) are not ours.
        for index in (0..req.runs).filter(|&r| shard.owns(&req.algorithms, algorithm, r)) {
            let dir = run_dir(&req.out, algorithm, index);
            if dir.exists() {
                match check_run(&dir, index, req.finished.need(), Some(manifest)) {
                    Ok(_) => {
                        plan.skipped += 1;
                        continue;
                    }
                    Err(b) if !req.finished.repairs() => plan.broken.push(b),
                    Err(_) => {} // moved aside when its job starts
                }
            }
            plan.jobs.push(Job {
                algorithm,
                index,
                dir,
                seed: manifest.run_seed(index),
                manifest: manifest.clone(),
            });
        }
        for (index, dir) in runs_beyond(&req.out.join(algorithm.name()), manifest.runs)? {
            if req.finished.repairs() {
                plan.strays.push(dir);
            } else {
                plan.broken.push(BrokenRun {
                    dir,
                    damage: Damage::BeyondRuns {
                        index,
                        runs: manifest.runs,
                    },
                });
            }
        }
    }
    Ok(plan)
}

/// The `run-XXX/` directories in `alg_dir` with XXX at or past `runs`.
fn runs_beyond(alg_dir: &Path, runs: usize) -> Result<Vec<(usize, PathBuf)>> {
    let mut out = Vec::new();
    let entries = match std::fs::read_dir(alg_dir) {
        Ok(entries) => entries,
        Err(e) => return Err(swarm_ppl_shared::Error::io(alg_dir, e).into()),
    };
    for entry in entries {
        let path = entry
            .map_err(|e| swarm_ppl_shared::Error::io(alg_dir, e))?
            .path();
        let index = path
            .file_name()
            .and_then(|n| n.to_str())
            .and_then(|n| n.strip_prefix("run-"))
            .filter(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|d| d.parse::<usize>().ok());
        if let Some(index) = index.filter(|&i| i >= runs && path.is_dir()) {
            out.push((index, path));
        }
    }
    out.sort();
    Ok(out)
}

/// The error a resume that found broken runs stops with, naming them all.
fn broken_runs(broken: &[BrokenRun]) -> swarm_ppl_shared::Error {
    let all: Vec<String> = broken.iter().map(BrokenRun::to_string).collect();
    swarm_ppl_shared::Error::new(
        swarm_ppl_shared::ErrorKind::Corrupt,
        format!(
            "{} finished run{} broken, nothing was run: {}",
            broken.len(),
            if broken.len() == 1 { " is" } else { "s are" },
            all.join("; ")
        ),
    )
    .with_hint(REPAIR_HINT)
}

/// Make one job's run into its `.partial` directory, then rename it whole.
fn make(
    req: &SweepRequest<'_>,
    transport: TransportKind,
    job: &Job,
    progress: &Progress,
    stop: &Shutdown,
) -> Result<()> {
    // The run is ours alone while we write it (shards that overlap are
    // refused here).
    let Some(_run_lock) = claim(job, req.finished)? else {
        progress.run_done(job.algorithm.name(), job.index); // finished meanwhile by a shard
        return Ok(());
    };
    let run = RunRequest {
        loaded: req.loaded,
        algorithm: job.algorithm,
        seed: job.seed,
        queries: req.queries,
        dir: partial(&job.dir),
        transport,
        progress: Some(progress.clone()),
        telemetry: req.telemetry.clone(),
    };
    run_one(&run, stop)
        .and_then(|_| {
            std::fs::rename(&run.dir, &job.dir)
                .with_context(|| format!("moving {} to {}", run.dir.display(), job.dir.display()))
        })
        .with_context(|| {
            format!(
                "{} run {} ({})",
                job.algorithm,
                job.index,
                job.dir.display()
            )
        })?;
    progress.run_done(job.algorithm.name(), job.index);
    Ok(())
}

fn partial(dir: &Path) -> PathBuf {
    let mut s = dir.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// Take `job`'s run lock and make way for it: when repairing, move a broken
/// run aside; remove the unfinished `.partial` a killed sweep left. The
/// run is checked again under the lock: `None` when it was finished
/// meanwhile (by an overlapping shard, or its repair).
fn claim(job: &Job, finished: Finished) -> Result<Option<OutputLock>> {
    let lock = OutputLock::run(&job.dir)?;
    if job.dir.exists() {
        match check_run(&job.dir, job.index, finished.need(), Some(&job.manifest)) {
            Ok(_) => return Ok(None),
            Err(broken) if finished.repairs() => {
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
