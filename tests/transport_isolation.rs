//! Isolation and cleanup: two runs on one machine at once do not
//! interfere; a run leaves no process, file or shared memory behind —
//! neither when dropped, nor on Ctrl-C, nor (after the next run's cleanup)
//! when its orchestrator crashed.

use orchestrator::test_support::workload::{run_workload, Workload};
use orchestrator::transport::process::domain::shm_segments;
use orchestrator::transport::{LocalAgents, ProcessAgents};
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Duration;
use swarm_ppl_tests::{assert_nothing_left, pid_alive, process_options, signal, wait_for};

const AGENT: &str = env!("CARGO_BIN_EXE_swarm-ppl-test-agent");
const ORCHESTRATOR: &str = env!("CARGO_BIN_EXE_swarm-ppl-test-orchestrator");

#[test]
fn two_runs_at_once_do_not_interfere() {
    let dir = tempfile::tempdir().unwrap();
    let workloads = [
        Workload {
            robots: 2,
            lanes: 3,
            steps: 30,
            batches: 2,
            seed: 31,
        },
        Workload {
            robots: 2,
            lanes: 2,
            steps: 30,
            batches: 2,
            seed: 32,
        },
    ];
    let handles: Vec<_> = workloads
        .iter()
        .map(|&w| {
            let ipc = dir.path().to_path_buf();
            std::thread::spawn(move || {
                let mut procs = ProcessAgents::spawn(
                    w.robots,
                    w.agent_config(),
                    w.lanes,
                    process_options(AGENT, &ipc),
                )
                .unwrap();
                let trace = run_workload(&mut procs, &w, &mut |_, _| {}).unwrap();
                (trace, procs.prefix().to_string())
            })
        })
        .collect();
    let results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_ne!(results[0].1, results[1].1, "both runs got the same prefix");
    for (w, (trace, _)) in workloads.iter().zip(&results) {
        let mut local = LocalAgents::new(w.robots, w.agent_config());
        let expected = run_workload(&mut local, w, &mut |_, _| {}).unwrap();
        assert_eq!(trace, &expected);
    }
}

/// Start the test orchestrator; its `ready` line: prefix, root, agent pids.
fn start_orchestrator(
    ipc: &std::path::Path,
    mode: &str,
) -> (std::process::Child, String, PathBuf, Vec<u32>) {
    let mut child = Command::new(ORCHESTRATOR)
        .args([AGENT, ipc.to_str().unwrap(), "2", mode])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.as_mut().unwrap())
        .read_line(&mut line)
        .unwrap();
    let mut words = line.split_whitespace();
    assert_eq!(words.next(), Some("ready"), "{line:?}");
    let prefix = words.next().unwrap().to_string();
    let root = PathBuf::from(words.next().unwrap());
    let pids = words.map(|p| p.parse().unwrap()).collect();
    (child, prefix, root, pids)
}

#[test]
fn a_crashed_run_is_cleaned_up_by_the_next() {
    let dir = tempfile::tempdir().unwrap();
    let (mut child, prefix, root, pids) = start_orchestrator(dir.path(), "crash");
    assert!(!child.wait().unwrap().success());
    // The agents notice their orchestrator is gone and leave by themselves.
    for &pid in &pids {
        assert!(
            wait_for(Duration::from_secs(10), || !pid_alive(pid)),
            "agent {pid} outlived its crashed orchestrator"
        );
    }
    // The crashed orchestrator's domain is still there…
    assert!(root.exists());
    assert!(!shm_segments(&prefix).is_empty());
    // …until the next run starts.
    let w = Workload {
        robots: 1,
        lanes: 2,
        steps: 5,
        batches: 1,
        seed: 4,
    };
    let procs =
        ProcessAgents::spawn(1, w.agent_config(), 2, process_options(AGENT, dir.path())).unwrap();
    assert!(!root.exists(), "{} survived the cleanup", root.display());
    assert!(shm_segments(&prefix).is_empty());
    drop(procs);
}

#[test]
fn ctrl_c_stops_the_agents_and_removes_everything() {
    let dir = tempfile::tempdir().unwrap();
    let (mut child, prefix, root, pids) = start_orchestrator(dir.path(), "wait");
    signal(child.id(), libc::SIGINT);
    let status = child.wait().unwrap();
    assert!(status.success(), "{status}");
    let mut rest = String::new();
    std::io::Read::read_to_string(child.stdout.as_mut().unwrap(), &mut rest).unwrap();
    assert_eq!(rest.trim(), "clean");
    assert_nothing_left(&pids, &prefix, &root);
}
