//! `swarm-ppl scenario check FILE`: parse and check a scenario, build its
//! world, and print one JSON object describing it (with the oracle for a
//! maze).

use crate::runner::load_scenario;
use crate::world::arena::ArenaGeometry;
use crate::world::oracle::maze_oracle;
use crate::world::wall_follower::WallFollower;
use crate::world::{run_episode, World};
use anyhow::Context;
use serde_json::{json, Value};
use std::path::PathBuf;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::limits;
use swarm_ppl_shared::scenario::{RobotScenario, Task};

/// Arguments of `scenario check`.
#[derive(Debug, Clone, clap::Args)]
pub struct ScenarioCheckArgs {
    /// The scenario TOML file (or an embedded scenario's name).
    pub file: PathBuf,
    /// Override the number of robots (swarm: 2..=64).
    #[arg(long)]
    pub robots: Option<usize>,
    /// Scenario overrides, checked like `run` checks them.
    #[command(flatten)]
    pub sets: crate::flags::SetFlags,
}

/// The JSON summary of `scenario` (what `scenario check` prints).
pub fn summary(scenario: &RobotScenario) -> anyhow::Result<Value> {
    // Building the world checks the start poses.
    let world = World::new(scenario, scenario.lanes)?;
    let arena = ArenaGeometry::new(scenario);
    let mut out = json!({
        "name": scenario.name,
        "task": scenario.task.name(),
        "robots": world.robots(),
        "horizon": world.horizon(),
        "lanes": world.lanes(),
        "arena_cm": scenario.arena.size,
        "walls": scenario.arena.walls.len(),
        "boxes": scenario.arena.boxes.len(),
        "narrowest_gap_cm": arena.narrowest_gap().map(round2),
        "radius_cm": scenario.robot.radius,
        "v_max": scenario.robot.v_max,
        "omega_max": scenario.robot.omega_max,
        "ir_range_cm": scenario.robot.ir.range,
        "ir_headings_deg": scenario.robot.ir.headings_deg,
        "starts": scenario.starts.mode,
        "tile_cm": scenario.tiles.size,
        "proximity_cm": scenario.tiles.proximity,
        "generations": scenario.learning.generations,
        "learning": scenario.learning,
    });
    if scenario.task == Task::Maze {
        let fields = out.as_object_mut().context("summary is an object")?;
        if arena.obstacles.len() > limits::ORACLE_OBSTACLES {
            // Too many walls for the oracle (about cubic): say so, and
            // skip the wall follower with it (a maze this full is a test).
            fields.insert(
                "oracle_skipped".into(),
                json!(format!(
                    "{} walls and boxes (outer ones included), above the {} the oracle is computed for",
                    arena.obstacles.len(),
                    limits::ORACLE_OBSTACLES
                )),
            );
            return Ok(out);
        }
        let oracle = maze_oracle(scenario)?;
        let follower = WallFollower::default();
        let replay = run_episode(scenario, 0, |s, m| follower.control(s, m))?;
        let arrival = match replay.outcome {
            Outcome::Reach { arrival, .. } => arrival,
            Outcome::Tiles { .. } => None,
        };
        fields.insert(
            "oracle_steps".into(),
            json!(oracle.steps(scenario.robot.v_max)),
        );
        fields.insert("oracle_path_cm".into(), json!(round2(oracle.length_cm)));
        fields.insert("oracle_arrival_cm".into(), json!(round2(oracle.arrival_cm)));
        fields.insert("wall_follower_arrival".into(), json!(arrival));
        fields.insert(
            "wall_follower_min_distance_cm".into(),
            json!(round2(match replay.outcome {
                Outcome::Reach { min_distance, .. } => min_distance,
                Outcome::Tiles { .. } => f64::NAN,
            })),
        );
    }
    Ok(out)
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// `scenario check`: print the summary as one JSON line.
pub fn check(args: ScenarioCheckArgs) -> anyhow::Result<()> {
    // The same loading as `run`, so both accept and refuse the same files.
    let scenario = load_scenario(Some(&args.file), args.robots, &args.sets.set)?.scenario;
    let out = summary(&scenario)
        .with_context(|| format!("{}: the scenario does not build", args.file.display()))?;
    crate::stdout::line(serde_json::to_string(&out)?)?;
    Ok(())
}
