//! The physics world of the robot scenarios (DESIGN §1, §6, §9, §10).
//!
//! One rapier2d world holds L independent episodes ("lanes"): lane l's
//! robots collide with each other and with the walls, never with another
//! lane's robots (collision groups, see [`lanes`]), and their IR rays see
//! only walls and their own lane's robots (see [`ir`]). Robots are dynamic
//! discs driven each step by `set_linvel` / `set_angvel`; walls are static
//! cuboids.
//!
//! **Units.** Rapier works directly in the scenario's units: lengths in cm,
//! time in control steps. Its time step is `dt = 1`, so a velocity is in
//! cm/step and an angular velocity in rad/step: o₁ → v = o₁·v_max, o₂ → ω =
//! o₂·ω_max, applied along the current heading. `length_unit = 100` (cm per
//! metre) scales rapier's metre-tuned tolerances to centimetres; its contact
//! prediction distance is then 2 cm, above the largest accepted v_max
//! ([`swarm_ppl_shared::limits::robot::V_MAX`]), so a robot never moves past
//! a wall between two contact updates. Gravity is zero (a top view). Rapier
//! computes in f32: positions are exact to ~2·10⁻⁵ cm over the arena.
//!
//! **Material.** Rapier's default, fixed for every scenario (DESIGN §9):
//! friction 0.5, restitution 0, density 1 (a robot's mass is π·3.5² ≈ 38.5),
//! 4 solver iterations, CCD as rapier sets it by default.
//!
//! **Determinism.** [`World::reset`] rebuilds the rapier state from the start
//! poses (only the pipeline's scratch buffers survive), so an episode depends
//! only on its seed and the motors applied, not on earlier episodes; tests
//! check that a lane's trajectory is bit-identical whether it runs alone or
//! beside other lanes.
//!
//! **Hot path.** [`World::sense`] never allocates. [`World::step`] allocates
//! nothing of its own; rapier makes a few small allocations per step (its
//! list of modified bodies is handed to each step and regrown).

pub mod arena;
pub mod groups;
pub mod ir;
pub mod lanes;
mod myopic;
pub mod oracle;
pub mod reach;
pub mod replay;
pub mod starts;
pub mod tiles;
pub mod wall_follower;

pub use replay::{replay, run_episode, Replay};

use arena::{ArenaGeometry, P2};
use ir::{IrRays, Seen};
use rapier2d::math::Vector;
use rapier2d::prelude::{
    ColliderBuilder, IntegrationParameters, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
};
use reach::ReachTracker;
use starts::{start_poses, Pose};
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::limits::WORLD_LANES;
use swarm_ppl_shared::policy::{MOTORS, SENSORS};
use swarm_ppl_shared::scenario::{RobotScenario, Task};
use swarm_ppl_shared::teacher::Noise;
use swarm_ppl_shared::{Error, Result};
use tiles::TileTracker;

/// Rapier's length unit: centimetres per metre (see the module docs).
pub const LENGTH_UNIT: f32 = 100.0;

/// What a lane's outcome is made of.
#[derive(Debug, Clone, PartialEq)]
enum Tracker {
    Reach(ReachTracker),
    Tiles(TileTracker),
}

impl Tracker {
    fn start(&mut self, positions: &[P2]) {
        match self {
            Tracker::Reach(t) => t.start(positions[0]),
            Tracker::Tiles(t) => t.start(positions),
        }
    }

    fn observe(&mut self, positions: &[P2]) {
        match self {
            Tracker::Reach(t) => t.observe(positions[0]),
            Tracker::Tiles(t) => t.observe(positions),
        }
    }

    fn outcome(&self) -> Outcome {
        match self {
            Tracker::Reach(t) => t.outcome(),
            Tracker::Tiles(t) => t.outcome(),
        }
    }
}

/// L lanes of N robots in one rapier world.
pub struct World {
    scenario: RobotScenario,
    arena: ArenaGeometry,
    robots: usize,
    lanes: usize,
    active: usize,
    physics: PhysicsWorld,
    /// Robot bodies of the active lanes, robot-major: `robot * active + lane`.
    bodies: Vec<RigidBodyHandle>,
    ir: IrRays,
    trackers: Vec<Tracker>,
    /// One lane's robot positions, reused every step.
    scratch: Vec<P2>,
    /// One lane's robot poses for sensing, reused every step.
    seen: Vec<Seen>,
    poses: Vec<Pose>,
    steps: u32,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("scenario", &self.scenario.name)
            .field("robots", &self.robots)
            .field("lanes", &self.lanes)
            .field("active", &self.active)
            .field("steps", &self.steps)
            .finish()
    }
}

impl World {
    /// A world for `scenario` with room for `lanes` episodes at once
    /// (1..=32). Checks that the start poses are collision-free (for random
    /// starts: that a placement exists, with seed 0).
    pub fn new(scenario: &RobotScenario, lanes: usize) -> Result<World> {
        if !(1..=WORLD_LANES).contains(&lanes) {
            return Err(Error::input(format!(
                "lanes: {lanes} is out of range: accepted 1..={WORLD_LANES} (one collision group per lane)"
            ))
            .with_hint("run more episodes side by side with several worlds"));
        }
        let arena = ArenaGeometry::new(scenario);
        let robots = scenario.robots;
        // The myopic view is computed only when the expert asks for it.
        let myopic = match scenario.expert.noise {
            Noise::Myopic { gamma } => Some(gamma),
            _ => None,
        };
        let tracker = match scenario.task {
            Task::Maze => {
                let goal = scenario.goal.ok_or_else(|| {
                    Error::input(format!("{}: goal: a maze needs a goal", scenario.name))
                })?;
                Tracker::Reach(
                    ReachTracker::new(
                        (goal.center[0], goal.center[1]),
                        goal.radius,
                        scenario.horizon,
                    )
                    .with_myopic(myopic),
                )
            }
            Task::TwoRobot | Task::Swarm => Tracker::Tiles(
                TileTracker::new(
                    &scenario.tiles,
                    scenario.arena.size,
                    robots,
                    scenario.horizon,
                )
                .with_myopic(myopic),
            ),
        };
        let mut poses = Vec::with_capacity(robots);
        start_poses(scenario, &arena, robots, 0, &mut poses)
            .map_err(|e| Error::input(format!("{}: {}", scenario.name, e)))?;
        let ir = IrRays::new(&scenario.robot, &arena).map_err(|e| {
            Error::input(format!("{}: {}", scenario.name, e.message()))
                .with_hint(e.hint().unwrap_or_default())
        })?;
        Ok(World {
            scenario: scenario.clone(),
            arena,
            robots,
            lanes,
            active: 0,
            physics: PhysicsWorld::new(),
            bodies: Vec::with_capacity(robots * lanes),
            ir,
            seen: Vec::with_capacity(robots),
            trackers: vec![tracker; lanes],
            scratch: Vec::with_capacity(robots),
            poses,
            steps: 0,
        })
    }

    /// N robots per lane.
    pub fn robots(&self) -> usize {
        self.robots
    }

    /// L lanes (capacity).
    pub fn lanes(&self) -> usize {
        self.lanes
    }

    /// Lanes of the current batch (the length of the last `reset`'s seeds).
    pub fn active(&self) -> usize {
        self.active
    }

    /// The episode length H.
    pub fn horizon(&self) -> u32 {
        self.scenario.horizon
    }

    /// Steps taken since the last reset.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The scenario.
    pub fn scenario(&self) -> &RobotScenario {
        &self.scenario
    }

    /// The walls.
    pub fn arena(&self) -> &ArenaGeometry {
        &self.arena
    }

    /// Start a batch of `seeds.len()` ≤ lanes episodes: lane l's start
    /// poses come from `seeds[l]` (fixed starts ignore it). Unused lanes
    /// hold no robots.
    ///
    /// # Panics
    /// If `seeds.len()` exceeds the capacity, or if random placement fails
    /// for a seed although it succeeded in [`World::new`] (only possible in
    /// an arena with almost no free room).
    pub fn reset(&mut self, seeds: &[u64]) {
        if let Err(e) = self.try_reset(seeds) {
            panic!("{e}");
        }
    }

    /// [`World::reset`], returning placement failures as errors.
    pub fn try_reset(&mut self, seeds: &[u64]) -> Result<()> {
        assert!(
            seeds.len() <= self.lanes,
            "{} episodes for a world of {} lanes",
            seeds.len(),
            self.lanes
        );
        let mut physics = self.fresh_physics();
        self.bodies.clear();
        self.active = seeds.len();
        self.steps = 0;
        // Place lane by lane, then insert robot-major so handles follow the
        // array layout.
        let mut all: Vec<Pose> = Vec::with_capacity(self.robots * seeds.len());
        for &seed in seeds {
            start_poses(
                &self.scenario,
                &self.arena,
                self.robots,
                seed,
                &mut self.poses,
            )?;
            all.extend_from_slice(&self.poses);
        }
        let radius = self.scenario.robot.radius as f32;
        for robot in 0..self.robots {
            for lane in 0..self.active {
                let (x, y, h) = all[lane * self.robots + robot];
                let body = RigidBodyBuilder::dynamic()
                    .translation(Vector::new(x as f32, y as f32))
                    .rotation(h as f32)
                    .can_sleep(false);
                let collider =
                    ColliderBuilder::ball(radius).collision_groups(lanes::lane_groups(lane));
                let (handle, _) = physics.insert(body, collider);
                self.bodies.push(handle);
            }
        }
        // Refresh the broad phase so that sensing before the first step sees
        // every collider.
        physics.detect_collisions(&(), &());
        self.physics = physics;
        for lane in 0..self.active {
            self.lane_positions(lane);
            self.trackers[lane].start(&self.scratch);
        }
        Ok(())
    }

    /// A rapier world with the walls only, keeping the old pipeline's
    /// scratch buffers.
    fn fresh_physics(&mut self) -> PhysicsWorld {
        let pipeline = std::mem::take(&mut self.physics.physics_pipeline);
        let mut physics = PhysicsWorld {
            gravity: Vector::ZERO,
            integration_parameters: IntegrationParameters {
                dt: 1.0,
                length_unit: LENGTH_UNIT,
                ..IntegrationParameters::default()
            },
            physics_pipeline: pipeline,
            ..PhysicsWorld::new()
        };
        for o in &self.arena.obstacles {
            let collider = ColliderBuilder::cuboid(o.half.0 as f32, o.half.1 as f32)
                .translation(Vector::new(o.center.0 as f32, o.center.1 as f32))
                .rotation(o.angle as f32)
                .collision_groups(lanes::wall_groups());
            physics.insert_collider(collider, None);
        }
        physics
    }

    /// Lane `lane`'s robot positions into `scratch`.
    fn lane_positions(&mut self, lane: usize) {
        self.scratch.clear();
        for robot in 0..self.robots {
            let t = self.physics.bodies[self.bodies[robot * self.active + lane]].translation();
            self.scratch.push((f64::from(t.x), f64::from(t.y)));
        }
    }

    /// IR readings of every robot of the active lanes, robot-major:
    /// `out[(robot * active + lane) * 8 + k]` is ray k (the scenario's
    /// `robot.ir.headings_deg[k]`), r = 1 − d/range ∈ [0, 1].
    pub fn sense(&mut self, out: &mut [f64]) {
        assert_eq!(
            out.len(),
            self.bodies.len() * SENSORS,
            "sense: {} readings for {} robots",
            out.len(),
            self.bodies.len()
        );
        for lane in 0..self.active {
            self.seen.clear();
            for robot in 0..self.robots {
                let body = &self.physics.bodies[self.bodies[robot * self.active + lane]];
                let (t, rot) = (body.translation(), body.rotation());
                self.seen.push(Seen {
                    center: (f64::from(t.x), f64::from(t.y)),
                    heading: (f64::from(rot.cos()), f64::from(rot.sin())),
                });
            }
            for robot in 0..self.robots {
                let at = (robot * self.active + lane) * SENSORS;
                self.ir.read(&self.seen, robot, &mut out[at..at + SENSORS]);
            }
        }
    }

    /// Lane `lane`'s robot `robot` IR readings cast through rapier's query
    /// pipeline instead (slower; to cross-check [`World::sense`]).
    pub fn sense_with_rapier(&self, lane: usize, robot: usize, out: &mut [f64]) {
        assert!(lane < self.active, "lane {lane} is not active");
        ir::rapier_readings(
            &self.scenario.robot,
            &self.physics,
            lanes::lane_groups(lane),
            self.bodies[robot * self.active + lane],
            out,
        );
    }

    /// Apply motor outputs (robot-major like [`World::sense`], 2 per robot:
    /// o₁ → v = o₁·v_max along the heading, o₂ → ω = o₂·ω_max; both clamped
    /// to [−1, 1], NaN → 0) and advance one step; updates every active
    /// lane's outcome.
    pub fn step(&mut self, motors: &[f64]) {
        assert_eq!(
            motors.len(),
            self.bodies.len() * MOTORS,
            "step: {} motor values for {} robots",
            motors.len(),
            self.bodies.len()
        );
        let v_max = self.scenario.robot.v_max;
        let omega_max = self.scenario.robot.omega_max;
        for (&handle, m) in self.bodies.iter().zip(motors.chunks_exact(MOTORS)) {
            let body = &mut self.physics.bodies[handle];
            let v = (motor(m[0]) * v_max) as f32;
            let w = (motor(m[1]) * omega_max) as f32;
            let rot = *body.rotation();
            body.set_linvel(Vector::new(rot.cos(), rot.sin()) * v, true);
            body.set_angvel(w, true);
        }
        self.physics.step();
        self.steps += 1;
        for lane in 0..self.active {
            self.lane_positions(lane);
            self.trackers[lane].observe(&self.scratch);
        }
    }

    /// One step under a hand-written controller: [`World::sense`], then
    /// `controller(sensors, motors)` for every robot of every active lane
    /// (8 readings in, 2 outputs out), then [`World::step`]. `sensors` and
    /// `motors` are the caller's scratch, sized as `sense` and `step` want.
    /// Replays and the world bench drive the world this way; the learning
    /// loop goes through the agents instead.
    pub fn step_scripted(
        &mut self,
        sensors: &mut [f64],
        motors: &mut [f64],
        mut controller: impl FnMut(&[f64], &mut [f64]),
    ) {
        self.sense(sensors);
        for (s, m) in sensors
            .chunks_exact(SENSORS)
            .zip(motors.chunks_exact_mut(MOTORS))
        {
            controller(s, m);
        }
        self.step(motors);
    }

    /// What the expert sees of lane `lane`'s episode so far.
    pub fn outcome(&self, lane: usize) -> Outcome {
        assert!(lane < self.active, "lane {lane} is not active");
        self.trackers[lane].outcome()
    }

    /// Move robot `robot` of lane `lane` to `pose` (x cm, y cm, heading
    /// rad), at rest. For tests and tools: the lane's outcome is not
    /// restarted.
    pub fn set_pose(&mut self, lane: usize, robot: usize, pose: (f64, f64, f64)) {
        assert!(lane < self.active, "lane {lane} is not active");
        let handle = self.bodies[robot * self.active + lane];
        let body = &mut self.physics.bodies[handle];
        body.set_position(
            rapier2d::math::Pose::new(Vector::new(pose.0 as f32, pose.1 as f32), pose.2 as f32),
            true,
        );
        body.set_linvel(Vector::ZERO, true);
        body.set_angvel(0.0, true);
        self.physics.detect_collisions(&(), &());
    }

    /// Pose of robot `robot` of lane `lane`: x cm, y cm, heading rad.
    pub fn pose(&self, lane: usize, robot: usize) -> (f64, f64, f64) {
        assert!(lane < self.active, "lane {lane} is not active");
        let body = &self.physics.bodies[self.bodies[robot * self.active + lane]];
        let t = body.translation();
        (
            f64::from(t.x),
            f64::from(t.y),
            f64::from(body.rotation().angle()),
        )
    }
}

/// A motor command in [−1, 1] (NaN → 0).
fn motor(o: f64) -> f64 {
    if o.is_nan() {
        0.0
    } else {
        o.clamp(-1.0, 1.0)
    }
}
