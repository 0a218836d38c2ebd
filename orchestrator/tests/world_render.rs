//! `render`: pictures of every scenario, of the oracle and wall follower,
//! and of a run's best archived policies replayed.

use orchestrator::commands::render::{render, RenderArgs};
use orchestrator::results::{Archived, RunInfo};
use orchestrator::world::replay::replay_policy;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::policy::random_theta;
use swarm_ppl_shared::rng::{derive_seed, stream, Role};
use swarm_ppl_shared::scenario::{parse, TWO_ROBOT_TOML};

fn args(file: Option<PathBuf>, run: Option<PathBuf>, output: PathBuf) -> RenderArgs {
    RenderArgs {
        file,
        run,
        final_policy: false,
        call: None,
        output,
        robots: None,
        oracle: false,
        wall_follower: false,
        width: Some(400),
        gif: false,
        lane: None,
        frames: None,
        read: Default::default(),
    }
}

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(name)
}

fn polylines(svg: &Path) -> usize {
    std::fs::read_to_string(svg)
        .unwrap()
        .matches("<polyline")
        .count()
}

#[test]
fn every_scenario_renders_to_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["maze.toml", "two-robot.toml", "swarm.toml"] {
        for ext in ["svg", "png"] {
            let out = dir.path().join(format!("{name}.{ext}"));
            render(args(Some(scenario_path(name)), None, out.clone())).unwrap();
            let bytes = std::fs::read(&out).unwrap();
            match ext {
                "svg" => assert!(String::from_utf8_lossy(&bytes).contains("<svg")),
                _ => assert_eq!(&bytes[1..4], b"PNG"),
            }
        }
    }
}

#[test]
fn maze_paths_are_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain.svg");
    render(args(Some(scenario_path("maze.toml")), None, plain.clone())).unwrap();
    let with = dir.path().join("paths.svg");
    let mut a = args(Some(scenario_path("maze.toml")), None, with.clone());
    a.oracle = true;
    a.wall_follower = true;
    render(a).unwrap();
    assert_eq!(polylines(&with), polylines(&plain) + 2);
}

#[test]
fn a_run_of_two_robots_replays_its_best_policy() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    std::fs::create_dir(&run).unwrap();
    let seed = 31;
    let s = parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap();
    RunInfo::new(seed, "ppl-bvr", 5, &s.name, TWO_ROBOT_TOML, s.robots)
        .write(&run)
        .unwrap();
    let mut lines = String::new();
    for call in 0..5u64 {
        let theta = random_theta(&mut stream(call, Role::Init, 0));
        let episode = 100 + call;
        let replayed = replay_policy(&s, &theta, derive_seed(seed, Role::Starts, episode)).unwrap();
        let shown = Archived {
            call: call as usize + 1,
            theta,
            episode,
            mu: Vec::new(),
            outcome: replayed.outcome,
            true_return: replayed.outcome.true_return(),
        };
        lines.push_str(&format!("{}\n", serde_json::to_string(&shown).unwrap()));
    }
    std::fs::write(run.join("archive.jsonl"), lines).unwrap();
    let plain = dir.path().join("plain.svg");
    render(args(
        Some(scenario_path("two-robot.toml")),
        None,
        plain.clone(),
    ))
    .unwrap();
    let out = dir.path().join("run.svg");
    render(args(None, Some(run.clone()), out.clone())).unwrap();
    // With several robots only the best policy is replayed (three
    // policies' six overlapping paths cluttered it, issue 26): 1 × 2 robots.
    assert_eq!(polylines(&out), polylines(&plain) + 2);
    // A malformed archive line is an error naming the file and line.
    std::fs::write(run.join("archive.jsonl"), "{\"call\": 1}\n").unwrap();
    let e = render(args(None, Some(run), out)).unwrap_err();
    let m = format!("{e:#}");
    assert!(m.contains("archive.jsonl:1:"), "{m}");
}

#[test]
fn unknown_format_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let e = render(args(
        Some(scenario_path("maze.toml")),
        None,
        dir.path().join("x.jpg"),
    ))
    .unwrap_err();
    assert!(
        e.to_string().contains("accepted extensions .svg and .png"),
        "{e}"
    );
}
