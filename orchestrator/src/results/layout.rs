//! The one results layout, `OUT/ALG/run-XXX/`, written by `run` (any
//! `--runs`), `sweep` and the 2-D RiverSwim alike, and found again at any
//! level: a run directory, an algorithm directory, or an experiment.
//!
//! Every run found is held to the rule of `select.rs` first (files
//! against their checksums, seed and index against `ALG/sweep.json`): an
//! unfinished or damaged one is an error naming it, or left out and named
//! when the caller skips them (`--skip-unfinished`).
//!
//! Older layouts stay readable: a single `run` used to write its files
//! straight into OUT/ (read as a run), and the 2-D RiverSwim wrote
//! `ALG/run-XXX.csv` files (read as runs of ALG).

use super::integrity::{BrokenRun, Damage, Need};
use super::select::{check_run, Unfinished};
use super::sweep_manifest::{self, Manifest};
use super::{AlgorithmName, RunSummary};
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
/// (`run-007.partial` is an unfinished sweep run: [`partial_index`]).
fn run_index(name: &str) -> Option<usize> {
    let digits = name.strip_prefix("run-")?;
    (!digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
        .then(|| digits.parse().ok())
        .flatten()
}

/// Index of a `run-XXX.partial` name (a sweep's run not finished yet).
fn partial_index(name: &str) -> Option<usize> {
    name.strip_suffix(".partial").and_then(run_index)
}

/// The runs found under a directory, by the rule of `select.rs`.
#[derive(Debug, Default)]
pub struct Selection {
    /// The finished, whole runs, sorted by algorithm, then index.
    pub runs: Vec<FoundRun>,
    /// The unfinished or damaged runs left out (only with
    /// [`Unfinished::Skip`]; otherwise they are an error).
    pub skipped: Vec<BrokenRun>,
}

/// The sweep manifest of the algorithm directory `alg_dir`, if any.
fn manifest_of(alg_dir: &Path) -> Result<Option<Manifest>> {
    sweep_manifest::read(&alg_dir.join(sweep_manifest::MANIFEST))
}

/// The run in `dir` itself, if `dir` is one: a finished one in `Ok`, an
/// unfinished or damaged one in `Err`. `algorithm` is its directory's
/// name when known, `manifest` its algorithm's sweep record.
/// True if `dir` holds run directories (`run-XXX/`, `run-XXX.partial/`)
/// or the old RiverSwim files (`run-XXX.csv`): an algorithm directory,
/// never a run.
fn holds_runs(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries.filter_map(|e| e.ok()).any(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            run_index(&name).is_some()
                || partial_index(&name).is_some()
                || name.strip_suffix(".csv").and_then(run_index).is_some()
        })
    })
}

fn as_run(
    dir: &Path,
    algorithm: Option<&str>,
    manifest: Option<&Manifest>,
) -> Option<std::result::Result<FoundRun, BrokenRun>> {
    let calls = calls_path(dir);
    let index = dir
        .file_name()
        .and_then(|n| run_index(&n.to_string_lossy()))
        .unwrap_or(0);
    if holds_runs(dir) {
        // An algorithm directory (the 2-D RiverSwim's has a summary.json of
        // its own, the experiment's): its runs are below it.
        return None;
    }
    if RunSummary::exists(dir) {
        // A robot run, finished (summary.json is written last), checked
        // against the checksums it records and its sweep: a broken run is
        // refused, not averaged in. Published copies keep only calls.csv
        // and summary.json.
        return Some(
            check_run(dir, index, Need::Calls, manifest).map(|summary| FoundRun {
                algorithm: match algorithm {
                    Some(a) => a.into(),
                    None => summary.algorithm,
                },
                index,
                calls,
                dir: dir.to_path_buf(),
                kind: RunKind::Robot,
            }),
        );
    }
    if super::RunInfo::path(dir).is_file() {
        // A robot run still going, or stopped, or its summary removed.
        return Some(Err(BrokenRun {
            dir: dir.to_path_buf(),
            damage: Damage::NoSummary,
        }));
    }
    if !calls.is_file() {
        return None;
    }
    Some(Ok(FoundRun {
        algorithm: match algorithm {
            Some(a) => a.into(),
            None => parent_name(dir).as_str().into(),
        },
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

/// The runs directly under an algorithm directory `dir`: finished ones
/// into `found.runs`, unfinished or damaged ones into `found.skipped`.
fn runs_of_algorithm(dir: &Path, algorithm: &str, found: &mut Selection) -> Result<()> {
    let manifest = manifest_of(dir)?;
    let mut runs = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| swarm_ppl_shared::Error::io(dir, e))? {
        let path = entry?.path();
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if path.is_dir() && run_index(&name).is_some() {
            match as_run(&path, Some(algorithm), manifest.as_ref()) {
                Some(Ok(run)) => runs.push(run),
                Some(Err(broken)) => found.skipped.push(broken),
                // Neither a robot run nor a RiverSwim one: not what a
                // run directory holds.
                None => found.skipped.push(BrokenRun {
                    dir: path,
                    damage: Damage::NoSummary,
                }),
            }
        } else if path.is_dir() && partial_index(&name).is_some() {
            found.skipped.push(BrokenRun {
                dir: path,
                damage: Damage::Partial,
            });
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
    found.runs.extend(runs);
    Ok(())
}

/// Every run under `dir`, whatever level `dir` is: one run, one
/// algorithm's runs, or an experiment of several algorithms; runs come
/// sorted by algorithm, then index. Unfinished or damaged runs (the rule
/// of `select.rs`) are an error naming each, unless `unfinished` skips
/// them ([`Selection::skipped`]). An error names the directory and the
/// layout it looked for when no finished run is found.
pub fn find_runs(dir: &Path, unfinished: Unfinished) -> Result<Selection> {
    if !dir.is_dir() {
        bail!(
            "{}: not a directory (give a results directory: OUT, OUT/ALG or OUT/ALG/run-XXX)",
            dir.display()
        );
    }
    let mut found = Selection::default();
    let lone = dir.file_name().map(|n| n.to_string_lossy().into_owned());
    let lone_manifest = match lone.as_deref().and_then(run_index) {
        Some(_) => dir.parent().map(manifest_of).transpose()?.flatten(),
        None => None,
    };
    if lone.as_deref().and_then(partial_index).is_some() {
        found.skipped.push(BrokenRun {
            dir: dir.to_path_buf(),
            damage: Damage::Partial,
        });
    } else {
        match as_run(dir, None, lone_manifest.as_ref()) {
            Some(Ok(run)) => found.runs.push(run),
            Some(Err(broken)) => found.skipped.push(broken),
            None => {
                runs_of_algorithm(dir, &dir_name(dir), &mut found)?;
                if found.runs.is_empty() && found.skipped.is_empty() {
                    let mut algs: Vec<PathBuf> = std::fs::read_dir(dir)
                        .map_err(|e| swarm_ppl_shared::Error::io(dir, e))?
                        .filter_map(|e| e.ok().map(|e| e.path()))
                        .filter(|p| p.is_dir())
                        .collect();
                    algs.sort();
                    for alg in algs {
                        runs_of_algorithm(&alg, &dir_name(&alg), &mut found)?;
                    }
                }
            }
        }
    }
    if !found.skipped.is_empty() && unfinished == Unfinished::Refuse {
        return Err(super::select::refusal(&found.skipped).into());
    }
    if found.runs.is_empty() {
        bail!(
            "{}: no finished runs found (looked for OUT/ALG/run-XXX/calls.csv with its \
             summary.json, at this level and the two below{})",
            dir.display(),
            match found.skipped.len() {
                0 => String::new(),
                n => format!("; {n} unfinished or damaged left out"),
            }
        );
    }
    found
        .runs
        .sort_by(|a, b| (&a.algorithm, a.index).cmp(&(&b.algorithm, b.index)));
    Ok(found)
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
        let all = find_runs(out.path(), Unfinished::Refuse).unwrap().runs;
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
        assert_eq!(
            find_runs(&out.path().join("ppl-bvr"), Unfinished::Refuse)
                .unwrap()
                .runs
                .len(),
            2
        );
        let one = find_runs(
            &run_dir(out.path(), Algorithm::PplBvr, 1),
            Unfinished::Refuse,
        )
        .unwrap()
        .runs;
        assert_eq!(one.len(), 1);
        assert_eq!((one[0].algorithm.as_str(), one[0].index), ("ppl-bvr", 1));
        assert_eq!(one[0].kind, RunKind::RiverSwim);
        let empty = tempfile::tempdir().unwrap();
        let e = find_runs(empty.path(), Unfinished::Refuse)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no finished runs"), "{e}");
    }
}
