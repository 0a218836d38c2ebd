//! The arena's geometry in plain f64: every wall as an oriented rectangle.
//!
//! The physics (static cuboids), the start sampler, the oracle and the
//! renderer all read walls from here, so they agree on where walls are.

use swarm_ppl_shared::scenario::{ArenaSize, RobotScenario};

/// Thickness of the four outer walls, cm. They lie outside `[0, width] ×
/// [0, height]`, so
/// only their inner faces matter; thick enough that nothing tunnels out.
pub const OUTER_WALL_CM: f64 = 10.0;

/// A 2-D point or vector, cm.
pub type P2 = (f64, f64);

/// A wall: a rectangle with centre, half extents along its own axes, and the
/// angle of its first axis from +x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// Centre, cm.
    pub center: P2,
    /// Half length along the obstacle's axis, half width across it, cm.
    pub half: P2,
    /// Angle of the obstacle's axis from +x, rad.
    pub angle: f64,
    /// True for the four walls closing the arena.
    pub outer: bool,
}

impl Obstacle {
    /// A thick segment from `a` to `b`, `thickness` wide, extended by half
    /// the thickness past each end (square caps).
    pub fn segment(a: P2, b: P2, thickness: f64) -> Obstacle {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = dx.hypot(dy);
        Obstacle {
            center: ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0),
            half: (len / 2.0 + thickness / 2.0, thickness / 2.0),
            angle: dy.atan2(dx),
            outer: false,
        }
    }

    /// An axis-aligned box from `min` to `max`.
    pub fn aabb(min: P2, max: P2) -> Obstacle {
        Obstacle {
            center: ((min.0 + max.0) / 2.0, (min.1 + max.1) / 2.0),
            half: ((max.0 - min.0) / 2.0, (max.1 - min.1) / 2.0),
            angle: 0.0,
            outer: false,
        }
    }

    /// `p` in the obstacle's frame.
    fn local(&self, p: P2) -> P2 {
        let (c, s) = (self.angle.cos(), self.angle.sin());
        let (dx, dy) = (p.0 - self.center.0, p.1 - self.center.1);
        (c * dx + s * dy, -s * dx + c * dy)
    }

    /// Distance from `p` to the rectangle (0 inside).
    pub fn distance(&self, p: P2) -> f64 {
        let (x, y) = self.local(p);
        let ex = (x.abs() - self.half.0).max(0.0);
        let ey = (y.abs() - self.half.1).max(0.0);
        ex.hypot(ey)
    }

    /// The four corners, counter-clockwise.
    pub fn corners(&self) -> [P2; 4] {
        let (c, s) = (self.angle.cos(), self.angle.sin());
        let (hx, hy) = self.half;
        [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
            .map(|(x, y)| (self.center.0 + c * x - s * y, self.center.1 + s * x + c * y))
    }

    /// Bounding box `[x_min, y_min, x_max, y_max]`.
    pub fn bounds(&self) -> [f64; 4] {
        let k = self.corners();
        let xs = k.map(|p| p.0);
        let ys = k.map(|p| p.1);
        let lo = |v: [f64; 4]| v.into_iter().fold(f64::INFINITY, f64::min);
        let hi = |v: [f64; 4]| v.into_iter().fold(f64::NEG_INFINITY, f64::max);
        [lo(xs), lo(ys), hi(xs), hi(ys)]
    }

    /// The four edges as (start, end) pairs.
    pub fn edges(&self) -> [(P2, P2); 4] {
        let k = self.corners();
        [(k[0], k[1]), (k[1], k[2]), (k[2], k[3]), (k[3], k[0])]
    }

    /// True when `p` is strictly inside the rectangle.
    pub fn contains(&self, p: P2) -> bool {
        let (x, y) = self.local(p);
        x.abs() < self.half.0 && y.abs() < self.half.1
    }

    /// Distance from segment `a`–`b` to the rectangle (0 if they meet).
    pub fn segment_distance(&self, a: P2, b: P2) -> f64 {
        if self.contains(a) || self.contains(b) {
            return 0.0;
        }
        self.edges()
            .iter()
            .map(|&(c, d)| segment_segment_distance(a, b, c, d))
            .fold(f64::INFINITY, f64::min)
    }

    /// Distance between two rectangles (0 if they overlap).
    pub fn obstacle_distance(&self, other: &Obstacle) -> f64 {
        if other.corners().iter().any(|&p| self.contains(p))
            || self.corners().iter().any(|&p| other.contains(p))
        {
            return 0.0;
        }
        self.edges()
            .iter()
            .map(|&(a, b)| other.segment_distance(a, b))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Every wall of a scenario: the outer walls first, then line walls, then boxes.
#[derive(Debug, Clone, PartialEq)]
pub struct ArenaGeometry {
    /// Width and height of the arena, cm.
    pub size: ArenaSize,
    /// The walls.
    pub obstacles: Vec<Obstacle>,
}

impl ArenaGeometry {
    /// The walls of `scenario`.
    pub fn new(scenario: &RobotScenario) -> ArenaGeometry {
        let size = scenario.arena.size;
        let (w, h) = (size.width, size.height);
        let t = OUTER_WALL_CM;
        // Left, right, bottom, top.
        let outer = [
            ((-t, -t), (0.0, h + t)),
            ((w, -t), (w + t, h + t)),
            ((0.0, -t), (w, 0.0)),
            ((0.0, h), (w, h + t)),
        ];
        let mut obstacles: Vec<Obstacle> = outer
            .iter()
            .map(|&(min, max)| Obstacle {
                outer: true,
                ..Obstacle::aabb(min, max)
            })
            .collect();
        for w in &scenario.arena.walls {
            obstacles.push(Obstacle::segment(
                (w.from[0], w.from[1]),
                (w.to[0], w.to[1]),
                scenario.wall_thickness(w),
            ));
        }
        for b in &scenario.arena.boxes {
            obstacles.push(Obstacle::aabb((b.min[0], b.min[1]), (b.max[0], b.max[1])));
        }
        ArenaGeometry { size, obstacles }
    }

    /// Distance from `p` to the nearest wall.
    pub fn clearance(&self, p: P2) -> f64 {
        self.obstacles
            .iter()
            .map(|o| o.distance(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// Distance from segment `a`–`b` to the nearest wall.
    pub fn segment_clearance(&self, a: P2, b: P2) -> f64 {
        self.obstacles
            .iter()
            .map(|o| o.segment_distance(a, b))
            .fold(f64::INFINITY, f64::min)
    }

    /// The narrowest gap between two walls that do not touch, cm: the
    /// tightest passage a robot may have to squeeze through.
    ///
    /// Sweep and prune: walls sorted by the left edge of their bounding
    /// boxes; a pair whose boxes are farther apart (in x or y) than the
    /// best gap so far cannot beat it. The same pairs' distances as a test
    /// of every pair, each computed as that test did (lower index first),
    /// so the same minimum — in about linear time for walls spread over
    /// the arena instead of quadratic.
    pub fn narrowest_gap(&self) -> Option<f64> {
        // Pruning keeps pairs up to this far past the best: a distance
        // rounded below its box gap is still compared.
        const SLACK: f64 = 1e-9;
        let boxes: Vec<[f64; 4]> = self.obstacles.iter().map(Obstacle::bounds).collect();
        let mut order: Vec<usize> = (0..boxes.len()).collect();
        order.sort_by(|&a, &b| boxes[a][0].total_cmp(&boxes[b][0]).then(a.cmp(&b)));
        let mut best: Option<f64> = None;
        for (k, &i) in order.iter().enumerate() {
            for &j in &order[k + 1..] {
                let bound = best.unwrap_or(f64::INFINITY) + SLACK;
                let (bi, bj) = (&boxes[i], &boxes[j]);
                if bj[0] - bi[2] > bound {
                    break;
                }
                if (bj[1] - bi[3]).max(bi[1] - bj[3]) > bound {
                    continue;
                }
                let (a, b) = (i.min(j), i.max(j));
                let d = self.obstacles[a].obstacle_distance(&self.obstacles[b]);
                if d > 1e-9 {
                    best = Some(best.map_or(d, |x| x.min(d)));
                }
            }
        }
        best
    }
}

fn dot(a: P2, b: P2) -> f64 {
    a.0 * b.0 + a.1 * b.1
}

fn sub(a: P2, b: P2) -> P2 {
    (a.0 - b.0, a.1 - b.1)
}

fn cross(a: P2, b: P2) -> f64 {
    a.0 * b.1 - a.1 * b.0
}

/// Distance from point `p` to segment `a`–`b`.
pub fn point_segment_distance(p: P2, a: P2, b: P2) -> f64 {
    let ab = sub(b, a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = (a.0 + t * ab.0, a.1 + t * ab.1);
    (p.0 - q.0).hypot(p.1 - q.1)
}

/// True when segments `a`–`b` and `c`–`d` cross properly (touching and
/// collinear overlaps are found by the endpoint distances instead).
fn segments_cross(a: P2, b: P2, c: P2, d: P2) -> bool {
    let d1 = cross(sub(b, a), sub(c, a));
    let d2 = cross(sub(b, a), sub(d, a));
    let d3 = cross(sub(d, c), sub(a, c));
    let d4 = cross(sub(d, c), sub(b, c));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Distance between segments `a`–`b` and `c`–`d`.
pub fn segment_segment_distance(a: P2, b: P2, c: P2, d: P2) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_obstacle_has_square_caps() {
        let o = Obstacle::segment((0.0, 0.0), (10.0, 0.0), 2.0);
        assert!((o.distance((-1.0, 0.0))).abs() < 1e-12);
        assert!((o.distance((-2.0, 0.0)) - 1.0).abs() < 1e-12);
        assert!((o.distance((5.0, 4.0)) - 3.0).abs() < 1e-12);
        assert!(o.contains((5.0, 0.5)));
    }

    #[test]
    fn the_narrowest_gap_is_the_minimum_over_every_pair() {
        use rand::{Rng as _, SeedableRng};
        let mut rng = swarm_ppl_shared::rng::Rng::seed_from_u64(11);
        for case in 0..30 {
            let size = 300.0;
            let mut obstacles = Vec::new();
            for _ in 0..rng.random_range(0..60) {
                let mut p = || (rng.random_range(0.0..size), rng.random_range(0.0..size));
                let (a, b) = (p(), p());
                obstacles.push(if case % 2 == 0 {
                    Obstacle::segment(a, b, 2.0)
                } else {
                    Obstacle::aabb((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1)))
                });
            }
            let arena = ArenaGeometry {
                size: ArenaSize::square(size),
                obstacles,
            };
            let mut every_pair: Option<f64> = None;
            for (i, a) in arena.obstacles.iter().enumerate() {
                for b in &arena.obstacles[i + 1..] {
                    let d = a.obstacle_distance(b);
                    if d > 1e-9 {
                        every_pair = Some(every_pair.map_or(d, |x| x.min(d)));
                    }
                }
            }
            assert_eq!(arena.narrowest_gap(), every_pair, "case {case}");
        }
    }

    #[test]
    fn segment_distances() {
        assert_eq!(
            segment_segment_distance((0.0, 0.0), (2.0, 2.0), (0.0, 2.0), (2.0, 0.0)),
            0.0
        );
        let d = segment_segment_distance((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0));
        assert!((d - 1.0).abs() < 1e-12);
        let o = Obstacle::aabb((0.0, 0.0), (1.0, 1.0));
        assert!((o.segment_distance((-1.0, 3.0), (2.0, 3.0)) - 2.0).abs() < 1e-12);
        assert_eq!(o.segment_distance((-1.0, 0.5), (2.0, 0.5)), 0.0);
    }
}
