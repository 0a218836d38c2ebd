//! Live telemetry end to end: a real subscriber process beside a short
//! two-robot run gets every call in order and poses during every call; a
//! run's files are the same with telemetry off, with nobody listening and
//! with a subscriber that never reads; the Python example reads a live run.

use orchestrator::transport::process::domain::shm_segments;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use swarm_ppl_shared::telemetry::TelemetryInfo;

const SWARM_PPL: &str = env!("CARGO_BIN_EXE_swarm-ppl");
const PROBE: &str = env!("CARGO_BIN_EXE_swarm-ppl-telemetry-probe");
const QUERIES: usize = 6;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The two-robot scenario with horizon `horizon`. Runs that check poses
/// per call keep call 1 long enough (about a second) for a subscriber
/// process to attach before it ends; the others are as short as can be.
fn two_robot(dir: &Path, horizon: u32) -> PathBuf {
    let text = std::fs::read_to_string(repo_root().join("scenarios/two-robot.toml")).unwrap();
    assert!(text.contains("horizon = 2000"));
    let path = dir.join("two-robot.toml");
    std::fs::write(
        &path,
        text.replace("horizon = 2000", &format!("horizon = {horizon}")),
    )
    .unwrap();
    path
}

/// The run directory of a one-run `--out BASE/name` (OUT/ALG/run-XXX).
fn run_dir(base: &Path, name: &str) -> PathBuf {
    base.join(name).join("ppl-bvr").join("run-000")
}

/// `swarm-ppl run` of the short scenario into the run directory `out` (made
/// by [`run_dir`]), with `extra` flags, its domains under `ipc`.
fn run(scenario: &Path, out: &Path, ipc: &Path, extra: &[&str]) {
    let o = Command::new(SWARM_PPL)
        .arg("run")
        .arg(scenario)
        .args([
            "--algorithm",
            "ppl-bvr",
            "--seed",
            "3",
            "--transport",
            "local",
        ])
        .args(["--queries", &QUERIES.to_string()])
        .arg("--out")
        .arg(out.ancestors().nth(2).expect("a run directory of run_dir"))
        .args(extra)
        .env("SWARM_PPL_IPC_DIR", ipc)
        .env("RUST_LOG", "warn")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "swarm-ppl run: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn probe(out: &Path, extra: &[&str]) -> Child {
    Command::new(PROBE)
        .arg(out)
        .args(extra)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap()
}

fn report(child: Child) -> Value {
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "the probe failed");
    serde_json::from_slice(&o.stdout).unwrap()
}

/// After the run: its telemetry domain and shared memory are gone.
fn assert_torn_down(out: &Path) {
    let info = TelemetryInfo::from_run_dir(out).unwrap();
    assert!(!info.root.exists(), "{} is left", info.root.display());
    assert!(shm_segments(&info.prefix).is_empty(), "shared memory left");
}

#[test]
fn a_subscriber_gets_every_call_in_order_and_poses_during_each() {
    let tmp = tempfile::tempdir().unwrap();
    let (scenario, ipc) = (two_robot(tmp.path(), 1000), tmp.path().join("ipc"));
    let out = run_dir(tmp.path(), "run");
    let child = probe(&out, &[]);
    run(&scenario, &out, &ipc, &["--telemetry-every", "10"]);
    let r = report(child);
    let calls: Vec<u64> = serde_json::from_value(r["calls"].clone()).unwrap();
    assert_eq!(calls, (1..=QUERIES as u64).collect::<Vec<_>>(), "{r}");
    let best: Vec<f64> = serde_json::from_value(r["best"].clone()).unwrap();
    assert!(
        best.windows(2).all(|w| w[1] >= w[0]),
        "best so far never drops: {best:?}"
    );
    let poses: Vec<(u64, u32)> = serde_json::from_value(r["pose_samples"].clone()).unwrap();
    for call in 1..=QUERIES as u32 {
        assert!(
            poses.iter().any(|&(_, c)| c == call),
            "no pose sample during call {call} (a subscriber that attaches late misses \
             the poses of the calls before): {poses:?}"
        );
    }
    assert!(
        poses.windows(2).all(|w| w[1].0 > w[0].0),
        "pose samples in order"
    );
    let events: Vec<String> = serde_json::from_value(r["events"].clone()).unwrap();
    assert_eq!(
        events.last().map(String::as_str),
        Some("finished"),
        "{events:?}"
    );
    assert!(events.iter().any(|e| e == "init done"), "{events:?}");
    assert_eq!(
        events.iter().filter(|e| *e == "call shown").count(),
        QUERIES
    );
    assert_torn_down(&out);
}

#[test]
fn files_are_the_same_without_telemetry_unread_and_stalled() {
    let tmp = tempfile::tempdir().unwrap();
    let (scenario, ipc) = (two_robot(tmp.path(), 100), tmp.path().join("ipc"));
    let off = run_dir(tmp.path(), "off");
    run(&scenario, &off, &ipc, &["--no-telemetry"]);
    let run_json: Value =
        serde_json::from_str(&std::fs::read_to_string(off.join("run.json")).unwrap()).unwrap();
    assert!(run_json["telemetry"].is_null());
    assert!(!off.join("telemetry.json").exists());
    let unread = run_dir(tmp.path(), "unread");
    run(&scenario, &unread, &ipc, &[]);
    assert_torn_down(&unread);
    let stalled = run_dir(tmp.path(), "stalled");
    let child = probe(&stalled, &["--stall"]);
    run(&scenario, &stalled, &ipc, &["--telemetry-every", "1"]);
    assert_eq!(report(child)["stalled"], Value::Bool(true));
    assert_torn_down(&stalled);
    for file in ["calls.csv", "archive.jsonl"] {
        let want = std::fs::read(off.join(file)).unwrap();
        for dir in [&unread, &stalled] {
            assert!(
                std::fs::read(dir.join(file)).unwrap() == want,
                "{} differs from the run without telemetry",
                dir.join(file).display()
            );
        }
    }
}

/// The Python example against a live run, with the interpreter of a venv
/// that has examples/python/requirements.txt (`.ci/run` makes one and
/// sets `SWARM_PPL_PYTHON`); skipped with the reason when there is none.
#[test]
fn the_python_example_reads_a_live_run() {
    let Some(python) = std::env::var_os("SWARM_PPL_PYTHON") else {
        eprintln!(
            "skipped: SWARM_PPL_PYTHON is not set (no venv with examples/python/requirements.txt)"
        );
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let (scenario, ipc) = (two_robot(tmp.path(), 1000), tmp.path().join("ipc"));
    let out = run_dir(tmp.path(), "run");
    let child = Command::new(python)
        .arg(repo_root().join("examples/python/watch.py"))
        .arg(&out)
        .arg("--wait")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    run(&scenario, &out, &ipc, &["--telemetry-every", "5"]);
    let o = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "watch.py failed: {}\n{stdout}",
        String::from_utf8_lossy(&o.stderr)
    );
    for call in 1..=QUERIES {
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with(&format!("call {call} "))),
            "watch.py printed no line for call {call}:\n{stdout}"
        );
    }
    assert!(stdout.contains("poses "), "no pose line:\n{stdout}");
    assert!(
        stdout
            .lines()
            .last()
            .is_some_and(|l| l.contains("finished")),
        "{stdout}"
    );
}
