//! The orchestrator of swarm-ppl: hosts the physics world, steps it, feeds
//! the agents their sensors and applies their motors, runs the ES, plays
//! the expert and fits the RankSVM.

pub mod transport;

/// Subcommands' logic (wired into main.rs by the lead).
pub mod commands {
    pub mod rank;
}
