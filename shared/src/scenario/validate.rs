//! Checking a scenario: every field against its bound in [`crate::limits`]
//! and the fields' consistency with the task. A failed check names the
//! field as a dotted path (`robot.v_max`, `arena.walls[2].from`); the
//! caller adds the file and, when it has the text, the line.

use super::schema::{ArenaSize, RobotScenario, StartMode, Task};
use super::to_error;
use crate::limits::{self, Count, Real};
use crate::policy::SENSORS;
use crate::Result;

/// One failed check: the field and what it accepts.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FieldError {
    /// Dotted path of the field, e.g. `robot.v_max` or `arena.walls[2].from`.
    pub path: String,
    /// What is wrong and what is accepted.
    pub message: String,
}

pub(super) type Checked = std::result::Result<(), FieldError>;

pub(super) fn field_err(path: impl Into<String>, message: impl Into<String>) -> FieldError {
    FieldError {
        path: path.into(),
        message: message.into(),
    }
}

/// `value` of field `path` against `bound`.
pub(super) fn real(path: &str, bound: Real, value: f64) -> Checked {
    bound.check(value).map_err(|m| field_err(path, m))
}

/// `n` of field `path` against `bound`.
fn count(path: &str, bound: Count, n: usize) -> Checked {
    bound.check(n).map_err(|m| field_err(path, m))
}

/// A field with a path and a bound of its own, and its value.
pub(super) enum Scalar {
    /// A real field.
    Real(&'static str, Real, f64),
    /// A count (an integer field, or the length of a list).
    Count(&'static str, Count, usize),
}

impl Scalar {
    fn check(&self) -> Checked {
        match *self {
            Scalar::Real(path, bound, value) => real(path, bound, value),
            Scalar::Count(path, bound, n) => count(path, bound, n),
        }
    }
}

/// A point inside the arena, at least `margin` from its edge.
fn point(path: &str, p: [f64; 2], size: ArenaSize, margin: f64) -> Checked {
    let within = |c: f64, side: f64| c.is_finite() && c >= margin && c <= side - margin;
    if within(p[0], size.width) && within(p[1], size.height) {
        return Ok(());
    }
    let accepted = if size.is_square() {
        format!("coordinates in [{margin}, {}] cm", size.width - margin)
    } else {
        format!(
            "x in [{margin}, {}] and y in [{margin}, {}] cm",
            size.width - margin,
            size.height - margin
        )
    };
    Err(field_err(
        path,
        format!(
            "[{}, {}] is outside the arena: accepted {accepted}",
            p[0], p[1]
        ),
    ))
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

    pub(super) fn check(&self) -> Checked {
        if self.name.trim().is_empty() {
            return Err(field_err("name", "is empty: accepted a non-empty string"));
        }
        self.check_robots()?;
        count("lanes", limits::LANES, self.lanes).map_err(|e| FieldError {
            message: format!(
                "{} (an agent's lanes travel in one fixed-size wire message)",
                e.message
            ),
            ..e
        })?;
        self.check_arena_size()?;
        self.scalars().iter().try_for_each(Scalar::check)?;
        if let Some(b) = self.learning.es.theta_box {
            real("learning.es.theta_box", limits::learning::es::THETA_BOX, b)?;
        }
        self.check_arena()?;
        self.check_robot()?;
        self.check_goal()?;
        self.check_starts()?;
        self.check_expert()
    }

    /// Every field whose path and bound are fixed, once the arena's size is
    /// known, in the order they are checked (the first out of bounds is the
    /// one reported). The section checks after it take the fields whose
    /// path or bound depend on others: a wall's points, the IR headings,
    /// the goal, the start poses, the expert's ties and noise parameter.
    pub(super) fn scalars(&self) -> [Scalar; 26] {
        use limits::{arena, learning, robot, starts, tiles};
        use Scalar::{Count as C, Real as R};
        let (a, r, l) = (&self.arena, &self.robot, &self.learning);
        let tile = tiles::size(a.size.longer());
        [
            C("horizon", limits::HORIZON, self.horizon as usize),
            R(
                "arena.wall_thickness",
                arena::WALL_THICKNESS,
                a.wall_thickness,
            ),
            C("arena.walls", arena::WALLS, a.walls.len()),
            C("arena.boxes", arena::BOXES, a.boxes.len()),
            R("robot.radius", robot::RADIUS, r.radius),
            R("robot.v_max", robot::V_MAX, r.v_max),
            R("robot.omega_max", robot::OMEGA_MAX, r.omega_max),
            R("robot.ir.range", robot::ir::RANGE, r.ir.range),
            R("starts.clearance", starts::CLEARANCE, self.starts.clearance),
            R("tiles.size", tile, self.tiles.size),
            R("tiles.proximity", tiles::PROXIMITY, self.tiles.proximity),
            R("learning.epsilon", learning::EPSILON, l.epsilon),
            R("learning.c", learning::C, l.c),
            R("learning.alpha0", learning::ALPHA0, l.alpha0),
            R(
                "learning.alpha_factor",
                learning::ALPHA_FACTOR,
                l.alpha_factor,
            ),
            R("learning.alpha_p", learning::ALPHA_P, l.alpha_p),
            C("learning.generations", learning::GENERATIONS, l.generations),
            C(
                "learning.init_generations",
                learning::INIT_GENERATIONS,
                l.init_generations,
            ),
            C("learning.knn", learning::KNN, l.knn as usize),
            C(
                "learning.rank_interior_after",
                learning::RANK_INTERIOR_AFTER,
                l.rank_interior_after,
            ),
            C("learning.ensemble_k", learning::ENSEMBLE_K, l.ensemble_k),
            R(
                "learning.ensemble_kappa",
                learning::ENSEMBLE_KAPPA,
                l.ensemble_kappa,
            ),
            C("learning.es.lambda", learning::es::LAMBDA, l.es.lambda),
            R("learning.es.sigma0", learning::es::SIGMA0, l.es.sigma0),
            R(
                "learning.es.sigma_factor",
                learning::es::SIGMA_FACTOR,
                l.es.sigma_factor,
            ),
            R(
                "learning.es.failure_root",
                learning::es::FAILURE_ROOT,
                l.es.failure_root,
            ),
        ]
    }

    fn check_robots(&self) -> Checked {
        let accepted = self.task.robots();
        if accepted.contains(self.robots) {
            return Ok(());
        }
        let what = if accepted.min == accepted.max {
            format!("exactly {}", accepted.min)
        } else {
            accepted.to_string()
        };
        let task = match self.task {
            Task::Maze => "a maze",
            Task::TwoRobot => "a two-robot task",
            Task::Swarm => "a swarm",
        };
        Err(field_err(
            "robots",
            format!("{} robots in {task}: accepted {what}", self.robots),
        ))
    }

    /// The arena's sides: one (`arena.size`) for a square, else two.
    fn check_arena_size(&self) -> Checked {
        let size = self.arena.size;
        if size.is_square() {
            return real("arena.size", limits::arena::SIZE, size.width);
        }
        real("arena.size[0]", limits::arena::SIZE, size.width)?;
        real("arena.size[1]", limits::arena::SIZE, size.height)
    }

    /// The walls' and boxes' corners inside the arena.
    fn check_arena(&self) -> Checked {
        let a = &self.arena;
        for (i, w) in a.walls.iter().enumerate() {
            let p = format!("arena.walls[{i}]");
            point(&format!("{p}.from"), w.from, a.size, 0.0)?;
            point(&format!("{p}.to"), w.to, a.size, 0.0)?;
            if w.from == w.to {
                return Err(field_err(
                    format!("{p}.to"),
                    "equals `from`: accepted a segment of positive length",
                ));
            }
            if let Some(t) = w.thickness {
                real(&format!("{p}.thickness"), limits::arena::WALL_THICKNESS, t)?;
            }
        }
        for (i, b) in a.boxes.iter().enumerate() {
            let p = format!("arena.boxes[{i}]");
            point(&format!("{p}.min"), b.min, a.size, 0.0)?;
            point(&format!("{p}.max"), b.max, a.size, 0.0)?;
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

    /// The IR headings: one per policy input, each a heading.
    fn check_robot(&self) -> Checked {
        let r = &self.robot;
        if r.ir.headings_deg.len() != SENSORS {
            return Err(field_err(
                "robot.ir.headings_deg",
                super::bounded::headings_message(r.ir.headings_deg.len()),
            ));
        }
        for (k, h) in r.ir.headings_deg.iter().enumerate() {
            real(
                &format!("robot.ir.headings_deg[{k}]"),
                limits::robot::ir::HEADING_DEG,
                *h,
            )?;
        }
        Ok(())
    }

    fn check_goal(&self) -> Checked {
        match (self.task, &self.goal) {
            (Task::Maze, None) => Err(field_err(
                "goal",
                "is missing: a maze needs a [goal] table with `center` and `radius`",
            )),
            (Task::Maze, Some(g)) => {
                point("goal.center", g.center, self.arena.size, 0.0)?;
                real(
                    "goal.radius",
                    limits::goal::radius(self.arena.size.shorter()),
                    g.radius,
                )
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

    fn check_starts(&self) -> Checked {
        let s = &self.starts;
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
                    let path = format!("starts.poses[{i}]");
                    point(&path, [p[0], p[1]], self.arena.size, self.robot.radius)?;
                    real(&format!("{path}[2]"), limits::starts::HEADING, p[2])?;
                }
                Ok(())
            }
            StartMode::Random | StartMode::RandomPerRun => {
                let mode = s.mode.name();
                if self.task == Task::Maze {
                    return Err(field_err(
                        "starts.mode",
                        format!(
                            "\"{mode}\" in a maze: accepted \"fixed\" (DESIGN §9 fixes the start)"
                        ),
                    ));
                }
                if !s.poses.is_empty() {
                    return Err(field_err(
                        "starts.poses",
                        format!(
                            "is set with mode = \"{mode}\": accepted only with mode = \"fixed\""
                        ),
                    ));
                }
                self.check_random_room()
            }
        }
    }

    /// Random starts draw a centre in `[r + c, width − r − c] × [r + c,
    /// height − r − c]` (r the radius, c the clearance): that range must
    /// not be empty. Whether the robots then fit among the walls is found
    /// by drawing (the world's start sampler errs after a bounded number of
    /// draws).
    fn check_random_room(&self) -> Checked {
        let (size, r) = (self.arena.size.shorter(), self.robot.radius);
        let c = self.starts.clearance;
        let arena = self.arena.size;
        if size - 2.0 * r <= 0.0 {
            return Err(field_err(
                "robot.radius",
                format!(
                    "{r} leaves no room for a robot in an arena of {arena} cm: accepted below {} cm",
                    size / 2.0
                ),
            ));
        }
        if size - 2.0 * (r + c) <= 0.0 {
            return Err(field_err(
                "starts.clearance",
                format!(
                    "{c} leaves no room for random starts: a robot of radius {r} cm in an arena of \
                     {arena} cm needs 2·(radius + clearance) < {size}: accepted below {} cm",
                    size / 2.0 - r
                ),
            ));
        }
        Ok(())
    }
}
