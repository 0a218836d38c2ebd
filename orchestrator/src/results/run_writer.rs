//! Streams one run's records to its directory.

use super::{create_dir, write_atomic};
use anyhow::Result;
use serde::Serialize;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use swarm_ppl_shared::ppl::{Archived, CallRecord};

/// The end-of-run summary (`summary.json`).
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    /// Algorithm name.
    pub algorithm: String,
    /// Run seed.
    pub seed: u64,
    /// Expert calls made.
    pub expert_calls: usize,
    /// First call whose shown policy reached the goal (reach tasks), else null.
    pub expert_calls_to_goal: Option<usize>,
    /// Best true return shown.
    pub final_best_return: f64,
    /// States in the robots' tables at the end (summed over robots).
    pub bvr_states: u64,
    /// Robot-steps simulated.
    pub robot_steps: u64,
    /// Robot-steps per second of wall time.
    pub robot_steps_per_second: f64,
    /// Wall time of the run.
    pub wall_seconds: f64,
    /// Expert calls whose RankSVM refit ran out of passes (J_t is then the
    /// solver's last iterate; see the warnings in the log).
    pub rank_fits_at_pass_limit: usize,
    /// Why the run ended before its budget of expert calls (the ES
    /// diverged), or null when it made them all.
    pub stopped_early: Option<String>,
}

/// The open files of one run.
pub struct RunFiles {
    dir: PathBuf,
    calls: BufWriter<File>,
    timing: BufWriter<File>,
    archive: BufWriter<File>,
}

const CALLS_HEADER: &str =
    "call,true_return,best_so_far,alpha,sigma,bvr_states,robot_steps,fit_objective,pairs";

fn open(path: &Path) -> Result<BufWriter<File>> {
    Ok(BufWriter::new(
        File::create(path).map_err(|e| swarm_ppl_shared::Error::io(path, e))?,
    ))
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x}"))
}

impl RunFiles {
    /// Create `dir` and its files; `run_json` goes to `run.json`.
    pub fn create(dir: &Path, run_json: &serde_json::Value) -> Result<Self> {
        create_dir(dir)?;
        // A rerun replaces an unfinished run: remove its end marker first.
        let _ = std::fs::remove_file(dir.join("summary.json"));
        write_atomic(
            &dir.join("run.json"),
            serde_json::to_string_pretty(run_json)?.as_bytes(),
        )?;
        let mut calls = open(&dir.join("calls.csv"))?;
        writeln!(calls, "{CALLS_HEADER}")?;
        let mut timing = open(&dir.join("timing.csv"))?;
        writeln!(timing, "call,wall_seconds,fit_seconds")?;
        let archive = open(&dir.join("archive.jsonl"))?;
        Ok(RunFiles {
            dir: dir.to_path_buf(),
            calls,
            timing,
            archive,
        })
    }

    /// Append one expert call; flushed at once so a crash loses nothing done.
    pub fn record(&mut self, r: &CallRecord, shown: &Archived) -> Result<()> {
        let io = |e: std::io::Error| swarm_ppl_shared::Error::io(&self.dir, e);
        writeln!(
            self.calls,
            "{},{},{},{},{},{},{},{},{}",
            r.call,
            r.true_return,
            r.best_so_far,
            opt(r.alpha),
            r.sigma,
            r.bvr_states,
            r.robot_steps,
            opt(r.fit_objective),
            r.pairs
        )
        .map_err(io)?;
        writeln!(
            self.timing,
            "{},{},{}",
            r.call, r.wall_seconds, r.fit_seconds
        )
        .map_err(io)?;
        serde_json::to_writer(&mut self.archive, shown)?;
        writeln!(self.archive).map_err(io)?;
        for w in [&mut self.calls, &mut self.timing, &mut self.archive] {
            w.flush().map_err(io)?;
        }
        Ok(())
    }

    /// Write `summary.json` (atomically): the run is complete.
    pub fn finish(self, summary: &RunSummary) -> Result<()> {
        write_atomic(
            &self.dir.join("summary.json"),
            serde_json::to_string_pretty(summary)?.as_bytes(),
        )
    }
}
