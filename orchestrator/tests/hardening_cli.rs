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

/// `swarm-ppl run two-robot` (one short call) with `env`: exit code and
/// stderr.
fn run_with(dir: &std::path::Path, env: &[(&str, &std::ffi::OsStr)]) -> (Option<i32>, String) {
    let mut cmd = swarm_ppl();
    cmd.args([
        "run",
        "two-robot",
        "--queries",
        "1",
        "--set",
        "horizon=20",
        "--out",
    ])
    .arg(dir.join("out"));
    if !env.iter().any(|(k, _)| *k == "SWARM_PPL_IPC_DIR") {
        cmd.env("SWARM_PPL_IPC_DIR", dir.join("ipc"));
    }
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn an_ipc_directory_too_long_for_a_socket_path_is_named_with_the_limit() {
    // Before: "iceoryx2: cannot listen to wake-ups: ResourceCreationFailed".
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("i".repeat(70));
    let (code, stderr) = run_with(dir.path(), &[("SWARM_PPL_IPC_DIR", long.as_os_str())]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{} (SWARM_PPL_IPC_DIR or its default): the iceoryx2 directory's path is too long",
            long.display()
        )) && stderr.contains("a Unix socket path holds at most 107: accepted up to"),
        "{stderr}"
    );
    assert!(!long.exists(), "nothing is created");
}

#[test]
fn an_ipc_directory_that_is_a_file_or_in_procfs_is_named_as_such() {
    // Before: "File exists (os error 17)" and "No such file or directory".
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, b"").unwrap();
    let (code, stderr) = run_with(dir.path(), &[("SWARM_PPL_IPC_DIR", file.as_os_str())]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!("{}: a file, not a directory", file.display())),
        "{stderr}"
    );
    for proc in ["/proc/swarm-ppl-ipc", "/proc/self/fd"] {
        let (code, stderr) = run_with(dir.path(), &[("SWARM_PPL_IPC_DIR", proc.as_ref())]);
        assert_eq!(code, Some(1), "{stderr}");
        assert!(
            stderr.contains(&format!(
                "{proc}: the iceoryx2 directory is on procfs (/proc), which holds no files"
            )) && stderr.contains("SWARM_PPL_IPC_DIR"),
            "{stderr}"
        );
    }
}

#[test]
fn an_agent_binary_that_is_a_directory_is_said_to_be_one() {
    // Before: "… does not exist".
    let dir = tempfile::tempdir().unwrap();
    let (code, stderr) = run_with(
        dir.path(),
        &[("SWARM_PPL_AGENT_BIN", dir.path().as_os_str())],
    );
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "the agent binary {} (from SWARM_PPL_AGENT_BIN) is a directory, not a program",
            dir.path().display()
        )),
        "{stderr}"
    );
}

#[test]
fn a_journal_limit_that_is_no_number_of_mib_is_refused() {
    // Before: ignored with a warning, the run went on with the default.
    let dir = tempfile::tempdir().unwrap();
    for bad in ["abc", "-1"] {
        let (code, stderr) = run_with(dir.path(), &[("SWARM_PPL_JOURNAL_LIMIT_MIB", bad.as_ref())]);
        assert_eq!(code, Some(1), "{stderr}");
        assert!(
            stderr.contains(&format!(
                "SWARM_PPL_JOURNAL_LIMIT_MIB={bad:?}: accepted a whole number of MiB, 1 or more \
                 (default 1024)"
            )),
            "{stderr}"
        );
        assert!(!dir.path().join("out/ppl-bvr/run-000/summary.json").exists());
    }
}

#[test]
fn resuming_after_a_killed_sweep_prints_no_iceoryx2_warnings() {
    // Before: blocks of "[W] … Found corrupted service …" from iceoryx2's
    // own log while the dead run's domains were cleaned up.
    let dir = tempfile::tempdir().unwrap();
    let ipc = dir.path().join("ipc");
    let sweep = |out: &std::path::Path| {
        let mut cmd = swarm_ppl();
        cmd.args([
            "sweep",
            "two-robot",
            "--algorithms",
            "ppl-bvr",
            "--runs",
            "2",
        ])
        // Processes, whatever `auto` would pick on this machine: the probe
        // is about the agents' iceoryx2 domains.
        .args(["--transport", "processes"])
        .args(["--queries", "3", "--jobs", "2", "--no-telemetry", "--out"])
        .arg(out)
        .env("SWARM_PPL_IPC_DIR", &ipc)
        .env_remove("IOX2_LOG_LEVEL");
        cmd
    };
    let out = dir.path().join("sweep");
    let mut first = sweep(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Until both runs' agents are up, then SIGKILL: no teardown at all.
    let t0 = std::time::Instant::now();
    while std::fs::read_dir(&ipc).map_or(0, |d| d.count()) < 2 {
        assert!(
            t0.elapsed() < std::time::Duration::from_secs(60),
            "no domains"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(800));
    first.kill().unwrap();
    first.wait().unwrap();
    // The agents leave by themselves (parent death); their files stay.
    std::thread::sleep(std::time::Duration::from_millis(500));
    let resumed = sweep(&out).output().unwrap();
    let stderr = String::from_utf8_lossy(&resumed.stderr);
    assert!(resumed.status.success(), "{stderr}");
    assert!(!stderr.contains("[W]"), "{stderr}");
    assert!(!stderr.contains("corrupted service"), "{stderr}");
}
