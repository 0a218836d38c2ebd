//! The orchestrator of swarm-ppl: hosts the physics world, steps it, feeds
//! the agents their sensors and applies their motors, runs the ES, plays
//! the expert and fits the RankSVM.

pub mod transport;
pub mod world;

/// The subcommands' implementations (the CLI in main.rs wires them).
pub mod commands {
    pub mod render;
    pub mod scenario;
}
