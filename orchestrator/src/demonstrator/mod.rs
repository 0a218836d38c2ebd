//! [`WorldDemonstrator`]: runs candidates in a world, lanes in parallel,
//! with the robots' agents behind any [`Agents`] transport — the one step
//! loop of the project (runs, sweeps, `swarm-ppl bench`, the criterion
//! transport bench and the transport tests all drive it). The world is the
//! physics world ([`LaneGroups`]) or, for transport tests, any other
//! [`StepWorld`].
//!
//! With G lane groups (DESIGN §10) the loop is pipelined: once the agents
//! answered group g of step t, the world steps and senses group g and sends
//! it for step t + 1, while the agents compute group g + 1 of step t. G = 1
//! is the plain lockstep loop (sense, act, step).

mod split;
mod world;

pub use split::StepSplit;
pub use world::StepWorld;

use crate::transport::{Agents, LaneGroup};
use crate::world::groups::{default_groups, LaneGroups, MAX_LANE_GROUPS};
use crate::world::World;
use split::Lap;
use swarm_ppl_shared::demonstrator::{
    numbered, AgentMemory, CandidateId, Demonstration, Demonstrator,
};
use swarm_ppl_shared::policy::{MOTORS, SENSORS};
use swarm_ppl_shared::Result;

/// Sees the world after each step of the step loop, once every lane group
/// has stepped (telemetry's poses). It must not block: it runs on the step
/// loop's thread.
pub type StepHook<W = LaneGroups> = Box<dyn FnMut(u32, &W)>;

/// The world plus the agents: one [`Demonstrator`] for every transport.
/// The world is a type parameter, not a trait object: the step loop calls
/// it with static dispatch.
pub struct WorldDemonstrator<A: Agents, W: StepWorld = LaneGroups> {
    world: W,
    agents: A,
    seed: u64,
    next_episode: u64,
    next_id: CandidateId,
    robot_steps: u64,
    /// Per group: its sensors and motors, robot-major over its lanes.
    sensors: Vec<Vec<f64>>,
    motors: Vec<Vec<f64>>,
    step_hook: Option<StepHook<W>>,
    /// Where the step time goes, when asked for ([`Self::measure_split`]).
    split: Option<StepSplit>,
}

impl<A: Agents> WorldDemonstrator<A> {
    /// Demonstrate in `world` through `agents`, its lanes in
    /// [`default_groups`] groups when the agents compute beside the world
    /// ([`Agents::overlaps`]), else in one; episode start positions derive
    /// from `seed` (DESIGN §11: one stream per episode).
    pub fn new(world: World, agents: A, seed: u64) -> Result<Self> {
        let groups = if agents.overlaps() {
            default_groups(world.lanes())
        } else {
            1
        };
        Self::with_groups(world, agents, seed, groups)
    }

    /// [`WorldDemonstrator::new`] with `groups` lane groups (1: no
    /// pipelining). The numbers are the same for every G.
    pub fn with_groups(world: World, agents: A, seed: u64, groups: usize) -> Result<Self> {
        check_agents(world.robots(), &agents)?;
        Self::in_world(LaneGroups::from_world(world, groups)?, agents, seed)
    }
}

/// One agent per robot of a lane.
fn check_agents(robots: usize, agents: &impl Agents) -> Result<()> {
    if robots != agents.count() {
        return Err(swarm_ppl_shared::Error::input(format!(
            "{} agents for {robots} robots per lane: one agent per robot",
            agents.count(),
        )));
    }
    Ok(())
}

impl<A: Agents, W: StepWorld> WorldDemonstrator<A, W> {
    /// Demonstrate in `world`, in the lane groups it has, through `agents`;
    /// episode start positions derive from `seed` (DESIGN §11).
    pub fn in_world(world: W, agents: A, seed: u64) -> Result<Self> {
        check_agents(world.robots(), &agents)?;
        let groups = world.groups();
        if !(1..=MAX_LANE_GROUPS).contains(&groups) {
            return Err(swarm_ppl_shared::Error::input(format!(
                "a world of {groups} lane groups; the step loop runs 1..={MAX_LANE_GROUPS}"
            ))
            .with_hint("build the world with 1 group (no pipelining) or 2"));
        }
        Ok(WorldDemonstrator {
            world,
            agents,
            seed,
            next_episode: 0,
            next_id: 0,
            robot_steps: 0,
            sensors: vec![Vec::new(); groups],
            motors: vec![Vec::new(); groups],
            step_hook: None,
            split: None,
        })
    }

    /// The world's lanes, in their groups.
    pub fn world(&self) -> &W {
        &self.world
    }

    /// Lane groups G.
    pub fn groups(&self) -> usize {
        self.world.groups()
    }

    /// Call `hook` after every world step from now on.
    pub fn set_step_hook(&mut self, hook: StepHook<W>) {
        self.step_hook = Some(hook);
    }

    /// Measure where the step loop's time goes from now on (reads the clock
    /// three times per group and step: for the bench, not for runs).
    pub fn measure_split(&mut self) {
        self.split.get_or_insert_with(StepSplit::default);
    }

    /// What [`Self::measure_split`] measured so far, and start again.
    pub fn take_split(&mut self) -> Option<StepSplit> {
        self.split.as_mut().map(std::mem::take)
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
        let mode = self.world.start_mode();
        let seeds: Vec<u64> = (0..active as u64)
            .map(|l| mode.episode_seed(self.seed, first_episode + l))
            .collect();
        self.next_episode += active as u64;
        self.world.reset(&seeds)?;
        let lanes = numbered(&mut self.next_id, thetas);
        self.agents.begin(&lanes)?;
        // A short batch may leave a group empty: it takes no part.
        let groups: Vec<LaneGroup> = (0..self.world.groups())
            .map(|g| {
                let (first, lanes) = self.world.range(g);
                LaneGroup {
                    index: g as u32,
                    first,
                    lanes,
                }
            })
            .filter(|g| g.lanes > 0)
            .collect();
        let horizon = self.world.horizon();
        for g in groups.iter().filter(|_| horizon > 0) {
            let i = g.index as usize;
            self.sensors[i].resize(robots * g.lanes * SENSORS, 0.0);
            self.motors[i].resize(robots * g.lanes * MOTORS, 0.0);
            self.world.sense(i, &mut self.sensors[i]);
            self.agents.send(0, *g, &self.sensors[i])?;
        }
        let mut split = self.split.unwrap_or_default();
        let mut lap = Lap::start(self.split.is_some());
        for step in 0..horizon {
            for g in &groups {
                let i = g.index as usize;
                self.agents.receive(step, *g, &mut self.motors[i])?;
                lap.lap(&mut split.wait);
                self.world.step(i, &self.motors[i]);
                if step + 1 < horizon {
                    self.world.sense(i, &mut self.sensors[i]);
                    lap.lap(&mut split.world);
                    self.agents.send(step + 1, *g, &self.sensors[i])?;
                    lap.lap(&mut split.send);
                } else {
                    lap.lap(&mut split.world);
                }
            }
            if let Some(hook) = &mut self.step_hook {
                hook(step, &self.world);
            }
        }
        if let Some(s) = &mut self.split {
            split.steps += u64::from(horizon);
            *s = split;
        }
        self.robot_steps += u64::from(horizon) * (robots * active) as u64;
        let scores = self.agents.end()?;
        for lane in 0..active {
            out.push(Demonstration {
                id: lanes[lane].0,
                episode: first_episode + lane as u64,
                scores: scores
                    .iter()
                    .map(|per_agent| per_agent[lane].clone())
                    .collect(),
                outcome: self.world.outcome(lane),
            });
        }
        Ok(())
    }
}

impl<A: Agents, W: StepWorld> Demonstrator for WorldDemonstrator<A, W> {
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

    fn memory(&mut self) -> &mut dyn AgentMemory {
        &mut self.agents
    }

    fn robot_steps(&self) -> u64 {
        self.robot_steps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transport::LocalAgents;
    use swarm_ppl_shared::policy::random_theta;
    use swarm_ppl_shared::rng::{stream, Role};
    use swarm_ppl_shared::scenario::{parse, TWO_ROBOT_TOML};

    /// The same candidates in 1 and in 2 lane groups, also in batches that
    /// leave group 1 empty or short: the same scores and outcomes.
    #[test]
    fn lane_groups_change_no_number() {
        let text = TWO_ROBOT_TOML.replace("horizon = 2000", "horizon = 60");
        let s = parse(&text, "two-robot.toml").unwrap();
        let config = s.agent_config();
        let mut rng = stream(3, Role::Es, 0);
        let thetas: Vec<Vec<f64>> = (0..s.lanes + 2).map(|_| random_theta(&mut rng)).collect();
        let run = |groups: usize| {
            let world = World::new(&s, s.lanes).unwrap();
            let agents = LocalAgents::new(s.robots, config);
            let mut demo = WorldDemonstrator::with_groups(world, agents, 9, groups).unwrap();
            let mut out = Vec::new();
            for n in [1, 3, thetas.len()] {
                out.extend(demo.demonstrate(&thetas[..n]).unwrap());
            }
            (out, demo.robot_steps())
        };
        let (one, steps) = run(1);
        assert_eq!(one.len(), 1 + 3 + s.lanes + 2);
        assert_eq!(run(2), (one, steps));
    }

    #[test]
    fn bad_group_counts_and_agent_counts_are_refused() {
        let s = parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap();
        let config = s.agent_config();
        let demo = |groups: usize, agents: usize| {
            let world = World::new(&s, 3).unwrap();
            WorldDemonstrator::with_groups(world, LocalAgents::new(agents, config), 1, groups)
                .map(|_| ())
        };
        assert!(demo(1, s.robots).is_ok());
        assert!(demo(2, s.robots).is_ok());
        for (groups, agents) in [(0, s.robots), (3, s.robots), (1, s.robots + 1)] {
            let e = demo(groups, agents).unwrap_err();
            assert_eq!(e.kind(), swarm_ppl_shared::ErrorKind::Input, "{e}");
        }
    }
}
