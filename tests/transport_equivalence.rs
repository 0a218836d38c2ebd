//! Same inputs → same outputs: the single-thread loop, agent threads and
//! agent processes give bit-identical motors, scores and μ's on a
//! synthetic lockstep workload with feedback.

use orchestrator::transport::synthetic::{run_workload, run_workload_in, Trace, Workload};
use orchestrator::transport::{LocalAgents, ProcessAgents, ThreadAgents};
use orchestrator::world::World;
use swarm_ppl_shared::scenario::{parse, TWO_ROBOT_TOML};
use swarm_ppl_shared::wire::wait::{WaitPolicy, SPIN_THEN_BLOCK_BUDGET};
use swarm_ppl_tests::{assert_nothing_left, process_options};

const AGENT: &str = env!("CARGO_BIN_EXE_swarm-ppl-test-agent");

fn local(w: &Workload) -> Trace {
    let mut agents = LocalAgents::new(w.robots, w.agent_config());
    run_workload(&mut agents, w, &mut |_, _| {}).unwrap()
}

fn assert_same(got: &Trace, expected: &Trace, what: &str) {
    assert_eq!(
        got.first_motor_difference(expected),
        None,
        "{what}: motors differ"
    );
    assert_eq!(got.scores, expected.scores, "{what}: scores differ");
    assert_eq!(got.archived, expected.archived, "{what}: μ's differ");
    assert_eq!(got, expected);
}

fn check(w: Workload, policy: Option<WaitPolicy>) {
    let expected = local(&w);
    let mut threads = match policy {
        Some(p) => ThreadAgents::with_policy(w.robots, w.agent_config(), p),
        None => ThreadAgents::new(w.robots, w.agent_config()),
    }
    .unwrap();
    let got = run_workload(&mut threads, &w, &mut |_, _| {}).unwrap();
    assert_same(&got, &expected, "threads");
    drop(threads);

    let dir = tempfile::tempdir().unwrap();
    let mut options = process_options(AGENT, dir.path());
    options.wait = policy;
    let mut procs = ProcessAgents::spawn(w.robots, w.agent_config(), w.lanes, options).unwrap();
    let got = run_workload(&mut procs, &w, &mut |_, _| {}).unwrap();
    assert_same(&got, &expected, "processes");
    assert!(procs.restarts().is_empty());
    let (pids, prefix, root) = (
        procs.pids(),
        procs.prefix().to_string(),
        procs.root().to_path_buf(),
    );
    drop(procs);
    assert_nothing_left(&pids, &prefix, &root);
}

#[test]
fn two_synchronized_agent_processes() {
    check(
        Workload {
            robots: 2,
            lanes: 7,
            steps: 60,
            batches: 3,
            seed: 1,
        },
        None,
    );
}

#[test]
fn eight_agent_processes() {
    check(
        Workload {
            robots: 8,
            lanes: 3,
            steps: 25,
            batches: 2,
            seed: 2,
        },
        None,
    );
}

#[test]
fn spin_then_block_gives_the_same_numbers() {
    check(
        Workload {
            robots: 1,
            lanes: 4,
            steps: 30,
            batches: 2,
            seed: 3,
        },
        Some(WaitPolicy::spin_then_block(SPIN_THEN_BLOCK_BUDGET)),
    );
}

#[test]
fn the_physics_world_gives_the_same_numbers_through_processes() {
    let scenario = parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap();
    let w = Workload {
        robots: scenario.robots,
        lanes: 3,
        steps: 120,
        batches: 2,
        seed: 4,
    };
    let run = |agents: &mut dyn orchestrator::transport::Agents| {
        let mut world = World::new(&scenario, w.lanes).unwrap();
        run_workload_in(agents, &mut world, &w, &mut |_, _| {}).unwrap()
    };
    let expected = run(&mut LocalAgents::new(w.robots, w.agent_config()));
    let dir = tempfile::tempdir().unwrap();
    let mut procs = ProcessAgents::spawn(
        w.robots,
        w.agent_config(),
        w.lanes,
        process_options(AGENT, dir.path()),
    )
    .unwrap();
    assert_same(
        &run(&mut procs),
        &expected,
        "processes in the physics world",
    );
}

/// Agents that park inside an episode (a budget far below the gaps the
/// hook makes) are woken by the orchestrator after its next message; their
/// park slice is longer than the request deadline, so a lost wake-up would
/// show as a hung agent being restarted.
#[test]
fn agents_parked_mid_episode_are_woken() {
    let w = Workload {
        robots: 2,
        lanes: 2,
        steps: 30,
        batches: 2,
        seed: 5,
    };
    let expected = local(&w);
    let mut policy = WaitPolicy::adaptive(usize::MAX, 1);
    policy.busy_budget = swarm_ppl_shared::wire::wait::MIN_PARK_BUDGET;
    policy.idle_budget = swarm_ppl_shared::wire::wait::MIN_PARK_BUDGET;
    policy.park_slice = std::time::Duration::from_secs(30);
    let dir = tempfile::tempdir().unwrap();
    let mut options = process_options(AGENT, dir.path());
    options.wait = Some(policy);
    options.request_timeout = Some(std::time::Duration::from_secs(10));
    let mut procs = ProcessAgents::spawn(w.robots, w.agent_config(), w.lanes, options).unwrap();
    let mut hook = |_: usize, step: u32| {
        if step.is_multiple_of(5) {
            std::thread::sleep(std::time::Duration::from_millis(3));
        }
    };
    let got = run_workload(&mut procs, &w, &mut hook).unwrap();
    assert_same(&got, &expected, "parked agents");
    assert!(procs.restarts().is_empty(), "{:?}", procs.restarts());
}
