//! [`StepWorld`]: what the step loop asks of a world, so that one loop
//! ([`super::WorldDemonstrator`]'s) drives both the physics world
//! ([`LaneGroups`] of rapier worlds) and the transport tests' fake world
//! (`test_support::synthetic::FakeWorld`).
//!
//! The loop is generic over it (static dispatch): the production loop
//! compiles to the same calls into [`LaneGroups`] as before the trait.

use crate::world::groups::LaneGroups;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::scenario::StartMode;
use swarm_ppl_shared::Result;

/// A world of lanes (independent episodes) in G lane groups, each sensed
/// and stepped on its own (DESIGN §10 pipelining). A group's arrays are
/// robot-major over its own lanes: lane l of robot r at
/// `(r * lanes_in_group + l) * width`, as [`crate::transport::Agents`]
/// takes them.
pub trait StepWorld {
    /// Robots per lane.
    fn robots(&self) -> usize;

    /// Lane capacity over all groups: the most candidates per batch.
    fn lanes(&self) -> usize;

    /// Steps per episode (H).
    fn horizon(&self) -> u32;

    /// Lane groups G (1: the plain lockstep loop).
    fn groups(&self) -> usize;

    /// Start a batch of `seeds.len()` ≤ [`StepWorld::lanes`] episodes, lane
    /// l from `seeds[l]`, split over the groups (a short batch may leave a
    /// group empty).
    fn reset(&mut self, seeds: &[u64]) -> Result<()>;

    /// First lane and lane count of group `g` in the current batch.
    fn range(&self, g: usize) -> (usize, usize);

    /// Sensors of group `g`, 8 per robot and lane.
    fn sense(&mut self, g: usize, out: &mut [f64]);

    /// Apply group `g`'s motors (2 per robot and lane) and advance it one
    /// step.
    fn step(&mut self, g: usize, motors: &[f64]);

    /// What the expert sees of batch lane `lane`'s episode so far.
    fn outcome(&self, lane: usize) -> Outcome;

    /// How the scenario starts its episodes, which decides the seed each
    /// episode's lane is reset with ([`StartMode::episode_seed`]). Default:
    /// a seed per episode (the fake worlds of the tests).
    fn start_mode(&self) -> StartMode {
        StartMode::Random
    }
}

impl StepWorld for LaneGroups {
    fn robots(&self) -> usize {
        LaneGroups::robots(self)
    }

    fn lanes(&self) -> usize {
        LaneGroups::lanes(self)
    }

    fn horizon(&self) -> u32 {
        LaneGroups::horizon(self)
    }

    fn groups(&self) -> usize {
        self.count()
    }

    fn reset(&mut self, seeds: &[u64]) -> Result<()> {
        LaneGroups::reset(self, seeds)
    }

    fn range(&self, g: usize) -> (usize, usize) {
        LaneGroups::range(self, g)
    }

    #[inline]
    fn sense(&mut self, g: usize, out: &mut [f64]) {
        self.world_mut(g).sense(out);
    }

    #[inline]
    fn step(&mut self, g: usize, motors: &[f64]) {
        self.world_mut(g).step(motors);
    }

    fn outcome(&self, lane: usize) -> Outcome {
        LaneGroups::outcome(self, lane)
    }

    fn start_mode(&self) -> StartMode {
        self.scenario().starts.mode
    }
}
