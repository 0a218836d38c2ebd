//! `swarm-ppl merge DIR… --out MERGED`: join the shards of one sweep.
//!
//! Shards made in separate directories (`sweep --shard I/N --out DIR_I`)
//! are checked to be of one sweep — per algorithm, every directory's
//! `ALG/sweep.json` names the same experiment (`Difference::between`) —
//! and to hold every run `0..runs` of every algorithm exactly once. All
//! problems are reported together (`MergeError`), naming the algorithm, the
//! run and the directories, and nothing is written then. Otherwise the runs
//! are copied into `MERGED.partial/`, renamed to `MERGED/` when whole.
//!
//! The copy is byte for byte, so every deterministic file (`run.json`,
//! `calls.csv`, `archive.jsonl`, `sweep.json`) is identical to what an
//! unsharded sweep of the same parameters writes. `timing.csv` and the
//! timing fields of `summary.json` are copied too: they are the wall times
//! the run really took on its shard's host, which no other sweep
//! reproduces.

mod problem;

pub use problem::{MergeError, Problem};

use crate::results::integrity::{verify, Need};
use crate::results::select::check_run;
use crate::results::sweep_manifest::{self, Difference, Manifest, MANIFEST};
use crate::results::OutputLock;
use anyhow::{Context, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// Sweep directories: shards of one sweep (`sweep --shard I/N`).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// The merged sweep directory (must not exist, or be empty).
    #[arg(long)]
    pub out: PathBuf,
}

/// What the merged directory will hold, checked.
#[derive(Debug)]
pub struct Plan {
    algorithms: BTreeMap<String, AlgorithmPlan>,
}

#[derive(Debug)]
struct AlgorithmPlan {
    /// The manifest file with the largest `runs`, byte for byte.
    manifest: Vec<u8>,
    /// Run r's source directory, for r in 0..runs.
    runs: Vec<PathBuf>,
}

/// One algorithm of one input directory.
struct Found {
    manifest: Manifest,
    bytes: Vec<u8>,
    finished: BTreeMap<usize, PathBuf>,
    unfinished: BTreeMap<usize, PathBuf>,
}

/// `run-XXX` (as `sweep` names it) → (XXX, is it `.partial`).
fn run_index(name: &str) -> Option<(usize, bool)> {
    let (stem, partial) = match name.strip_suffix(".partial") {
        Some(stem) => (stem, true),
        None => (name, false),
    };
    let digits = stem.strip_prefix("run-")?;
    if !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let run: usize = digits.parse().ok()?;
    (format!("run-{run:03}") == stem).then_some((run, partial))
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> anyhow::Error + '_ {
    move |e| swarm_ppl_shared::Error::io(path, e).into()
}

/// The subdirectories of `dir`, sorted by name.
fn subdirs(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        if entry.file_type().map_err(io(dir))?.is_dir() {
            out.push((
                entry.file_name().to_string_lossy().into_owned(),
                entry.path(),
            ));
        }
    }
    out.sort();
    Ok(out)
}

/// Read one input directory: its algorithms, or the problem with it.
fn scan(dir: &Path, problems: &mut Vec<Problem>) -> Result<BTreeMap<String, Found>> {
    let mut algorithms = BTreeMap::new();
    for (name, alg_dir) in subdirs(dir)? {
        let runs: Vec<(String, PathBuf)> = subdirs(&alg_dir)?
            .into_iter()
            .filter(|(n, _)| run_index(n).is_some())
            .collect();
        let manifest_path = alg_dir.join(MANIFEST);
        let Some(manifest) = sweep_manifest::read(&manifest_path)? else {
            if !runs.is_empty() {
                problems.push(Problem::NoManifest { dir: alg_dir });
            }
            continue;
        };
        let bytes = std::fs::read(&manifest_path).map_err(io(&manifest_path))?;
        let mut found = Found {
            manifest,
            bytes,
            finished: BTreeMap::new(),
            unfinished: BTreeMap::new(),
        };
        for (run_name, path) in runs {
            let (run, partial) = run_index(&run_name).expect("filtered above");
            // A finished run is renamed into place after its summary.json;
            // a broken one (files unlike its checksums, or a seed unlike
            // the one the sweep gives its index) is not copied. Runs past
            // the sweep's count are reported below, with every shard's.
            if !partial && path.join("summary.json").is_file() {
                let checked = if run < found.manifest.runs {
                    check_run(&path, run, Need::Whole, Some(&found.manifest)).map(drop)
                } else {
                    verify(&path, Need::Whole).map(drop)
                };
                if let Err(broken) = checked {
                    problems.push(Problem::Broken {
                        algorithm: name.clone(),
                        run,
                        why: broken.to_string(),
                    });
                }
                found.finished.insert(run, path);
            } else {
                found.unfinished.insert(run, path);
            }
        }
        algorithms.insert(name, found);
    }
    if algorithms.is_empty() {
        problems.push(Problem::NotASweep {
            dir: dir.to_path_buf(),
        });
    }
    Ok(algorithms)
}

/// Check that `dirs` are the whole of one sweep, and say where each run is.
/// Errors: I/O errors naming the path, or a [`MergeError`] with every
/// problem found.
pub fn plan(dirs: &[PathBuf]) -> Result<Plan> {
    let mut problems = Vec::new();
    let mut seen = Vec::new();
    let mut inputs = Vec::new();
    for dir in dirs {
        let canonical = std::fs::canonicalize(dir).map_err(io(dir))?;
        if seen.contains(&canonical) {
            problems.push(Problem::SameDirectory { dir: dir.clone() });
            continue;
        }
        seen.push(canonical);
        inputs.push((dir.clone(), scan(dir, &mut problems)?));
    }
    // Per algorithm: (directory, what it holds), in the order given.
    let mut by_algorithm: BTreeMap<String, Vec<(&PathBuf, &Found)>> = BTreeMap::new();
    for (dir, algorithms) in &inputs {
        for (name, found) in algorithms {
            by_algorithm
                .entry(name.clone())
                .or_default()
                .push((dir, found));
        }
    }
    let mut algorithms = BTreeMap::new();
    for (name, mut holders) in by_algorithm {
        let (reference_dir, reference) = holders[0];
        // Another sweep's runs are reported as such, not as duplicates.
        holders.retain(|&(dir, found)| {
            let Some(difference) = Difference::between(&found.manifest, &reference.manifest) else {
                return true;
            };
            problems.push(Problem::OtherSweep {
                algorithm: name.clone(),
                dir: dir.clone(),
                reference: reference_dir.clone(),
                difference,
                found: difference.value(&found.manifest),
                expected: difference.value(&reference.manifest),
            });
            false
        });
        let widest = holders
            .iter()
            .map(|&(_, f)| f)
            .max_by_key(|f| f.manifest.runs)
            .expect("an algorithm has a holder");
        let runs = widest.manifest.runs;
        let mut sources = Vec::with_capacity(runs);
        for run in 0..runs {
            let have: Vec<(&PathBuf, &PathBuf)> = holders
                .iter()
                .filter_map(|&(dir, f)| f.finished.get(&run).map(|src| (dir, src)))
                .collect();
            match have.as_slice() {
                [(_, src)] => sources.push((*src).clone()),
                [] => problems.push(Problem::Missing {
                    algorithm: name.clone(),
                    run,
                    unfinished: holders
                        .iter()
                        .filter_map(|&(_, f)| f.unfinished.get(&run).cloned())
                        .collect(),
                }),
                _ => problems.push(Problem::Duplicate {
                    algorithm: name.clone(),
                    run,
                    dirs: have.iter().map(|&(dir, _)| dir.clone()).collect(),
                }),
            }
        }
        for &(dir, found) in &holders {
            for &run in found.finished.keys().filter(|&&r| r >= runs) {
                problems.push(Problem::BeyondRuns {
                    algorithm: name.clone(),
                    run,
                    dir: dir.clone(),
                    runs,
                });
            }
        }
        algorithms.insert(
            name,
            AlgorithmPlan {
                manifest: widest.bytes.clone(),
                runs: sources,
            },
        );
    }
    if problems.is_empty() {
        Ok(Plan { algorithms })
    } else {
        Err(MergeError { problems }.into())
    }
}

/// `out` as a sibling with `.partial` appended (the staging directory).
fn staging(out: &Path) -> Result<PathBuf> {
    let name = out.file_name().with_context(|| {
        format!(
            "--out {}: give the merged directory a name of its own",
            out.display()
        )
    })?;
    let mut staged = name.to_owned();
    staged.push(".partial");
    Ok(out.with_file_name(staged))
}

fn copy_dir(src: &Path, dst: &Path) -> Result<()> {
    std::fs::create_dir(dst).map_err(io(dst))?;
    for entry in std::fs::read_dir(src).map_err(io(src))? {
        let entry = entry.map_err(io(src))?;
        let to = dst.join(entry.file_name());
        if entry.file_type().map_err(io(src))?.is_dir() {
            copy_dir(&entry.path(), &to)?;
        } else {
            std::fs::copy(entry.path(), &to).map_err(io(&entry.path()))?;
        }
    }
    Ok(())
}

impl Plan {
    /// Runs per algorithm.
    pub fn runs(&self) -> BTreeMap<&str, usize> {
        self.algorithms
            .iter()
            .map(|(name, p)| (name.as_str(), p.runs.len()))
            .collect()
    }

    /// Copy everything into `out` (which must not exist, or be empty),
    /// through `out.partial/` so that `out` appears whole.
    pub fn write(&self, out: &Path) -> Result<()> {
        if out.exists() {
            let mut entries = std::fs::read_dir(out).map_err(io(out))?;
            if entries.next().is_some() {
                anyhow::bail!(
                    "--out {}: exists and is not empty; merge into a new directory",
                    out.display()
                );
            }
        }
        let staged = staging(out)?;
        // One merge into `out` at a time: the lock lives in the staging
        // directory and moves with it into `out`, released (and removed)
        // once `out` is whole. (A merge that passed the check above while
        // another finished fails at the rename: `out` is not empty.)
        let mut owner = OutputLock::exclusive(&staged)?;
        // Anything else in the staging directory was left by a merge that
        // was stopped: ours to redo.
        for entry in std::fs::read_dir(&staged).map_err(io(&staged))? {
            let path = entry.map_err(io(&staged))?.path();
            if path == owner.path() {
                continue;
            }
            if path.is_dir() {
                std::fs::remove_dir_all(&path).map_err(io(&path))?;
            } else {
                std::fs::remove_file(&path).map_err(io(&path))?;
            }
        }
        for (name, p) in &self.algorithms {
            let alg_dir = staged.join(name);
            crate::results::create_dir(&alg_dir)?;
            let manifest = alg_dir.join(MANIFEST);
            std::fs::write(&manifest, &p.manifest).map_err(io(&manifest))?;
            for (run, src) in p.runs.iter().enumerate() {
                copy_dir(src, &alg_dir.join(format!("run-{run:03}")))?;
            }
        }
        std::fs::rename(&staged, out)
            .with_context(|| format!("moving {} to {}", staged.display(), out.display()))?;
        owner.moved_to(out);
        Ok(())
    }
}

/// Execute `merge`.
pub fn execute(args: &MergeArgs) -> Result<()> {
    let plan = plan(&args.dirs)?;
    plan.write(&args.out)?;
    crate::stdout::line(
        serde_json::json!({ "out": args.out, "runs": plan.runs(), "from": args.dirs }),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fake sweep directory: `runs` of manifest, finished and `.partial` runs.
    fn fake(dir: &Path, alg: &str, seed: u64, runs: usize, finished: &[usize], partial: &[usize]) {
        let alg_dir = dir.join(alg);
        std::fs::create_dir_all(&alg_dir).unwrap();
        let manifest = Manifest {
            algorithm: alg.into(),
            queries: 3,
            seed,
            runs,
            scenario: serde_json::json!({"name": "maze"}),
        };
        std::fs::write(
            alg_dir.join(MANIFEST),
            serde_json::to_string_pretty(&manifest).unwrap(),
        )
        .unwrap();
        for &r in finished {
            let run = alg_dir.join(format!("run-{r:03}"));
            std::fs::create_dir_all(&run).unwrap();
            std::fs::write(run.join("calls.csv"), format!("{alg} {r}\n")).unwrap();
            std::fs::write(run.join("archive.jsonl"), "").unwrap();
            finished_summary(&run, manifest.run_seed(r));
        }
        for &r in partial {
            std::fs::create_dir_all(alg_dir.join(format!("run-{r:03}.partial"))).unwrap();
        }
    }

    /// A summary.json that records the run's files as they are (no calls:
    /// calls.csv's one line is its "header") and the seed `seed`.
    fn finished_summary(run: &Path, seed: u64) {
        crate::results::RunSummary {
            schema_version: crate::results::SCHEMA_VERSION,
            algorithm: "fake".into(),
            scenario_name: None,
            seed,
            expert_calls: 0,
            expert_calls_to_goal: None,
            final_best_return: None,
            bvr_states: 0,
            robot_steps: 0,
            robot_steps_per_second: 0.0,
            wall_seconds: 0.0,
            rank_fits_at_pass_limit: 0,
            stopped_early: None,
            noise: None,
            questions_per_call: None,
            files: crate::results::integrity::checks(run).unwrap(),
        }
        .write(run)
        .unwrap();
    }

    fn problems(dirs: &[PathBuf]) -> Vec<Problem> {
        let err = plan(dirs).unwrap_err();
        err.downcast_ref::<MergeError>()
            .unwrap_or_else(|| panic!("a MergeError: {err:#}"))
            .problems
            .clone()
    }

    #[test]
    fn run_names_are_sweeps_own() {
        assert_eq!(run_index("run-007"), Some((7, false)));
        assert_eq!(run_index("run-1234.partial"), Some((1234, true)));
        for other in [
            "run-7",
            "run-",
            "run-0x1",
            "run-007.old",
            "sweep.json",
            "run--01",
        ] {
            assert_eq!(run_index(other), None, "{other}");
        }
    }

    #[test]
    fn complete_shards_merge_byte_for_byte() {
        let tmp = tempfile::tempdir().unwrap();
        let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
        fake(&a, "novelty", 5, 3, &[0, 2], &[]);
        fake(&b, "novelty", 5, 3, &[1], &[]);
        fake(&b, "ppl-bvr", 5, 1, &[0], &[]);
        let out = tmp.path().join("merged");
        let plan = plan(&[a.clone(), b.clone()]).unwrap();
        plan.write(&out).unwrap();
        for r in 0..3 {
            let got = std::fs::read_to_string(out.join(format!("novelty/run-{r:03}/calls.csv")));
            assert_eq!(got.unwrap(), format!("novelty {r}\n"));
        }
        assert_eq!(
            std::fs::read(out.join("novelty").join(MANIFEST)).unwrap(),
            std::fs::read(a.join("novelty").join(MANIFEST)).unwrap()
        );
        assert!(out.join("ppl-bvr/run-000/summary.json").is_file());
        assert!(!staging(&out).unwrap().exists());
        assert!(
            !out.join(crate::results::lock::LOCK_FILE).exists(),
            "the merge's lock leaves with it"
        );
        // A second merge into the same, now full, directory is refused.
        let err = plan.write(&out).unwrap_err().to_string();
        assert!(err.contains("not empty"), "{err}");
    }

    #[test]
    fn missing_duplicated_and_foreign_runs_are_each_named() {
        let tmp = tempfile::tempdir().unwrap();
        let [a, b, c] = ["a", "b", "c"].map(|n| tmp.path().join(n));
        fake(&a, "novelty", 5, 4, &[0, 1], &[]);
        fake(&b, "novelty", 5, 4, &[1], &[3]);
        fake(&c, "novelty", 6, 4, &[2], &[]); // fills no gap
        let found = problems(&[a.clone(), b.clone(), c.clone()]);
        let foreign = Problem::OtherSweep {
            algorithm: "novelty".into(),
            dir: c.clone(),
            reference: a.clone(),
            difference: Difference::Seed,
            found: "6".into(),
            expected: "5".into(),
        };
        let duplicate = Problem::Duplicate {
            algorithm: "novelty".into(),
            run: 1,
            dirs: vec![a.clone(), b.clone()],
        };
        let missing = |run, unfinished: Vec<PathBuf>| Problem::Missing {
            algorithm: "novelty".into(),
            run,
            unfinished,
        };
        assert_eq!(
            found,
            vec![
                foreign,
                duplicate,
                missing(2, vec![]),
                missing(3, vec![b.join("novelty/run-003.partial")]),
            ]
        );
        let message = MergeError { problems: found }.to_string();
        assert!(message.contains("novelty run 2 is missing"), "{message}");
        assert!(message.contains("--seed 6"), "{message}");
        assert!(!tmp.path().join("merged").exists());
    }

    #[test]
    fn a_broken_run_is_named_and_not_merged() {
        let tmp = tempfile::tempdir().unwrap();
        let a = tmp.path().join("a");
        fake(&a, "novelty", 5, 2, &[0, 1], &[]);
        std::fs::write(a.join("novelty/run-001/calls.csv"), "novelty 1, cut").unwrap();
        let found = problems(std::slice::from_ref(&a));
        assert!(
            matches!(&found[..], [Problem::Broken { run: 1, why, .. }] if why.contains("calls.csv")),
            "{found:?}"
        );
        assert!(MergeError { problems: found }
            .to_string()
            .contains("novelty run 1 is broken"));
    }

    #[test]
    fn inputs_that_are_no_sweep_are_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let (a, empty, stray) = (
            tmp.path().join("a"),
            tmp.path().join("empty"),
            tmp.path().join("stray"),
        );
        fake(&a, "novelty", 5, 1, &[0], &[]);
        std::fs::create_dir_all(&empty).unwrap();
        std::fs::create_dir_all(stray.join("novelty/run-000")).unwrap();
        fake(&stray, "ppl-bvr", 5, 1, &[], &[]);
        let found = problems(&[
            a.clone(),
            tmp.path().join("./a"),
            empty.clone(),
            stray.clone(),
        ]);
        assert_eq!(
            found,
            vec![
                Problem::SameDirectory {
                    dir: tmp.path().join("./a")
                },
                Problem::NotASweep { dir: empty },
                Problem::NoManifest {
                    dir: stray.join("novelty")
                },
                Problem::Missing {
                    algorithm: "ppl-bvr".into(),
                    run: 0,
                    unfinished: vec![]
                },
            ]
        );
        let err = plan(&[tmp.path().join("nowhere")]).unwrap_err();
        assert!(format!("{err:#}").contains("nowhere"), "{err:#}");
    }
}
