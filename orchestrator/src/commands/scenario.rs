//! `swarm-ppl scenario check FILE`: parse and check a scenario, build its
//! world, and print one JSON object describing it (with the oracle for a
//! maze). `swarm-ppl scenario list`: the embedded scenarios and those in
//! a directory, each with its task, robots and the one-line `description`
//! of its own file (the one home of that text).

use crate::runner::scenario::parse_with_robots;
use crate::runner::{embedded_names, embedded_text, load_scenario};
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

/// Arguments of `scenario list`.
#[derive(Debug, Clone, clap::Args)]
pub struct ScenarioListArgs {
    /// The directory of scenario files listed after the embedded ones
    /// (absent: only the embedded ones).
    #[arg(long, default_value = "scenarios")]
    pub dir: PathBuf,
}

/// One scenario of the list: where it is and what it says of itself.
struct Listed {
    /// `embedded` or the file's path.
    source: String,
    /// Its name (the `name` field), or the file's stem when it does not parse.
    name: String,
    /// Task, robots and description, or why the file does not parse.
    parsed: Result<RobotScenario, String>,
}

impl Listed {
    fn json(&self) -> Value {
        match &self.parsed {
            Ok(s) => json!({
                "name": self.name,
                "source": self.source,
                "task": s.task.name(),
                "robots": s.robots,
                "description": s.description,
            }),
            Err(e) => json!({ "name": self.name, "source": self.source, "error": e }),
        }
    }

    fn person(&self) -> String {
        match &self.parsed {
            Ok(s) => format!(
                "{:<13} {:<9} {:>2}  {:<26} {}",
                self.name,
                s.task.name(),
                s.robots,
                self.source,
                s.description
            ),
            Err(e) => format!(
                "{:<13} {:<9} {:>2}  {:<26} does not parse: {e}",
                self.name, "-", "-", self.source
            ),
        }
    }
}

/// The embedded scenarios, then every `*.toml` in `dir` (by file name).
fn listed(dir: &std::path::Path) -> anyhow::Result<Vec<Listed>> {
    let mut all = Vec::new();
    for name in embedded_names() {
        let text = embedded_text(name).context("an embedded name has its text")?;
        let origin = format!("<embedded {name}.toml>");
        all.push(Listed {
            source: "embedded".into(),
            name: name.to_string(),
            parsed: parse_with_robots(text, &origin, None).map_err(|e| e.to_string()),
        });
    }
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(all),
        Err(e) => return Err(anyhow::Error::new(e).context(format!("listing {}", dir.display()))),
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()
        .with_context(|| format!("listing {}", dir.display()))?;
    files.retain(|p| p.extension().is_some_and(|x| x == "toml"));
    files.sort();
    for path in files {
        let parsed = load_scenario(Some(&path), None, &[])
            .map(|l| l.scenario)
            .map_err(|e| e.to_string());
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        all.push(Listed {
            name: parsed
                .as_ref()
                .map(|s| s.name.clone())
                .ok()
                .or(stem)
                .unwrap_or_default(),
            source: path.display().to_string(),
            parsed,
        });
    }
    Ok(all)
}

/// `scenario list`: one JSON line per scenario for a script, a table for a
/// person.
pub fn list(args: &ScenarioListArgs) -> anyhow::Result<()> {
    let all = listed(&args.dir)?;
    match crate::stdout::reader() {
        crate::stdout::Reader::Script => {
            for one in &all {
                crate::stdout::line(one.json())?;
            }
        }
        crate::stdout::Reader::Person => {
            crate::stdout::line(format!(
                "{:<13} {:<9} {:>2}  {:<26} description",
                "name", "task", "N", "source"
            ))?;
            for one in &all {
                crate::stdout::line(one.person())?;
            }
            crate::stdout::line("next: swarm-ppl run NAME (an embedded name) or swarm-ppl run FILE; swarm-ppl scenario check NAME|FILE for the details")?;
        }
    }
    Ok(())
}
