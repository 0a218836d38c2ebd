//! `scripts/slurm-sweep.sh` parses (`bash -n`) and, run as Slurm would run
//! its array tasks (the task variables set by hand), makes each task's
//! shard into one shared directory, which then holds the whole sweep.

use orchestrator::commands::shard::Shard;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use swarm_ppl_shared::ppl::Algorithm;

const ALGORITHMS: [Algorithm; 2] = [Algorithm::Novelty, Algorithm::ExpertOnly];
const RUNS: usize = 3;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn script() -> PathBuf {
    repo_root().join("scripts/slurm-sweep.sh")
}

/// The script as array task `id` of `count` (first index `min`).
fn task(dir: &Path, id: usize, min: usize, count: usize) -> Output {
    let text = std::fs::read_to_string(repo_root().join("scenarios/maze.toml")).unwrap();
    let scenario = dir.join("maze.toml");
    std::fs::write(&scenario, text.replace("horizon = 2000", "horizon = 100")).unwrap();
    let names: Vec<&str> = ALGORITHMS.iter().map(|a| a.name()).collect();
    Command::new("bash")
        .arg(script())
        .args(["--log-format", "json"])
        .current_dir(dir)
        .env("SLURM_ARRAY_TASK_ID", id.to_string())
        .env("SLURM_ARRAY_TASK_MIN", min.to_string())
        .env("SLURM_ARRAY_TASK_COUNT", count.to_string())
        .env("SLURM_CPUS_PER_TASK", "2")
        .env("SWARM_PPL", env!("CARGO_BIN_EXE_swarm-ppl"))
        .env("SWEEP_SCENARIO", &scenario)
        .env("SWEEP_OUT", dir.join("sweep"))
        .env("SWEEP_ALGORITHMS", names.join(","))
        .env("SWEEP_RUNS", RUNS.to_string())
        .env("SWEEP_QUERIES", "2")
        .env("RUST_LOG", "warn")
        .output()
        .unwrap()
}

fn finished(dir: &Path) -> Vec<(Algorithm, usize)> {
    ALGORITHMS
        .iter()
        .flat_map(|&a| (0..RUNS).map(move |r| (a, r)))
        .filter(|(a, r)| {
            dir.join(format!("sweep/{}/run-{r:03}/summary.json", a.name()))
                .is_file()
        })
        .collect()
}

#[test]
fn the_script_parses() {
    let out = Command::new("bash")
        .arg("-n")
        .arg(script())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn docs_cluster_shows_the_script_as_it_is() {
    let doc = std::fs::read_to_string(repo_root().join("docs/CLUSTER.md")).unwrap();
    let script = std::fs::read_to_string(script()).unwrap();
    assert!(
        doc.contains(&format!("```bash\n{script}```")),
        "docs/CLUSTER.md shows scripts/slurm-sweep.sh verbatim; copy it again"
    );
}

#[test]
fn array_tasks_make_their_shards_and_together_the_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    // An array --array=1-2 (first index 1): task 2 is shard 1 of 2.
    let out = task(tmp.path(), 2, 1, 2);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["shard"], "1/2");
    let shard = Shard::new(1, 2).unwrap();
    let expected: Vec<_> = ALGORITHMS
        .iter()
        .flat_map(|&a| (0..RUNS).map(move |r| (a, r)))
        .filter(|&(a, r)| shard.owns(&ALGORITHMS, a, r))
        .collect();
    assert_eq!(finished(tmp.path()), expected, "only shard 1's runs");
    // Requeued after preemption, a task runs again and skips its runs.
    let again = task(tmp.path(), 2, 1, 2);
    let report: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(report["runs_skipped"], expected.len());
    let out = task(tmp.path(), 1, 1, 2);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(finished(tmp.path()).len(), ALGORITHMS.len() * RUNS);
    // `merge` of the shared directory finds the sweep whole.
    let merged = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("merge")
        .arg(tmp.path().join("sweep"))
        .arg("--out")
        .arg(tmp.path().join("merged"))
        .output()
        .unwrap();
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
}

#[test]
fn a_task_outside_the_array_or_outside_slurm_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = task(tmp.path(), 5, 0, 2);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not in 0..1"));
    let bare = Command::new("bash")
        .arg(script())
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert!(!bare.status.success());
    assert!(String::from_utf8_lossy(&bare.stderr).contains("SLURM_ARRAY_TASK_ID"));
    assert!(!tmp.path().join("sweep").exists());
}
