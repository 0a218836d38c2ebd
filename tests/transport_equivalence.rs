//! Same inputs → same outputs: the single-thread loop, agent threads and
//! agent processes give bit-identical motors, scores and μ's on a
//! synthetic workload with feedback (the fake world, and the physics
//! world), and whole PPL runs write byte-identical calls.csv and
//! archive.jsonl for every transport and lane-group count, also when an
//! agent is killed with two lane groups in flight. Everything here drives
//! the production step loop (`WorldDemonstrator`).

use orchestrator::demonstrator::WorldDemonstrator;
use orchestrator::results::RunFiles;
use orchestrator::test_support::workload::{run_workload, run_workload_in, Trace, Workload};
use orchestrator::transport::{Agents, LaneGroup};
use orchestrator::transport::{LocalAgents, ProcessAgents, ThreadAgents};
use orchestrator::world::groups::LaneGroups;
use orchestrator::world::World;
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentMemory, AgentScores, CandidateId};
use swarm_ppl_shared::ppl::{self, Algorithm, RunSpec};
use swarm_ppl_shared::scenario::RobotScenario;
use swarm_ppl_shared::scenario::{parse, TWO_ROBOT_TOML};
use swarm_ppl_shared::wire::wait::{WaitPolicy, SPIN_THEN_BLOCK_BUDGET};
use swarm_ppl_shared::ErrorKind;
use swarm_ppl_tests::{assert_nothing_left, process_options, spawn_workload};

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

/// The pipelined loop on the fake world, two lane groups in flight: the
/// threads and the processes answer as the single-thread loop does, and
/// the scores are those of one group.
#[test]
fn two_lane_groups_give_the_same_numbers() {
    let w = Workload {
        robots: 2,
        lanes: 5,
        steps: 40,
        batches: 2,
        seed: 6,
    };
    let run = |agents: &mut dyn Agents| {
        let world = w.world().with_groups(2).unwrap();
        run_workload_in(agents, world, &w, &mut |_, _| {}).unwrap()
    };
    let expected = run(&mut LocalAgents::new(w.robots, w.agent_config()));
    assert_eq!(expected.scores, local(&w).scores, "G = 2 vs G = 1");
    let mut threads = ThreadAgents::new(w.robots, w.agent_config()).unwrap();
    assert_same(&run(&mut threads), &expected, "threads, G = 2");
    drop(threads);
    let dir = tempfile::tempdir().unwrap();
    let mut procs = spawn_workload(AGENT, &w, w.robots, dir.path());
    assert_same(&run(&mut procs), &expected, "processes, G = 2");
    assert!(procs.restarts().is_empty());
}

/// The observing policy's last resort under load, from the first wait:
/// both sides park after a short spin, and every wake-up must arrive
/// (a lost one would stall a step for a whole park slice, or hang).
#[test]
fn blocking_waiters_give_the_same_numbers() {
    check(
        Workload {
            robots: 2,
            lanes: 4,
            steps: 30,
            batches: 2,
            seed: 4,
        },
        Some(WaitPolicy::blocking()),
    );
}

#[test]
fn the_physics_world_gives_the_same_numbers_through_processes() {
    let text = TWO_ROBOT_TOML.replace("horizon = 2000", "horizon = 120");
    let scenario = parse(&text, "two-robot.toml").unwrap();
    let w = Workload {
        robots: scenario.robots,
        lanes: 3,
        steps: scenario.horizon,
        batches: 2,
        seed: 4,
    };
    let run = |agents: &mut dyn Agents| {
        let world = LaneGroups::new(&scenario, w.lanes, 1).unwrap();
        run_workload_in(agents, world, &w, &mut |_, _| {}).unwrap()
    };
    let expected = run(&mut LocalAgents::new(w.robots, w.agent_config()));
    let dir = tempfile::tempdir().unwrap();
    let mut procs = spawn_workload(AGENT, &w, w.robots, dir.path());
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

// ---------------------------------------------------------------------------
// Whole PPL runs through the production step loop (WorldDemonstrator), for
// every transport and lane-group count G: byte-identical calls.csv and
// archive.jsonl.

/// The two-robot scenario, short episodes.
fn short_two_robot() -> RobotScenario {
    let text = TWO_ROBOT_TOML.replace("horizon = 2000", "horizon = 150");
    parse(&text, "two-robot.toml").unwrap()
}

/// Run PPL_BvR for 3 expert calls through `agents` with `groups` lane
/// groups; calls.csv and archive.jsonl as written, and the agents back.
fn ppl_files<A: Agents>(s: &RobotScenario, agents: A, groups: usize) -> (Vec<u8>, Vec<u8>, A) {
    ppl_files_asked(s, agents, groups, Default::default(), 3)
}

/// [`ppl_files`] for `queries` calls asked by `protocol` (the selection
/// rule is `s.learning.selection`).
fn ppl_files_asked<A: Agents>(
    s: &RobotScenario,
    agents: A,
    groups: usize,
    protocol: swarm_ppl_shared::teacher::Protocol,
    queries: usize,
) -> (Vec<u8>, Vec<u8>, A) {
    let world = World::new(s, s.lanes).unwrap();
    let mut demo = WorldDemonstrator::with_groups(world, agents, 8, groups).unwrap();
    assert_eq!(demo.groups(), groups);
    let spec = RunSpec {
        algorithm: Algorithm::PplBvr,
        params: s.learning,
        queries,
        seed: 8,
        expert: s.scripted_expert(),
        protocol,
        counting: Default::default(),
        noise: s.expert.noise,
    };
    let dir = tempfile::tempdir().unwrap();
    let info = orchestrator::results::RunInfo::new(8, "ppl-bvr", queries, &s.name, "", s.robots);
    let mut files = RunFiles::create(dir.path(), &info).unwrap();
    let mut observer = |r: &ppl::CallRecord, shown: &ppl::Archived| {
        files
            .record(r, shown)
            .map_err(|e| swarm_ppl_shared::Error::new(ErrorKind::Io, format!("{e:#}")))
    };
    ppl::run(&mut demo, &spec, &mut observer).unwrap();
    drop(files);
    let read = |f: &str| std::fs::read(dir.path().join(f)).unwrap();
    (read("calls.csv"), read("archive.jsonl"), demo.into_agents())
}

fn processes(s: &RobotScenario, dir: &std::path::Path) -> ProcessAgents {
    ProcessAgents::spawn(
        s.robots,
        s.agent_config(),
        s.lanes,
        process_options(AGENT, dir),
    )
    .unwrap()
}

#[test]
fn every_transport_and_group_count_writes_the_same_files() {
    let s = short_two_robot();
    let (calls, archive, _) = ppl_files(&s, LocalAgents::new(s.robots, s.agent_config()), 1);
    assert!(calls.split(|&b| b == b'\n').count() > 3, "calls were made");
    for groups in [1, 2] {
        let what = |t: &str| format!("{t}, G = {groups}");
        let (c, a, _) = ppl_files(&s, LocalAgents::new(s.robots, s.agent_config()), groups);
        assert!(c == calls && a == archive, "{}", what("local"));
        let threads = ThreadAgents::new(s.robots, s.agent_config()).unwrap();
        let (c, a, _) = ppl_files(&s, threads, groups);
        assert!(c == calls && a == archive, "{}", what("threads"));
        let dir = tempfile::tempdir().unwrap();
        let (c, a, procs) = ppl_files(&s, processes(&s, dir.path()), groups);
        assert!(c == calls && a == archive, "{}", what("processes"));
        assert!(procs.restarts().is_empty());
    }
}

/// The selection rules other than PPL's (DESIGN §13) under versus-best:
/// their extra vectors and scores cross the wire, and local, threaded and
/// process agents write the same files.
#[test]
fn aeus_and_ensemble_write_the_same_files_on_every_transport() {
    use swarm_ppl_shared::ppl::Selection;
    use swarm_ppl_shared::teacher::Protocol;
    let mut files = Vec::new();
    for selection in [Selection::Aeus, Selection::Ensemble] {
        let mut s = short_two_robot();
        s.learning.selection = selection;
        let run = |agents| ppl_files_asked(&s, agents, 1, Protocol::VersusBest, 4);
        let (calls, archive, _) = run(LocalAgents::new(s.robots, s.agent_config()));
        let what = |t: &str| format!("{}, {t}", selection.name());
        let threads = ThreadAgents::new(s.robots, s.agent_config()).unwrap();
        let (c, a, _) = ppl_files_asked(&s, threads, 1, Protocol::VersusBest, 4);
        assert!(c == calls && a == archive, "{}", what("threads"));
        let dir = tempfile::tempdir().unwrap();
        let procs = processes(&s, dir.path());
        let (c, a, procs) = ppl_files_asked(&s, procs, 1, Protocol::VersusBest, 4);
        assert!(c == calls && a == archive, "{}", what("processes"));
        assert!(procs.restarts().is_empty());
        files.push(calls);
    }
    // The two rules choose differently (so each rule's scores were used).
    assert_ne!(files[0], files[1]);
}

/// Process agents that SIGKILL one agent just before a given step's
/// group 1 is sent, i.e. while group 0 of that step is in flight.
struct KillBefore {
    inner: ProcessAgents,
    victim: usize,
    episode_batches: usize,
    at: (usize, u32),
    killed: bool,
}

impl Agents for KillBefore {
    fn count(&self) -> usize {
        self.inner.count()
    }
    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> swarm_ppl_shared::Result<()> {
        self.episode_batches += 1;
        self.inner.begin(lanes)
    }
    fn send(
        &mut self,
        step: u32,
        group: LaneGroup,
        sensors: &[f64],
    ) -> swarm_ppl_shared::Result<()> {
        let now = (self.episode_batches, step);
        if !self.killed && now == self.at && group.index == 1 {
            swarm_ppl_tests::signal(self.inner.pids()[self.victim], libc::SIGKILL);
            self.killed = true;
        }
        self.inner.send(step, group, sensors)
    }
    fn receive(
        &mut self,
        step: u32,
        group: LaneGroup,
        motors: &mut [f64],
    ) -> swarm_ppl_shared::Result<()> {
        self.inner.receive(step, group, motors)
    }
    fn end(&mut self) -> swarm_ppl_shared::Result<Vec<Vec<AgentScores>>> {
        self.inner.end()
    }
}

impl AgentMemory for KillBefore {
    fn archive(&mut self, id: CandidateId) -> swarm_ppl_shared::Result<Vec<Mu>> {
        self.inner.archive(id)
    }
    fn discard_pending(&mut self) -> swarm_ppl_shared::Result<()> {
        self.inner.discard_pending()
    }
    fn set_weights(&mut self, slices: &[Vec<f64>]) -> swarm_ppl_shared::Result<()> {
        self.inner.set_weights(slices)
    }
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> swarm_ppl_shared::Result<()> {
        self.inner.set_extra(slices)
    }
    fn checkpoint(&mut self) -> swarm_ppl_shared::Result<()> {
        self.inner.checkpoint()
    }
}

#[test]
fn a_killed_agent_with_two_lane_groups_changes_nothing() {
    let s = short_two_robot();
    let (calls, archive, _) = ppl_files(&s, LocalAgents::new(s.robots, s.agent_config()), 1);
    let dir = tempfile::tempdir().unwrap();
    let agents = KillBefore {
        inner: processes(&s, dir.path()),
        victim: 1,
        episode_batches: 0,
        // The third episode batch (after two expert calls' worth of
        // journal), mid-episode.
        at: (3, 70),
        killed: false,
    };
    let (c, a, agents) = ppl_files(&s, agents, 2);
    assert!(agents.killed, "the kill happened");
    assert!(c == calls, "calls.csv differs after the crash");
    assert!(a == archive, "archive.jsonl differs after the crash");
    let restarts = agents.inner.restarts();
    assert_eq!(restarts.len(), 1, "{restarts:?}");
    assert_eq!(restarts[0].agent, 1);
}

#[test]
fn lane_groups_out_of_order_are_clear_errors() {
    let s = short_two_robot();
    let theta = vec![0.1; swarm_ppl_shared::policy::THETA_LEN];
    let lanes: Vec<(CandidateId, &[f64])> = (0..4).map(|i| (i, theta.as_slice())).collect();
    let g0 = LaneGroup {
        index: 0,
        first: 0,
        lanes: 2,
    };
    let g1 = LaneGroup {
        index: 1,
        first: 2,
        lanes: 2,
    };
    let sensors = vec![0.5; s.robots * 2 * 8];
    let mut motors = vec![0.0; s.robots * 2 * 2];
    let dir = tempfile::tempdir().unwrap();
    let mut procs = processes(&s, dir.path());
    // The orchestrator's side: a receive of what was not sent.
    procs.begin(&lanes).unwrap();
    procs.send(0, g0, &sensors).unwrap();
    let e = procs.receive(1, g0, &mut motors).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Protocol, "{e}");
    assert!(e.message().contains("step 0"), "{e}");
    let e = procs.send(0, g0, &sensors).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Protocol, "{e}");
    procs.receive(0, g0, &mut motors).unwrap();
    // The agents' side: group 1 of step 0 again, then group 0 of step 2.
    procs.send(0, g1, &sensors).unwrap();
    procs.receive(0, g1, &mut motors).unwrap();
    procs.send(0, g1, &sensors).unwrap();
    let e = procs.receive(0, g1, &mut motors).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Protocol, "{e}");
    assert!(
        e.message().contains("group 1") && e.message().contains("expected"),
        "{e}"
    );
    assert!(procs.restarts().is_empty());
}
