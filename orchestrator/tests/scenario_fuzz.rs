//! Generated scenario files, valid and not: what `scenario check` does with
//! them (parse, validate, build the world, summarise) never panics or
//! aborts, and what it refuses it refuses with an error naming a field; a
//! few of them through the binary's `run --queries 1` either run or fail
//! with an error naming a field.
//!
//! Before the bounds of issue 16 this found the start sampler's panic on
//! random starts with no room (arena 100, clearance 50: "cannot sample
//! empty range").

use orchestrator::commands::scenario::summary;
use orchestrator::runner::{overrides, Override};
use proptest::prelude::*;
use std::path::Path;
use std::process::Command;
use swarm_ppl_shared::scenario::{parse, MAZE_TOML, MEDIUM_MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};

/// Fields a generated file changes, with the values tried (in range, at
/// the edges, past them, of the wrong type).
const FIELDS: &[(&str, &[&str])] = &[
    ("horizon", &["1", "20", "0", "-3", "100001", "\"x\""]),
    ("lanes", &["1", "16", "17", "0"]),
    ("robots", &["1", "2", "64", "65", "0"]),
    (
        "arena.size",
        &[
            "10",
            "100",
            "253",
            "9.99",
            "1e9",
            "nan",
            "[380.0, 172.0]",
            "[300.0, 253.0]",
            "[253.0, 9.0]",
            "[100.0]",
        ],
    ),
    ("arena.wall_thickness", &["0.001", "2", "50", "0", "-1"]),
    ("robot.radius", &["0.5", "3.5", "49", "50", "0", "1e300"]),
    ("robot.v_max", &["0.01", "2", "2.01", "inf"]),
    ("robot.omega_max", &["0.2", "3.14", "4"]),
    ("robot.ir.range", &["0.1", "6", "100", "101"]),
    ("starts.clearance", &["0", "1", "45", "50", "51"]),
    ("starts.mode", &["\"random\"", "\"fixed\"", "\"other\""]),
    ("tiles.size", &["0.0001", "0.253", "1", "25", "253", "1e6"]),
    ("tiles.proximity", &["1", "100", "0", "-inf"]),
    ("learning.epsilon", &["0.45", "0", "-1", "nan", "1000"]),
    ("learning.generations", &["1", "0", "100001"]),
    ("learning.knn", &["1", "0", "10001"]),
    ("learning.es.lambda", &["1", "0"]),
    ("goal.radius", &["1", "0", "1e9"]),
    (
        "goal.center",
        &["[10.0, 10.0]", "[-1.0, 5.0]", "[1e9, 1e9]"],
    ),
];

/// A line wall (`box_ = false`) or a box from `a` to `b`, as TOML.
fn obstacle(box_: bool, a: (f64, f64), b: (f64, f64)) -> String {
    if box_ {
        let (lo, hi) = ((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1)));
        format!(
            "\n[[arena.boxes]]\nmin = [{:?}, {:?}]\nmax = [{:?}, {:?}]\n",
            lo.0, lo.1, hi.0, hi.1
        )
    } else {
        format!(
            "\n[[arena.walls]]\nfrom = [{:?}, {:?}]\nto = [{:?}, {:?}]\n",
            a.0, a.1, b.0, b.1
        )
    }
}

/// One generated scenario: a shipped one, short episodes, some fields
/// changed and some walls added.
#[derive(Debug, Clone)]
struct Generated {
    text: String,
    sets: Vec<String>,
}

fn generated() -> impl Strategy<Value = Generated> {
    let base = prop_oneof![Just(0usize), Just(1), Just(2), Just(3)];
    let sets = prop::collection::vec((0..FIELDS.len(), any::<prop::sample::Index>()), 0..4);
    let point = (-20.0f64..300.0, -20.0f64..300.0);
    let walls = prop::collection::vec((any::<bool>(), point.clone(), point), 0..12);
    (base, sets, walls).prop_map(|(base, sets, walls)| {
        let text = [MAZE_TOML, TWO_ROBOT_TOML, SWARM_TOML, MEDIUM_MAZE_TOML][base]
            .replace("horizon = 2000", "horizon = 30");
        let mut text = text;
        for (box_, a, b) in walls {
            text.push_str(&obstacle(box_, a, b));
        }
        let sets = sets
            .into_iter()
            .map(|(f, i)| {
                let (key, values) = FIELDS[f];
                format!("{key}={}", values[i.index(values.len())])
            })
            .collect();
        Generated { text, sets }
    })
}

/// What `scenario check` does, in process: `Ok` with the summary, or the
/// error's text.
fn check(g: &Generated) -> Result<(), String> {
    let sets: Vec<Override> = g
        .sets
        .iter()
        .map(|s| s.parse::<Override>())
        .collect::<Result<_, _>>()?;
    let text = overrides::apply(&g.text, "gen.toml", &sets).map_err(|e| e.to_string())?;
    let scenario = parse(&text, "gen.toml").map_err(|e| e.to_string())?;
    summary(&scenario).map(|_| ()).map_err(|e| format!("{e:#}"))
}

/// The top-level fields of a scenario: an error names one of them.
const TOP_FIELDS: &[&str] = &[
    "name",
    "task",
    "robots",
    "horizon",
    "lanes",
    "arena",
    "robot",
    "goal",
    "starts",
    "tiles",
    "learning",
    "expert",
    "(syntax)",
    "(document)",
];

fn names_a_field(message: &str) -> bool {
    TOP_FIELDS
        .iter()
        .any(|f| message.contains(&format!(": {f}")) || message.starts_with(&format!("{f}:")))
}

proptest! {
    // Each case builds a world (and, for a maze, runs the oracle and a
    // wall follower): a modest count keeps CI fast.
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn scenario_check_never_panics_and_names_the_field_it_refuses(g in generated()) {
        let outcome = std::panic::catch_unwind(|| check(&g));
        let outcome = outcome.map_err(|_| format!("panicked on {:?}\n{}", g.sets, g.text));
        if let Err(message) = outcome.unwrap() {
            prop_assert!(names_a_field(&message), "no field named: {message}\n{:?}", g.sets);
        }
    }
}

fn swarm_ppl() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
    cmd.env("RUST_LOG", "error");
    cmd
}

/// `run --queries 1` of `text` (local transport): exit status and stderr.
fn run_once(dir: &Path, name: &str, text: &str) -> (bool, String) {
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    let out = swarm_ppl()
        .args(["run", "--queries", "1", "--transport", "local", "--out"])
        .arg(dir.join(format!("out-{name}")))
        .arg(&file)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(1),
        "{name}: ended by {:?}: {stderr}",
        out.status
    );
    (out.status.success(), stderr)
}

#[test]
fn run_once_either_runs_or_names_a_field() {
    let dir = tempfile::tempdir().unwrap();
    let short = TWO_ROBOT_TOML
        .replace("horizon = 2000", "horizon = 20")
        .replace("generations = 5", "generations = 1");
    // Valid, with extra walls: runs.
    let mut walled = short.clone();
    for i in 0..20 {
        let x = 20.0 + 10.0 * i as f64;
        walled.push_str(&obstacle(false, (x, 220.0), (x + 5.0, 230.0)));
    }
    let (ok, stderr) = run_once(dir.path(), "walled.toml", &walled);
    assert!(ok, "{stderr}");
    // No room for random starts (the arena 100, clearance 50).
    let cramped = without_obstacles(&short)
        .replace("size = 253.0", "size = 100.0")
        .replace("clearance = 1.0", "clearance = 50.0");
    let (ok, stderr) = run_once(dir.path(), "cramped.toml", &cramped);
    assert!(!ok);
    assert!(
        stderr.contains("starts.clearance: 50 leaves no room"),
        "{stderr}"
    );
    // A tile far smaller than the arena allows (the abort).
    let tiny = short.replace("size = 25.0", "size = 0.0001");
    let (ok, stderr) = run_once(dir.path(), "tiny.toml", &tiny);
    assert!(!ok);
    assert!(
        stderr.contains("tiles.size: 0.0001 is out of range"),
        "{stderr}"
    );
    // No free place among the walls: the sampler's error, before the run.
    let mut full = short.replace("clearance = 1.0", "clearance = 40.0");
    full.push_str(&obstacle(true, (60.0, 60.0), (190.0, 190.0)));
    let (ok, stderr) = run_once(dir.path(), "full.toml", &full);
    assert!(!ok);
    assert!(stderr.contains("starts: no free place"), "{stderr}");
}

#[test]
fn a_maze_with_more_walls_than_the_oracle_takes_is_checked_without_it() {
    // Before: the oracle's visibility graph ran on (22 s at 200 walls,
    // about cubic: hours at the 10 000 walls the bound accepts).
    let mut text = MAZE_TOML.replace("horizon = 2000", "horizon = 30");
    for i in 0..150 {
        let (x, y) = (5.0 + (i % 15) as f64 * 3.0, 150.0 + (i / 15) as f64 * 3.0);
        text.push_str(&obstacle(false, (x, y), (x + 1.0, y)));
    }
    let scenario = parse(&text, "maze.toml").unwrap();
    let out = summary(&scenario).unwrap();
    let skipped = out["oracle_skipped"].as_str().unwrap();
    assert!(skipped.contains("above the 128"), "{skipped}");
    assert!(out.get("oracle_steps").is_none());
    let e = orchestrator::world::oracle::maze_oracle(&scenario).unwrap_err();
    assert!(
        e.message()
            .contains("walls and boxes (outer ones included)"),
        "{e}"
    );
}

/// `text` without its boxes and line walls.
fn without_obstacles(text: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with("[[arena.") {
            skipping = true;
        } else if line.starts_with('[') {
            skipping = false;
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}
