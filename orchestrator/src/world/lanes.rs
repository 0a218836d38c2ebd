//! Keeping lanes apart in one rapier world (DESIGN §10): lane l owns
//! collision-group bit l. Walls belong to every group, so every lane sees
//! them; a robot of lane l belongs to and filters on bit l only, so robots
//! of one lane collide with each other and the walls, never with another
//! lane's robots. The IR rays ([`super::ir`]) look at their own lane's
//! robots only; cast through rapier with the lane's groups (the cross-check)
//! they see the same.

use rapier2d::prelude::{Group, InteractionGroups, InteractionTestMode};
use swarm_ppl_shared::limits::WORLD_LANES;

/// Groups of the walls: members of every lane, interacting with every lane.
pub fn wall_groups() -> InteractionGroups {
    InteractionGroups::new(Group::ALL, Group::ALL, InteractionTestMode::And)
}

/// Groups of lane `lane`'s robots and of its IR rays.
pub fn lane_groups(lane: usize) -> InteractionGroups {
    assert!(
        lane < WORLD_LANES,
        "lane {lane} exceeds the {WORLD_LANES} group bits"
    );
    let bit = Group::from_bits_retain(1 << lane);
    InteractionGroups::new(bit, bit, InteractionTestMode::And)
}
