//! The one results layout, `OUT/ALG/run-XXX/`, written by `run` (any
//! `--runs`), `sweep` and the 2-D RiverSwim alike, and found again at any
//! level: a run directory, an algorithm directory, or an experiment.
//!
//! Every finished robot run found is checked first (`integrity.rs`): a
//! broken one is an error naming it and its file.
//!
//! Older layouts stay readable: a single `run` used to write its files
//! straight into OUT/ (read as a run), and the 2-D RiverSwim wrote
//! `ALG/run-XXX.csv` files (read as runs of ALG).

use super::AlgorithmName;
use anyhow::{bail, Result};
use std::path::{Path, PathBuf};
use swarm_ppl_shared::ppl::Algorithm;

/// Directory of run `index` of algorithm `algorithm` under `out`.
pub fn run_dir(out: &Path, algorithm: Algorithm, index: usize) -> PathBuf {
    out.join(algorithm.name()).join(format!("run-{index:03}"))
}

/// A results directory's label in a picture or a table (`plot`'s
/// series, `export`'s experiment column): its path as given, without a
/// trailing slash.
pub fn dir_label(dir: &Path) -> String {
    dir.display().to_string().trim_end_matches('/').to_string()
}

/// The calls file of a run directory.
pub fn calls_path(run: &Path) -> PathBuf {
    run.join("calls.csv")
}

/// What kind of run a found run is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunKind {
    /// A robot run: `run.json`, `calls.csv`, `archive.jsonl`, `summary.json`.
    Robot,
    /// A 2-D RiverSwim run: its `calls.csv` of
    /// [`super::RiverSwimCallRecord`] rows.
    RiverSwim,
}

/// One finished run found under a directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FoundRun {
    /// The algorithm (its directory name, or summary.json's for a lone
    /// run; any other name is kept as [`AlgorithmName::Unknown`]).
    pub algorithm: AlgorithmName,
    /// The run's index (from `run-XXX`; 0 for a lone run).
    pub index: usize,
    /// Its calls file (`…/calls.csv`, or an old `ALG/run-XXX.csv`).
    pub calls: PathBuf,
    /// Its directory (for an old RiverSwim file: the algorithm directory).
    pub dir: PathBuf,
    /// Robot or RiverSwim.
    pub kind: RunKind,
}

/// Index of a `run-XXX` name (`run-007` → 7), None for anything else
/// (`run-007.partial` is an unfinished sweep run: not a run).
fn run_index(name: &str) -> Option<usize> {
    let digits = name.strip_prefix("run-")?;
    (!digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
        .then(|| digits.parse().ok())
        .flatten()
}

/// The finished run in `dir` itself, if `dir` is one.
fn as_run(dir: &Path, algorithm: Option<&str>) -> Result<Option<FoundRun>> {
    let calls = calls_path(dir);
    if !calls.is_file() {
        return Ok(None);
    }
    let index = dir
        .file_name()
        .and_then(|n| run_index(&n.to_string_lossy()))
        .unwrap_or(0);
    if super::RunSummary::exists(dir) {
        // A robot run, finished (summary.json is written last), checked
        // against the checksums it records: a broken run is refused, not
        // averaged in. Published copies keep only calls.csv and
        // summary.json.
        let summary = super::integrity::verify(dir, super::integrity::Need::Calls)
            .map_err(|broken| broken.into_error(super::integrity::READER_HINT))?;
        let algorithm = match algorithm {
            Some(a) => a.into(),
            None => summary.algorithm,
        };
        return Ok(Some(FoundRun {
            algorithm,
            index,
            calls,
            dir: dir.to_path_buf(),
            kind: RunKind::Robot,
        }));
    }
    if super::RunInfo::path(dir).is_file() {
        // A robot run still going, or stopped: not finished.
        return Ok(None);
    }
    let algorithm = match algorithm {
        Some(a) => a.into(),
        None => parent_name(dir).as_str().into(),
    };
    Ok(Some(FoundRun {
        algorithm,
        index,
        calls,
        dir: dir.to_path_buf(),
        kind: RunKind::RiverSwim,
    }))
}

fn parent_name(dir: &Path) -> String {
    dir.canonicalize()
        .ok()
        .and_then(|d| d.parent().and_then(|p| p.file_name()).map(|n| n.to_owned()))
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".to_string())
}

fn dir_name(dir: &Path) -> String {
    dir.canonicalize()
        .ok()
        .and_then(|d| d.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_else(|| dir.display().to_string())
}

/// The finished runs directly under an algorithm directory `dir`.
fn runs_of_algorithm(dir: &Path, algorithm: &str) -> Result<Vec<FoundRun>> {
    let mut runs = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| swarm_ppl_shared::Error::io(dir, e))? {
        let path = entry?.path();
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if path.is_dir() && run_index(&name).is_some() {
            if let Some(run) = as_run(&path, Some(algorithm))? {
                runs.push(run);
            }
        } else if path.is_file() {
            // The 2-D RiverSwim's old layout: ALG/run-XXX.csv.
            if let Some(index) = name.strip_suffix(".csv").and_then(run_index) {
                runs.push(FoundRun {
                    algorithm: algorithm.into(),
                    index,
                    calls: path.clone(),
                    dir: dir.to_path_buf(),
                    kind: RunKind::RiverSwim,
                });
            }
        }
    }
    runs.sort_by_key(|r| r.index);
    Ok(runs)
}

/// Every finished run under `dir`, whatever level `dir` is: one run, one
/// algorithm's runs, or an experiment of several algorithms. Runs come
/// sorted by algorithm, then index. An error names the directory and the
/// layout it looked for when nothing is found.
pub fn find_runs(dir: &Path) -> Result<Vec<FoundRun>> {
    if !dir.is_dir() {
        bail!(
            "{}: not a directory (give a results directory: OUT, OUT/ALG or OUT/ALG/run-XXX)",
            dir.display()
        );
    }
    if let Some(run) = as_run(dir, None)? {
        return Ok(vec![run]);
    }
    let mut runs = runs_of_algorithm(dir, &dir_name(dir))?;
    if runs.is_empty() {
        let mut algs: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| swarm_ppl_shared::Error::io(dir, e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_dir())
            .collect();
        algs.sort();
        for alg in algs {
            runs.extend(runs_of_algorithm(&alg, &dir_name(&alg))?);
        }
    }
    if runs.is_empty() {
        bail!(
            "{}: no finished runs found (looked for OUT/ALG/run-XXX/calls.csv with its \
             summary.json, at this level and the two below)",
            dir.display()
        );
    }
    runs.sort_by(|a, b| (&a.algorithm, a.index).cmp(&(&b.algorithm, b.index)));
    Ok(runs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_names() {
        assert_eq!(run_index("run-007"), Some(7));
        assert_eq!(run_index("run-007.partial"), None);
        assert_eq!(run_index("run-"), None);
        assert_eq!(run_index("summary"), None);
    }

    #[test]
    fn riverswim_runs_at_every_level() {
        let out = tempfile::tempdir().unwrap();
        let header = "call,true_return,best_so_far,alpha,optimal_a,optimal_b\n1,1,1,,0,0\n";
        for (alg, k) in [
            (Algorithm::PplBvr, 0),
            (Algorithm::PplBvr, 1),
            (Algorithm::Novelty, 0),
        ] {
            let d = run_dir(out.path(), alg, k);
            std::fs::create_dir_all(&d).unwrap();
            std::fs::write(calls_path(&d), header).unwrap();
        }
        // Old layout next to the new one.
        std::fs::write(out.path().join("novelty/run-001.csv"), header).unwrap();
        let all = find_runs(out.path()).unwrap();
        let names: Vec<(&str, usize)> = all
            .iter()
            .map(|r| (r.algorithm.as_str(), r.index))
            .collect();
        assert_eq!(
            names,
            [
                ("novelty", 0),
                ("novelty", 1),
                ("ppl-bvr", 0),
                ("ppl-bvr", 1)
            ]
        );
        assert_eq!(find_runs(&out.path().join("ppl-bvr")).unwrap().len(), 2);
        let one = find_runs(&run_dir(out.path(), Algorithm::PplBvr, 1)).unwrap();
        assert_eq!(one.len(), 1);
        assert_eq!((one[0].algorithm.as_str(), one[0].index), ("ppl-bvr", 1));
        assert_eq!(one[0].kind, RunKind::RiverSwim);
        let empty = tempfile::tempdir().unwrap();
        let e = find_runs(empty.path()).unwrap_err().to_string();
        assert!(e.contains("no finished runs"), "{e}");
    }
}
