//! A synthetic lockstep workload for the transports' tests and benches: a
//! fake world whose sensors are a deterministic function of the step, the
//! lane, the robot and the motors it applied before — so the agents'
//! outputs feed back into their inputs, as in the real world, and any
//! divergence between transports shows up at once.

use crate::transport::Agents;
use swarm_ppl_shared::bvr::{Mu, DEFAULT_EPSILON};
use swarm_ppl_shared::demonstrator::{AgentScores, CandidateId};
use swarm_ppl_shared::policy::{random_theta, MOTORS, SENSORS};
use swarm_ppl_shared::rng::{derive_seed, stream, Role};
use swarm_ppl_shared::wire::to_agent::AgentConfig;
use swarm_ppl_shared::Result;

/// Per robot and lane: position x, y and heading.
const POSE: usize = 3;
/// Side of the fake world's torus.
const SIDE: f64 = 10.0;
/// Largest turn per step (DESIGN §1's default ω_max).
const OMEGA_MAX: f64 = 0.2;
/// Readings below this read as nothing in range, like a short IR ray.
const IR_FLOOR: f64 = 0.35;

/// The fake world: `robots` per lane, `lanes` independent lanes.
#[derive(Debug, Clone)]
pub struct FakeWorld {
    robots: usize,
    lanes: usize,
    poses: Vec<f64>,
}

impl FakeWorld {
    /// A world of `robots` robots in each of `lanes` lanes.
    pub fn new(robots: usize, lanes: usize) -> Self {
        FakeWorld {
            robots,
            lanes,
            poses: vec![0.0; robots * lanes * POSE],
        }
    }

    /// Start positions from `seed` (one per lane).
    pub fn reset(&mut self, seeds: &[u64]) {
        for r in 0..self.robots {
            for (l, &seed) in seeds.iter().enumerate().take(self.lanes) {
                let i = (r * self.lanes + l) * POSE;
                let s = seed
                    .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                    .wrapping_add(r as u64);
                self.poses[i] = (s % 1000) as f64 / 100.0;
                self.poses[i + 1] = ((s >> 20) % 1000) as f64 / 100.0;
                self.poses[i + 2] = ((s >> 40) % 628) as f64 / 100.0;
            }
        }
    }

    /// Sensors of every robot and lane, robot-major:
    /// `out[(robot * lanes + lane) * 8 + k]`.
    pub fn sense(&self, step: u32, out: &mut [f64]) {
        for (i, (pose, s)) in self
            .poses
            .chunks_exact(POSE)
            .zip(out.chunks_exact_mut(SENSORS))
            .enumerate()
        {
            let (x, y, h) = (pose[0], pose[1], pose[2]);
            for (k, v) in s.iter_mut().enumerate() {
                let kf = k as f64;
                let phase = x * (0.37 + 0.05 * kf)
                    + y * (0.23 - 0.03 * kf)
                    + h * kf
                    + 0.01 * f64::from(step)
                    + 0.7 * i as f64;
                let r = 0.5 + 0.5 * phase.sin();
                *v = if r < IR_FLOOR { 0.0 } else { r };
            }
        }
    }

    /// Apply motors (same layout, 2 per robot and lane).
    pub fn step(&mut self, motors: &[f64]) {
        for (pose, m) in self
            .poses
            .chunks_exact_mut(POSE)
            .zip(motors.chunks_exact(MOTORS))
        {
            pose[2] += m[1] * OMEGA_MAX;
            pose[0] = (pose[0] + m[0] * pose[2].cos()).rem_euclid(SIDE);
            pose[1] = (pose[1] + m[0] * pose[2].sin()).rem_euclid(SIDE);
        }
    }
}

/// A world the lockstep loop can drive: the fake world here, or the
/// physics world ([`crate::world::World`]). Layouts are robot-major, as
/// [`Agents::act`] takes them.
pub trait LockstepWorld {
    /// Robots per lane.
    fn robots(&self) -> usize;
    /// Start one episode per seed (the active lanes).
    fn reset(&mut self, seeds: &[u64]) -> Result<()>;
    /// Sensors of step `step`, 8 per robot and active lane.
    fn sense(&mut self, step: u32, out: &mut [f64]);
    /// Apply motors, 2 per robot and active lane, and advance.
    fn step(&mut self, motors: &[f64]);
}

impl LockstepWorld for FakeWorld {
    fn robots(&self) -> usize {
        self.robots
    }
    fn reset(&mut self, seeds: &[u64]) -> Result<()> {
        FakeWorld::reset(self, seeds);
        Ok(())
    }
    fn sense(&mut self, step: u32, out: &mut [f64]) {
        FakeWorld::sense(self, step, out);
    }
    fn step(&mut self, motors: &[f64]) {
        FakeWorld::step(self, motors);
    }
}

impl LockstepWorld for crate::world::World {
    fn robots(&self) -> usize {
        crate::world::World::robots(self)
    }
    fn reset(&mut self, seeds: &[u64]) -> Result<()> {
        self.try_reset(seeds)
    }
    fn sense(&mut self, _step: u32, out: &mut [f64]) {
        crate::world::World::sense(self, out);
    }
    fn step(&mut self, motors: &[f64]) {
        crate::world::World::step(self, motors);
    }
}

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
    /// The agents' settings for this workload.
    pub fn agent_config(&self) -> AgentConfig {
        AgentConfig {
            epsilon: DEFAULT_EPSILON,
            horizon: self.steps,
            knn: 1,
        }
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

/// Run `w` on `agents`: each batch begins `lanes` random candidates, steps
/// the fake world `steps` times, ends, archives one candidate, installs new
/// weights, checkpoints and discards the rest. `hook(batch, step)` runs
/// before every step (tests kill agents there).
pub fn run_workload<A: Agents + ?Sized>(
    agents: &mut A,
    w: &Workload,
    hook: &mut dyn FnMut(usize, u32),
) -> Result<Trace> {
    run_workload_in(agents, &mut FakeWorld::new(w.robots, w.lanes), w, hook)
}

/// [`run_workload`] in another world (`w.robots` must be its robots).
pub fn run_workload_in<A: Agents + ?Sized>(
    agents: &mut A,
    world: &mut dyn LockstepWorld,
    w: &Workload,
    hook: &mut dyn FnMut(usize, u32),
) -> Result<Trace> {
    let mut sensors = vec![0.0; w.robots * w.lanes * SENSORS];
    let mut motors = vec![0.0; w.robots * w.lanes * MOTORS];
    let mut trace = Trace::default();
    for batch in 0..w.batches {
        let mut rng = stream(w.seed, Role::Es, batch as u64);
        let thetas: Vec<Vec<f64>> = (0..w.lanes).map(|_| random_theta(&mut rng)).collect();
        let ids: Vec<CandidateId> = (0..w.lanes)
            .map(|l| (batch * w.lanes + l) as CandidateId)
            .collect();
        let lanes: Vec<(CandidateId, &[f64])> = ids
            .iter()
            .zip(&thetas)
            .map(|(&id, t)| (id, t.as_slice()))
            .collect();
        agents.begin(&lanes)?;
        let seeds: Vec<u64> = ids
            .iter()
            .map(|&id| derive_seed(w.seed, Role::Starts, id))
            .collect();
        world.reset(&seeds)?;
        for step in 0..w.steps {
            hook(batch, step);
            world.sense(step, &mut sensors);
            agents.act(step, &sensors, &mut motors)?;
            trace.motors.extend(motors.iter().map(|m| m.to_bits()));
            world.step(&motors);
        }
        let scores = agents.end()?;
        trace.scores.push(scores);
        let chosen = ids[batch % w.lanes];
        let mus = agents.archive(chosen)?;
        let dim = mus.iter().map(Mu::support_end).max().unwrap_or(0);
        let slices: Vec<Vec<f64>> = (0..w.robots)
            .map(|a| {
                (0..dim)
                    .map(|i| ((i * 7 + a * 3 + batch) % 11) as f64 / 10.0 - 0.5)
                    .collect()
            })
            .collect();
        trace.archived.push(mus);
        // The PPL loop's order after an expert call: archive, refit,
        // checkpoint, and only then discard the phase's candidates.
        agents.set_weights(&slices)?;
        agents.checkpoint()?;
        agents.discard_pending()?;
    }
    Ok(trace)
}

/// Run `steps` steps of one batch of `lanes` random candidates on
/// `agents` in `world` (the bench's unit of work); robot-steps done.
pub fn run_episode<A: Agents + ?Sized>(
    agents: &mut A,
    world: &mut dyn LockstepWorld,
    lanes: usize,
    steps: u32,
    seed: u64,
) -> Result<u64> {
    let robots = world.robots();
    let mut sensors = vec![0.0; robots * lanes * SENSORS];
    let mut motors = vec![0.0; robots * lanes * MOTORS];
    let mut rng = stream(seed, Role::Es, 0);
    let thetas: Vec<Vec<f64>> = (0..lanes).map(|_| random_theta(&mut rng)).collect();
    let lanes_in: Vec<(CandidateId, &[f64])> = thetas
        .iter()
        .enumerate()
        .map(|(l, t)| (l as CandidateId, t.as_slice()))
        .collect();
    agents.begin(&lanes_in)?;
    let seeds: Vec<u64> = (0..lanes as u64)
        .map(|l| derive_seed(seed, Role::Starts, l))
        .collect();
    world.reset(&seeds)?;
    for step in 0..steps {
        world.sense(step, &mut sensors);
        agents.act(step, &sensors, &mut motors)?;
        world.step(&motors);
    }
    agents.end()?;
    agents.discard_pending()?;
    Ok((robots * lanes) as u64 * u64::from(steps))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::transport::{LocalAgents, ThreadAgents};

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
}
