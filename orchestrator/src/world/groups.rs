//! Lane groups (DESIGN §10 pipelining): the world's lanes split into G
//! consecutive groups, each in a rapier world of its own, so one group can
//! be sensed and stepped while the agents compute another's motors.
//!
//! Lanes never touch (collision groups, IR rays see only the own lane), and
//! a lane's trajectory is bit-identical whether it runs alone or beside
//! other lanes (tests/world_lanes.rs), so splitting them changes no number.
//! Group g holds lanes `first(g)..first(g) + len(g)` of the batch; its
//! arrays are robot-major over its own lanes, like [`World::sense`].

use super::World;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::scenario::RobotScenario;
use swarm_ppl_shared::{Error, Result};

/// Most lane groups a world is split into (DESIGN §10: 2 pipelined); the
/// hot-path services buffer `MAX_LANE_GROUPS + 1` samples.
pub const MAX_LANE_GROUPS: usize = 2;

/// Lane groups a run uses when not told otherwise: 1, the plain lockstep
/// path. DESIGN §10's prototype gained 1.22–1.34× from 2 pipelined groups,
/// but on this code 2 groups measured slower than 1 in every `swarm-ppl
/// bench` column (1, 2 and 8 robots, quiet 2-core machine: G=2/G=1 between
/// 0.60 and 0.99; docs/PERFORMANCE.md), so the measurement decides; `bench`
/// keeps measuring both.
pub fn default_groups(_lanes: usize) -> usize {
    1
}

/// The lanes of a world, in G groups of their own rapier world each.
#[derive(Debug)]
pub struct LaneGroups {
    worlds: Vec<World>,
    lanes: usize,
    /// First lane of each group in the current batch, and one past the last.
    bounds: Vec<usize>,
}

impl LaneGroups {
    /// `lanes` lanes of `scenario` in `groups` groups (1..=2, at most one
    /// group per lane).
    pub fn new(scenario: &RobotScenario, lanes: usize, groups: usize) -> Result<Self> {
        if !(1..=MAX_LANE_GROUPS).contains(&groups) || groups > lanes.max(1) {
            return Err(Error::input(format!(
                "lane groups: {groups} for {lanes} lanes; accepted 1..={} and at most one per lane",
                MAX_LANE_GROUPS.min(lanes.max(1))
            ))
            .with_hint("use 1 group (no pipelining) or 2 groups with at least 2 lanes"));
        }
        let worlds = (0..groups)
            .map(|g| World::new(scenario, split(lanes, groups, g).1))
            .collect::<Result<Vec<_>>>()?;
        Ok(LaneGroups {
            worlds,
            lanes,
            bounds: vec![0; groups + 1],
        })
    }

    /// Split an existing world's scenario and lanes into `groups` groups.
    pub fn from_world(world: World, groups: usize) -> Result<Self> {
        if groups == 1 {
            let lanes = world.lanes();
            return Ok(LaneGroups {
                worlds: vec![world],
                lanes,
                bounds: vec![0; 2],
            });
        }
        LaneGroups::new(world.scenario(), world.lanes(), groups)
    }

    /// G.
    pub fn count(&self) -> usize {
        self.worlds.len()
    }

    /// Lane capacity over all groups.
    pub fn lanes(&self) -> usize {
        self.lanes
    }

    /// Robots per lane.
    pub fn robots(&self) -> usize {
        self.worlds[0].robots()
    }

    /// Episode length.
    pub fn horizon(&self) -> u32 {
        self.worlds[0].horizon()
    }

    /// The scenario.
    pub fn scenario(&self) -> &RobotScenario {
        self.worlds[0].scenario()
    }

    /// Start a batch of `seeds.len()` ≤ lanes episodes, split over the
    /// groups as [`split`] says (a group may be left empty by a short
    /// batch).
    pub fn reset(&mut self, seeds: &[u64]) -> Result<()> {
        let g = self.worlds.len();
        for (i, world) in self.worlds.iter_mut().enumerate() {
            let (first, len) = split(seeds.len(), g, i);
            self.bounds[i] = first;
            world.try_reset(&seeds[first..first + len])?;
        }
        self.bounds[g] = seeds.len();
        Ok(())
    }

    /// First lane and lane count of group `g` in the current batch.
    pub fn range(&self, g: usize) -> (usize, usize) {
        (self.bounds[g], self.bounds[g + 1] - self.bounds[g])
    }

    /// Group `g`'s world.
    pub fn world(&self, g: usize) -> &World {
        &self.worlds[g]
    }

    /// Group `g`'s world, to sense or step it.
    pub fn world_mut(&mut self, g: usize) -> &mut World {
        &mut self.worlds[g]
    }

    /// What the expert sees of batch lane `lane`.
    pub fn outcome(&self, lane: usize) -> Outcome {
        let g = (0..self.worlds.len())
            .find(|&g| lane < self.bounds[g + 1])
            .expect("lane of the current batch");
        self.worlds[g].outcome(lane - self.bounds[g])
    }
}

/// First lane and lane count of group `g` of `lanes` lanes in `groups`
/// groups: the first `lanes % groups` groups get one lane more.
pub fn split(lanes: usize, groups: usize, g: usize) -> (usize, usize) {
    let (base, extra) = (lanes / groups, lanes % groups);
    let len = base + usize::from(g < extra);
    let first = g * base + g.min(extra);
    (first, len)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_cover_every_lane_once() {
        for lanes in 0..20 {
            for groups in 1..=2 {
                let mut next = 0;
                for g in 0..groups {
                    let (first, len) = split(lanes, groups, g);
                    assert_eq!(first, next);
                    next += len;
                }
                assert_eq!(next, lanes);
            }
        }
        assert_eq!(split(7, 2, 0), (0, 4));
        assert_eq!(split(7, 2, 1), (4, 3));
    }
}
