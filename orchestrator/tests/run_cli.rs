//! `swarm-ppl run` end to end on the real world: the files a run leaves,
//! the same seed giving the same bytes in every transport, and errors.

mod common;

use common::short_scenario;
use std::path::Path;
use std::process::{Command, Output};

fn run(scenario: &Path, algorithm: &str, transport: &str, out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("run")
        .arg(scenario)
        .args([
            "--algorithm",
            algorithm,
            "--seed",
            "3",
            "--queries",
            "4",
            "--transport",
            transport,
            "--out",
        ])
        .arg(out)
        .args(extra)
        .env("RUST_LOG", "warn")
        .output()
        .unwrap()
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_run_leaves_its_files() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 300);
    let out = tmp.path().join("maze");
    let o = run(&scenario, "ppl-bvr", "local", &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let calls = String::from_utf8(read(&out.join("ppl-bvr/run-000/calls.csv"))).unwrap();
    let mut lines = calls.lines();
    assert_eq!(
        lines.next().unwrap(),
        "call,true_return,best_so_far,alpha,sigma,bvr_states,robot_steps,fit_objective,pairs"
    );
    assert_eq!(lines.count(), 4, "one row per expert call");
    let archive = String::from_utf8(read(&out.join("ppl-bvr/run-000/archive.jsonl"))).unwrap();
    assert_eq!(archive.lines().count(), 4);
    let first: serde_json::Value = serde_json::from_str(archive.lines().next().unwrap()).unwrap();
    assert_eq!(first["theta"].as_array().unwrap().len(), 112);
    let summary: serde_json::Value =
        serde_json::from_slice(&read(&out.join("ppl-bvr/run-000/summary.json"))).unwrap();
    for key in [
        "expert_calls_to_goal",
        "final_best_return",
        "bvr_states",
        "robot_steps",
        "robot_steps_per_second",
    ] {
        assert!(summary.get(key).is_some(), "summary.json has {key}");
    }
    // 2 init phases of 20 ES iterations and 2 phases of 10, λ = 7 episodes of 300 steps.
    assert_eq!(summary["robot_steps"], (2 * 20 + 2 * 10) * 7 * 300);
}

#[test]
fn same_seed_same_bytes_in_every_transport() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "two-robot.toml", 200);
    let mut outputs = Vec::new();
    // Two synchronized robot-agent processes on the two-robot task against
    // the same run in-process.
    for transport in ["local", "threads", "local", "processes"] {
        let out = tmp.path().join(format!("out-{}", outputs.len()));
        let o = run(&scenario, "ppl-noinit", transport, &out, &[]);
        assert!(
            o.status.success(),
            "{transport}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        outputs.push((
            read(&out.join("ppl-noinit/run-000/calls.csv")),
            read(&out.join("ppl-noinit/run-000/archive.jsonl")),
        ));
    }
    assert_eq!(outputs[0], outputs[2], "same seed, same bytes");
    assert_eq!(
        outputs[0], outputs[1],
        "threads give the same bytes as the single-thread loop"
    );
    assert_eq!(
        outputs[0], outputs[3],
        "two agent processes give the same bytes as the single-thread loop"
    );
}

#[test]
fn bad_inputs_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 100);
    let o = run(&scenario, "ppl-magic", "local", &tmp.path().join("x"), &[]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("ppl-magic") && err.contains("expert-only"),
        "{err}"
    );

    let bad = tmp.path().join("bad.toml");
    std::fs::write(
        &bad,
        std::fs::read_to_string(&scenario)
            .unwrap()
            .replace("lanes = 7", "lanes = 7\nlanez = 3"),
    )
    .unwrap();
    let o = run(&bad, "ppl-bvr", "local", &tmp.path().join("y"), &[]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.toml") && err.contains("lanez"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn ctrl_c_stops_between_calls_keeps_them_and_exits_130() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 300);
    let out = tmp.path().join("interrupted");
    let child = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("run")
        .arg(&scenario)
        .args(["--algorithm", "expert-only", "--queries", "100000"])
        .args(["--transport", "local", "--out"])
        .arg(&out)
        .env("RUST_LOG", "warn")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let rows = || {
        std::fs::read_to_string(out.join("expert-only/run-000/calls.csv"))
            .map(|t| t.lines().count().saturating_sub(1))
            .unwrap_or(0)
    };
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while rows() < 2 && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(rows() >= 2, "the run made two calls");
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted after expert call"), "{err}");
    // Every call made is kept, whole; the run is not marked finished.
    let calls =
        orchestrator::results::read_calls(&out.join("expert-only/run-000/calls.csv")).unwrap();
    assert!(calls.len() >= 2);
    assert!(calls.iter().enumerate().all(|(k, c)| c.call == k + 1));
    let archive =
        orchestrator::results::read_archive(&out.join("expert-only/run-000/archive.jsonl"))
            .unwrap();
    assert_eq!(archive.len(), calls.len());
    assert!(!orchestrator::results::RunSummary::exists(
        &out.join("expert-only/run-000")
    ));
}
