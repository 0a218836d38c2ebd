//! The progress display is for a person at a terminal: when stderr is a
//! pipe (a test, CI, `2> log`), `run` draws no bar and prints plain log
//! lines instead, one per expert call and one per finished run.

use std::process::Command;

fn run_maze(out: &std::path::Path, rust_log: Option<&str>) -> (bool, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
    cmd.args([
        "run",
        "maze",
        "--transport",
        "local",
        "--queries",
        "2",
        "--runs",
        "2",
        "--set",
        "horizon=40",
        "--out",
    ])
    .arg(out);
    match rust_log {
        Some(filter) => cmd.env("RUST_LOG", filter),
        None => cmd.env_remove("RUST_LOG"),
    };
    let o = cmd.output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn no_bar_but_plain_log_lines_when_stderr_is_not_a_terminal() {
    let tmp = tempfile::tempdir().unwrap();
    let (ok, stderr) = run_maze(&tmp.path().join("a"), None);
    assert!(ok, "{stderr}");
    // One line per call (2 runs × 2 calls) and per run, nothing redrawn.
    assert_eq!(stderr.matches("expert call").count(), 4, "{stderr}");
    assert_eq!(stderr.matches("run finished").count(), 2, "{stderr}");
    assert!(stderr.contains("runs_done=2 runs=2"), "{stderr}");
    assert!(!stderr.contains('\r'), "a bar redraws with \\r: {stderr:?}");
    assert!(
        !stderr.contains('\u{1b}'),
        "no terminal escapes: {stderr:?}"
    );
    assert!(!stderr.contains("ETA"), "{stderr}");
    // RUST_LOG decides when set.
    let (ok, quiet) = run_maze(&tmp.path().join("b"), Some("warn"));
    assert!(ok, "{quiet}");
    assert!(!quiet.contains("expert call"), "{quiet}");
}
