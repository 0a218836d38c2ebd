//! What a `render` picture shows — the scenario, the tracks, the counted
//! tiles — built by `mod.rs` and drawn by `draw.rs` and `gif.rs`.

use crate::world::arena::P2;
use swarm_ppl_shared::scenario::RobotScenario;

/// A set of paths drawn in one colour, with its legend.
#[derive(Debug, Clone)]
pub(super) struct Track {
    pub(super) label: String,
    pub(super) paths: Vec<Vec<P2>>,
    /// Thin, dashed-looking reference (oracle) rather than a trajectory.
    pub(super) reference: bool,
}

/// Everything a picture shows.
#[derive(Debug, Clone)]
pub(super) struct Scene {
    pub(super) scenario: RobotScenario,
    pub(super) title: String,
    pub(super) tracks: Vec<Track>,
    /// Tiles counted in the best replay (exploration tasks).
    pub(super) counted: Vec<bool>,
    /// A frame of a replay in motion: the paths end where the robots are
    /// now, drawn as discs, not as end crosses.
    pub(super) moving: bool,
}
