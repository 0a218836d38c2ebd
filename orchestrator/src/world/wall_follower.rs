//! A hand-written reactive controller that follows the wall on its right
//! using only the 8 IR readings (DESIGN §9: the maze must be solvable by a
//! reactive policy). It is a fixed rule (IR → o₁, o₂), like the learnt
//! policies: no memory, no position.

use swarm_ppl_shared::policy::{MOTORS, SENSORS};
use swarm_ppl_shared::scenario::IR_HEADINGS_DEG;

/// The index of the IR ray at `deg` in the scenarios' default order
/// ([`IR_HEADINGS_DEG`], the e-puck's), so the follower names its rays by
/// heading and the order has one home.
fn ray(deg: f64) -> usize {
    IR_HEADINGS_DEG
        .iter()
        .position(|&d| d == deg)
        .expect("the wall follower reads default IR headings only")
}

/// Gains and set points of the right-hand wall follower; every value is a
/// motor command in [−1, 1] or an IR reading in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallFollower {
    /// Reading of the −45° ray the follower holds (higher = closer).
    pub target: f64,
    /// Turn command per unit of reading error.
    pub gain: f64,
    /// A reading ahead (±15°, +45°) above this makes it turn left.
    pub front_limit: f64,
    /// (o₁, o₂) while a wall is ahead: a left turn, almost on the spot.
    pub corner: (f64, f64),
    /// (o₁, o₂) when only the rear-right ray sees the wall: it has just
    /// passed a wall's end and pivots right round it.
    pub pivot: (f64, f64),
    /// (o₁, o₂) when nothing is seen: open space.
    pub open: (f64, f64),
}

impl Default for WallFollower {
    fn default() -> Self {
        WallFollower {
            target: 0.3,
            gain: 3.0,
            front_limit: 0.05,
            corner: (0.6, 1.0),
            pivot: (0.3, -1.0),
            open: (1.0, 0.0),
        }
    }
}

impl WallFollower {
    /// Motor outputs (o₁, o₂) for IR readings `ir`.
    pub fn control(&self, ir: &[f64], out: &mut [f64]) {
        debug_assert_eq!(ir.len(), SENSORS);
        debug_assert_eq!(out.len(), MOTORS);
        // Headings in degrees, positive to the left.
        let [front_right, right_45, right, back_right, left_45, front_left] =
            [-15.0, -45.0, -90.0, -150.0, 45.0, 15.0].map(|deg| ir[ray(deg)]);
        let front = front_right.max(front_left).max(left_45);
        let side = right_45.max(right);
        let (v, w) = if front > self.front_limit {
            // Wall ahead: turn left.
            self.corner
        } else if side > 0.0 {
            // Hold the wall on the right at the set point.
            (1.0, (self.gain * (right_45 - self.target)).clamp(-1.0, 1.0))
        } else if back_right > 0.0 {
            self.pivot
        } else {
            self.open
        };
        out[0] = v;
        out[1] = w;
    }
}
