//! [`WorldDemonstrator`]: runs candidates in the physics world, lanes in
//! parallel, with the robots' agents behind any [`Agents`] transport.

use crate::transport::Agents;
use crate::world::World;
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{CandidateId, Demonstration, Demonstrator};
use swarm_ppl_shared::policy::{MOTORS, SENSORS};
use swarm_ppl_shared::rng::{derive_seed, Role};
use swarm_ppl_shared::Result;

/// Sees the world after each step of the step loop (telemetry's poses).
/// It must not block: it runs on the step loop's thread.
pub type StepHook = Box<dyn FnMut(u32, &World)>;

/// The world plus the agents: one [`Demonstrator`] for every transport.
pub struct WorldDemonstrator<A: Agents> {
    world: World,
    agents: A,
    seed: u64,
    next_episode: u64,
    next_id: CandidateId,
    robot_steps: u64,
    sensors: Vec<f64>,
    motors: Vec<f64>,
    step_hook: Option<StepHook>,
}

impl<A: Agents> WorldDemonstrator<A> {
    /// Demonstrate in `world` through `agents`; episode start positions
    /// derive from `seed` (DESIGN §11: one stream per episode).
    pub fn new(world: World, agents: A, seed: u64) -> Self {
        assert_eq!(world.robots(), agents.count(), "one agent per robot");
        WorldDemonstrator {
            world,
            agents,
            seed,
            next_episode: 0,
            next_id: 0,
            robot_steps: 0,
            sensors: Vec::new(),
            motors: Vec::new(),
            step_hook: None,
        }
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Call `hook` after every world step from now on.
    pub fn set_step_hook(&mut self, hook: StepHook) {
        self.step_hook = Some(hook);
    }

    /// The agents.
    pub fn agents_mut(&mut self) -> &mut A {
        &mut self.agents
    }

    /// Take the agents back (to shut them down).
    pub fn into_agents(self) -> A {
        self.agents
    }

    /// Run one batch of at most `lanes` candidates.
    fn batch(&mut self, thetas: &[Vec<f64>], out: &mut Vec<Demonstration>) -> Result<()> {
        let active = thetas.len();
        let robots = self.world.robots();
        let first_episode = self.next_episode;
        let seeds: Vec<u64> = (0..active as u64)
            .map(|l| derive_seed(self.seed, Role::Starts, first_episode + l))
            .collect();
        let ids: Vec<CandidateId> = (0..active as u64).map(|l| self.next_id + l).collect();
        self.next_episode += active as u64;
        self.next_id += active as u64;
        self.world.reset(&seeds);
        let lanes: Vec<(CandidateId, &[f64])> = ids
            .iter()
            .copied()
            .zip(thetas.iter().map(Vec::as_slice))
            .collect();
        self.agents.begin(&lanes)?;
        self.sensors.resize(robots * active * SENSORS, 0.0);
        self.motors.resize(robots * active * MOTORS, 0.0);
        let horizon = self.world.horizon();
        for step in 0..horizon {
            self.world.sense(&mut self.sensors);
            self.agents.act(step, &self.sensors, &mut self.motors)?;
            self.world.step(&self.motors);
            if let Some(hook) = &mut self.step_hook {
                hook(step, &self.world);
            }
        }
        self.robot_steps += u64::from(horizon) * (robots * active) as u64;
        let scores = self.agents.end()?;
        for lane in 0..active {
            out.push(Demonstration {
                id: ids[lane],
                episode: first_episode + lane as u64,
                scores: scores.iter().map(|per_agent| per_agent[lane]).collect(),
                outcome: self.world.outcome(lane),
            });
        }
        Ok(())
    }
}

impl<A: Agents> Demonstrator for WorldDemonstrator<A> {
    fn robots(&self) -> usize {
        self.world.robots()
    }

    fn demonstrate(&mut self, candidates: &[Vec<f64>]) -> Result<Vec<Demonstration>> {
        let mut out = Vec::with_capacity(candidates.len());
        for chunk in candidates.chunks(self.world.lanes().max(1)) {
            self.batch(chunk, &mut out)?;
        }
        Ok(out)
    }

    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>> {
        self.agents.archive(id)
    }

    fn discard_pending(&mut self) -> Result<()> {
        self.agents.discard_pending()
    }

    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()> {
        self.agents.set_weights(slices)
    }

    fn checkpoint(&mut self) -> Result<()> {
        self.agents.checkpoint()
    }

    fn robot_steps(&self) -> u64 {
        self.robot_steps
    }
}
