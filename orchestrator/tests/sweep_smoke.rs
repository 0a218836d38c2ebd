//! CI's 2-run smoke version of each robot sweep of docs/RESULTS.md: every
//! algorithm, the real scenario files, then `plot` on the result. The full
//! sweeps are run by hand (the commands are in docs/RESULTS.md).
//!
//! The three sweeps take turns (one lock) and run one job at a time: on a
//! 2-core machine, parallel sweeps of busy-waiting agents starve each other
//! (DESIGN §10), and the point here is that every part runs, not speed.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

const ALGORITHMS: [&str; 5] = [
    "ppl-bvr",
    "ppl-param",
    "expert-only",
    "novelty",
    "ppl-noinit",
];

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Sweep `scenario` with 2 runs × 3 calls of every algorithm, plot it, and
/// return summary.csv.
fn smoke(scenario: &str, extra: &[&str]) -> String {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let status = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("sweep")
        .arg(repo_root().join("scenarios").join(scenario))
        .args(["--algorithms", &ALGORITHMS.join(",")])
        .args([
            "--runs",
            "2",
            "--queries",
            "3",
            "--seed",
            "1",
            "--jobs",
            "1",
        ])
        .args(extra)
        .arg("--out")
        .arg(&out)
        .env("RUST_LOG", "warn")
        .status()
        .unwrap();
    assert!(status.success(), "sweep of {scenario}");
    let plot = out.join("curves.svg");
    let status = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("plot")
        .arg(&out)
        .arg("-o")
        .arg(&plot)
        .status()
        .unwrap();
    assert!(status.success(), "plot of {scenario}");
    assert!(std::fs::metadata(&plot).unwrap().len() > 1000);
    for alg in ALGORITHMS {
        for run in 0..2 {
            let calls = out.join(format!("{alg}/run-{run:03}/calls.csv"));
            let rows = std::fs::read_to_string(&calls).unwrap();
            assert_eq!(rows.lines().count(), 1 + 3, "{}", calls.display());
        }
    }
    std::fs::read_to_string(out.join("summary.csv")).unwrap()
}

fn assert_every_algorithm_has_two_runs(summary: &str) {
    for alg in ALGORITHMS {
        let row = summary
            .lines()
            .find(|l| l.starts_with(&format!("{alg},")))
            .unwrap_or_else(|| panic!("no {alg} row in\n{summary}"));
        assert!(row.starts_with(&format!("{alg},2,")), "{row}");
    }
}

#[test]
fn maze_sweep_smoke() {
    assert_every_algorithm_has_two_runs(&smoke("maze.toml", &["--transport", "local"]));
}

#[test]
fn two_robot_sweep_smoke_with_agent_processes() {
    // The default transport: one robot-agent process per robot.
    assert_every_algorithm_has_two_runs(&smoke("two-robot.toml", &[]));
}

#[test]
fn swarm_sweep_smoke_four_robots() {
    assert_every_algorithm_has_two_runs(&smoke(
        "swarm.toml",
        &["--robots", "4", "--transport", "local"],
    ));
}
