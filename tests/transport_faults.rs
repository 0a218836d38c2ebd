//! Faults of agent processes: a SIGKILL mid-episode is detected, the agent
//! respawned, restored and replayed, and the run's numbers are those of an
//! undisturbed run; an agent that cannot come back, speaks another version,
//! sends garbage or hangs is an error naming it — never a panic or a hang.

use orchestrator::test_support::synthetic::FakeWorld;
use orchestrator::test_support::workload::{run_batch, run_workload, Workload};
use orchestrator::transport::{Agents, LocalAgents, ProcessAgents};
use std::time::{Duration, Instant};
use swarm_ppl_shared::demonstrator::AgentMemory;
use swarm_ppl_shared::ErrorKind;
use swarm_ppl_tests::{assert_nothing_left, pid_alive, process_options, signal, spawn_workload};

const AGENT: &str = env!("CARGO_BIN_EXE_swarm-ppl-test-agent");
const FAULT: &str = robot_agent::fault::FAULT_ENV;

/// The liveness deadline for detecting a killed agent.
const DETECTION_DEADLINE: Duration = Duration::from_secs(1);

fn workload() -> Workload {
    Workload {
        robots: 2,
        lanes: 3,
        steps: 40,
        batches: 3,
        seed: 21,
    }
}

/// Kill agent `victim` with SIGKILL before step `step` of batch `batch`;
/// the run must match the undisturbed one, after replaying `replayed`
/// journal entries (the work since the last checkpoint).
fn kill_and_compare(victim: usize, batch: usize, step: u32, replayed: usize) {
    let w = workload();
    let mut local = LocalAgents::new(w.robots, w.agent_config());
    let expected = run_workload(&mut local, &w, &mut |_, _| {}).unwrap();

    let dir = tempfile::tempdir().unwrap();
    let mut procs = spawn_workload(AGENT, &w, w.robots, dir.path());
    let pid = procs.pids()[victim];
    let mut killed_at = None;
    let got = {
        let mut hook = |b: usize, s: u32| {
            if (b, s) == (batch, step) {
                signal(pid, libc::SIGKILL);
                killed_at = Some(Instant::now());
            }
        };
        run_workload(&mut procs, &w, &mut hook).unwrap()
    };
    assert_eq!(
        got.first_motor_difference(&expected),
        None,
        "motors differ after the crash"
    );
    assert_eq!(got, expected, "scores or μ's differ after the crash");

    let restarts = procs.restarts();
    assert_eq!(restarts.len(), 1, "{restarts:?}");
    let r = &restarts[0];
    assert_eq!((r.agent, r.old_pid), (victim, pid));
    assert_ne!(r.new_pid, pid);
    assert_eq!(r.replayed, replayed, "{r:?}");
    assert_eq!(procs.pids()[victim], r.new_pid);
    let detected = r.detected_at.duration_since(killed_at.unwrap());
    assert!(detected < DETECTION_DEADLINE, "detected after {detected:?}");
    assert!(!pid_alive(pid));
    let (pids, prefix, root) = (
        procs.pids(),
        procs.prefix().to_string(),
        procs.root().to_path_buf(),
    );
    drop(procs);
    assert_nothing_left(&pids, &prefix, &root);
}

#[test]
fn an_agent_killed_mid_episode_is_restored_and_replayed() {
    // Batch 1: restored from the checkpoint taken after batch 0 (while its
    // candidates were still pending; it became the base when they were
    // discarded), then replayed: discard, begin, 17 steps.
    kill_and_compare(1, 1, 17, 1 + 1 + 17);
}

#[test]
fn an_agent_killed_before_any_checkpoint_is_replayed_from_scratch() {
    // Begin and 5 steps.
    kill_and_compare(0, 0, 5, 1 + 5);
}

#[test]
fn an_agent_that_cannot_be_restarted_is_an_error_naming_it() {
    let w = workload();
    let dir = tempfile::tempdir().unwrap();
    let mut procs = spawn_workload(AGENT, &w, w.robots, dir.path());
    let world = || FakeWorld::new(w.robots, w.lanes, 10);
    run_batch(&mut procs, world(), 1).unwrap();
    procs.set_agent_env(FAULT, "fail-at-start");
    let pid = procs.pids()[1];
    signal(pid, libc::SIGKILL);
    let err = run_batch(&mut procs, world(), 2).unwrap_err();
    assert_eq!(err.kind(), ErrorKind::Agent);
    let msg = err.to_string();
    assert!(msg.contains(&format!("agent 1 (pid {pid})")), "{msg}");
    assert!(msg.contains("could not be restarted"), "{msg}");
    assert!(msg.contains("attempt 3"), "{msg}");
}

fn spawn_with_fault(fault: &str) -> swarm_ppl_shared::Error {
    let w = workload();
    let dir = tempfile::tempdir().unwrap();
    let mut options = process_options(AGENT, dir.path());
    options.env.push((FAULT.into(), fault.into()));
    options.start_timeout = Some(Duration::from_millis(500));
    let err = ProcessAgents::spawn(1, w.agent_config(), w.lanes, options).unwrap_err();
    // Nothing stays behind after a failed start either.
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
    err
}

#[test]
fn an_agent_failing_at_start_is_an_error_naming_it() {
    let err = spawn_with_fault("fail-at-start");
    assert_eq!(err.kind(), ErrorKind::Agent);
    assert!(err.to_string().contains("agent 0 (pid"), "{err}");
}

#[test]
fn an_agent_of_another_protocol_version_is_refused() {
    let err = spawn_with_fault("wrong-version");
    assert_eq!(err.kind(), ErrorKind::Protocol);
    let msg = err.to_string();
    assert!(msg.contains("agent 0 (pid"), "{msg}");
    assert!(msg.contains("protocol version"), "{msg}");
}

#[test]
fn a_malformed_message_is_refused() {
    let err = spawn_with_fault("garbage");
    assert_eq!(err.kind(), ErrorKind::Protocol);
    assert!(err.to_string().contains("malformed"), "{err}");
}

#[test]
fn a_hung_agent_is_killed_and_reported() {
    let err = spawn_with_fault("hang");
    assert_eq!(err.kind(), ErrorKind::Agent);
    let msg = err.to_string();
    assert!(msg.contains("did not answer"), "{msg}");
    assert!(msg.contains("agent 0"), "{msg}");
}

#[test]
fn act_with_the_wrong_layout_is_an_input_error() {
    let w = workload();
    let dir = tempfile::tempdir().unwrap();
    let mut procs = spawn_workload(AGENT, &w, 1, dir.path());
    let theta = vec![0.0; swarm_ppl_shared::policy::THETA_LEN];
    procs.begin(&[(0, &theta)]).unwrap();
    let err = procs.act(0, &[0.0; 3], &mut [0.0; 2]).unwrap_err();
    assert_eq!(err.kind(), ErrorKind::Input);
    // The run goes on after the refused call.
    let mut motors = [0.0; 2];
    procs.act(0, &[0.5; 8], &mut motors).unwrap();
    assert!(procs.archive(99).is_err());
}

#[test]
fn a_configure_the_agent_cannot_run_is_an_error_reply_naming_the_field() {
    // Before: the agent process panicked on ε ≤ 0 ("ε must be positive"),
    // was respawned three times and the run failed with "could not be
    // restarted". Now the agent answers with an error naming the field.
    for epsilon in [0.0, -0.5, f64::NAN] {
        let w = workload();
        let config = swarm_ppl_shared::wire::to_agent::AgentConfig {
            epsilon,
            ..w.agent_config()
        };
        let dir = tempfile::tempdir().unwrap();
        let err = ProcessAgents::spawn(1, config, w.lanes, process_options(AGENT, dir.path()))
            .unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("epsilon"), "{msg}");
        assert!(!msg.contains("could not be restarted"), "{msg}");
    }
}
