//! A sweep split into shards (`sweep --shard I/N`), run at once — two
//! shards sharing one directory, one on its own — with one shard killed
//! and re-run, merges into a directory identical to the unsharded sweep;
//! a missing shard and a shard of another sweep are refused, naming what
//! is wrong.

use orchestrator::commands::shard::Shard;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};
use swarm_ppl_shared::ppl::Algorithm;

const ALGORITHMS: [Algorithm; 3] = [Algorithm::PplBvr, Algorithm::Novelty, Algorithm::PplParam];
const RUNS: usize = 4;
const SHARDS: usize = 3;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The maze with a short horizon, so that a run takes a fraction of a second.
fn short_maze(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo_root().join("scenarios/maze.toml")).unwrap();
    assert!(
        text.contains("horizon = 2000"),
        "maze.toml states its horizon"
    );
    let path = dir.join("maze.toml");
    std::fs::write(&path, text.replace("horizon = 2000", "horizon = 200")).unwrap();
    path
}

fn sweep(scenario: &Path, out: &Path, seed: &str, extra: &[&str]) -> Command {
    let names: Vec<&str> = ALGORITHMS.iter().map(|a| a.name()).collect();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
    cmd.arg("sweep")
        .arg(scenario)
        .args(["--algorithms", &names.join(",")])
        .args([
            "--runs",
            &RUNS.to_string(),
            "--queries",
            "4",
            "--seed",
            seed,
        ])
        // No live feed: its telemetry.json names a per-process domain, and
        // this test compares the shards' files with the unsharded sweep's.
        .args(["--transport", "local", "--no-telemetry", "--out"])
        .arg(out)
        .args(extra)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd
}

fn shard_of(scenario: &Path, out: &Path, seed: &str, index: usize) -> Command {
    let shard = format!("{index}/{SHARDS}");
    sweep(scenario, out, seed, &["--shard", &shard, "--jobs", "1"])
}

fn succeed(what: &str, output: Output) -> Output {
    assert!(
        output.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn wait(what: &str, child: Child) -> Output {
    succeed(what, child.wait_with_output().unwrap())
}

fn merge(dirs: &[&Path], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("merge")
        .args(dirs)
        .arg("--out")
        .arg(out)
        .env("RUST_LOG", "warn")
        .output()
        .unwrap()
}

/// The pairs shard `index` makes.
fn share(index: usize) -> Vec<(Algorithm, usize)> {
    let shard = Shard::new(index, SHARDS).unwrap();
    ALGORITHMS
        .iter()
        .flat_map(|&a| (0..RUNS).map(move |r| (a, r)))
        .filter(|&(a, r)| shard.owns(&ALGORITHMS, a, r))
        .collect()
}

fn finished(out: &Path, pairs: &[(Algorithm, usize)]) -> usize {
    pairs
        .iter()
        .filter(|(a, r)| {
            out.join(format!("{}/run-{r:03}/summary.json", a.name()))
                .is_file()
        })
        .count()
}

/// Every file under `root`, by relative path.
fn files(root: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, into: &mut BTreeMap<String, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, into);
            } else {
                let rel = path.strip_prefix(root).unwrap().display().to_string();
                into.insert(rel, std::fs::read(&path).unwrap());
            }
        }
    }
    let mut into = BTreeMap::new();
    walk(root, root, &mut into);
    into
}

/// `summary.json` without its wall-time fields.
fn deterministic_summary(bytes: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    let fields = v.as_object_mut().unwrap();
    for timing in ["wall_seconds", "robot_steps_per_second"] {
        assert!(fields.remove(timing).is_some(), "summary.json has {timing}");
    }
    v
}

/// Same files; deterministic ones byte for byte, timing ones in shape.
fn assert_same_sweep(merged: &Path, whole: &Path) {
    let (m, w) = (files(merged), files(whole));
    assert_eq!(
        m.keys().collect::<Vec<_>>(),
        w.keys().collect::<Vec<_>>(),
        "the same files"
    );
    assert_eq!(
        m.len(),
        ALGORITHMS.len() * (1 + RUNS * 5),
        "sweep.json + 5 files a run"
    );
    for (rel, bytes) in &m {
        let expected = &w[rel];
        if rel.ends_with("timing.csv") {
            let rows = |b: &[u8]| String::from_utf8_lossy(b).lines().count();
            assert_eq!(rows(bytes), rows(expected), "{rel}: one row per call");
        } else if rel.ends_with("summary.json") {
            assert_eq!(
                deterministic_summary(bytes),
                deterministic_summary(expected),
                "{rel}"
            );
        } else if rel.ends_with("run.json") {
            // Provenance names the command line (--shard, --out) and the
            // machine: everything else must match.
            let without = |b: &[u8]| {
                let mut v: serde_json::Value = serde_json::from_slice(b).unwrap();
                v.as_object_mut().unwrap().remove("provenance");
                v
            };
            assert_eq!(without(bytes), without(expected), "{rel}");
        } else {
            assert!(bytes == expected, "{rel} differs from the unsharded sweep");
        }
    }
}

fn refused(output: &Output, out: &Path) -> String {
    assert!(!output.status.success(), "the merge is refused");
    assert!(!out.exists(), "a refused merge writes nothing");
    let err = String::from_utf8_lossy(&output.stderr).to_string();
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn missing(pair: (Algorithm, usize)) -> String {
    format!("{} run {} is missing", pair.0.name(), pair.1)
}

#[test]
fn shards_run_at_once_killed_and_rerun_merge_into_the_unsharded_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_maze(tmp.path());
    let [whole, shared, own, foreign] =
        ["whole", "shared", "own", "foreign"].map(|n| tmp.path().join(n));
    succeed(
        "the unsharded sweep",
        sweep(&scenario, &whole, "5", &["--jobs", "2"])
            .output()
            .unwrap(),
    );

    // Three shards at once: 0 and 1 in one directory, 2 in its own.
    let first = shard_of(&scenario, &shared, "5", 0).spawn().unwrap();
    let mut killed = shard_of(&scenario, &shared, "5", 1).spawn().unwrap();
    let third = shard_of(&scenario, &own, "5", 2).spawn().unwrap();
    let victim = share(1);
    let deadline = Instant::now() + Duration::from_secs(60);
    while finished(&shared, &victim) == 0 && Instant::now() < deadline {
        assert!(
            killed.try_wait().unwrap().is_none(),
            "shard 1 ended before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    killed.kill().unwrap();
    killed.wait().unwrap();
    let done = finished(&shared, &victim);
    assert!(
        (1..victim.len()).contains(&done),
        "shard 1 was killed part way ({done} of {} runs)",
        victim.len()
    );
    wait("shard 0", first);
    wait("shard 2", third);
    assert_eq!(finished(&shared, &share(0)), share(0).len());
    assert_eq!(finished(&own, &share(2)), share(2).len());
    assert_eq!(finished(&own, &share(0)) + finished(&own, &share(1)), 0);

    // The killed shard's unfinished runs keep the merge from happening.
    let merged = tmp.path().join("merged");
    let err = refused(&merge(&[&shared, &own], &merged), &merged);
    let lost: Vec<_> = victim
        .iter()
        .filter(|(a, r)| !shared.join(format!("{}/run-{r:03}", a.name())).exists())
        .collect();
    for &&pair in &lost {
        assert!(err.contains(&missing(pair)), "{err}");
    }

    let rerun = succeed(
        "shard 1 re-run",
        shard_of(&scenario, &shared, "5", 1).output().unwrap(),
    );
    let report: serde_json::Value = serde_json::from_slice(&rerun.stdout).unwrap();
    assert_eq!(report["shard"], "1/3");
    assert_eq!(report["runs_skipped"], done, "finished runs are kept");

    // A missing shard is refused, naming its runs.
    let err = refused(&merge(&[&shared], &merged), &merged);
    for pair in share(2) {
        assert!(err.contains(&missing(pair)), "{err}");
    }
    // A shard of another sweep (another seed) is refused, naming the field.
    succeed(
        "a shard of another sweep",
        shard_of(&scenario, &foreign, "6", 2).output().unwrap(),
    );
    let err = refused(&merge(&[&shared, &foreign], &merged), &merged);
    assert!(
        err.contains(&format!(
            "{} is a shard of another sweep",
            foreign.display()
        )) && err.contains("--seed 6")
            && err.contains("with 5"),
        "{err}"
    );

    succeed("the merge", merge(&[&shared, &own], &merged));
    assert_same_sweep(&merged, &whole);
}

#[test]
fn a_bad_shard_value_names_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_maze(tmp.path());
    for (value, says) in [
        ("3/3", "does not exist"),
        ("0/0", "at least 1"),
        ("x", "I/N"),
    ] {
        let out = sweep(&scenario, &tmp.path().join("s"), "5", &["--shard", value])
            .output()
            .unwrap();
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--shard") && err.contains(says),
            "{value}: {err}"
        );
        assert!(!tmp.path().join("s").exists(), "nothing was started");
    }
}
