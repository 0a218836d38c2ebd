//! `scripts/slurm-sweep.sh` parses (`bash -n`) and, run as Slurm would run
//! its array tasks (the task variables set by hand), makes each task's
//! shard into one shared directory, which then holds the whole sweep; it
//! runs one shard again by `SWEEP_SHARD`/`SWEEP_SHARDS`, copies a shard's
//! own directory back, keeps its agents off a foreign `XDG_RUNTIME_DIR`,
//! and refuses what docs/CLUSTER.md says it refuses (exit code 2, nothing
//! written). `slurm_cluster.rs` runs it on a real Slurm.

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

/// The script in `dir` with a short maze sweep's settings and `vars` (an
/// empty value removes the variable); nothing else of the caller's
/// environment's Slurm or sweep settings.
fn run(dir: &Path, vars: &[(&str, &str)]) -> Output {
    let text = std::fs::read_to_string(repo_root().join("scenarios/maze.toml")).unwrap();
    let scenario = dir.join("maze.toml");
    std::fs::write(&scenario, text.replace("horizon = 2000", "horizon = 100")).unwrap();
    let mut cmd = Command::new("bash");
    cmd.arg(script())
        .args(["--log-format", "json"])
        .current_dir(dir);
    for (k, _) in std::env::vars() {
        if k.starts_with("SLURM_") || k.starts_with("SWEEP_") || k == "SWARM_PPL_IPC_DIR" {
            cmd.env_remove(k);
        }
    }
    cmd.env("SLURM_CPUS_PER_TASK", "2")
        .env("SWARM_PPL", env!("CARGO_BIN_EXE_swarm-ppl"))
        .env("SWEEP_SCENARIO", &scenario)
        .env("SWEEP_OUT", dir.join("sweep"))
        // ':' as through `sbatch --export`; the same set as ',' below.
        .env("SWEEP_ALGORITHMS", "novelty:expert-only")
        .env("SWEEP_RUNS", RUNS.to_string())
        .env("SWEEP_QUERIES", "2")
        .env("RUST_LOG", "warn");
    for (k, v) in vars {
        if v.is_empty() {
            cmd.env_remove(k);
        } else {
            cmd.env(k, v);
        }
    }
    cmd.output().unwrap()
}

/// The script as array task `id` of `count` (first index `min`).
fn task(dir: &Path, id: usize, min: usize, count: usize) -> Output {
    let (id, min, count) = (id.to_string(), min.to_string(), count.to_string());
    run(
        dir,
        &[
            ("SLURM_ARRAY_TASK_ID", &id),
            ("SLURM_ARRAY_TASK_MIN", &min),
            ("SLURM_ARRAY_TASK_COUNT", &count),
        ],
    )
}

fn succeeded(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn finished_in(out: &Path) -> Vec<(Algorithm, usize)> {
    ALGORITHMS
        .iter()
        .flat_map(|&a| (0..RUNS).map(move |r| (a, r)))
        .filter(|(a, r)| {
            out.join(format!("{}/run-{r:03}/summary.json", a.name()))
                .is_file()
        })
        .collect()
}

fn finished(dir: &Path) -> Vec<(Algorithm, usize)> {
    finished_in(&dir.join("sweep"))
}

fn share(index: usize, count: usize) -> Vec<(Algorithm, usize)> {
    let shard = Shard::new(index, count).unwrap();
    ALGORITHMS
        .iter()
        .flat_map(|&a| (0..RUNS).map(move |r| (a, r)))
        .filter(|&(a, r)| shard.owns(&ALGORITHMS, a, r))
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
fn the_script_asks_for_what_any_node_has() {
    let script = std::fs::read_to_string(script()).unwrap();
    let directives: Vec<&str> = script
        .lines()
        .filter(|l| l.starts_with("#SBATCH"))
        .collect();
    assert!(
        directives.contains(&"#SBATCH --cpus-per-task=1"),
        "{directives:?}"
    );
    for absent in ["--array", "--mem", "--time"] {
        assert!(
            !directives.iter().any(|d| d.contains(absent)),
            "no {absent} in the script (docs/CLUSTER.md, cores, memory, time): {directives:?}"
        );
    }
}

#[test]
fn array_tasks_make_their_shards_and_together_the_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    // An array --array=1-2 (first index 1): task 2 is shard 1 of 2.
    let report = succeeded(&task(tmp.path(), 2, 1, 2));
    assert_eq!(report["shard"], "1/2");
    let expected = share(1, 2);
    assert_eq!(finished(tmp.path()), expected, "only shard 1's runs");
    // Requeued after preemption, a task runs again and skips its runs.
    let report = succeeded(&task(tmp.path(), 2, 1, 2));
    assert_eq!(report["runs_skipped"], expected.len());
    // Commas and '+' are separators too (where no sbatch splits them).
    let out = run(
        tmp.path(),
        &[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
            ("SWEEP_ALGORITHMS", "expert-only,novelty"),
        ],
    );
    assert_eq!(succeeded(&out)["shard"], "0/2");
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
fn one_shard_runs_again_by_sweep_shard_or_by_array_index() {
    let tmp = tempfile::tempdir().unwrap();
    // A job without --array: SWEEP_SHARD of SWEEP_SHARDS.
    let report = succeeded(&run(
        tmp.path(),
        &[("SWEEP_SHARD", "2"), ("SWEEP_SHARDS", "3")],
    ));
    assert_eq!(report["shard"], "2/3");
    assert_eq!(finished(tmp.path()), share(2, 3));
    // --array=2 with SWEEP_SHARDS=3: the array index is the shard.
    let report = succeeded(&run(
        tmp.path(),
        &[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
            ("SWEEP_SHARDS", "3"),
        ],
    ));
    assert_eq!(report["shard"], "2/3");
    assert_eq!(report["runs_skipped"], share(2, 3).len());
}

/// The script refuses, with exit code 2, saying `says`, writing nothing.
fn refused(vars: &[(&str, &str)], says: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let out = run(tmp.path(), vars);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{vars:?}: {err}");
    assert!(err.contains(says), "{vars:?}: {err}");
    assert!(
        !tmp.path().join("sweep").exists(),
        "{vars:?}: nothing written"
    );
}

#[test]
fn what_docs_cluster_says_is_refused_is_refused() {
    let array = |id: &'static str, min: &'static str, count: &'static str| {
        [
            ("SLURM_ARRAY_TASK_ID", id),
            ("SLURM_ARRAY_TASK_MIN", min),
            ("SLURM_ARRAY_TASK_COUNT", count),
        ]
    };
    // A task outside its array (a step: --array=0-9:5).
    refused(&array("5", "0", "2"), "not in 0..1");
    // Not an array task, no SWEEP_SHARD: sbatch without --array.
    refused(&[], "not an array task");
    // An array of one task: not shard 1 of anything.
    refused(&array("1", "1", "1"), "an array of one task");
    // SWEEP_SHARD in an array of several tasks: all would run it.
    let mut vars = array("0", "0", "3").to_vec();
    vars.extend([("SWEEP_SHARD", "1"), ("SWEEP_SHARDS", "3")]);
    refused(&vars, "would all run it at once");
    refused(&[("SWEEP_SHARD", "1")], "needs SWEEP_SHARDS");
    refused(&[("SWEEP_SHARDS", "3")], "needs SWEEP_SHARD");
    refused(
        &[("SWEEP_SHARD", "3"), ("SWEEP_SHARDS", "3")],
        "not in 0..2",
    );
    refused(
        &[("SWEEP_SHARD", "x"), ("SWEEP_SHARDS", "3")],
        "not a number",
    );
    let one = [("SWEEP_SHARD", "0"), ("SWEEP_SHARDS", "1")];
    // Quotes that `sbatch --export` passed through.
    let mut vars = one.to_vec();
    vars.push(("SWEEP_ALGORITHMS", "'ppl-bvr:expert-only'"));
    refused(&vars, "holds quotes");
    // No swarm-ppl where SWARM_PPL says, or on PATH.
    let mut vars = one.to_vec();
    vars.push(("SWARM_PPL", "/nonexistent/target/release/swarm-ppl"));
    refused(
        &vars,
        "SWARM_PPL=/nonexistent/target/release/swarm-ppl is not an executable file",
    );
    let mut vars = one.to_vec();
    vars.extend([("SWARM_PPL", ""), ("PATH", "/usr/bin:/bin")]);
    refused(&vars, "swarm-ppl is not on the PATH");
    let mut vars = one.to_vec();
    vars.push(("SWEEP_SCENARIO", "scenarios/nonexistent.toml"));
    refused(&vars, "is not a file");
    // A copy back needs a directory per shard.
    let mut vars = one.to_vec();
    vars.push(("SWEEP_COPY_BACK", "/nonexistent"));
    refused(&vars, "{shard}");
}

#[test]
fn a_shard_of_its_own_is_copied_back_and_resumes_from_the_copy() {
    let tmp = tempfile::tempdir().unwrap();
    let scratch = tmp.path().join("scratch/s-{shard}");
    let back = tmp.path().join("back");
    let vars = [
        ("SLURM_ARRAY_TASK_ID", "1"),
        ("SLURM_ARRAY_TASK_MIN", "0"),
        ("SLURM_ARRAY_TASK_COUNT", "2"),
        ("SWEEP_OUT", scratch.to_str().unwrap()),
        ("SWEEP_COPY_BACK", back.to_str().unwrap()),
    ];
    let report = succeeded(&run(tmp.path(), &vars));
    assert_eq!(report["shard"], "1/2");
    assert_eq!(finished_in(&back.join("s-1")), share(1, 2));
    let names = |d: &Path| -> Vec<String> {
        std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect()
    };
    assert_eq!(names(&back), ["s-1"], "no copy left aside");
    assert!(
        names(&tmp.path().join("scratch")).is_empty(),
        "scratch freed"
    );
    // Run again on another node (empty scratch): it starts from the copy.
    let report = succeeded(&run(tmp.path(), &vars));
    assert_eq!(report["runs_skipped"], share(1, 2).len());
    assert_eq!(finished_in(&back.join("s-1")), share(1, 2));
}

#[test]
fn agents_meet_in_the_tasks_own_ipc_dir_whatever_xdg_runtime_dir_says() {
    let tmp = tempfile::tempdir().unwrap();
    // XDG_RUNTIME_DIR from a login session: not a directory here.
    let foreign = tmp.path().join("runtime-dir-of-the-login-session");
    std::fs::write(&foreign, "").unwrap();
    let report = succeeded(&run(
        tmp.path(),
        &[
            ("SWEEP_SHARD", "0"),
            ("SWEEP_SHARDS", "1"),
            ("SWEEP_ALGORITHMS", "expert-only"),
            ("SWEEP_RUNS", "1"),
            ("SWEEP_QUERIES", "1"),
            ("SWEEP_TRANSPORT", "processes"),
            ("XDG_RUNTIME_DIR", foreign.to_str().unwrap()),
        ],
    ));
    assert_eq!(report["runs_done"], 1);
    let telemetry: serde_json::Value = serde_json::from_slice(
        &std::fs::read(tmp.path().join("sweep/expert-only/run-000/telemetry.json")).unwrap(),
    )
    .unwrap();
    let root = Path::new(telemetry["root"].as_str().unwrap());
    let own = root.parent().unwrap();
    assert!(own.to_str().unwrap().starts_with("/tmp/spp."), "{root:?}");
    assert!(!own.exists(), "the task's IPC dir {own:?} is removed");
}
