//! The replay journal never overflows (issue 16, item 5): the agents are
//! checkpointed between episodes before the journal passes its limit, so
//! an agent killed late in a long call — many episodes after the last
//! expert call's checkpoint — is restored and replayed to the numbers of
//! an undisturbed run. Before, past the limit the run failed ("exceeded
//! the replay journal"); at 64 robots the default start phase alone was
//! larger than the default 1 GiB.

use orchestrator::demonstrator::WorldDemonstrator;
use orchestrator::results::RunFiles;
use orchestrator::test_support::synthetic::FakeWorld;
use orchestrator::test_support::tap::Tap;
use orchestrator::transport::{Agents, LaneGroup, LocalAgents, ProcessAgents};
use orchestrator::world::World;
use std::cell::Cell;
use std::rc::Rc;
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentMemory, AgentScores, CandidateId, Demonstrator};
use swarm_ppl_shared::policy::THETA_LEN;
use swarm_ppl_shared::ppl::{self, Algorithm, RunSpec};
use swarm_ppl_shared::scenario::{parse, RobotScenario, SWARM_TOML};
use swarm_ppl_shared::wire::to_agent::AgentConfig;
use swarm_ppl_shared::{ErrorKind, Result};
use swarm_ppl_tests::process_options;

const AGENT: &str = env!("CARGO_BIN_EXE_swarm-ppl-test-agent");

const ROBOTS: usize = 2;
const LANES: usize = 3;
const STEPS: u32 = 40;
const EPISODES: usize = 8;

/// A deterministic θ for candidate `id`.
fn theta(id: u64) -> Vec<f64> {
    (0..THETA_LEN)
        .map(|i| ((i as u64 * 7 + id * 13) % 17) as f64 / 8.5 - 1.0)
        .collect()
}

type Phase = (Vec<Vec<Vec<AgentScores>>>, Vec<Vec<Mu>>);

/// One long self-training phase: `EPISODES` episode batches with no
/// checkpoint between them (their candidates stay pending), then the
/// phase's choice — a candidate of the first batch — archived.
/// `hook(episode, step)` runs before each step.
fn phase<A: Agents + ?Sized>(agents: &mut A, hook: &mut dyn FnMut(usize, u32)) -> Result<Phase> {
    let world = FakeWorld::new(ROBOTS, LANES, STEPS);
    let mut demo = WorldDemonstrator::in_world(world, Tap::with_hook(agents, hook), 1000)?;
    for e in 0..EPISODES {
        // Candidate ids count from 0 over the phase: lane l of episode e
        // is candidate e·LANES + l.
        let thetas: Vec<Vec<f64>> = (0..LANES).map(|l| theta((e * LANES + l) as u64)).collect();
        demo.demonstrate(&thetas)?;
    }
    let archived = vec![demo.memory().archive(1)?];
    demo.memory().discard_pending()?;
    let (_, scores) = demo.into_agents().into_record();
    Ok((scores, archived))
}

fn config() -> AgentConfig {
    AgentConfig {
        epsilon: 0.45,
        horizon: STEPS,
        knn: 1,
    }
}

#[test]
fn an_agent_killed_late_in_a_long_phase_is_restored_past_the_journal_limit() {
    let expected = phase(&mut LocalAgents::new(ROBOTS, config()), &mut |_, _| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut options = process_options(AGENT, dir.path());
    // About 17 KB per episode: the phase's 8 episodes are ~140 KB, so a
    // 50 KB journal would overflow in the third.
    options.journal_limit_bytes = Some(50_000);
    let mut procs = ProcessAgents::spawn(ROBOTS, config(), LANES, options).unwrap();
    let victim = procs.pids()[1];
    let mut hook = |e: usize, step: u32| {
        if (e, step) == (EPISODES - 2, STEPS / 2) {
            swarm_ppl_tests::signal(victim, libc::SIGKILL);
        }
    };
    let got = phase(&mut procs, &mut hook).unwrap();
    assert_eq!(got.0, expected.0, "scores differ after the crash");
    assert_eq!(got.1, expected.1, "the archived μ's differ after the crash");
    assert_eq!(procs.restarts().len(), 1, "{:?}", procs.restarts());
    assert!(
        procs.auto_checkpoints() >= 2,
        "{}",
        procs.auto_checkpoints()
    );
}

#[test]
fn an_episode_larger_than_the_journal_names_the_variable_that_raises_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut options = process_options(AGENT, dir.path());
    options.journal_limit_bytes = Some(1_000);
    let mut procs = ProcessAgents::spawn(ROBOTS, config(), LANES, options).unwrap();
    let victim = procs.pids()[0];
    let mut hook = |e: usize, step: u32| {
        if (e, step) == (0, STEPS - 5) {
            swarm_ppl_tests::signal(victim, libc::SIGKILL);
        }
    };
    let err = phase(&mut procs, &mut hook).unwrap_err();
    assert_eq!(err.kind(), ErrorKind::Agent);
    let hint = err.hint().unwrap_or_default();
    assert!(hint.contains("SWARM_PPL_JOURNAL_LIMIT_MIB"), "{err}");
}

// ---------------------------------------------------------------------------
// The case: 64 robots, an agent killed late in call 1 of a whole
// PPL run (short episodes and phases so it fits CI, and a journal limit
// scaled down with them).

/// Agents that SIGKILL one agent at step `at.1` of episode batch `at.0`
/// (counted from 1), counting the batches in `batches`.
struct KillAt<A> {
    inner: A,
    victim: Option<u32>,
    batches: Rc<Cell<usize>>,
    at: (usize, u32),
    killed: bool,
}

impl<A> KillAt<A> {
    fn new(inner: A, victim: Option<u32>, at: (usize, u32)) -> Self {
        KillAt {
            inner,
            victim,
            batches: Rc::new(Cell::new(0)),
            at,
            killed: false,
        }
    }
}

impl<A: Agents> Agents for KillAt<A> {
    fn count(&self) -> usize {
        self.inner.count()
    }
    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
        self.batches.set(self.batches.get() + 1);
        self.inner.begin(lanes)
    }
    fn send(&mut self, step: u32, group: LaneGroup, sensors: &[f64]) -> Result<()> {
        if let Some(pid) = self.victim {
            if !self.killed && (self.batches.get(), step) == self.at {
                swarm_ppl_tests::signal(pid, libc::SIGKILL);
                self.killed = true;
            }
        }
        self.inner.send(step, group, sensors)
    }
    fn receive(&mut self, step: u32, group: LaneGroup, motors: &mut [f64]) -> Result<()> {
        self.inner.receive(step, group, motors)
    }
    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>> {
        self.inner.end()
    }
}

impl<A: Agents> AgentMemory for KillAt<A> {
    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>> {
        self.inner.archive(id)
    }
    fn discard_pending(&mut self) -> Result<()> {
        self.inner.discard_pending()
    }
    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()> {
        self.inner.set_weights(slices)
    }
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()> {
        self.inner.set_extra(slices)
    }
    fn checkpoint(&mut self) -> Result<()> {
        self.inner.checkpoint()
    }
}

fn swarm64() -> RobotScenario {
    let text = SWARM_TOML.replace("horizon = 2000", "horizon = 20");
    let mut s = parse(&text, "swarm.toml")
        .unwrap()
        .with_robots(64, "swarm.toml")
        .unwrap();
    s.learning.generations = 1;
    s.learning.init_generations = 10;
    s
}

/// PPL_BvR for 2 expert calls through `agents`: calls.csv, archive.jsonl,
/// the batches begun when call 1 was recorded, and the agents back.
fn ppl_files<A: Agents>(
    s: &RobotScenario,
    agents: KillAt<A>,
) -> (Vec<u8>, Vec<u8>, usize, KillAt<A>) {
    let batches = agents.batches.clone();
    let world = World::new(s, s.lanes).unwrap();
    let mut demo = WorldDemonstrator::with_groups(world, agents, 8, 1).unwrap();
    let spec = RunSpec {
        algorithm: Algorithm::PplBvr,
        params: s.learning,
        queries: 2,
        seed: 8,
        expert: s.scripted_expert(),
        protocol: Default::default(),
        counting: Default::default(),
        noise: s.expert.noise,
    };
    let dir = tempfile::tempdir().unwrap();
    let info = orchestrator::results::RunInfo::new(8, "ppl-bvr", 2, &s.name, "", s.robots);
    let mut files = RunFiles::create(dir.path(), &info).unwrap();
    let mut first_call = None;
    let mut observer = |r: &ppl::CallRecord, shown: &ppl::Archived| {
        first_call.get_or_insert(batches.get());
        files
            .record(r, shown)
            .map_err(|e| swarm_ppl_shared::Error::new(ErrorKind::Io, format!("{e:#}")))
    };
    ppl::run(&mut demo, &spec, &mut observer).unwrap();
    drop(files);
    let read = |f: &str| std::fs::read(dir.path().join(f)).unwrap();
    let first_call = first_call.expect("call 1 was recorded");
    (
        read("calls.csv"),
        read("archive.jsonl"),
        first_call,
        demo.into_agents(),
    )
}

#[test]
fn sixty_four_agents_one_killed_late_in_call_one_write_the_same_files() {
    let s = swarm64();
    let local = KillAt::new(LocalAgents::new(s.robots, s.agent_config()), None, (0, 0));
    let (calls, archive, call_one, _) = ppl_files(&s, local);
    // One episode here is ~0.6 MB (64 agents × 7 lanes × 8 readings × 8 B
    // × 20 steps): a 2 MiB journal holds three, fewer than call 1's.
    assert!(
        call_one >= 5,
        "call 1 has {call_one} batches: too few to fill the journal"
    );

    let dir = tempfile::tempdir().unwrap();
    let mut options = process_options(AGENT, dir.path());
    options.journal_limit_bytes = Some(2 << 20);
    let procs = ProcessAgents::spawn(s.robots, s.agent_config(), s.lanes, options).unwrap();
    let victim = procs.pids()[37];
    // Mid-episode in call 1's last batch.
    let agents = KillAt::new(procs, Some(victim), (call_one, s.horizon / 2));
    let (c, a, _, agents) = ppl_files(&s, agents);
    assert!(agents.killed, "the kill happened");
    assert!(c == calls, "calls.csv differs after the crash");
    assert!(a == archive, "archive.jsonl differs after the crash");
    let restarts = agents.inner.restarts();
    assert_eq!(restarts.len(), 1, "{restarts:?}");
    assert_eq!(restarts[0].agent, 37);
    assert!(agents.inner.auto_checkpoints() >= 1);
}
