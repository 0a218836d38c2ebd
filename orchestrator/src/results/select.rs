//! The one rule for an unfinished or damaged run, applied by every reader
//! (`plot`, `export`, `render`) and by a sweep's resume and `merge`:
//!
//! - `run-XXX.partial/` is **unfinished** (a sweep is making it, or was
//!   stopped);
//! - `run-XXX/` without `summary.json` is **unfinished or damaged** (a
//!   `run` still going, or a summary removed);
//! - a finished run whose files differ from the checksums it recorded, or
//!   whose seed is not the one its sweep's seed and index give
//!   ([`Manifest::run_seed`]), or whose index is at or past the runs its
//!   `ALG/sweep.json` records, is **damaged**.
//!
//! [`check_run`] says which (as a [`BrokenRun`]); what is done with it
//! depends on who reads: a reader refuses, naming every such run, unless
//! told to skip them ([`Unfinished::Skip`], `--skip-unfinished`), and then
//! names each run it left out; the resume makes unfinished runs again and
//! refuses damaged ones (or moves them aside with `--repair`); `merge`
//! refuses both. Runs without an `ALG/sweep.json` (`run --runs N`, copies
//! without it) are checked for their files only.

use super::integrity::{verify, BrokenRun, Damage, Need};
use super::run_summary::RunSummary;
use super::sweep_manifest::Manifest;
use std::path::Path;

/// What a reader does with runs [`check_run`] refuses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Unfinished {
    /// Refuse, naming every such run (the default).
    #[default]
    Refuse,
    /// Leave them out, naming each (`--skip-unfinished`).
    Skip,
}

impl Unfinished {
    /// `Skip` when `skip` (the flag given), else `Refuse`.
    pub fn skip_if(skip: bool) -> Self {
        if skip {
            Unfinished::Skip
        } else {
            Unfinished::Refuse
        }
    }
}

/// Check the finished run `dir`, run `index` of its algorithm, against its
/// files ([`verify`]) and, when its `ALG/sweep.json` is known, against the
/// sweep: its index within the recorded runs, its seed the one
/// [`Manifest::run_seed`] gives.
pub fn check_run(
    dir: &Path,
    index: usize,
    need: Need,
    manifest: Option<&Manifest>,
) -> Result<RunSummary, BrokenRun> {
    let broken = |damage| BrokenRun {
        dir: dir.to_path_buf(),
        damage,
    };
    if let Some(m) = manifest {
        if index >= m.runs {
            return Err(broken(Damage::BeyondRuns {
                index,
                runs: m.runs,
            }));
        }
    }
    let summary = verify(dir, need)?;
    if let Some(m) = manifest {
        let expected = m.run_seed(index);
        if summary.seed != expected {
            return Err(broken(Damage::Seed {
                found: summary.seed,
                expected,
                index,
                sweep_seed: m.seed,
            }));
        }
    }
    Ok(summary)
}

/// The refusal of a reader that found `rejected` runs: every one named,
/// with the hint saying how to skip them.
pub fn refusal(rejected: &[BrokenRun]) -> swarm_ppl_shared::Error {
    let all: Vec<String> = rejected.iter().map(BrokenRun::to_string).collect();
    swarm_ppl_shared::Error::new(
        swarm_ppl_shared::ErrorKind::Corrupt,
        format!(
            "{} run{} unfinished or damaged: {}",
            rejected.len(),
            if rejected.len() == 1 { " is" } else { "s are" },
            all.join("; ")
        ),
    )
    .with_hint(super::integrity::READER_HINT)
}

/// What a reader that skipped `skipped` runs says on stderr, or `None`
/// when it skipped none.
pub fn skipped_note(skipped: &[BrokenRun]) -> Option<String> {
    if skipped.is_empty() {
        return None;
    }
    let all: Vec<String> = skipped.iter().map(BrokenRun::to_string).collect();
    Some(format!(
        "note: --skip-unfinished left out {} unfinished or damaged run{}: {}",
        skipped.len(),
        if skipped.len() == 1 { "" } else { "s" },
        all.join("; ")
    ))
}
