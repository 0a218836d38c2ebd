//! A sweep killed at any moment and started again with the same command
//! resumes, and ends with the same results as an uninterrupted sweep.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn swarm_ppl() -> Command {
    Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn sweep_command(out: &Path) -> Command {
    sweep_with(out, "expert-only,ppl-noinit", "3", "4")
}

fn sweep_with(out: &Path, algorithms: &str, runs: &str, queries: &str) -> Command {
    let mut cmd = swarm_ppl();
    cmd.arg("sweep")
        .arg(repo_root().join("scenarios/maze.toml"))
        .args([
            "--algorithms",
            algorithms,
            "--runs",
            runs,
            "--queries",
            queries,
            "--seed",
            "5",
        ])
        .args(["--jobs", "2", "--transport", "local", "--out"])
        .arg(out)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    cmd
}

/// Every deterministic file of a sweep, by relative path.
fn deterministic_files(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    for alg in ["expert-only", "ppl-noinit"] {
        for run in 0..3 {
            for name in ["calls.csv", "archive.jsonl", "run.json"] {
                let rel = format!("{alg}/run-{run:03}/{name}");
                let mut bytes =
                    std::fs::read(out.join(&rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
                if name == "run.json" {
                    // Provenance names the command line (its --out) and
                    // the machine: everything else must match.
                    let mut info: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                    info.as_object_mut().unwrap().remove("provenance");
                    bytes = serde_json::to_vec(&info).unwrap();
                }
                files.push((rel, bytes));
            }
        }
    }
    files
}

fn finished_runs(out: &Path) -> usize {
    ["expert-only", "ppl-noinit"]
        .iter()
        .flat_map(|alg| (0..3).map(move |r| out.join(format!("{alg}/run-{r:03}/summary.json"))))
        .filter(|p| p.is_file())
        .count()
}

#[test]
fn killed_sweep_resumes_to_identical_results() {
    let tmp = tempfile::tempdir().unwrap();
    let (whole, killed) = (tmp.path().join("whole"), tmp.path().join("killed"));
    assert!(sweep_command(&whole).status().unwrap().success());
    assert_eq!(finished_runs(&whole), 6);

    // Kill the second sweep once some but not all runs have finished.
    let mut child = sweep_command(&killed).spawn().unwrap();
    let deadline = Instant::now() + Duration::from_secs(300);
    while finished_runs(&killed) < 2 && Instant::now() < deadline {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    let after_kill = finished_runs(&killed);
    assert!(
        after_kill < 6 || child.try_wait().is_ok(),
        "the sweep was interrupted or had finished"
    );

    assert!(
        sweep_command(&killed).status().unwrap().success(),
        "the resumed sweep succeeds"
    );
    assert_eq!(finished_runs(&killed), 6);
    assert_eq!(deterministic_files(&whole), deterministic_files(&killed));
    // No partial directories are left behind.
    for alg in ["expert-only", "ppl-noinit"] {
        for entry in std::fs::read_dir(killed.join(alg)).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().to_string();
            assert!(!name.ends_with(".partial"), "{alg}/{name} left behind");
        }
    }
}

#[test]
fn unwritable_out_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("not-a-dir");
    std::fs::write(&file, b"x").unwrap();
    let out = sweep_command(&file.join("sub"))
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not-a-dir"), "the error names the path: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn resuming_with_other_parameters_is_refused_and_algorithms_may_differ() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let sweep = |algorithms: &str, queries: &str| {
        sweep_with(&out, algorithms, "1", queries)
            .stderr(Stdio::piped())
            .output()
            .unwrap()
    };
    assert!(sweep("expert-only", "3").status.success());
    // Another algorithm with another budget shares the directory.
    assert!(sweep("ppl-noinit", "2").status.success());
    // The same algorithm with another budget is refused, naming the field.
    let refused = sweep("expert-only", "5");
    assert!(!refused.status.success());
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        err.contains("expert-only") && err.contains("--queries 3") && err.contains("gives 5"),
        "{err}"
    );
    let rows = std::fs::read_to_string(out.join("expert-only/run-000/calls.csv")).unwrap();
    assert_eq!(rows.lines().count(), 1 + 3, "the finished run is untouched");
}

/// A sweep published with scripts/export-results.sh (calls.csv and
/// summary.json of each run, archive.jsonl left behind) resumes on another
/// machine with `--keep-published`: the published runs are kept as they
/// are, the missing ones are made — and they are the runs an unbroken
/// sweep makes. Without the flag the published runs are broken ones.
#[test]
fn a_published_sweep_resumes_with_keep_published() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    let (whole, part) = (results.join("whole"), results.join("part"));
    let sweep = |out: &Path, runs: &str, extra: &[&str]| {
        sweep_with(out, "expert-only", runs, "4")
            .args(extra)
            .stderr(Stdio::piped())
            .output()
            .unwrap()
    };
    assert!(sweep(&whole, "3", &[]).status.success());
    assert!(sweep(&part, "2", &[]).status.success());
    // Publish `part` the way the docs are made: a copy of the repository's
    // script, run in a scratch tree with `results/part`.
    std::fs::create_dir_all(tmp.path().join("scripts")).unwrap();
    std::fs::copy(
        repo_root().join("scripts/export-results.sh"),
        tmp.path().join("scripts/export-results.sh"),
    )
    .unwrap();
    let exported = Command::new("bash")
        .arg(tmp.path().join("scripts/export-results.sh"))
        .arg("part")
        .status()
        .unwrap();
    assert!(exported.success());
    let published = tmp.path().join("docs/results/part");
    assert!(!published.join("expert-only/run-000/archive.jsonl").exists());
    // A sweep.json per algorithm travels with it; its runs are kept.
    let again = sweep(&published, "3", &[]);
    assert!(!again.status.success(), "published runs lack archive.jsonl");
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(err.contains("archive.jsonl is missing"), "{err}");
    let kept = published.join("expert-only/run-000/calls.csv");
    let before = std::fs::read(&kept).unwrap();
    let resumed = sweep(&published, "3", &["--keep-published"]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert_eq!(std::fs::read(&kept).unwrap(), before);
    assert!(!published.join("expert-only/run-000/archive.jsonl").exists());
    for run in 0..3 {
        let rel = format!("expert-only/run-{run:03}/calls.csv");
        assert_eq!(
            std::fs::read(published.join(&rel)).unwrap(),
            std::fs::read(whole.join(&rel)).unwrap(),
            "{rel}"
        );
    }
}
