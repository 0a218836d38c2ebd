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
use swarm_ppl_shared::limits;
use swarm_ppl_shared::policy::SENSORS;
use swarm_ppl_shared::scenario::RobotSpec;
use swarm_ppl_shared::{Error, Result};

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
///
/// Built wall by wall over the cells near each wall only (the rows its
/// reach crosses, and in each row the columns between the ends of that
/// crossing), so the cost grows with the walls' total length, not with
/// cells × walls; each cell's list is the one a test of every wall against
/// every cell gives, in wall order.
#[derive(Debug, Clone, PartialEq)]
struct WallIndex {
    /// Cells per row (along x) and per column (along y).
    cols: usize,
    rows: usize,
    /// `starts[c]..starts[c + 1]` indexes `walls` for cell c.
    starts: Vec<u32>,
    walls: Vec<u16>,
}

// Walls are numbered in 16 bits; the scenario bounds their count.
const _: () = assert!(limits::OBSTACLES_MAX <= u16::MAX as usize + 1);

impl WallIndex {
    fn new(arena: &ArenaGeometry, reach: f64) -> Result<WallIndex> {
        let (cols, rows) = grid(arena);
        let half_diag = CELL_CM * std::f64::consts::FRAC_1_SQRT_2;
        // 1 cm spare for robots pressed a little past the edge.
        let within = reach + half_diag + 1.0;
        let cells = cols * rows;
        // Two passes over the same (cell, wall) pairs: count, then fill.
        let mut counts = vec![0u32; cells + 1];
        let mut total = 0usize;
        for o in &arena.obstacles {
            near_cells(o, within, (cols, rows), |c| {
                counts[c] += 1;
                total += 1;
            });
            if total > limits::WALL_INDEX_ENTRIES {
                return Err(Error::input(format!(
                    "arena: the walls and boxes lie within IR reach of more than {} \
                     (cell, wall) pairs of the {CELL_CM} cm grid",
                    limits::WALL_INDEX_ENTRIES
                ))
                .with_hint("use fewer, shorter or less overlapping walls and boxes"));
            }
        }
        let mut starts = Vec::with_capacity(cells + 1);
        let mut at = 0u32;
        for &n in &counts[..cells] {
            starts.push(at);
            at += n;
        }
        starts.push(at);
        let mut fill: Vec<u32> = starts[..cells].to_vec();
        let mut walls = vec![0u16; total];
        for (i, o) in arena.obstacles.iter().enumerate() {
            near_cells(o, within, (cols, rows), |c| {
                walls[fill[c] as usize] = i as u16;
                fill[c] += 1;
            });
        }
        Ok(WallIndex {
            cols,
            rows,
            starts,
            walls,
        })
    }

    /// Walls near a robot centred at `p` (outside the grid: the nearest
    /// edge cell, whose list covers every wall within reach of the arena).
    #[inline]
    fn near(&self, p: (f64, f64)) -> &[u16] {
        let col = (p.0 / CELL_CM).floor().clamp(0.0, (self.cols - 1) as f64) as usize;
        let row = (p.1 / CELL_CM).floor().clamp(0.0, (self.rows - 1) as f64) as usize;
        let c = row * self.cols + col;
        &self.walls[self.starts[c] as usize..self.starts[c + 1] as usize]
    }
}

/// Cells of the wall index over `arena` (columns, rows): one more than
/// cover each side, for robots pressed a little past the far edges.
fn grid(arena: &ArenaGeometry) -> (usize, usize) {
    let across = |side: f64| (side / CELL_CM).ceil() as usize + 1;
    (across(arena.size.width), across(arena.size.height))
}

/// Calls `visit` with every cell (row-major index in a grid of `cols` ×
/// `rows` cells of [`CELL_CM`]) whose centre is within `within` of
/// obstacle `o`, in cell order.
///
/// A row's candidates are the columns whose centres lie where the row's
/// centre line crosses `o` grown by `within` along both of its axes (a
/// rectangle holding every point within `within` of `o`); each candidate is
/// then tested exactly, as the per-cell test of every wall would.
fn near_cells(
    o: &Obstacle,
    within: f64,
    (cols, rows): (usize, usize),
    mut visit: impl FnMut(usize),
) {
    let (c, s) = (o.angle.cos(), o.angle.sin());
    let grown = (o.half.0 + within, o.half.1 + within);
    // The grown rectangle's bounding box gives the rows.
    let ext_y = s.abs() * grown.0 + c.abs() * grown.1;
    let (last_col, last_row) = (cols as f64 - 1.0, rows as f64 - 1.0);
    let row_of = |y: f64| (y / CELL_CM - 0.5).clamp(0.0, last_row);
    let (row_lo, row_hi) = (
        row_of(o.center.1 - ext_y).floor() as usize,
        row_of(o.center.1 + ext_y).ceil() as usize,
    );
    for row in row_lo..=row_hi {
        let y = (row as f64 + 0.5) * CELL_CM;
        // The line (t, y) in o's frame: local = (c·(t − cx) + s·dy, −s·(t − cx) + c·dy).
        let dy = y - o.center.1;
        let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
        for (a, b, h) in [(c, s * dy, grown.0), (-s, c * dy, grown.1)] {
            if a.abs() < 1e-12 {
                if b.abs() > h {
                    t0 = f64::INFINITY;
                }
            } else {
                let (mut lo, mut hi) = ((-h - b) / a, (h - b) / a);
                if lo > hi {
                    std::mem::swap(&mut lo, &mut hi);
                }
                t0 = t0.max(lo);
                t1 = t1.min(hi);
            }
        }
        if t0 > t1 {
            continue;
        }
        // One cell of slack either side for rounding; the exact test decides.
        let (x0, x1) = (o.center.0 + t0, o.center.0 + t1);
        let col_lo = ((x0 / CELL_CM - 0.5).floor() - 1.0).clamp(0.0, last_col) as usize;
        let col_hi = ((x1 / CELL_CM - 0.5).ceil() + 1.0).clamp(0.0, last_col) as usize;
        for col in col_lo..=col_hi {
            let centre = ((col as f64 + 0.5) * CELL_CM, y);
            if o.distance(centre) <= within {
                visit(row * cols + col);
            }
        }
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
    pub fn new(robot: &RobotSpec, arena: &ArenaGeometry) -> Result<IrRays> {
        let mut dirs = [(1.0, 0.0); SENSORS];
        for (d, h) in dirs.iter_mut().zip(&robot.ir.headings_deg) {
            let a = h.to_radians();
            *d = (a.cos(), a.sin());
        }
        let reach = robot.radius + robot.ir.range;
        Ok(IrRays {
            dirs,
            radius: robot.radius,
            range: robot.ir.range,
            walls: arena.obstacles.iter().map(WallFrame::new).collect(),
            index: WallIndex::new(arena, reach)?,
        })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::arena::Obstacle;
    use rand::{Rng as _, SeedableRng};

    /// The index as it was first built: every wall against every cell.
    fn every_wall_against_every_cell(arena: &ArenaGeometry, reach: f64) -> Vec<Vec<u16>> {
        let (cols, rows) = grid(arena);
        let half_diag = CELL_CM * std::f64::consts::FRAC_1_SQRT_2;
        let mut lists = Vec::new();
        for row in 0..rows {
            for col in 0..cols {
                let centre = ((col as f64 + 0.5) * CELL_CM, (row as f64 + 0.5) * CELL_CM);
                let near = arena.obstacles.iter().enumerate();
                let near = near.filter(|(_, o)| o.distance(centre) <= reach + half_diag + 1.0);
                lists.push(near.map(|(i, _)| i as u16).collect());
            }
        }
        lists
    }

    #[test]
    fn the_index_lists_what_a_test_of_every_cell_lists() {
        let mut rng = swarm_ppl_shared::rng::Rng::seed_from_u64(7);
        for case in 0..20 {
            // Squares and rectangles.
            let width = rng.random_range(10.0..400.0);
            let height = if case % 2 == 0 {
                width
            } else {
                rng.random_range(10.0..400.0)
            };
            let mut arena = ArenaGeometry {
                size: swarm_ppl_shared::scenario::ArenaSize::new(width, height),
                obstacles: Vec::new(),
            };
            // Some walls reach past the arena, as the outer walls do.
            for _ in 0..rng.random_range(0..30) {
                let p = |rng: &mut swarm_ppl_shared::rng::Rng| {
                    (
                        rng.random_range(-20.0..width + 20.0),
                        rng.random_range(-20.0..height + 20.0),
                    )
                };
                let (a, b) = (p(&mut rng), p(&mut rng));
                arena.obstacles.push(if rng.random_bool(0.5) {
                    Obstacle::segment(a, b, rng.random_range(0.1..20.0))
                } else {
                    Obstacle::aabb((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1)))
                });
            }
            let reach = rng.random_range(1.0..60.0);
            let index = WallIndex::new(&arena, reach).unwrap();
            let expected = every_wall_against_every_cell(&arena, reach);
            for (c, want) in expected.iter().enumerate() {
                let got = &index.walls[index.starts[c] as usize..index.starts[c + 1] as usize];
                assert_eq!(got, &want[..], "case {case}, cell {c}");
            }
        }
    }

    #[test]
    fn an_index_past_its_bound_is_an_error_not_an_abort() {
        // 10 000 boxes as large as a 100 m arena: 1.6 M cells each.
        let size = 10_000.0;
        let big = Obstacle::aabb((0.0, 0.0), (size, size));
        let arena = ArenaGeometry {
            size: swarm_ppl_shared::scenario::ArenaSize::square(size),
            obstacles: vec![big; 10_000],
        };
        let e = WallIndex::new(&arena, 10.0).unwrap_err();
        assert_eq!(e.kind(), swarm_ppl_shared::ErrorKind::Input);
        assert!(e.message().contains("(cell, wall) pairs"), "{e}");
    }
}
