//! A fake world for the transports' tests: sensors that are a
//! deterministic function of the step, the lane, the robot and the motors
//! it applied before — so the agents' outputs feed back into their inputs,
//! as in the real world, and any divergence between transports shows up at
//! once. It costs no physics, and the production step loop drives it
//! through [`StepWorld`] like the physics world.

use crate::demonstrator::StepWorld;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::policy::{MOTORS, SENSORS};
use swarm_ppl_shared::{Error, Result};

/// Per robot and lane: position x, y and heading.
const POSE: usize = 3;
/// Side of the fake world's torus.
const SIDE: f64 = 10.0;
/// Largest turn per step (DESIGN §1's default ω_max).
const OMEGA_MAX: f64 = 0.2;
/// Readings below this read as nothing in range, like a short IR ray.
const IR_FLOOR: f64 = 0.35;

/// The fake world: `robots` per lane, up to `lanes` independent lanes,
/// episodes of `horizon` steps, all lanes in one lane group.
#[derive(Debug, Clone)]
pub struct FakeWorld {
    robots: usize,
    lanes: usize,
    horizon: u32,
    /// Lanes of the current batch.
    active: usize,
    /// Steps since the last reset (a term of every reading).
    steps: u32,
    /// Robot-major over the active lanes: `(robot * active + lane) * POSE`.
    poses: Vec<f64>,
    /// Per lane: robot 0's least distance to the torus's centre so far
    /// (the lane's outcome).
    closest: Vec<f64>,
}

impl FakeWorld {
    /// A world of `robots` robots in each of up to `lanes` lanes, episodes
    /// of `horizon` steps.
    pub fn new(robots: usize, lanes: usize, horizon: u32) -> Self {
        FakeWorld {
            robots,
            lanes,
            horizon,
            active: 0,
            steps: 0,
            poses: Vec::with_capacity(robots * lanes * POSE),
            closest: Vec::with_capacity(lanes),
        }
    }

    /// Lane `lane`'s robot 0 distance to the centre now.
    fn distance(&self, lane: usize) -> f64 {
        let i = lane * POSE;
        let (dx, dy) = (self.poses[i] - SIDE / 2.0, self.poses[i + 1] - SIDE / 2.0);
        dx.hypot(dy)
    }
}

impl StepWorld for FakeWorld {
    fn robots(&self) -> usize {
        self.robots
    }

    fn lanes(&self) -> usize {
        self.lanes
    }

    fn horizon(&self) -> u32 {
        self.horizon
    }

    fn groups(&self) -> usize {
        1
    }

    /// Start positions from the seeds (one per lane).
    fn reset(&mut self, seeds: &[u64]) -> Result<()> {
        if seeds.len() > self.lanes {
            return Err(Error::input(format!(
                "fake world: {} episodes for {} lanes",
                seeds.len(),
                self.lanes
            ))
            .with_hint("make the fake world with as many lanes as a batch has candidates"));
        }
        self.active = seeds.len();
        self.steps = 0;
        self.poses.clear();
        self.poses.resize(self.robots * self.active * POSE, 0.0);
        for r in 0..self.robots {
            for (l, &seed) in seeds.iter().enumerate() {
                let i = (r * self.active + l) * POSE;
                let s = seed
                    .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                    .wrapping_add(r as u64);
                self.poses[i] = (s % 1000) as f64 / 100.0;
                self.poses[i + 1] = ((s >> 20) % 1000) as f64 / 100.0;
                self.poses[i + 2] = ((s >> 40) % 628) as f64 / 100.0;
            }
        }
        self.closest = (0..self.active).map(|l| self.distance(l)).collect();
        Ok(())
    }

    fn range(&self, g: usize) -> (usize, usize) {
        assert_eq!(g, 0, "the fake world has one lane group");
        (0, self.active)
    }

    /// Sensors of every robot and lane, robot-major:
    /// `out[(robot * active + lane) * 8 + k]`.
    fn sense(&mut self, g: usize, out: &mut [f64]) {
        assert_eq!(g, 0, "the fake world has one lane group");
        assert_eq!(
            out.len(),
            self.poses.len() / POSE * SENSORS,
            "sense: readings"
        );
        let step = self.steps;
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
    fn step(&mut self, g: usize, motors: &[f64]) {
        assert_eq!(g, 0, "the fake world has one lane group");
        assert_eq!(
            motors.len(),
            self.poses.len() / POSE * MOTORS,
            "step: motors"
        );
        for (pose, m) in self
            .poses
            .chunks_exact_mut(POSE)
            .zip(motors.chunks_exact(MOTORS))
        {
            pose[2] += m[1] * OMEGA_MAX;
            pose[0] = (pose[0] + m[0] * pose[2].cos()).rem_euclid(SIDE);
            pose[1] = (pose[1] + m[0] * pose[2].sin()).rem_euclid(SIDE);
        }
        self.steps += 1;
        for l in 0..self.active {
            self.closest[l] = self.closest[l].min(self.distance(l));
        }
    }

    /// Robot 0's least distance to the centre, as a goal never reached.
    fn outcome(&self, lane: usize) -> Outcome {
        Outcome::Reach {
            arrival: None,
            min_distance: self.closest[lane],
            horizon: self.horizon,
            myopic: None,
        }
    }
}
