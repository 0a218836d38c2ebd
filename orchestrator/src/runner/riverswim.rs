//! The 2-D RiverSwim experiment solved in-process (DESIGN §7): many
//! independent runs of one enumerative variant, written as
//! `OUT/<algorithm>/run-XXX/calls.csv` ([`crate::results::RiverSwimCallRecord`]
//! rows; the layout of every run) and `OUT/<algorithm>/summary.json`, each written atomically. The
//! files hold no timing, so the same seed gives the same bytes whatever the
//! thread count.

use super::run_seed;
use crate::results::layout::calls_path;
use crate::results::{riverswim_csv, run_dir, write_atomic};
use crate::shutdown::Shutdown;
use anyhow::{Context as _, Result};
use std::path::PathBuf;
use swarm_ppl_shared::riverswim::enumerate::{self as bvr_enum, BvrSpace};
use swarm_ppl_shared::riverswim::experiment::{self, RunConfig, RunRecord, Summary};
use swarm_ppl_shared::riverswim::grid::HORIZON;

/// One experiment to make.
#[derive(Debug, Clone)]
pub struct RiverSwimRequest {
    /// The variant and its settings.
    pub config: RunConfig,
    /// Independent runs (the paper: 41).
    pub runs: usize,
    /// The experiment's seed; run k's is [`run_seed`]`(seed, k, runs)`.
    pub seed: u64,
    /// Worker threads (the output does not depend on them).
    pub threads: usize,
    /// Output directory; files go to `OUT/<algorithm>/`.
    pub out: PathBuf,
}

/// What a finished experiment wrote.
#[derive(Debug, Clone)]
pub struct RiverSwimOutcome {
    /// The directory of its files.
    pub dir: PathBuf,
    /// Its summary (also in `dir/summary.json`).
    pub summary: Summary,
}

/// Run the experiment and write its files.
pub fn run(req: &RiverSwimRequest) -> Result<RiverSwimOutcome> {
    anyhow::ensure!(req.runs >= 1, "--runs must be at least 1");
    anyhow::ensure!(req.threads >= 1, "--threads must be at least 1");
    let (space, _) = bvr_enum::enumerate(HORIZON)?;
    req.config.validate(&space)?;
    let records = run_parallel(&space, req)?;
    let dir = req.out.join(req.config.algorithm.name());
    crate::results::create_dir(&dir)?;
    for (k, r) in records.iter().enumerate() {
        let run = run_dir(&req.out, req.config.algorithm, k);
        crate::results::create_dir(&run)?;
        write_atomic(&calls_path(&run), &riverswim_csv(r)?)?;
    }
    let summary = experiment::summarize(&req.config, req.seed, &space, &records);
    let mut json_bytes = serde_json::to_vec_pretty(&summary)?;
    json_bytes.push(b'\n');
    write_atomic(&dir.join("summary.json"), &json_bytes)?;
    Ok(RiverSwimOutcome { dir, summary })
}

/// All runs, on the request's workers ([`super::pool`]); the records come
/// back in run order whatever the thread count. The runs do not check for
/// a shutdown (a signal ends them with the process), so the pool's flag is
/// its own.
fn run_parallel(space: &BvrSpace, req: &RiverSwimRequest) -> Result<Vec<RunRecord>> {
    let (runs, config) = (req.runs, &req.config);
    super::pool::run_jobs((0..runs).collect(), req.threads, &Shutdown::new(), |k| {
        experiment::run(space, config, run_seed(req.seed, k, runs))
            .with_context(|| format!("run {k}"))
    })
}
