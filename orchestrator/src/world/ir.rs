//! The 8 IR rays (DESIGN §1): cast from the body edge at fixed headings
//! relative to the robot's heading, range 6 cm; reading r = 1 − d/range
//! (0 = nothing within range, 1 = touching). Rays hit walls and robots of
//! the robot's own lane, never the robot itself.
//!
//! Rays are cast analytically against the same shapes rapier simulates
//! (wall rectangles, robot discs), not through rapier's query pipeline:
//! measured on this machine, rapier's BVH ray casts cost 1.4–4.2 µs per
//! robot for 8 rays (more when lanes overlap in space, as every lane's
//! robot is a candidate that the group filter then rejects), over the
//! 3 µs per robot-step budget of DESIGN §10 on their own. Here each robot
//! only looks at the walls listed for its grid cell and at its own lane's
//! robots within reach. [`rapier_readings`] casts the same rays through
//! rapier; a test checks both agree.

use super::arena::{ArenaGeometry, Obstacle};
use rapier2d::math::Vector;
use rapier2d::prelude::{InteractionGroups, PhysicsWorld, QueryFilter, Ray, RigidBodyHandle};
use swarm_ppl_shared::policy::SENSORS;
use swarm_ppl_shared::scenario::RobotSpec;

/// Side of the cells of the wall index, cm.
const CELL_CM: f64 = 8.0;

/// A wall in the form the ray test wants: centre, axis (cos, sin), half sizes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WallFrame {
    center: (f64, f64),
    axis: (f64, f64),
    half: (f64, f64),
}

impl WallFrame {
    fn new(o: &Obstacle) -> WallFrame {
        WallFrame {
            center: o.center,
            axis: (o.angle.cos(), o.angle.sin()),
            half: o.half,
        }
    }

    /// Distance along the unit ray (`o`, `d`) to the rectangle, if below
    /// `max`; 0 when `o` is inside (a solid cast).
    #[inline]
    fn cast(&self, o: (f64, f64), d: (f64, f64), max: f64) -> Option<f64> {
        let (c, s) = self.axis;
        let (px, py) = (o.0 - self.center.0, o.1 - self.center.1);
        let local_o = [c * px + s * py, -s * px + c * py];
        let local_d = [c * d.0 + s * d.1, -s * d.0 + c * d.1];
        let half = [self.half.0, self.half.1];
        let (mut t0, mut t1) = (0.0f64, max);
        for i in 0..2 {
            if local_d[i].abs() < 1e-12 {
                if local_o[i].abs() > half[i] {
                    return None;
                }
            } else {
                let inv = 1.0 / local_d[i];
                let (mut a, mut b) = ((-half[i] - local_o[i]) * inv, (half[i] - local_o[i]) * inv);
                if a > b {
                    std::mem::swap(&mut a, &mut b);
                }
                t0 = t0.max(a);
                t1 = t1.min(b);
                if t0 > t1 {
                    return None;
                }
            }
        }
        Some(t0)
    }
}

/// Distance along the unit ray (`o`, `d`) to the disc (`c`, `r`), if below
/// `max`; 0 when `o` is inside.
#[inline]
fn cast_disc(o: (f64, f64), d: (f64, f64), c: (f64, f64), r: f64, max: f64) -> Option<f64> {
    let (fx, fy) = (o.0 - c.0, o.1 - c.1);
    let k = fx * fx + fy * fy - r * r;
    if k <= 0.0 {
        return Some(0.0);
    }
    let b = fx * d.0 + fy * d.1;
    if b >= 0.0 {
        return None; // pointing away from a disc it is outside of
    }
    let disc = b * b - k;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t <= max).then_some(t)
}

/// The walls near each cell of a grid over the arena: those a ray of a
/// robot centred anywhere in the cell can reach.
#[derive(Debug, Clone, PartialEq)]
struct WallIndex {
    per_side: usize,
    /// `starts[c]..starts[c + 1]` indexes `walls` for cell c.
    starts: Vec<u32>,
    walls: Vec<u16>,
}

impl WallIndex {
    fn new(arena: &ArenaGeometry, reach: f64) -> WallIndex {
        let per_side = (arena.size / CELL_CM).ceil() as usize + 1;
        let half_diag = CELL_CM * std::f64::consts::FRAC_1_SQRT_2;
        let mut starts = vec![0u32];
        let mut walls = Vec::new();
        for row in 0..per_side {
            for col in 0..per_side {
                let centre = ((col as f64 + 0.5) * CELL_CM, (row as f64 + 0.5) * CELL_CM);
                for (i, o) in arena.obstacles.iter().enumerate() {
                    // 1 cm spare for robots pressed a little past the edge.
                    if o.distance(centre) <= reach + half_diag + 1.0 {
                        walls.push(i as u16);
                    }
                }
                starts.push(walls.len() as u32);
            }
        }
        WallIndex {
            per_side,
            starts,
            walls,
        }
    }

    /// Walls near a robot centred at `p` (outside the grid: the nearest
    /// edge cell, whose list covers every wall within reach of the arena).
    #[inline]
    fn near(&self, p: (f64, f64)) -> &[u16] {
        let last = (self.per_side - 1) as f64;
        let col = (p.0 / CELL_CM).floor().clamp(0.0, last) as usize;
        let row = (p.1 / CELL_CM).floor().clamp(0.0, last) as usize;
        let c = row * self.per_side + col;
        &self.walls[self.starts[c] as usize..self.starts[c + 1] as usize]
    }
}

/// A robot's pose for sensing: centre and heading (cos, sin).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Seen {
    /// Centre, cm.
    pub center: (f64, f64),
    /// (cos, sin) of the heading.
    pub heading: (f64, f64),
}

/// The ray geometry of the robots and the walls they can see.
#[derive(Debug, Clone, PartialEq)]
pub struct IrRays {
    /// (cos, sin) of each ray's heading relative to the robot's heading.
    dirs: [(f64, f64); SENSORS],
    radius: f64,
    range: f64,
    walls: Vec<WallFrame>,
    index: WallIndex,
}

impl IrRays {
    /// The rays of `robot` among `arena`'s walls. `robot.ir.headings_deg`
    /// has exactly [`SENSORS`] entries (checked by the scenario).
    pub fn new(robot: &RobotSpec, arena: &ArenaGeometry) -> IrRays {
        let mut dirs = [(1.0, 0.0); SENSORS];
        for (d, h) in dirs.iter_mut().zip(&robot.ir.headings_deg) {
            let a = h.to_radians();
            *d = (a.cos(), a.sin());
        }
        let reach = robot.radius + robot.ir.range;
        IrRays {
            dirs,
            radius: robot.radius,
            range: robot.ir.range,
            walls: arena.obstacles.iter().map(WallFrame::new).collect(),
            index: WallIndex::new(arena, reach),
        }
    }

    /// The 8 readings of robot `me` of a lane whose robots are `lane`
    /// (`me` indexes it), into `out`.
    pub fn read(&self, lane: &[Seen], me: usize, out: &mut [f64]) {
        let Seen {
            center: p,
            heading: (c, s),
        } = lane[me];
        let reach2 = (2.0 * self.radius + self.range).powi(2);
        let near_walls = self.index.near(p);
        for (o, &(dc, ds)) in out.iter_mut().zip(&self.dirs) {
            let d = (c * dc - s * ds, s * dc + c * ds);
            let origin = (p.0 + self.radius * d.0, p.1 + self.radius * d.1);
            let mut best = self.range;
            for &w in near_walls {
                if let Some(t) = self.walls[w as usize].cast(origin, d, best) {
                    best = best.min(t);
                }
            }
            for (j, other) in lane.iter().enumerate() {
                let (dx, dy) = (other.center.0 - p.0, other.center.1 - p.1);
                if j != me && dx * dx + dy * dy < reach2 {
                    if let Some(t) = cast_disc(origin, d, other.center, self.radius, best) {
                        best = best.min(t);
                    }
                }
            }
            *o = (1.0 - best / self.range).clamp(0.0, 1.0);
        }
    }
}

/// The same 8 readings cast through rapier's query pipeline: walls and the
/// robots whose collision groups match `groups`, excluding `body` itself.
/// Slower than [`IrRays::read`]; kept to cross-check it.
pub fn rapier_readings(
    robot: &RobotSpec,
    physics: &PhysicsWorld,
    groups: InteractionGroups,
    body: RigidBodyHandle,
    out: &mut [f64],
) {
    let filter = QueryFilter::new().groups(groups).exclude_rigid_body(body);
    let query = physics.query_pipeline_with_filter(filter);
    let b = &physics.bodies[body];
    let (pos, rot) = (b.translation(), b.rotation());
    let (radius, range) = (robot.radius as f32, robot.ir.range as f32);
    for (o, h) in out.iter_mut().zip(&robot.ir.headings_deg) {
        let a = rot.angle() + h.to_radians() as f32;
        let dir = Vector::new(a.cos(), a.sin());
        let ray = Ray::new(pos + dir * radius, dir);
        *o = match query.cast_ray(&ray, range, true) {
            Some((_, toi)) => f64::from(1.0 - toi / range).clamp(0.0, 1.0),
            None => 0.0,
        };
    }
}
