//! Issue 27's gathering: a run whose per-step waits moved to blocking (CPU
//! hogs on every core) is held on one core — the driving thread and every
//! thread of every agent process — computes the same numbers there, and
//! gets its cores back when its agents are dropped. The waits are made to
//! block from the first step (an observing policy that starts blocking),
//! since hogs on a test machine would be a timing test.

use orchestrator::test_support::workload::{run_workload, Trace, Workload};
use orchestrator::transport::{LocalAgents, ProcessAgents, ThreadAgents};
use swarm_ppl_shared::wire::wait::affinity::{thread_cpus, threads_of, CpuSet};
use swarm_ppl_shared::wire::wait::WaitPolicy;
use swarm_ppl_tests::{assert_nothing_left, process_options};

const AGENT: &str = env!("CARGO_BIN_EXE_swarm-ppl-test-agent");

fn workload() -> Workload {
    Workload {
        robots: 2,
        lanes: 3,
        steps: 40,
        // Two: the second begins with the run held (the idle watch judges
        // only after 200 ms, far more than these batches take).
        batches: 2,
        seed: 27,
    }
}

fn local(w: &Workload) -> Trace {
    let mut agents = LocalAgents::new(w.robots, w.agent_config());
    run_workload(&mut agents, w, &mut |_, _| {}).unwrap()
}

/// Run `test` on a thread of its own (the driving thread it holds and
/// gives back), so the harness's threads keep their cores.
fn on_a_driving_thread(test: impl FnOnce(CpuSet) + Send + 'static) {
    std::thread::spawn(move || test(thread_cpus(0).unwrap()))
        .join()
        .unwrap();
}

/// The driving thread has its CPUs of before again.
fn assert_given_back(mine: CpuSet) {
    assert_eq!(
        thread_cpus(0).unwrap(),
        mine,
        "the cores were not given back"
    );
}

/// Observing, and blocking from the start: the first per-step wait gathers.
fn blocking_observer() -> WaitPolicy {
    WaitPolicy {
        observe: true,
        ..WaitPolicy::blocking()
    }
}

#[test]
fn a_blocking_run_of_processes_is_held_on_one_core_and_given_its_cores_back() {
    on_a_driving_thread(|mine| {
        let w = workload();
        let expected = local(&w);
        let dir = tempfile::tempdir().unwrap();
        let mut options = process_options(AGENT, dir.path());
        options.wait = Some(blocking_observer());
        let mut procs = ProcessAgents::spawn(w.robots, w.agent_config(), w.lanes, options).unwrap();
        assert_eq!(procs.gathered_on(), None, "gathered before any step");
        let got = run_workload(&mut procs, &w, &mut |_, _| {}).unwrap();
        assert_eq!(got, expected, "the held run computed other numbers");
        assert!(procs.restarts().is_empty());
        // Held across batches (the machine here is not short of a core
        // for a whole watch span: the run was told it is).
        let cpu = procs.gathered_on().expect("a blocking run gathers");
        assert_eq!(thread_cpus(0).unwrap(), CpuSet::one(cpu), "driving thread");
        for pid in procs.pids() {
            let tids = threads_of(pid);
            assert!(!tids.is_empty(), "agent {pid} has no threads");
            for tid in tids {
                assert_eq!(
                    thread_cpus(tid).unwrap(),
                    CpuSet::one(cpu),
                    "agent {pid} thread {tid}"
                );
            }
        }
        let (pids, prefix, root) = (
            procs.pids(),
            procs.prefix().to_string(),
            procs.root().to_path_buf(),
        );
        drop(procs);
        assert_given_back(mine);
        assert_nothing_left(&pids, &prefix, &root);
    });
}

#[test]
fn a_blocking_run_of_threads_is_held_on_one_core_and_given_its_cores_back() {
    on_a_driving_thread(|mine| {
        let w = workload();
        let expected = local(&w);
        let mut threads =
            ThreadAgents::with_policy(w.robots, w.agent_config(), blocking_observer()).unwrap();
        let got = run_workload(&mut threads, &w, &mut |_, _| {}).unwrap();
        assert_eq!(got, expected, "the held run computed other numbers");
        assert_eq!(
            thread_cpus(0).unwrap().count(),
            1,
            "driving thread not held"
        );
        drop(threads);
        assert_given_back(mine);
    });
}

#[test]
fn two_transports_on_one_thread_share_the_hold_and_the_last_gives_it_back() {
    // The bench drives its process columns from one thread.
    on_a_driving_thread(|mine| {
        let w = workload();
        let dir = tempfile::tempdir().unwrap();
        let spawn = |sub: &str| {
            let mut options = process_options(AGENT, &dir.path().join(sub));
            options.wait = Some(blocking_observer());
            ProcessAgents::spawn(w.robots, w.agent_config(), w.lanes, options).unwrap()
        };
        let mut a = spawn("a");
        run_workload(&mut a, &w, &mut |_, _| {}).unwrap();
        let cpu = a.gathered_on().expect("a blocking run gathers");
        let mut b = spawn("b");
        run_workload(&mut b, &w, &mut |_, _| {}).unwrap();
        assert_eq!(
            b.gathered_on(),
            Some(cpu),
            "the second joins the first's core"
        );
        drop(a);
        assert_eq!(
            thread_cpus(0).unwrap(),
            CpuSet::one(cpu),
            "released too early"
        );
        drop(b);
        assert_given_back(mine);
    });
}
