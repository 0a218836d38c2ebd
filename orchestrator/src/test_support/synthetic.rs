//! A fake world for the transports' tests: sensors that are a
//! deterministic function of the step, the lane, the robot and the motors
//! it applied before — so the agents' outputs feed back into their inputs,
//! as in the real world, and any divergence between transports shows up at
//! once. It costs no physics, and the production step loop drives it
//! through [`StepWorld`] like the physics world.

use crate::demonstrator::StepWorld;
use crate::world::groups::{split, MAX_LANE_GROUPS};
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
/// episodes of `horizon` steps, in 1 or 2 lane groups split as the
/// physics world's ([`split`]). A reading depends on the lane's index in
/// the whole batch, never on its group, so every G gives the same numbers.
#[derive(Debug, Clone)]
pub struct FakeWorld {
    robots: usize,
    lanes: usize,
    horizon: u32,
    /// Lanes of the current batch.
    active: usize,
    /// First lane of each group in the current batch, and one past the last.
    bounds: Vec<usize>,
    /// Per group: steps since the last reset (a term of every reading).
    steps: Vec<u32>,
    /// Robot-major over the batch's lanes: `(robot * active + lane) * POSE`.
    poses: Vec<f64>,
    /// Per lane: robot 0's least distance to the torus's centre so far
    /// (the lane's outcome).
    closest: Vec<f64>,
}

impl FakeWorld {
    /// A world of `robots` robots in each of up to `lanes` lanes, episodes
    /// of `horizon` steps, one lane group.
    pub fn new(robots: usize, lanes: usize, horizon: u32) -> Self {
        FakeWorld {
            robots,
            lanes,
            horizon,
            active: 0,
            bounds: vec![0; 2],
            steps: vec![0],
            poses: Vec::with_capacity(robots * lanes * POSE),
            closest: Vec::with_capacity(lanes),
        }
    }

    /// The same world in `groups` lane groups (1..=2, at most one per lane).
    pub fn with_groups(mut self, groups: usize) -> Result<Self> {
        if !(1..=MAX_LANE_GROUPS).contains(&groups) || groups > self.lanes.max(1) {
            return Err(Error::input(format!(
                "fake world: {groups} lane groups for {} lanes; accepted 1..={MAX_LANE_GROUPS}, at most one per lane",
                self.lanes
            )));
        }
        self.bounds = vec![0; groups + 1];
        self.steps = vec![0; groups];
        Ok(self)
    }

    /// For every robot and lane of group `g`, robot-major over the group's
    /// lanes: its index in the batch (`robot * active + lane`, the poses'
    /// layout) and in the group's arrays.
    fn slots(&self, g: usize) -> impl Iterator<Item = (usize, usize)> {
        let (first, len) = self.range(g);
        let active = self.active;
        (0..self.robots)
            .flat_map(move |r| (0..len).map(move |l| (r * active + first + l, r * len + l)))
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
        self.steps.len()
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
        let groups = self.steps.len();
        for g in 0..groups {
            self.bounds[g] = split(self.active, groups, g).0;
            self.steps[g] = 0;
        }
        self.bounds[groups] = self.active;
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
        (self.bounds[g], self.bounds[g + 1] - self.bounds[g])
    }

    /// Sensors of group `g`'s robots and lanes: robot r of batch lane l
    /// reads with `i = r * active + l`, whatever the group.
    fn sense(&mut self, g: usize, out: &mut [f64]) {
        let n = self.robots * self.range(g).1;
        assert_eq!(out.len(), n * SENSORS, "sense: readings");
        let step = self.steps[g];
        for (i, at) in self.slots(g) {
            let pose = &self.poses[i * POSE..(i + 1) * POSE];
            let (x, y, h) = (pose[0], pose[1], pose[2]);
            for (k, v) in out[at * SENSORS..(at + 1) * SENSORS].iter_mut().enumerate() {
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

    /// Apply group `g`'s motors (2 per robot and lane, its layout).
    fn step(&mut self, g: usize, motors: &[f64]) {
        let n = self.robots * self.range(g).1;
        assert_eq!(motors.len(), n * MOTORS, "step: motors");
        for (i, at) in self.slots(g) {
            let pose = &mut self.poses[i * POSE..(i + 1) * POSE];
            let m = &motors[at * MOTORS..(at + 1) * MOTORS];
            pose[2] += m[1] * OMEGA_MAX;
            pose[0] = (pose[0] + m[0] * pose[2].cos()).rem_euclid(SIDE);
            pose[1] = (pose[1] + m[0] * pose[2].sin()).rem_euclid(SIDE);
        }
        self.steps[g] += 1;
        for l in self.bounds[g]..self.bounds[g + 1] {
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
