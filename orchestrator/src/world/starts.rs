//! Start poses of an episode (DESIGN §6, §9): fixed for the maze; for the
//! exploration tasks distinct uniform random collision-free positions and
//! uniform headings drawn from a ChaCha stream seeded with the lane's seed.

use super::arena::ArenaGeometry;
use rand::{Rng as _, SeedableRng};
use swarm_ppl_shared::rng::Rng;
use swarm_ppl_shared::scenario::{RobotScenario, StartMode};
use swarm_ppl_shared::{Error, Result};

/// Attempts per robot before random placement gives up.
const MAX_ATTEMPTS: usize = 100_000;

/// A pose: x cm, y cm, heading rad.
pub type Pose = (f64, f64, f64);

/// The start poses of `robots` robots for an episode with `seed`, into `out`.
///
/// Random mode draws, per robot in order, x uniform in `[r + c, width − r −
/// c]` then y in `[r + c, height − r − c]` (r the radius, c
/// `starts.clearance`) until the
/// disc keeps a gap ≥ c to every wall and every robot placed before, then a
/// heading uniform in [−π, π).
pub fn start_poses(
    scenario: &RobotScenario,
    arena: &ArenaGeometry,
    robots: usize,
    seed: u64,
    out: &mut Vec<Pose>,
) -> Result<()> {
    out.clear();
    let r = scenario.robot.radius;
    match scenario.starts.mode {
        StartMode::Fixed => {
            out.extend(
                scenario
                    .starts
                    .poses
                    .iter()
                    .take(robots)
                    .map(|p| (p[0], p[1], p[2])),
            );
            for (i, p) in out.iter().enumerate() {
                let gap = arena.clearance((p.0, p.1)) - r;
                if gap < 0.0 {
                    return Err(Error::input(format!(
                        "starts.poses[{i}]: the robot at ({}, {}) overlaps a wall by {:.3} cm",
                        p.0, p.1, -gap
                    ))
                    .with_hint("move the start pose away from the walls"));
                }
            }
            Ok(())
        }
        StartMode::Random | StartMode::RandomPerRun => {
            let c = scenario.starts.clearance;
            let (lo, x_hi, y_hi) = (r + c, arena.size.width - r - c, arena.size.height - r - c);
            let mut rng = Rng::seed_from_u64(seed);
            for i in 0..robots {
                let mut placed = false;
                for _ in 0..MAX_ATTEMPTS {
                    let (x, y) = (rng.random_range(lo..x_hi), rng.random_range(lo..y_hi));
                    let free_of_walls = arena.clearance((x, y)) >= r + c;
                    let free_of_robots =
                        out.iter().all(|q| (q.0 - x).hypot(q.1 - y) >= 2.0 * r + c);
                    if free_of_walls && free_of_robots {
                        let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                        out.push((x, y, heading));
                        placed = true;
                        break;
                    }
                }
                if !placed {
                    return Err(Error::input(format!(
                        "starts: no free place for robot {i} of {robots} after {MAX_ATTEMPTS} random draws"
                    ))
                    .with_hint("use fewer robots, a smaller starts.clearance or fewer walls"));
                }
            }
            Ok(())
        }
    }
}
