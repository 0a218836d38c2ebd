//! The scenario schema: the types a scenario file deserializes into, their
//! defaults (DESIGN §1, §6, §9) and the shipped scenarios. The accepted
//! ranges are in [`crate::limits`]; `validate.rs` checks them.

pub use super::arena_size::ArenaSize;
use crate::limits::{self, Count};
use crate::policy::SENSORS;
use crate::ppl::PplParams;
use crate::rng::{derive_seed, Role};
use crate::teacher::ExpertSettings;
use crate::wire::to_agent::AgentConfig;
use serde::{Deserialize, Serialize};

/// The hard maze (DESIGN §9), as shipped in `scenarios/maze.toml`.
pub const MAZE_TOML: &str = include_str!("../../../scenarios/maze.toml");
/// The medium maze on a rectangular arena (DESIGN §12), `scenarios/medium-maze.toml`.
pub const MEDIUM_MAZE_TOML: &str = include_str!("../../../scenarios/medium-maze.toml");
/// Two robots exploring together (DESIGN §6), `scenarios/two-robot.toml`.
pub const TWO_ROBOT_TOML: &str = include_str!("../../../scenarios/two-robot.toml");
/// A swarm of N robots exploring together (DESIGN §6), `scenarios/swarm.toml`.
pub const SWARM_TOML: &str = include_str!("../../../scenarios/swarm.toml");

/// Side of the square arena of every robot scenario: 6.4 m² → 253 cm (DESIGN §1).
pub const ARENA_SIZE_CM: f64 = 253.0;
/// Robot radius, e-puck-like (DESIGN §1).
pub const ROBOT_RADIUS_CM: f64 = 3.5;
/// IR range: a ray sees obstacles up to this far from the body edge (DESIGN §1).
pub const IR_RANGE_CM: f64 = 6.0;
/// IR ray headings relative to the robot's heading, in degrees, positive to
/// the left (DESIGN §1: ±15°, ±45°, ±90°, ±150°). Ray k of the sensor vector
/// is `IR_HEADINGS_DEG[k]`: the e-puck's order, clockwise from front-right.
pub const IR_HEADINGS_DEG: [f64; SENSORS] = [-15.0, -45.0, -90.0, -150.0, 150.0, 90.0, 45.0, 15.0];
/// Maximal rotational speed ω_max, rad/step (DESIGN §1, configurable).
pub const OMEGA_MAX: f64 = 0.2;
/// Thickness of line walls (DESIGN §9: 2 cm).
pub const WALL_THICKNESS_CM: f64 = 2.0;
/// Radius of the maze's goal disc ("green zone", DESIGN §9).
pub const GOAL_RADIUS_CM: f64 = 15.0;
/// Side of the exploration tiles (DESIGN §6: 25×25 cm).
pub const TILE_SIZE_CM: f64 = 25.0;
/// Two robots are "together" when their centres are closer than this (DESIGN §6).
pub const PROXIMITY_CM: f64 = 100.0;
/// Episodes run side by side in one world: λ = 7 (DESIGN §5, §10).
pub const DEFAULT_LANES: usize = 7;
/// ES iterations per self-training phase in the maze (DESIGN §5).
pub const MAZE_GENERATIONS: usize = 10;
/// ES iterations per self-training phase for two-robot and swarm (DESIGN §5).
pub const EXPLORE_GENERATIONS: usize = 5;
/// Default gap kept between random start positions and any obstacle, cm.
pub const START_CLEARANCE_CM: f64 = 1.0;

/// Which task a scenario is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Task {
    /// One robot, reach the goal (DESIGN §6, §9).
    Maze,
    /// Two robots, explore tiles while staying together (DESIGN §6).
    TwoRobot,
    /// N robots, explore tiles while staying near another robot (DESIGN §6).
    Swarm,
}

crate::named_enum! { Task: Maze = "maze", TwoRobot = "two-robot", Swarm = "swarm" }

impl Task {
    /// Robots the task accepts: a maze has one, two-robot two, a swarm
    /// [`limits::SWARM_ROBOTS`].
    pub fn robots(self) -> Count {
        match self {
            Task::Maze => Count::new(1, 1),
            Task::TwoRobot => Count::new(2, 2),
            Task::Swarm => limits::SWARM_ROBOTS,
        }
    }

    /// n_g of the task (DESIGN §5): maze 10, two-robot and swarm 5.
    pub fn default_generations(self) -> usize {
        match self {
            Task::Maze => MAZE_GENERATIONS,
            Task::TwoRobot | Task::Swarm => EXPLORE_GENERATIONS,
        }
    }

    /// What the task's true return counts ([`crate::expert::Outcome::true_return`]),
    /// for a person reading a result: the one home of this text.
    pub fn return_meaning(self) -> &'static str {
        match self {
            Task::Maze => {
                "H − the step the goal was reached at; when it was not reached, minus the \
                 closest distance to it (cm)"
            }
            Task::TwoRobot => "tiles explored together (entered while the two robots were close)",
            Task::Swarm => "tiles explored together (entered by a robot close to another one)",
        }
    }

    /// A true return `value` of this task on an episode of `horizon` steps,
    /// in words: `reached the goal at step 766 of 2000`, `14 tiles explored
    /// together`.
    pub fn describe_return(self, value: f64, horizon: u32) -> String {
        match self {
            // H − arrival ≥ 0 exactly when the goal was reached (arrival ≤ H).
            Task::Maze if value >= 0.0 => format!(
                "reached the goal at step {} of {horizon}",
                f64::from(horizon) - value
            ),
            Task::Maze => format!("did not reach the goal: closest {:.1} cm", -value),
            Task::TwoRobot | Task::Swarm => format!("{value} tiles explored together"),
        }
    }
}

/// A robot scenario: one TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotScenario {
    /// Short name, used in file names and reports.
    pub name: String,
    /// One line saying what the scenario is.
    #[serde(default)]
    pub description: String,
    /// The task, which fixes what the expert judges.
    pub task: Task,
    /// Robots per episode ([`Task::robots`]: maze 1, two-robot 2, swarm
    /// [`limits::SWARM_ROBOTS`]). `--robots N`
    /// overrides it (see [`RobotScenario::with_robots`]).
    pub robots: usize,
    /// Episode length H, in steps.
    pub horizon: u32,
    /// Episodes run side by side in one world (default λ = 7, at most
    /// [`limits::LANES`]).
    #[serde(default = "default_lanes")]
    pub lanes: usize,
    /// The arena and its walls.
    pub arena: Arena,
    /// The robot's body, motors and sensors.
    pub robot: RobotSpec,
    /// The goal disc (maze only).
    #[serde(default)]
    pub goal: Option<Goal>,
    /// How episodes start.
    pub starts: Starts,
    /// The tiles of the exploration tasks (drawn for every task).
    #[serde(default)]
    pub tiles: Tiles,
    /// Learning parameters; `generations` defaults to the task's n_g when the
    /// file does not set it.
    #[serde(default)]
    pub learning: PplParams,
    /// The scripted expert and how it is asked (`[expert]`: `protocol`,
    /// `comparison`, `tie_steps`, `tie_distance`, `noise`; DESIGN §6).
    #[serde(default)]
    pub expert: ExpertSettings,
}

fn default_lanes() -> usize {
    DEFAULT_LANES
}

/// The arena `[0, width] × [0, height]` (a square `[0, size]²` when `size`
/// is one number), closed by four outer walls, with inner walls as thick
/// line segments and axis-aligned boxes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arena {
    /// Side of the square, cm (DESIGN §1: 253), or `[width, height]`.
    #[serde(default = "default_arena_size")]
    pub size: ArenaSize,
    /// Thickness of line walls that do not set their own, cm (DESIGN §9: 2).
    #[serde(default = "default_wall_thickness")]
    pub wall_thickness: f64,
    /// Line walls: a rectangle of the given thickness centred on the
    /// segment, extended by half the thickness past each end (square caps),
    /// so walls meeting at a point close the corner.
    #[serde(default, deserialize_with = "super::bounded::walls")]
    pub walls: Vec<SegmentWall>,
    /// Axis-aligned rectangular obstacles.
    #[serde(default, deserialize_with = "super::bounded::boxes")]
    pub boxes: Vec<BoxWall>,
}

fn default_arena_size() -> ArenaSize {
    ArenaSize::square(ARENA_SIZE_CM)
}

fn default_wall_thickness() -> f64 {
    WALL_THICKNESS_CM
}

/// A line wall from `from` to `to`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentWall {
    /// One end (x, y), cm.
    pub from: [f64; 2],
    /// The other end (x, y), cm.
    pub to: [f64; 2],
    /// Thickness, cm; `arena.wall_thickness` when absent.
    #[serde(default)]
    pub thickness: Option<f64>,
}

/// An axis-aligned box obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxWall {
    /// Lower-left corner (x, y), cm.
    pub min: [f64; 2],
    /// Upper-right corner (x, y), cm.
    pub max: [f64; 2],
}

/// The robot: an e-puck-like disc with differential drive (DESIGN §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Radius, cm (DESIGN §1: 3.5).
    #[serde(default = "default_radius")]
    pub radius: f64,
    /// Translational speed at o₁ = 1, cm/step (DESIGN §1: chosen so the
    /// maze's oracle needs 900–1100 steps).
    pub v_max: f64,
    /// Rotational speed at o₂ = 1, rad/step (DESIGN §1: 0.2).
    #[serde(default = "default_omega_max")]
    pub omega_max: f64,
    /// The IR sensors.
    #[serde(default)]
    pub ir: IrSpec,
}

fn default_radius() -> f64 {
    ROBOT_RADIUS_CM
}

fn default_omega_max() -> f64 {
    OMEGA_MAX
}

/// The 8 IR rays (DESIGN §1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IrSpec {
    /// Range from the body edge, cm (DESIGN §1: 6).
    pub range: f64,
    /// Ray headings relative to the robot's heading, degrees, positive to
    /// the left; ray k of the sensor vector is `headings_deg[k]`.
    #[serde(deserialize_with = "super::bounded::headings")]
    pub headings_deg: Vec<f64>,
}

impl Default for IrSpec {
    fn default() -> Self {
        IrSpec {
            range: IR_RANGE_CM,
            headings_deg: IR_HEADINGS_DEG.to_vec(),
        }
    }
}

/// The maze's goal disc (DESIGN §9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Goal {
    /// Centre (x, y), cm.
    pub center: [f64; 2],
    /// Radius, cm (DESIGN §9: 15). Reached when the robot's centre is inside.
    #[serde(default = "default_goal_radius")]
    pub radius: f64,
}

fn default_goal_radius() -> f64 {
    GOAL_RADIUS_CM
}

crate::named_enum! { StartMode:
    Fixed = "fixed", Random = "random", RandomPerRun = "random-per-run",
}

/// How the robots are placed at the start of an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartMode {
    /// Always the same poses (`starts.poses`); the episode seed is unused.
    Fixed,
    /// Distinct uniform random collision-free positions and uniform
    /// headings, drawn from the episode's seed (DESIGN §6).
    Random,
    /// Drawn as [`StartMode::Random`] draws them, once per run: every
    /// episode of a run starts where its first episode does (DESIGN §6; a
    /// third reading of the paper's "start in (distinct) random positions").
    RandomPerRun,
}

impl StartMode {
    /// The seed episode `episode` of the run with `run_seed` places its
    /// robots from (DESIGN §11): its own stream for random starts, episode
    /// 0's for every episode with per-run starts (fixed starts ignore it).
    pub fn episode_seed(self, run_seed: u64, episode: u64) -> u64 {
        let episode = match self {
            StartMode::RandomPerRun => 0,
            StartMode::Fixed | StartMode::Random => episode,
        };
        derive_seed(run_seed, Role::Starts, episode)
    }
}

/// Start poses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Starts {
    /// Fixed, random per episode, or random per run.
    pub mode: StartMode,
    /// Fixed mode: one (x cm, y cm, heading rad) per robot.
    #[serde(default, deserialize_with = "super::bounded::poses")]
    pub poses: Vec<[f64; 3]>,
    /// Random modes: gap kept between a robot and any wall or other robot, cm.
    #[serde(default = "default_clearance")]
    pub clearance: f64,
}

fn default_clearance() -> f64 {
    START_CLEARANCE_CM
}

/// The exploration tiles and the proximity rule (DESIGN §6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tiles {
    /// Side of a square tile, cm (DESIGN §6: 25). Tiles are aligned on (0, 0);
    /// the last row and column are cut by the arena's edge.
    pub size: f64,
    /// A tile counts only when the robot entering it is closer than this to
    /// another robot, cm (DESIGN §6: 100).
    pub proximity: f64,
}

impl Default for Tiles {
    fn default() -> Self {
        Tiles {
            size: TILE_SIZE_CM,
            proximity: PROXIMITY_CM,
        }
    }
}

impl RobotScenario {
    /// What each robot's agent is configured with (the `Configure` message):
    /// the BvR's ε, the horizon H and Novelty's k, as the scenario sets them.
    pub fn agent_config(&self) -> AgentConfig {
        AgentConfig {
            epsilon: self.learning.epsilon,
            horizon: self.horizon,
            knn: self.learning.knn,
        }
    }

    /// The thickness of line wall `wall`.
    pub fn wall_thickness(&self, wall: &SegmentWall) -> f64 {
        wall.thickness.unwrap_or(self.arena.wall_thickness)
    }
}
