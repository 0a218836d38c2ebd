//! Helpers for the end-to-end tests.

use orchestrator::test_support::workload::Workload;
use orchestrator::transport::process::domain::shm_segments;
use orchestrator::transport::{ProcessAgents, ProcessOptions};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Options for a test run: the given agent binary, its own iceoryx2
/// directory (tests run in parallel and never share a domain).
pub fn process_options(agent_bin: &str, ipc_dir: &Path) -> ProcessOptions {
    ProcessOptions {
        agent_bin: Some(PathBuf::from(agent_bin)),
        ipc_dir: Some(ipc_dir.to_path_buf()),
        ..ProcessOptions::default()
    }
}

/// `robots` agent processes of `agent_bin` for workload `w` (its agent
/// configuration and lanes), in their own iceoryx2 directory `ipc_dir`.
pub fn spawn_workload(
    agent_bin: &str,
    w: &Workload,
    robots: usize,
    ipc_dir: &Path,
) -> ProcessAgents {
    ProcessAgents::spawn(
        robots,
        w.agent_config(),
        w.lanes,
        process_options(agent_bin, ipc_dir),
    )
    .unwrap()
}

/// Whether process `pid` exists and is not a zombie.
pub fn pid_alive(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(stat) => stat
            .rfind(')')
            .and_then(|i| stat[i + 1..].split_whitespace().next())
            .is_some_and(|state| state != "Z" && state != "X"),
        Err(_) => false,
    }
}

/// Poll `cond` until it holds or `limit` passed; whether it held.
pub fn wait_for(limit: Duration, mut cond: impl FnMut() -> bool) -> bool {
    let deadline = Instant::now() + limit;
    loop {
        if cond() {
            return true;
        }
        if Instant::now() > deadline {
            return false;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Assert that a run left no process, file or shared memory behind.
pub fn assert_nothing_left(pids: &[u32], prefix: &str, root: &Path) {
    for &pid in pids {
        assert!(
            wait_for(Duration::from_secs(10), || !pid_alive(pid)),
            "agent pid {pid} outlived its run"
        );
    }
    assert!(!root.exists(), "{} is still there", root.display());
    let shm = shm_segments(prefix);
    assert!(shm.is_empty(), "shared memory left behind: {shm:?}");
}

/// Send `signal` to `pid`.
pub fn signal(pid: u32, signal: i32) {
    // SAFETY: kill has no memory-safety preconditions.
    let rc = unsafe { libc::kill(pid as libc::pid_t, signal) };
    assert_eq!(rc, 0, "kill({pid}, {signal}) failed");
}
