//! Smaller hardening of issue 16 (item 6), through the binary: an agent
//! binary named by the environment that does not exist is an error (not a
//! silent fallback), and an I/O error says its cause once.

use std::process::Command;

fn swarm_ppl() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
    cmd.env("RUST_LOG", "error");
    cmd
}

#[test]
fn a_missing_agent_binary_named_by_the_environment_is_an_error() {
    // Before: the run silently fell back to this executable in agent mode.
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-agent");
    let out = swarm_ppl()
        .args(["run", "two-robot", "--queries", "1", "--out"])
        .arg(dir.path().join("out"))
        .env("SWARM_PPL_AGENT_BIN", &missing)
        .env("SWARM_PPL_IPC_DIR", dir.path().join("ipc"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{} (from SWARM_PPL_AGENT_BIN) does not exist",
            missing.display()
        )),
        "{stderr}"
    );
}

#[test]
fn an_io_error_says_its_cause_once() {
    // Before: "…: Is a directory (os error 21): Is a directory (os error 21)".
    let dir = tempfile::tempdir().unwrap();
    let out = swarm_ppl()
        .args(["scenario", "check"])
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.matches("(os error 21)").count(), 1, "{stderr}");
}
