//! The TOML scenario schema of the robot tasks (DESIGN §1, §6, §9).
//!
//! A scenario file says what world the robots live in (arena, walls, goal),
//! what the robots are (radius, speeds, IR rays), how episodes start and end,
//! what the expert counts, and the learning parameters. Units: cm, control
//! steps ("moves"), radians — except IR ray headings, which are in degrees.
//! Coordinates: x to the right, **y up**, the arena is `[0, size]²`, a
//! heading of 0 points along +x and angles grow counter-clockwise.
//!
//! [`parse`] and [`load`] check the file strictly: unknown fields are
//! rejected, and every error names the file, the line and column, the field
//! as a dotted path (`robot.v_max`, `arena.walls[2].from`) and the values it
//! accepts.
//!
//! ```
//! use swarm_ppl_shared::scenario::{parse, Task, MAZE_TOML};
//! let maze = parse(MAZE_TOML, "maze.toml").unwrap();
//! assert_eq!(maze.task, Task::Maze);
//! assert_eq!(maze.horizon, 2000);
//! let err = parse("name = 1", "bad.toml").unwrap_err();
//! assert!(err.message().starts_with("bad.toml:1:8: name:"));
//! ```

use crate::policy::SENSORS;
use crate::ppl::PplParams;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::Path;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// The hard maze (DESIGN §9), as shipped in `scenarios/maze.toml`.
pub const MAZE_TOML: &str = include_str!("../../scenarios/maze.toml");
/// Two robots exploring together (DESIGN §6), `scenarios/two-robot.toml`.
pub const TWO_ROBOT_TOML: &str = include_str!("../../scenarios/two-robot.toml");
/// A swarm of N robots exploring together (DESIGN §6), `scenarios/swarm.toml`.
pub const SWARM_TOML: &str = include_str!("../../scenarios/swarm.toml");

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
/// Lanes one world can hold: one collision-group bit per lane.
pub const MAX_LANES: usize = 32;
/// Largest swarm a scenario may ask for.
pub const MAX_SWARM: usize = 64;
/// ES iterations per self-training phase in the maze (DESIGN §5).
pub const MAZE_GENERATIONS: usize = 10;
/// ES iterations per self-training phase for two-robot and swarm (DESIGN §5).
pub const EXPLORE_GENERATIONS: usize = 5;
/// Largest v_max accepted, cm/step: a robot must not move farther in one step
/// than the physics' contact prediction distance (2 cm, see the world docs),
/// or it could tunnel into a 2 cm wall.
pub const MAX_V_MAX: f64 = 2.0;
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

impl Task {
    /// The kebab-case name used in files.
    pub fn name(self) -> &'static str {
        match self {
            Task::Maze => "maze",
            Task::TwoRobot => "two-robot",
            Task::Swarm => "swarm",
        }
    }

    /// n_g of the task (DESIGN §5): maze 10, two-robot and swarm 5.
    pub fn default_generations(self) -> usize {
        match self {
            Task::Maze => MAZE_GENERATIONS,
            Task::TwoRobot | Task::Swarm => EXPLORE_GENERATIONS,
        }
    }
}

impl std::fmt::Display for Task {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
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
    /// Robots per episode (maze 1, two-robot 2, swarm 2..=64). `--robots N`
    /// overrides it (see [`RobotScenario::with_robots`]).
    pub robots: usize,
    /// Episode length H, in steps.
    pub horizon: u32,
    /// Episodes run side by side in one world (default λ = 7).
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
    /// How the expert is asked (`[expert]`: `protocol = "all-pairs" |
    /// "insertion"`, default all-pairs).
    #[serde(default)]
    pub expert: crate::teacher::ExpertSettings,
}

fn default_lanes() -> usize {
    DEFAULT_LANES
}

/// The square arena `[0, size]²`, closed by four outer walls, with inner
/// walls as thick line segments and axis-aligned boxes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arena {
    /// Side of the square, cm (DESIGN §1: 253).
    #[serde(default = "default_arena_size")]
    pub size: f64,
    /// Thickness of line walls that do not set their own, cm (DESIGN §9: 2).
    #[serde(default = "default_wall_thickness")]
    pub wall_thickness: f64,
    /// Line walls: a rectangle of the given thickness centred on the
    /// segment, extended by half the thickness past each end (square caps),
    /// so walls meeting at a point close the corner.
    #[serde(default)]
    pub walls: Vec<SegmentWall>,
    /// Axis-aligned rectangular obstacles.
    #[serde(default)]
    pub boxes: Vec<BoxWall>,
}

fn default_arena_size() -> f64 {
    ARENA_SIZE_CM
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

/// How the robots are placed at the start of an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartMode {
    /// Always the same poses (`starts.poses`); the episode seed is unused.
    Fixed,
    /// Distinct uniform random collision-free positions and uniform
    /// headings, drawn from the episode's seed (DESIGN §6).
    Random,
}

/// Start poses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Starts {
    /// Fixed or random.
    pub mode: StartMode,
    /// Fixed mode: one (x cm, y cm, heading rad) per robot.
    #[serde(default)]
    pub poses: Vec<[f64; 3]>,
    /// Random mode: gap kept between a robot and any wall or other robot, cm.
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

/// One failed check: the field and what it accepts.
#[derive(Debug, Clone, PartialEq)]
struct FieldError {
    /// Dotted path of the field, e.g. `robot.v_max` or `arena.walls[2].from`.
    path: String,
    /// What is wrong and what is accepted.
    message: String,
}

fn field_err(path: impl Into<String>, message: impl Into<String>) -> FieldError {
    FieldError {
        path: path.into(),
        message: message.into(),
    }
}

/// Check that `value` lies in `lo..=hi` (or `lo < value` when `open_low`).
fn check_range(
    path: &str,
    value: f64,
    lo: f64,
    hi: f64,
    open_low: bool,
    unit: &str,
) -> std::result::Result<(), FieldError> {
    let low_ok = if open_low { value > lo } else { value >= lo };
    if value.is_finite() && low_ok && value <= hi {
        Ok(())
    } else {
        let lo_bracket = if open_low { "(" } else { "[" };
        Err(field_err(
            path,
            format!("{value} is out of range: accepted {lo_bracket}{lo}, {hi}] {unit}"),
        ))
    }
}

fn check_point(
    path: &str,
    p: [f64; 2],
    size: f64,
    margin: f64,
) -> std::result::Result<(), FieldError> {
    let inside = p
        .iter()
        .all(|c| c.is_finite() && *c >= margin && *c <= size - margin);
    if inside {
        Ok(())
    } else {
        Err(field_err(
            path,
            format!(
                "[{}, {}] is outside the arena: accepted coordinates in [{margin}, {}] cm",
                p[0],
                p[1],
                size - margin
            ),
        ))
    }
}

impl RobotScenario {
    /// Check every field's range and the fields' consistency with the task.
    /// Errors name `origin` (the file), the field and the accepted values.
    pub fn validate(&self, origin: &str) -> Result<()> {
        self.check().map_err(|e| to_error(origin, None, e))
    }

    /// The same scenario with `robots` robots (`--robots N`), re-validated.
    pub fn with_robots(&self, robots: usize, origin: &str) -> Result<RobotScenario> {
        let mut s = self.clone();
        s.robots = robots;
        s.check().map_err(|e| {
            // The override is the likely culprit; name it when `robots` is.
            let path = if e.path == "robots" {
                "--robots".to_string()
            } else {
                e.path
            };
            to_error(origin, None, FieldError { path, ..e })
        })?;
        Ok(s)
    }

    /// The thickness of line wall `wall`.
    pub fn wall_thickness(&self, wall: &SegmentWall) -> f64 {
        wall.thickness.unwrap_or(self.arena.wall_thickness)
    }

    fn check(&self) -> std::result::Result<(), FieldError> {
        if self.name.trim().is_empty() {
            return Err(field_err("name", "is empty: accepted a non-empty string"));
        }
        match self.task {
            Task::Maze if self.robots != 1 => {
                return Err(field_err(
                    "robots",
                    format!("{} robots in a maze: accepted exactly 1", self.robots),
                ))
            }
            Task::TwoRobot if self.robots != 2 => {
                return Err(field_err(
                    "robots",
                    format!(
                        "{} robots in a two-robot task: accepted exactly 2",
                        self.robots
                    ),
                ))
            }
            Task::Swarm if !(2..=MAX_SWARM).contains(&self.robots) => {
                return Err(field_err(
                    "robots",
                    format!(
                        "{} robots in a swarm: accepted 2..={MAX_SWARM}",
                        self.robots
                    ),
                ))
            }
            _ => {}
        }
        if !(1..=100_000).contains(&self.horizon) {
            return Err(field_err(
                "horizon",
                format!(
                    "{} is out of range: accepted 1..=100000 steps",
                    self.horizon
                ),
            ));
        }
        if !(1..=MAX_LANES).contains(&self.lanes) {
            return Err(field_err(
                "lanes",
                format!("{} is out of range: accepted 1..={MAX_LANES}", self.lanes),
            ));
        }
        self.check_arena()?;
        self.check_robot()?;
        self.check_goal()?;
        self.check_starts()?;
        let size = self.arena.size;
        check_range("tiles.size", self.tiles.size, 0.0, size, true, "cm")?;
        check_range(
            "tiles.proximity",
            self.tiles.proximity,
            0.0,
            1e6,
            true,
            "cm",
        )?;
        self.check_learning()
    }

    fn check_arena(&self) -> std::result::Result<(), FieldError> {
        let a = &self.arena;
        check_range("arena.size", a.size, 10.0, 10_000.0, false, "cm")?;
        check_range(
            "arena.wall_thickness",
            a.wall_thickness,
            0.0,
            50.0,
            true,
            "cm",
        )?;
        for (i, w) in a.walls.iter().enumerate() {
            let p = format!("arena.walls[{i}]");
            check_point(&format!("{p}.from"), w.from, a.size, 0.0)?;
            check_point(&format!("{p}.to"), w.to, a.size, 0.0)?;
            if w.from == w.to {
                return Err(field_err(
                    format!("{p}.to"),
                    "equals `from`: accepted a segment of positive length",
                ));
            }
            if let Some(t) = w.thickness {
                check_range(&format!("{p}.thickness"), t, 0.0, 50.0, true, "cm")?;
            }
        }
        for (i, b) in a.boxes.iter().enumerate() {
            let p = format!("arena.boxes[{i}]");
            check_point(&format!("{p}.min"), b.min, a.size, 0.0)?;
            check_point(&format!("{p}.max"), b.max, a.size, 0.0)?;
            if !(b.min[0] < b.max[0] && b.min[1] < b.max[1]) {
                return Err(field_err(
                    format!("{p}.max"),
                    format!(
                        "[{}, {}] is not above and right of `min` [{}, {}]: accepted max > min in x and y",
                        b.max[0], b.max[1], b.min[0], b.min[1]
                    ),
                ));
            }
        }
        Ok(())
    }

    fn check_robot(&self) -> std::result::Result<(), FieldError> {
        let r = &self.robot;
        check_range("robot.radius", r.radius, 0.0, 50.0, true, "cm")?;
        check_range("robot.v_max", r.v_max, 0.0, MAX_V_MAX, true, "cm/step")?;
        check_range(
            "robot.omega_max",
            r.omega_max,
            0.0,
            std::f64::consts::PI,
            true,
            "rad/step",
        )?;
        check_range("robot.ir.range", r.ir.range, 0.0, 100.0, true, "cm")?;
        if r.ir.headings_deg.len() != SENSORS {
            return Err(field_err(
                "robot.ir.headings_deg",
                format!(
                    "has {} headings: accepted exactly {SENSORS} (the policy has {SENSORS} inputs)",
                    r.ir.headings_deg.len()
                ),
            ));
        }
        for (k, h) in r.ir.headings_deg.iter().enumerate() {
            check_range(
                &format!("robot.ir.headings_deg[{k}]"),
                *h,
                -180.0,
                180.0,
                false,
                "degrees",
            )?;
        }
        Ok(())
    }

    fn check_goal(&self) -> std::result::Result<(), FieldError> {
        match (self.task, &self.goal) {
            (Task::Maze, None) => Err(field_err(
                "goal",
                "is missing: a maze needs a [goal] table with `center` and `radius`",
            )),
            (Task::Maze, Some(g)) => {
                check_point("goal.center", g.center, self.arena.size, 0.0)?;
                check_range("goal.radius", g.radius, 0.0, self.arena.size, true, "cm")
            }
            (_, Some(_)) => Err(field_err(
                "goal",
                format!(
                    "is set in a {} task: accepted only with task = \"maze\"",
                    self.task
                ),
            )),
            (_, None) => Ok(()),
        }
    }

    fn check_starts(&self) -> std::result::Result<(), FieldError> {
        let s = &self.starts;
        check_range("starts.clearance", s.clearance, 0.0, 50.0, false, "cm")?;
        match s.mode {
            StartMode::Fixed => {
                if s.poses.len() != self.robots {
                    return Err(field_err(
                        "starts.poses",
                        format!(
                            "has {} poses for {} robots: accepted one (x, y, heading) per robot",
                            s.poses.len(),
                            self.robots
                        ),
                    ));
                }
                for (i, p) in s.poses.iter().enumerate() {
                    check_point(
                        &format!("starts.poses[{i}]"),
                        [p[0], p[1]],
                        self.arena.size,
                        self.robot.radius,
                    )?;
                    check_range(
                        &format!("starts.poses[{i}][2]"),
                        p[2],
                        -2.0 * std::f64::consts::PI,
                        2.0 * std::f64::consts::PI,
                        false,
                        "rad",
                    )?;
                }
                Ok(())
            }
            StartMode::Random => {
                if self.task == Task::Maze {
                    return Err(field_err(
                        "starts.mode",
                        "\"random\" in a maze: accepted \"fixed\" (DESIGN §9 fixes the start)",
                    ));
                }
                if !s.poses.is_empty() {
                    return Err(field_err(
                        "starts.poses",
                        "is set with mode = \"random\": accepted only with mode = \"fixed\"",
                    ));
                }
                Ok(())
            }
        }
    }

    fn check_learning(&self) -> std::result::Result<(), FieldError> {
        let l = &self.learning;
        check_range("learning.epsilon", l.epsilon, 0.0, 1e3, true, "")?;
        check_range("learning.c", l.c, 0.0, 1e9, true, "")?;
        check_range("learning.alpha0", l.alpha0, 0.0, 1e9, false, "")?;
        check_range("learning.alpha_factor", l.alpha_factor, 1.0, 1e3, false, "")?;
        check_range("learning.alpha_p", l.alpha_p, 0.0, 1e3, true, "")?;
        if !(1..=100_000).contains(&l.generations) {
            return Err(field_err(
                "learning.generations",
                format!("{} is out of range: accepted 1..=100000", l.generations),
            ));
        }
        if l.init_generations > 100_000 {
            return Err(field_err(
                "learning.init_generations",
                format!(
                    "{} is out of range: accepted 0..=100000",
                    l.init_generations
                ),
            ));
        }
        if !(1..=10_000).contains(&l.knn) {
            return Err(field_err(
                "learning.knn",
                format!("{} is out of range: accepted 1..=10000", l.knn),
            ));
        }
        if !(1..=10_000).contains(&l.es.lambda) {
            return Err(field_err(
                "learning.es.lambda",
                format!("{} is out of range: accepted 1..=10000", l.es.lambda),
            ));
        }
        check_range("learning.es.sigma0", l.es.sigma0, 0.0, 1e6, true, "")?;
        check_range(
            "learning.es.sigma_factor",
            l.es.sigma_factor,
            1.0,
            1e3,
            false,
            "",
        )?;
        check_range(
            "learning.es.failure_root",
            l.es.failure_root,
            0.0,
            1e3,
            true,
            "",
        )
    }
}

/// Read and check the scenario file at `path`.
pub fn load(path: impl AsRef<Path>) -> Result<RobotScenario> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse(&text, &path.display().to_string())
}

/// Parse and check scenario `text`; `origin` names it in errors (a file
/// name). Fills `learning.generations` with the task's n_g when unset.
pub fn parse(text: &str, origin: &str) -> Result<RobotScenario> {
    let doc = DeTable::parse(text).map_err(|e| {
        let span = e.span();
        to_error(
            origin,
            span.map(|s| (text, s.start)),
            field_err("(syntax)", e.message().trim().to_string()),
        )
    })?;
    let mut scenario: RobotScenario = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let mut path = path_at(doc.get_ref(), span.start);
        // serde names a missing field but points at its table: add the name.
        if let Some(missing) = e
            .message()
            .strip_prefix("missing field `")
            .and_then(|m| m.split('`').next())
        {
            path = join(&path, missing);
        }
        if path.is_empty() {
            path = "(document)".to_string();
        }
        to_error(
            origin,
            Some((text, span.start)),
            field_err(path, e.message().trim().to_string()),
        )
    })?;
    if lookup(doc.get_ref(), &["learning", "generations"]).is_none() {
        scenario.learning.generations = scenario.task.default_generations();
    }
    scenario.check().map_err(|e| {
        let at = locate(doc.get_ref(), &e.path).map(|s| (text, s.start));
        to_error(origin, at, e)
    })?;
    Ok(scenario)
}

fn to_error(origin: &str, at: Option<(&str, usize)>, e: FieldError) -> Error {
    let place = match at {
        Some((text, offset)) => {
            let (line, col) = line_col(text, offset);
            format!("{origin}:{line}:{col}")
        }
        None => origin.to_string(),
    };
    Error::input(format!("{place}: {}: {}", e.path, e.message))
        .with_hint("see docs/SCENARIOS.md for every field and its accepted values")
}

/// 1-based line and column (in characters) of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..floor_char_boundary(text, offset)];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn contains(span: &Range<usize>, pos: usize) -> bool {
    span.start <= pos && pos < span.end.max(span.start + 1)
}

/// The dotted path of the innermost key or value whose span holds `pos`.
fn path_at(table: &DeTable<'_>, pos: usize) -> String {
    let mut path = String::new();
    descend_table(table, pos, &mut path);
    path
}

fn descend_table(table: &DeTable<'_>, pos: usize, path: &mut String) -> bool {
    for (key, value) in table.iter() {
        if contains(&key.span(), pos) {
            *path = join(path, key.get_ref());
            return true;
        }
        if contains(&value.span(), pos) || spans_inside(value, pos) {
            *path = join(path, key.get_ref());
            descend_value(value, pos, path);
            return true;
        }
    }
    false
}

fn descend_value(value: &Spanned<DeValue<'_>>, pos: usize, path: &mut String) {
    match value.get_ref() {
        DeValue::Table(t) => {
            descend_table(t, pos, path);
        }
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                if contains(&item.span(), pos) || spans_inside(item, pos) {
                    path.push_str(&format!("[{i}]"));
                    descend_value(item, pos, path);
                    return;
                }
            }
        }
        _ => {}
    }
}

/// True when some key or value nested in `value` holds `pos` (a `[table]`'s
/// own span is its header, not its body).
fn spans_inside(value: &Spanned<DeValue<'_>>, pos: usize) -> bool {
    match value.get_ref() {
        DeValue::Table(t) => t.iter().any(|(k, v)| {
            contains(&k.span(), pos) || contains(&v.span(), pos) || spans_inside(v, pos)
        }),
        DeValue::Array(items) => items
            .iter()
            .any(|v| contains(&v.span(), pos) || spans_inside(v, pos)),
        _ => false,
    }
}

fn lookup<'a, 'i>(table: &'a DeTable<'i>, keys: &[&str]) -> Option<&'a Spanned<DeValue<'i>>> {
    let (first, rest) = keys.split_first()?;
    let (_, value) = table.iter().find(|(k, _)| k.get_ref() == first)?;
    if rest.is_empty() {
        return Some(value);
    }
    match value.get_ref() {
        DeValue::Table(t) => lookup(t, rest),
        _ => None,
    }
}

/// The span of the value at dotted `path` (`a.b[2].c`, `a[1][2]`), or of its
/// nearest existing ancestor.
fn locate(table: &DeTable<'_>, path: &str) -> Option<Range<usize>> {
    let mut current: Option<&Spanned<DeValue<'_>>> = None;
    let mut best = None;
    for part in path.split('.') {
        let (key, indices) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        let t = match current.map(|v| v.get_ref()) {
            None => table,
            Some(DeValue::Table(t)) => t,
            _ => return best,
        };
        let (k, v) = t.iter().find(|(k, _)| k.get_ref() == key)?;
        best = Some(if v.span().is_empty() {
            k.span()
        } else {
            v.span()
        });
        current = Some(v);
        for idx in indices
            .split(['[', ']'])
            .filter(|s| !s.is_empty())
            .filter_map(|s| s.parse::<usize>().ok())
        {
            match current.map(|v| v.get_ref()) {
                Some(DeValue::Array(items)) if idx < items.len() => {
                    current = Some(&items[idx]);
                    best = Some(items[idx].span());
                }
                _ => return best,
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse(text, "t.toml").unwrap_err().message().to_string()
    }

    #[test]
    fn shipped_scenarios_parse() {
        let maze = parse(MAZE_TOML, "maze.toml").unwrap();
        assert_eq!(maze.task, Task::Maze);
        assert_eq!(maze.learning.generations, MAZE_GENERATIONS);
        let two = parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap();
        assert_eq!(two.task, Task::TwoRobot);
        assert_eq!(two.robots, 2);
        assert_eq!(two.learning.generations, EXPLORE_GENERATIONS);
        let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
        assert_eq!(swarm.task, Task::Swarm);
        assert_eq!(swarm.learning.generations, EXPLORE_GENERATIONS);
    }

    #[test]
    fn unknown_field_names_file_line_and_dotted_path() {
        let text = MAZE_TOML.replace("v_max =", "v_maxx =");
        let m = err(&text);
        assert!(m.starts_with("t.toml:"), "{m}");
        assert!(m.contains(": robot.v_maxx: unknown field `v_maxx`"), "{m}");
        assert!(m.contains("`v_max`"), "lists accepted fields: {m}");
    }

    #[test]
    fn out_of_range_names_field_and_range() {
        let text = MAZE_TOML.replace("v_max = ", "v_max = -");
        let m = err(&text);
        assert!(m.contains("robot.v_max: -"), "{m}");
        assert!(m.contains("accepted (0, 2] cm/step"), "{m}");
        let line = text.lines().position(|l| l.starts_with("v_max")).unwrap() + 1;
        assert!(m.starts_with(&format!("t.toml:{line}:")), "{m}");
    }

    #[test]
    fn nested_array_errors_have_indices() {
        let text = MAZE_TOML.replacen("from = [", "from = [\"x\", ", 3);
        let m = err(&text);
        assert!(m.contains("arena.walls[0].from"), "{m}");
        // Only the second box's `max`.
        let second = TWO_ROBOT_TOML.match_indices("max = [").nth(1).unwrap().0;
        let text = format!(
            "{}max = [-{}",
            &TWO_ROBOT_TOML[..second],
            &TWO_ROBOT_TOML[second + "max = [".len()..]
        );
        let m = err(&text);
        assert!(m.contains("arena.boxes[1].max"), "{m}");
    }

    #[test]
    fn missing_field_is_named() {
        let text: String = MAZE_TOML
            .lines()
            .filter(|l| !l.starts_with("v_max"))
            .map(|l| format!("{l}\n"))
            .collect();
        let m = err(&text);
        assert!(m.contains("robot.v_max: missing field `v_max`"), "{m}");
    }

    #[test]
    fn bad_task_lists_accepted_values() {
        let text = MAZE_TOML.replace("task = \"maze\"", "task = \"mace\"");
        let m = err(&text);
        assert!(m.contains(": task: unknown variant `mace`"), "{m}");
        assert!(m.contains("`two-robot`"), "{m}");
    }

    #[test]
    fn syntax_error_has_position() {
        let m = err("name = \"x\"\n[robot\n");
        assert!(m.starts_with("t.toml:2:"), "{m}");
    }

    #[test]
    fn robots_override_is_checked() {
        let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
        assert_eq!(swarm.with_robots(64, "swarm.toml").unwrap().robots, 64);
        let m = swarm.with_robots(65, "swarm.toml").unwrap_err();
        assert!(m.message().contains("--robots"), "{}", m.message());
        assert!(m.message().contains("2..=64"), "{}", m.message());
        let maze = parse(MAZE_TOML, "maze.toml").unwrap();
        assert!(maze.with_robots(2, "maze.toml").is_err());
    }

    #[test]
    fn expert_protocol_is_read_and_a_bad_one_is_refused_by_name() {
        use crate::teacher::Protocol;
        assert_eq!(
            parse(MAZE_TOML, "maze").unwrap().expert.protocol,
            Protocol::AllPairs
        );
        let text = format!("{MAZE_TOML}\n[expert]\nprotocol = \"insertion\"\n");
        assert_eq!(
            parse(&text, "t").unwrap().expert.protocol,
            Protocol::Insertion
        );
        let text = format!("{MAZE_TOML}\n[expert]\nprotocol = \"pairwise\"\n");
        let err = parse(&text, "t").unwrap_err().to_string();
        assert!(err.contains("expert.protocol"), "{err}");
        assert!(
            err.contains("all-pairs") && err.contains("insertion"),
            "{err}"
        );
    }

    #[test]
    fn learning_generations_can_be_overridden() {
        let text = format!("{TWO_ROBOT_TOML}\n");
        let text = text.replace("generations = 5", "generations = 7");
        assert_eq!(parse(&text, "t").unwrap().learning.generations, 7);
    }

    #[test]
    fn learning_generations_default_to_the_task() {
        let cut = TWO_ROBOT_TOML.find("[learning]").unwrap();
        let two = parse(&TWO_ROBOT_TOML[..cut], "t").unwrap();
        assert_eq!(two.learning.generations, EXPLORE_GENERATIONS);
        let cut = MAZE_TOML.find("[learning]").unwrap();
        let maze = parse(&MAZE_TOML[..cut], "t").unwrap();
        assert_eq!(maze.learning.generations, MAZE_GENERATIONS);
    }

    #[test]
    fn goal_only_in_maze() {
        let text = format!("{TWO_ROBOT_TOML}\n[goal]\ncenter = [10.0, 10.0]\n");
        let m = err(&text);
        assert!(m.contains(": goal: is set in a two-robot task"), "{m}");
    }
}
