//! What the page draws: the arena, and each shown demonstration replayed
//! from its policy and episode seed (the very episode whose outcome the
//! expert judges — replayed alone in a one-lane world, which gives the same
//! poses as its lane of the learning world).

use crate::world::replay::{replay_policy, Replay};
use anyhow::Result;
use serde_json::{json, Value};
use std::collections::HashMap;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::scenario::{RobotScenario, Task};
use swarm_ppl_shared::teacher::{Protocol, Shown};

/// What "better" means for `task`, as the page tells the person: what the
/// task's scripted expert prefers (`swarm_ppl_shared::expert::Expert::compare`),
/// so a person who follows it teaches the same thing. The one home of this
/// text; a new task does not compile until it has one.
pub fn better_means(task: Task) -> &'static str {
    match task {
        Task::Maze => {
            "better = reaches the goal (green disc) sooner; when neither reaches it, \
             comes closer to it at its closest"
        }
        Task::TwoRobot => {
            "better = explores more tiles together: a tile counts (shaded) only when a \
             robot enters it while near the other robot"
        }
        Task::Swarm => {
            "better = explores more tiles together: a tile counts (shaded) only when a \
             robot enters it while near another robot"
        }
    }
}

/// The run's settings as the page shows them, in one place: scenario, task,
/// robots, protocol, the selection rule (`learning.selection`), what
/// "better" means, and where the results go.
pub fn settings(scenario: &RobotScenario, protocol: Protocol, results: &std::path::Path) -> Value {
    json!({
        "scenario": scenario.name,
        "task": scenario.task.name(),
        "robots": scenario.robots,
        "protocol": protocol.name(),
        "selection": scenario.learning.selection.name(),
        "better": better_means(scenario.task),
        "results": results.display().to_string(),
    })
}

/// The arena as the page draws it (cm).
pub fn arena(scenario: &RobotScenario) -> Value {
    json!({
        "name": scenario.name,
        "task": scenario.task.name(),
        "size": scenario.arena.size,
        "wall_thickness": scenario.arena.wall_thickness,
        "walls": scenario.arena.walls,
        "boxes": scenario.arena.boxes,
        "goal": scenario.goal,
        "tile_size": scenario.tiles.size,
        "robot_radius": scenario.robot.radius,
        "horizon": scenario.horizon,
    })
}

/// Replays shown demonstrations, each once.
pub struct Replayer {
    scenario: RobotScenario,
    seed: u64,
    cache: HashMap<usize, Value>,
}

impl Replayer {
    /// Replays of `scenario`'s episodes under run seed `seed`.
    pub fn new(scenario: RobotScenario, seed: u64) -> Replayer {
        Replayer {
            scenario,
            seed,
            cache: HashMap::new(),
        }
    }

    /// The scenario.
    pub fn scenario(&self) -> &RobotScenario {
        &self.scenario
    }

    /// Replay `shown` (the episode seed its demonstration used).
    pub fn replay(&self, shown: &Shown<'_>) -> Result<Replay> {
        let episode_seed = self
            .scenario
            .starts
            .mode
            .episode_seed(self.seed, shown.episode);
        Ok(replay_policy(&self.scenario, shown.theta, episode_seed)?)
    }

    /// The page's view of `shown`: paths per robot (cm, 0.1 cm), counted
    /// tiles, its outcome, and whether the replay gave that outcome.
    pub fn view(&mut self, shown: &Shown<'_>) -> Result<Value> {
        if let Some(v) = self.cache.get(&shown.call) {
            return Ok(v.clone());
        }
        let replay = self.replay(shown)?;
        let matches = replay.outcome == shown.outcome;
        if !matches {
            tracing::warn!(
                call = shown.call,
                recorded = ?shown.outcome,
                replayed = ?replay.outcome,
                "the replay of this demonstration differs from what the expert judged"
            );
        }
        let paths: Vec<Vec<[f64; 2]>> = replay
            .paths
            .iter()
            .map(|p| p.iter().map(|&(x, y)| [round1(x), round1(y)]).collect())
            .collect();
        let view = json!({
            "call": shown.call,
            "episode": shown.episode,
            "outcome": shown.outcome,
            "describe": shown.outcome.to_string(),
            "replay_matches": matches,
            "replayed_outcome": replay.outcome,
            "paths": paths,
            "counted_tiles": counted_tiles(&self.scenario, &replay),
        });
        self.cache.insert(shown.call, view.clone());
        Ok(view)
    }
}

fn round1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// Indices (row · cols + col, [`crate::world::tiles::Tiling`]) of the tiles the proximity rule counted
/// (exploration tasks; none for a single robot).
fn counted_tiles(scenario: &RobotScenario, replay: &Replay) -> Vec<usize> {
    if replay.paths.len() < 2 || !matches!(replay.outcome, Outcome::Tiles { .. }) {
        return Vec::new();
    }
    crate::world::tiles::counted_tiles(scenario, &replay.paths)
        .into_iter()
        .enumerate()
        .filter_map(|(i, counted)| counted.then_some(i))
        .collect()
}
