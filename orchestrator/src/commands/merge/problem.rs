//! What keeps directories from merging into one sweep, as values a caller
//! can branch on, and how each is told to the user.

use crate::results::sweep_manifest::{Difference, MANIFEST};
use std::fmt;
use std::path::PathBuf;

/// One reason the directories do not merge into one sweep.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Problem {
    /// The same directory was given twice.
    SameDirectory {
        /// As given the second time.
        dir: PathBuf,
    },
    /// A directory without any `ALG/sweep.json`.
    NotASweep {
        /// The directory.
        dir: PathBuf,
    },
    /// `DIR/ALG/` holds runs but no `sweep.json`.
    NoManifest {
        /// `DIR/ALG`.
        dir: PathBuf,
    },
    /// `dir`'s manifest of `algorithm` is of another experiment than
    /// `reference`'s.
    OtherSweep {
        /// The algorithm.
        algorithm: String,
        /// The directory of the other sweep.
        dir: PathBuf,
        /// The first directory holding `algorithm`.
        reference: PathBuf,
        /// The first field that differs.
        difference: Difference,
        /// Its value in `dir`.
        found: String,
        /// Its value in `reference`.
        expected: String,
    },
    /// No directory holds run `run` of `algorithm` finished.
    Missing {
        /// The algorithm.
        algorithm: String,
        /// The run index.
        run: usize,
        /// Its unfinished directories (`run-XXX.partial/`), if any.
        unfinished: Vec<PathBuf>,
    },
    /// Run `run` of `algorithm` is finished in more than one directory.
    Duplicate {
        /// The algorithm.
        algorithm: String,
        /// The run index.
        run: usize,
        /// The sweep directories holding it.
        dirs: Vec<PathBuf>,
    },
    /// A finished run whose files are not what its `summary.json` records.
    Broken {
        /// The algorithm.
        algorithm: String,
        /// The run index.
        run: usize,
        /// What is wrong, naming the run directory and the file.
        why: String,
    },
    /// A finished run beyond the `runs` of every manifest of its algorithm.
    BeyondRuns {
        /// The algorithm.
        algorithm: String,
        /// The run index.
        run: usize,
        /// The sweep directory holding it.
        dir: PathBuf,
        /// The largest `runs` of the algorithm's manifests.
        runs: usize,
    },
}

fn list(dirs: &[PathBuf]) -> String {
    let names: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    names.join(", ")
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::SameDirectory { dir } => write!(f, "{} is given twice", dir.display()),
            Problem::NotASweep { dir } => write!(
                f,
                "{}: no ALG/{MANIFEST} inside, not a sweep directory",
                dir.display()
            ),
            Problem::NoManifest { dir } => write!(
                f,
                "{}: runs without a {MANIFEST}, not made by `swarm-ppl sweep`",
                dir.display()
            ),
            Problem::OtherSweep {
                algorithm,
                dir,
                reference,
                difference,
                found,
                expected,
            } => write!(
                f,
                "{} is a shard of another sweep: its {algorithm} was made with {} {found}, \
                 that of {} with {expected}",
                dir.display(),
                difference.flag(),
                reference.display()
            ),
            Problem::Missing {
                algorithm,
                run,
                unfinished,
            } => {
                write!(f, "{algorithm} run {run} is missing")?;
                if unfinished.is_empty() {
                    write!(f, " (no directory holds it; is a shard left out?)")
                } else {
                    write!(
                        f,
                        " (unfinished in {}: re-run that shard's command, it resumes)",
                        list(unfinished)
                    )
                }
            }
            Problem::Duplicate {
                algorithm,
                run,
                dirs,
            } => write!(
                f,
                "{algorithm} run {run} is in more than one directory: {}",
                list(dirs)
            ),
            Problem::Broken {
                algorithm,
                run,
                why,
            } => write!(
                f,
                "{algorithm} run {run} is broken: {why} (re-run that shard's command with \
                 --repair; the broken copy is moved aside)"
            ),
            Problem::BeyondRuns {
                algorithm,
                run,
                dir,
                runs,
            } => write!(
                f,
                "{}: {algorithm} run {run} is beyond the --runs {runs} of its manifests",
                dir.display()
            ),
        }
    }
}

/// The directories do not merge: every problem found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MergeError {
    /// What is wrong, in a stable order.
    pub problems: Vec<Problem>,
}

/// Problems listed in full in the message; the rest are counted.
const LISTED: usize = 20;

impl fmt::Display for MergeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the directories are not the whole of one sweep:")?;
        for p in self.problems.iter().take(LISTED) {
            write!(f, "\n  - {p}")?;
        }
        if self.problems.len() > LISTED {
            write!(f, "\n  … and {} more", self.problems.len() - LISTED)?;
        }
        write!(f, "\nnothing was written")
    }
}

impl std::error::Error for MergeError {}
