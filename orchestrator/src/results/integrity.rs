//! Integrity you can check: `summary.json` records the size and SHA-256 of
//! each deterministic file of a run (`calls.csv`, `archive.jsonl`) beside
//! its number of calls, and whoever reads a finished run checks them
//! ([`verify`]): the resume of a sweep, `plot`, `export`, `render --run`
//! and `merge`. A run that fails is *broken* ([`BrokenRun`], naming the
//! run and the file); `sweep --repair` moves it aside ([`set_aside`]) and
//! makes it again, never deleting it.
//!
//! Files of schema 2 and older carry no checksums: their `calls.csv` (and
//! `archive.jsonl`, when present) is checked to have one row per expert
//! call, no more.

use super::file_check::FileCheck;
use super::run_summary::RunSummary;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::{Error, ErrorKind};

/// The files of a run that the same seed reproduces byte for byte: the
/// ones whose checksums `summary.json` records.
pub const CHECKED_FILES: [&str; 2] = ["calls.csv", "archive.jsonl"];

/// The first schema whose `summary.json` records checksums.
const FIRST_CHECKED_SCHEMA: u32 = 3;

/// The checks of every [`CHECKED_FILES`] present in `dir`.
pub fn checks(dir: &Path) -> Result<BTreeMap<String, FileCheck>, Error> {
    let mut out = BTreeMap::new();
    for name in CHECKED_FILES {
        let path = dir.join(name);
        match FileCheck::of(&path) {
            Ok(check) => {
                out.insert(name.to_string(), check);
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(Error::io(&path, e)),
        }
    }
    Ok(out)
}

/// What a reader needs of a finished run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Need {
    /// Every file (a sweep's resume, `merge`).
    Whole,
    /// `calls.csv` and `summary.json`: published copies keep only those,
    /// so an absent `archive.jsonl` is not damage (`plot`, `export`).
    Calls,
}

/// Why a run directory is not a whole finished run of its sweep (the one
/// rule every reader and the resume apply: `select.rs`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Damage {
    /// `run-XXX.partial/`: a sweep is making it, or was stopped before it
    /// finished.
    Partial,
    /// `run-XXX/` without `summary.json`: a `run` still going or stopped,
    /// or a sweep's run whose `summary.json` was removed (a sweep renames a
    /// run into place only after writing it).
    NoSummary,
    /// `summary.json` cannot be read.
    Summary(String),
    /// A file is missing.
    Missing(&'static str),
    /// A file cannot be read.
    Unreadable(&'static str, String),
    /// `summary.json` (schema 3 or later) records no checksum of a file.
    Unrecorded(&'static str),
    /// A file's size or checksum differs from the recorded one.
    Changed {
        /// The file.
        file: &'static str,
        /// As recorded.
        recorded: FileCheck,
        /// As found.
        found: FileCheck,
    },
    /// The run's seed is not the one its sweep's seed and index give
    /// (`Manifest::run_seed`): a copy of another run, or of another sweep.
    Seed {
        /// The seed its `summary.json` records.
        found: u64,
        /// The seed run `index` of the sweep has.
        expected: u64,
        /// Its index (`run-XXX`).
        index: usize,
        /// The sweep's seed (`ALG/sweep.json`).
        sweep_seed: u64,
    },
    /// `run-XXX` with XXX at or past the runs its `ALG/sweep.json` records.
    BeyondRuns {
        /// Its index.
        index: usize,
        /// The runs recorded.
        runs: usize,
    },
    /// Another number of rows than expert calls.
    Rows {
        /// The file.
        file: &'static str,
        /// Rows found.
        rows: u64,
        /// Expert calls recorded.
        calls: usize,
    },
}

/// A finished run whose files are not what it recorded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BrokenRun {
    /// The run directory.
    pub dir: PathBuf,
    /// What is wrong.
    pub damage: Damage,
}

impl BrokenRun {
    /// The file that is wrong.
    pub fn file(&self) -> &'static str {
        match &self.damage {
            Damage::Partial | Damage::BeyondRuns { .. } => "",
            Damage::NoSummary | Damage::Summary(_) | Damage::Seed { .. } => "summary.json",
            Damage::Missing(f) | Damage::Unreadable(f, _) | Damage::Unrecorded(f) => f,
            Damage::Changed { file, .. } | Damage::Rows { file, .. } => file,
        }
    }

    /// An [`ErrorKind::Corrupt`] error saying what to do.
    pub fn into_error(self, hint: &str) -> Error {
        Error::new(ErrorKind::Corrupt, self.to_string()).with_hint(hint)
    }
}

impl std::fmt::Display for BrokenRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let file = self.dir.join(self.file());
        let file = file.display();
        let dir = self.dir.display();
        match &self.damage {
            Damage::Partial => write!(
                f,
                "{dir} is unfinished: a sweep is making it, or was stopped before it finished"
            ),
            Damage::Seed {
                found,
                expected,
                index,
                sweep_seed,
            } => write!(
                f,
                "{file} records seed {found}, but run {index} of its sweep (sweep.json: seed \
                 {sweep_seed}) has seed {expected}: the directory holds a copy of another run"
            ),
            Damage::BeyondRuns { index, runs } => write!(
                f,
                "{dir} is run {index}, beyond the {runs} runs its sweep.json records \
                 (run-000 to run-{:03})",
                runs.saturating_sub(1)
            ),
            Damage::NoSummary => write!(
                f,
                "{file} is missing: the run directory {} is unfinished or damaged",
                self.dir.display()
            ),
            Damage::Summary(why) => write!(f, "{file}: unreadable ({why})"),
            Damage::Missing(_) => write!(f, "{file} is missing"),
            Damage::Unreadable(_, why) => write!(f, "{file}: unreadable ({why})"),
            Damage::Unrecorded(name) => write!(
                f,
                "{}: records no checksum of {name}",
                self.dir.join("summary.json").display()
            ),
            Damage::Changed {
                recorded, found, ..
            } => write!(
                f,
                "{file} is not the file its run wrote: {} bytes, sha256 {}, where summary.json \
                 records {} bytes, sha256 {}",
                found.bytes, found.sha256, recorded.bytes, recorded.sha256
            ),
            Damage::Rows { rows, calls, .. } => write!(
                f,
                "{file} has {rows} rows where summary.json records {calls} expert calls"
            ),
        }
    }
}

/// The hint of a reader refusing an unfinished or damaged run.
pub const READER_HINT: &str = "give --skip-unfinished to read only the finished, whole runs \
     (it names each run it leaves out: e.g. to plot a sweep while it runs); a damaged run is \
     made again by the same sweep command with --repair (the broken copy is moved aside, not \
     deleted), or move the run directory away";

/// The hint of a command refusing the one broken run it was given.
const ONE_RUN_HINT: &str = "the run's files changed after it finished (truncated, edited or \
     partly copied); a sweep makes it again with the same command and --repair (the broken copy \
     is moved aside, not deleted), or move the run directory away";

/// Check the finished run in `dir` against its `summary.json`.
pub fn verify(dir: &Path, need: Need) -> Result<RunSummary, BrokenRun> {
    let broken = |damage| BrokenRun {
        dir: dir.to_path_buf(),
        damage,
    };
    if !RunSummary::exists(dir) {
        return Err(broken(Damage::NoSummary));
    }
    let summary = RunSummary::read(dir).map_err(|e| broken(Damage::Summary(format!("{e:#}"))))?;
    for file in CHECKED_FILES {
        let path = dir.join(file);
        let found = match FileCheck::of(&path) {
            Ok(found) => found,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                if file == "calls.csv" || need == Need::Whole {
                    return Err(broken(Damage::Missing(file)));
                }
                continue;
            }
            Err(e) => return Err(broken(Damage::Unreadable(file, e.to_string()))),
        };
        if summary.schema_version >= FIRST_CHECKED_SCHEMA {
            match summary.files.get(file) {
                Some(recorded) if *recorded != found => {
                    return Err(broken(Damage::Changed {
                        file,
                        recorded: recorded.clone(),
                        found,
                    }))
                }
                Some(_) => {}
                None => return Err(broken(Damage::Unrecorded(file))),
            }
        }
        // Also the only check of older files.
        let rows = found.lines - u64::from(file == "calls.csv").min(found.lines);
        if rows != summary.expert_calls as u64 {
            return Err(broken(Damage::Rows {
                file,
                rows,
                calls: summary.expert_calls,
            }));
        }
    }
    Ok(summary)
}

/// For a reader of one run directory that may still be running: check it
/// when it is finished (has its `summary.json`), with every file.
pub fn check_if_finished(dir: &Path) -> Result<(), Error> {
    if !RunSummary::exists(dir) {
        return Ok(());
    }
    verify(dir, Need::Whole)
        .map(drop)
        .map_err(|broken| broken.into_error(ONE_RUN_HINT))
}

/// Move the broken run `dir` aside to `run-XXX.broken-N/` (the first N
/// free), keeping it for inspection; returns where it went.
pub fn set_aside(dir: &Path) -> Result<PathBuf, Error> {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    for n in 1.. {
        let to = dir.with_file_name(format!("{name}.broken-{n}"));
        if to.exists() {
            continue;
        }
        std::fs::rename(dir, &to).map_err(|e| {
            Error::io(dir, e).with_hint(format!("move it away by hand (to {})", to.display()))
        })?;
        return Ok(to);
    }
    unreachable!("some run-XXX.broken-N is free")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(calls: usize, files: BTreeMap<String, FileCheck>) -> RunSummary {
        RunSummary {
            schema_version: super::super::SCHEMA_VERSION,
            algorithm: "ppl-bvr".into(),
            scenario_name: None,
            seed: 1,
            expert_calls: calls,
            expert_calls_to_goal: None,
            final_best_return: Some(1.0),
            bvr_states: 1,
            robot_steps: 1,
            robot_steps_per_second: 1.0,
            wall_seconds: 1.0,
            rank_fits_at_pass_limit: 0,
            stopped_early: None,
            noise: None,
            questions_per_call: None,
            files,
        }
    }

    fn finished_run(dir: &Path) {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join("calls.csv"), "call,x\n1,2\n2,3\n").unwrap();
        std::fs::write(dir.join("archive.jsonl"), "{}\n{}\n").unwrap();
        summary(2, checks(dir).unwrap()).write(dir).unwrap();
    }

    #[test]
    fn a_whole_run_passes_and_each_damage_is_named() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run-000");
        finished_run(&dir);
        assert_eq!(verify(&dir, Need::Whole).unwrap().expert_calls, 2);

        std::fs::write(dir.join("calls.csv"), "call,x\n1,2\n2,").unwrap();
        let e = verify(&dir, Need::Calls).unwrap_err();
        assert_eq!(e.file(), "calls.csv");
        assert!(e.to_string().contains("not the file its run wrote"), "{e}");

        finished_run(&dir);
        std::fs::remove_file(dir.join("archive.jsonl")).unwrap();
        verify(&dir, Need::Calls).unwrap();
        let e = verify(&dir, Need::Whole).unwrap_err();
        assert_eq!(e.damage, Damage::Missing("archive.jsonl"));

        std::fs::remove_file(dir.join("summary.json")).unwrap();
        let e = verify(&dir, Need::Calls).unwrap_err();
        assert_eq!(e.damage, Damage::NoSummary);
        assert!(e.to_string().contains("summary.json is missing"), "{e}");
    }

    #[test]
    fn older_files_are_held_to_one_row_per_call() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run-000");
        finished_run(&dir);
        let old = RunSummary {
            schema_version: 2,
            ..summary(3, BTreeMap::new())
        };
        old.write(&dir).unwrap();
        let e = verify(&dir, Need::Calls).unwrap_err();
        assert_eq!(
            e.damage,
            Damage::Rows {
                file: "calls.csv",
                rows: 2,
                calls: 3
            }
        );
        RunSummary {
            expert_calls: 2,
            ..old
        }
        .write(&dir)
        .unwrap();
        verify(&dir, Need::Whole).unwrap();
    }

    #[test]
    fn set_aside_keeps_every_broken_copy() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run-003");
        for n in 1..=2 {
            finished_run(&dir);
            let to = set_aside(&dir).unwrap();
            assert_eq!(to, tmp.path().join(format!("run-003.broken-{n}")));
            assert!(to.join("calls.csv").is_file());
            assert!(!dir.exists());
        }
    }
}
