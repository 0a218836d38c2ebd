//! The synthetic workload of the transport tests: episode batches of
//! random candidates through the production step loop
//! ([`WorldDemonstrator`]), in the fake world ([`FakeWorld`]) or any other
//! [`StepWorld`], with the learning loop's bookkeeping between batches
//! (archive, new weights, checkpoint, discard) — everything the agents
//! said recorded ([`Trace`]) for bit-for-bit comparisons of transports.

use super::synthetic::FakeWorld;
use super::tap::Tap;
use crate::demonstrator::{StepWorld, WorldDemonstrator};
use crate::transport::Agents;
use swarm_ppl_shared::bvr::{Mu, DEFAULT_EPSILON};
use swarm_ppl_shared::demonstrator::{AgentScores, Demonstrator};
use swarm_ppl_shared::policy::random_theta;
use swarm_ppl_shared::rng::{stream, Role};
use swarm_ppl_shared::scenario::{parse, SWARM_TOML};
use swarm_ppl_shared::wire::to_agent::AgentConfig;
use swarm_ppl_shared::{Error, Result};

/// One run of the workload.
#[derive(Debug, Clone, Copy)]
pub struct Workload {
    /// Agents (robots per lane).
    pub robots: usize,
    /// Lanes per episode batch.
    pub lanes: usize,
    /// Steps per episode (H).
    pub steps: u32,
    /// Episode batches.
    pub batches: usize,
    /// Seed of the candidates and start positions.
    pub seed: u64,
}

impl Workload {
    /// The agents' settings for this workload: those of the shipped swarm
    /// scenario at this workload's horizon, with the default ε and k = 1
    /// (the fake world has no scenario; the settings are made the one way
    /// every run makes them,
    /// [`swarm_ppl_shared::scenario::RobotScenario::agent_config`]).
    pub fn agent_config(&self) -> AgentConfig {
        let mut scenario =
            parse(SWARM_TOML, "swarm.toml").expect("the shipped swarm scenario parses");
        scenario.horizon = self.steps;
        scenario.learning.epsilon = DEFAULT_EPSILON;
        scenario.learning.knn = 1;
        scenario.agent_config()
    }

    /// The fake world this workload runs in.
    pub fn world(&self) -> FakeWorld {
        FakeWorld::new(self.robots, self.lanes, self.steps)
    }
}

/// Everything the agents said, for bit-for-bit comparisons.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// Bits of every motor output, in order.
    pub motors: Vec<u64>,
    /// Scores per batch, `[batch][agent][lane]`.
    pub scores: Vec<Vec<Vec<AgentScores>>>,
    /// μ's of the archived candidate per batch, `[batch][agent]`.
    pub archived: Vec<Vec<Mu>>,
}

impl Trace {
    /// Index of the first motor value where `self` and `other` differ.
    pub fn first_motor_difference(&self, other: &Trace) -> Option<usize> {
        self.motors
            .iter()
            .zip(&other.motors)
            .position(|(a, b)| a != b)
            .or((self.motors.len() != other.motors.len())
                .then(|| self.motors.len().min(other.motors.len())))
    }
}

/// Run `w` on `agents` in its fake world: each batch demonstrates `lanes`
/// random candidates for `steps` steps, archives one, installs new
/// weights, checkpoints and discards the rest. `hook(batch, step)` runs
/// before every step (tests kill agents there).
pub fn run_workload<A: Agents + ?Sized>(
    agents: &mut A,
    w: &Workload,
    hook: &mut dyn FnMut(usize, u32),
) -> Result<Trace> {
    run_workload_in(agents, w.world(), w, hook)
}

/// [`run_workload`] in another world: its robots per lane and its horizon
/// must be `w`'s, and it must hold `w.lanes` lanes.
pub fn run_workload_in<A: Agents + ?Sized, W: StepWorld>(
    agents: &mut A,
    world: W,
    w: &Workload,
    hook: &mut dyn FnMut(usize, u32),
) -> Result<Trace> {
    if (world.robots(), world.horizon()) != (w.robots, w.steps) || world.lanes() < w.lanes {
        return Err(Error::input(format!(
            "workload of {} robots × {} lanes × {} steps in a world of {} × {} × {}",
            w.robots,
            w.lanes,
            w.steps,
            world.robots(),
            world.lanes(),
            world.horizon()
        )));
    }
    let mut demo = WorldDemonstrator::in_world(world, Tap::with_hook(agents, hook), w.seed)?;
    let mut archived = Vec::with_capacity(w.batches);
    for batch in 0..w.batches {
        let mut rng = stream(w.seed, Role::Es, batch as u64);
        let thetas: Vec<Vec<f64>> = (0..w.lanes).map(|_| random_theta(&mut rng)).collect();
        let shown = demo.demonstrate(&thetas)?;
        let mus = demo.memory().archive(shown[batch % w.lanes].id)?;
        let dim = mus.iter().map(Mu::support_end).max().unwrap_or(0);
        let slices: Vec<Vec<f64>> = (0..w.robots)
            .map(|a| {
                (0..dim)
                    .map(|i| ((i * 7 + a * 3 + batch) % 11) as f64 / 10.0 - 0.5)
                    .collect()
            })
            .collect();
        archived.push(mus);
        // The PPL loop's order after an expert call: archive, refit,
        // checkpoint, and only then discard the phase's candidates.
        demo.memory().set_weights(&slices)?;
        demo.memory().checkpoint()?;
        demo.memory().discard_pending()?;
    }
    let (motors, scores) = demo.into_agents().into_record();
    Ok(Trace {
        motors,
        scores,
        archived,
    })
}

/// One batch of random candidates from `seed` in every lane of `world`,
/// then discarded: a run that only needs the agents to have worked.
/// Robot-steps done.
pub fn run_batch<A: Agents + ?Sized, W: StepWorld>(
    agents: &mut A,
    world: W,
    seed: u64,
) -> Result<u64> {
    let lanes = world.lanes();
    let mut demo = WorldDemonstrator::in_world(world, Tap::new(agents), seed)?;
    let mut rng = stream(seed, Role::Es, 0);
    let thetas: Vec<Vec<f64>> = (0..lanes).map(|_| random_theta(&mut rng)).collect();
    demo.demonstrate(&thetas)?;
    demo.memory().discard_pending()?;
    Ok(demo.robot_steps())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transport::{LocalAgents, ThreadAgents};
    use crate::world::groups::split;

    fn workload(robots: usize) -> Workload {
        Workload {
            robots,
            lanes: 3,
            steps: 40,
            batches: 3,
            seed: 11,
        }
    }

    #[test]
    fn feedback_matters_and_runs_repeat() {
        let w = workload(2);
        let mut a = LocalAgents::new(w.robots, w.agent_config());
        let t1 = run_workload(&mut a, &w, &mut |_, _| {}).unwrap();
        let mut b = LocalAgents::new(w.robots, w.agent_config());
        let t2 = run_workload(&mut b, &w, &mut |_, _| {}).unwrap();
        assert_eq!(t1, t2);
        // Every step's motors, for every batch, robot and lane.
        assert_eq!(t1.motors.len(), 3 * 40 * 2 * 3 * 2);
        // Distinct motors: the policies and the world do something.
        let mut distinct = t1.motors.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert!(distinct.len() > t1.motors.len() / 4);
        assert!(a.cores()[0].table().len() > 3);
    }

    #[test]
    fn threads_match_the_single_thread_loop() {
        for robots in [1, 3] {
            let w = workload(robots);
            let mut local = LocalAgents::new(w.robots, w.agent_config());
            let expected = run_workload(&mut local, &w, &mut |_, _| {}).unwrap();
            let mut threads = ThreadAgents::new(w.robots, w.agent_config()).unwrap();
            let got = run_workload(&mut threads, &w, &mut |_, _| {}).unwrap();
            assert_eq!(got.first_motor_difference(&expected), None);
            assert_eq!(got, expected);
        }
    }

    /// Motor bits per (batch, step, lane, robot) of a trace recorded with
    /// `groups` lane groups (each step's groups in turn, each robot-major
    /// over its lanes).
    fn by_lane(t: &Trace, w: &Workload, groups: usize) -> Vec<[u64; 2]> {
        let mut out = vec![[0; 2]; t.motors.len() / 2];
        let mut m = t.motors.chunks_exact(2);
        for batch_step in 0..w.batches * w.steps as usize {
            for g in 0..groups {
                let (first, len) = split(w.lanes, groups, g);
                for r in 0..w.robots {
                    for l in 0..len {
                        let pair = m.next().expect("a motor pair per robot and lane");
                        out[(batch_step * w.lanes + first + l) * w.robots + r] = [pair[0], pair[1]];
                    }
                }
            }
        }
        assert!(m.next().is_none());
        out
    }

    /// Two lane groups pipeline the fake world as they do the physics
    /// world, and change no number: the same motors per lane and step, the
    /// same scores and μ's.
    #[test]
    fn two_lane_groups_change_no_number() {
        let w = Workload {
            robots: 2,
            lanes: 5,
            steps: 30,
            batches: 3,
            seed: 7,
        };
        let run = |groups| {
            let mut agents = LocalAgents::new(w.robots, w.agent_config());
            let world = w.world().with_groups(groups).unwrap();
            run_workload_in(&mut agents, world, &w, &mut |_, _| {}).unwrap()
        };
        let (one, two) = (run(1), run(2));
        assert_eq!(two.scores, one.scores);
        assert_eq!(two.archived, one.archived);
        assert_eq!(by_lane(&two, &w, 2), by_lane(&one, &w, 1));
        assert_ne!(two.motors, one.motors, "G = 2 records in another order");
    }

    #[test]
    fn bad_group_counts_are_refused() {
        for (lanes, groups) in [(3, 0), (3, 3), (1, 2)] {
            let e = FakeWorld::new(1, lanes, 10)
                .with_groups(groups)
                .unwrap_err();
            assert_eq!(e.kind(), swarm_ppl_shared::ErrorKind::Input, "{e}");
        }
    }

    /// A fake world that claims `.1` lane groups.
    struct Claims(FakeWorld, usize);

    impl StepWorld for Claims {
        fn robots(&self) -> usize {
            self.0.robots()
        }
        fn lanes(&self) -> usize {
            self.0.lanes()
        }
        fn horizon(&self) -> u32 {
            self.0.horizon()
        }
        fn groups(&self) -> usize {
            self.1
        }
        fn reset(&mut self, seeds: &[u64]) -> Result<()> {
            self.0.reset(seeds)
        }
        fn range(&self, g: usize) -> (usize, usize) {
            self.0.range(g)
        }
        fn sense(&mut self, g: usize, out: &mut [f64]) {
            self.0.sense(g, out)
        }
        fn step(&mut self, g: usize, motors: &[f64]) {
            self.0.step(g, motors)
        }
        fn outcome(&self, lane: usize) -> swarm_ppl_shared::expert::Outcome {
            self.0.outcome(lane)
        }
    }

    #[test]
    fn the_step_loop_refuses_a_world_of_no_or_too_many_groups() {
        let w = workload(1);
        for groups in [0, 3] {
            let agents = LocalAgents::new(w.robots, w.agent_config());
            let world = Claims(w.world(), groups);
            let e = WorldDemonstrator::in_world(world, agents, 1).err().unwrap();
            assert_eq!(e.kind(), swarm_ppl_shared::ErrorKind::Input, "{e}");
        }
        let agents = LocalAgents::new(w.robots, w.agent_config());
        assert!(WorldDemonstrator::in_world(Claims(w.world(), 1), agents, 1).is_ok());
    }

    #[test]
    fn the_hook_sees_every_step_of_every_batch_once() {
        let w = workload(1);
        let mut seen = Vec::new();
        let mut agents = LocalAgents::new(w.robots, w.agent_config());
        run_workload(&mut agents, &w, &mut |b, s| seen.push((b, s))).unwrap();
        let expected: Vec<(usize, u32)> = (0..w.batches)
            .flat_map(|b| (0..w.steps).map(move |s| (b, s)))
            .collect();
        assert_eq!(seen, expected);
    }

    #[test]
    fn a_world_of_other_robots_or_horizon_is_refused() {
        let w = workload(2);
        let mut agents = LocalAgents::new(w.robots, w.agent_config());
        for world in [FakeWorld::new(3, 3, 40), FakeWorld::new(2, 3, 41)] {
            let e = run_workload_in(&mut agents, world, &w, &mut |_, _| {}).unwrap_err();
            assert_eq!(e.kind(), swarm_ppl_shared::ErrorKind::Input, "{e}");
        }
        assert_eq!(run_batch(&mut agents, w.world(), 1).unwrap(), 2 * 3 * 40);
    }
}
