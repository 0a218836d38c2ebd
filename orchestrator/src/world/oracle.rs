//! The maze's oracle (DESIGN §1): the shortest collision-free path of the
//! robot's disc from its start to the goal, and the steps it takes at v_max.
//!
//! Method: a visibility graph in configuration space. Walls inflated by the
//! robot's radius r have rounded corners (arcs of radius r); a shortest path
//! is straight except where it wraps such arcs. Around every wall corner we
//! place the K vertices of a polygon *circumscribing* the circle of radius
//! r + δ, so chords between neighbouring vertices stay outside the inflated
//! wall; vertices closer than r to any wall are dropped. Edges are the pairs
//! of vertices whose segment keeps a distance ≥ r to every wall, and A*
//! finds the shortest path from the start to the goal's centre. The result
//! is an upper bound of the true length, above it by well under 1 cm (the
//! polygon's excess over the arcs, ≈ 0.6 % of r per radian wrapped, plus δ).
//!
//! Turning in place costs no steps here: at ω_max = 0.2 rad/step a robot
//! turns half a circle in 16 steps, noise against ~1000.

use super::arena::{ArenaGeometry, P2};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use swarm_ppl_shared::scenario::RobotScenario;
use swarm_ppl_shared::{Error, Result};

/// Vertices of the polygon placed around each wall corner.
const CORNER_VERTICES: usize = 24;
/// Extra gap δ of the vertices beyond the robot's radius, cm.
const VERTEX_GAP_CM: f64 = 0.01;

/// The oracle's path.
#[derive(Debug, Clone, PartialEq)]
pub struct OraclePath {
    /// Corners of the path, from the start to the goal's centre.
    pub points: Vec<P2>,
    /// Length of the whole path, cm.
    pub length_cm: f64,
    /// Length until the centre first enters the goal disc, cm.
    pub arrival_cm: f64,
}

impl OraclePath {
    /// Steps until arrival at speed `v_max` cm/step: ⌈arrival / v_max⌉.
    pub fn steps(&self, v_max: f64) -> u32 {
        (self.arrival_cm / v_max).ceil() as u32
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on f; ties by node for a deterministic order.
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// True when the disc of radius `r` can sweep segment `a`–`b` without
/// touching a wall.
fn free_segment(arena: &ArenaGeometry, a: P2, b: P2, r: f64) -> bool {
    arena.obstacles.iter().all(|o| {
        // Cheap reject: the segment is far from the obstacle's bounding circle.
        let bound = o.half.0.hypot(o.half.1);
        super::arena::point_segment_distance(o.center, a, b) - bound >= r
            || o.segment_distance(a, b) >= r
    })
}

/// The shortest path for a disc of radius `radius` from `start` to `goal`
/// among `arena`'s walls.
pub fn shortest_path(arena: &ArenaGeometry, radius: f64, start: P2, goal: P2) -> Option<Vec<P2>> {
    let mut nodes = vec![start, goal];
    let k = CORNER_VERTICES as f64;
    let rho = (radius + VERTEX_GAP_CM) / (std::f64::consts::PI / k).cos();
    for o in &arena.obstacles {
        for c in o.corners() {
            for j in 0..CORNER_VERTICES {
                let a = (j as f64 + 0.5) * std::f64::consts::TAU / k;
                let p = (c.0 + rho * a.cos(), c.1 + rho * a.sin());
                if arena.size.strictly_contains(p)
                    && arena.clearance(p) >= radius + VERTEX_GAP_CM / 2.0
                {
                    nodes.push(p);
                }
            }
        }
    }
    let dist = |a: P2, b: P2| (a.0 - b.0).hypot(a.1 - b.1);
    let n = nodes.len();
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut open = BinaryHeap::new();
    g[0] = 0.0;
    open.push(Open {
        f: dist(start, goal),
        node: 0,
    });
    while let Some(Open { node, .. }) = open.pop() {
        if closed[node] {
            continue;
        }
        closed[node] = true;
        if node == 1 {
            let mut path = vec![goal];
            let mut at = 1;
            while at != 0 {
                at = parent[at];
                path.push(nodes[at]);
            }
            path.reverse();
            return Some(path);
        }
        let p = nodes[node];
        for next in 0..n {
            if closed[next] {
                continue;
            }
            let cand = g[node] + dist(p, nodes[next]);
            if cand < g[next] && free_segment(arena, p, nodes[next], radius) {
                g[next] = cand;
                parent[next] = node;
                open.push(Open {
                    f: cand + dist(nodes[next], goal),
                    node: next,
                });
            }
        }
    }
    None
}

/// Length of polyline `points` until it first comes strictly within
/// `radius` of `goal` (its whole length if it never does).
pub fn length_until_within(points: &[P2], goal: P2, radius: f64) -> f64 {
    let mut walked = 0.0;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        // Solve |a + t·(b − a) − goal| = radius for the first t ∈ [0, 1].
        let (fx, fy) = (a.0 - goal.0, a.1 - goal.1);
        let qa = dx * dx + dy * dy;
        let qb = 2.0 * (fx * dx + fy * dy);
        let qc = fx * fx + fy * fy - radius * radius;
        if qc < 0.0 {
            return walked;
        }
        let disc = qb * qb - 4.0 * qa * qc;
        if qa > 0.0 && disc >= 0.0 {
            let t = (-qb - disc.sqrt()) / (2.0 * qa);
            if (0.0..=1.0).contains(&t) {
                return walked + t * len;
            }
        }
        walked += len;
    }
    walked
}

/// The oracle of a maze scenario: its shortest path from the (first) start
/// pose to the goal's centre.
pub fn maze_oracle(scenario: &RobotScenario) -> Result<OraclePath> {
    let goal = scenario.goal.ok_or_else(|| {
        Error::input(format!(
            "{}: goal: the oracle needs a maze with a goal",
            scenario.name
        ))
    })?;
    let start = scenario.starts.poses.first().ok_or_else(|| {
        Error::input(format!(
            "{}: starts.poses: the oracle needs a fixed start",
            scenario.name
        ))
    })?;
    let arena = ArenaGeometry::new(scenario);
    let obstacles = arena.obstacles.len();
    if obstacles > swarm_ppl_shared::limits::ORACLE_OBSTACLES {
        return Err(Error::input(format!(
            "{}: arena: {obstacles} walls and boxes (outer ones included): the oracle's \
             visibility graph is computed up to {}",
            scenario.name,
            swarm_ppl_shared::limits::ORACLE_OBSTACLES
        ))
        .with_hint("its cost grows about with the cube of the walls; the maze itself runs"));
    }
    let (start, goal_c) = ((start[0], start[1]), (goal.center[0], goal.center[1]));
    let points = shortest_path(&arena, scenario.robot.radius, start, goal_c).ok_or_else(|| {
        Error::input(format!(
            "{}: arena.walls: no collision-free path for a {} cm disc from the start to the goal",
            scenario.name, scenario.robot.radius
        ))
        .with_hint("check the walls: the maze must be solvable")
    })?;
    let length_cm = points
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum();
    let arrival_cm = length_until_within(&points, goal_c, goal.radius);
    Ok(OraclePath {
        points,
        length_cm,
        arrival_cm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::arena::Obstacle;

    #[test]
    fn empty_arena_path_is_straight() {
        let arena = ArenaGeometry {
            size: swarm_ppl_shared::scenario::ArenaSize::square(100.0),
            obstacles: vec![],
        };
        let p = shortest_path(&arena, 3.5, (10.0, 10.0), (90.0, 70.0)).unwrap();
        assert_eq!(p, vec![(10.0, 10.0), (90.0, 70.0)]);
        assert!((length_until_within(&p, (90.0, 70.0), 10.0) - 90.0).abs() < 1e-9);
    }

    #[test]
    fn path_wraps_a_block_at_radius() {
        // A 20 cm wall across the straight line: the path goes round one end,
        // at distance r from the corner; its length is bounded by the exact
        // tangent path plus the polygon's small excess.
        let arena = ArenaGeometry {
            size: swarm_ppl_shared::scenario::ArenaSize::square(100.0),
            obstacles: vec![Obstacle::aabb((49.0, 40.0), (51.0, 60.0))],
        };
        let r = 3.5;
        let p = shortest_path(&arena, r, (20.0, 50.0), (80.0, 50.0)).unwrap();
        let len: f64 = p
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
            .sum();
        // Lower bound: via the point (50, 60 + r) ignoring the wall's width.
        let lower = 2.0 * 30.0f64.hypot(10.0 + r);
        assert!(len > lower - 1e-9, "{len} < {lower}");
        assert!(len < lower + 2.0 + 1.0, "{len} much longer than {lower}");
        for w in p.windows(2) {
            assert!(arena.segment_clearance(w[0], w[1]) >= r - 1e-9);
        }
    }
}
