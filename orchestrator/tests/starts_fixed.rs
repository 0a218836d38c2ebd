//! Fixed starts for two robots (issue 12's study): the `--set` overrides
//! documented in scenarios/two-robot.toml and docs/SCENARIOS.md give the
//! commented alternative of the file, every episode starts from those
//! poses whatever its seed, and `run` and `sweep` take them.

mod common;

use common::{ok, repo_root, short_scenario};
use orchestrator::runner::{load_scenario, Override};
use orchestrator::world::World;
use swarm_ppl_shared::rng::{derive_seed, Role};
use swarm_ppl_shared::scenario::{parse, StartMode, TWO_ROBOT_TOML};

/// The poses, as the docs give them.
const POSES: [[f64; 3]; 2] = [[60.0, 126.5, 0.0], [193.0, 126.5, std::f64::consts::PI]];
const SET_MODE: &str = "starts.mode=fixed";
const SET_POSES: &str = "starts.poses=[[60.0,126.5,0.0],[193.0,126.5,3.141592653589793]]";

fn sets() -> Vec<Override> {
    [SET_MODE, SET_POSES].map(|s| s.parse().unwrap()).to_vec()
}

#[test]
fn the_overrides_give_the_files_commented_alternative() {
    let file = repo_root().join("scenarios/two-robot.toml");
    let loaded = load_scenario(Some(&file), None, &sets()).unwrap();
    let s = &loaded.scenario;
    assert_eq!(s.starts.mode, StartMode::Fixed);
    assert_eq!(s.starts.poses, POSES.to_vec());
    // The file's comment spells the same two lines: uncommented in place of
    // `mode = "random"`, they give the same scenario.
    let commented = [
        "# mode = \"fixed\"\n",
        "# poses = [[60.0, 126.5, 0.0], [193.0, 126.5, 3.141592653589793]]\n",
    ];
    for line in commented {
        assert!(TWO_ROBOT_TOML.contains(line), "{line}");
    }
    let text = TWO_ROBOT_TOML
        .replace(commented[0], "")
        .replace(commented[1], "")
        .replace(
            "mode = \"random\"\n",
            &commented.map(|l| l.trim_start_matches("# ")).concat(),
        );
    assert_eq!(&parse(&text, "two-robot.toml").unwrap(), s);
    // The command in the comment is the one tested here.
    assert!(TWO_ROBOT_TOML.contains(&format!("--set {SET_MODE} --set '{SET_POSES}'")));
}

#[test]
fn every_episode_starts_from_the_fixed_poses() {
    let file = repo_root().join("scenarios/two-robot.toml");
    let s = load_scenario(Some(&file), None, &sets()).unwrap().scenario;
    let mut world = World::new(&s, 7).unwrap();
    let seeds: Vec<u64> = (0..7).map(|e| derive_seed(3, Role::Starts, e)).collect();
    world.reset(&seeds);
    for lane in 0..seeds.len() {
        for (robot, want) in POSES.iter().enumerate() {
            let p = world.pose(lane, robot);
            // The physics stores poses in f32.
            assert!(
                (p.0 - want[0]).abs() < 1e-4 && (p.1 - want[1]).abs() < 1e-4,
                "lane {lane} robot {robot}: {p:?}"
            );
            let turn = (p.2 - want[2]).rem_euclid(std::f64::consts::TAU);
            assert!(turn.min(std::f64::consts::TAU - turn) < 1e-5, "{p:?}");
        }
    }
}

#[test]
fn run_and_sweep_take_the_fixed_starts() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path(), "two-robot.toml", 100);
    let scenario = scenario.to_str().unwrap();
    let set = ["--set", SET_MODE, "--set", SET_POSES];
    let starts_of = |run: &std::path::Path| {
        let info: serde_json::Value =
            serde_json::from_slice(&std::fs::read(run.join("run.json")).unwrap()).unwrap();
        info["parameters"]["starts"].clone()
    };
    let want = serde_json::json!({"mode": "fixed", "poses": POSES, "clearance": 1.0});

    let out = dir.path().join("run");
    let mut args = vec!["run", scenario, "--queries", "2", "--transport", "local"];
    args.extend(set);
    args.extend(["--out", out.to_str().unwrap()]);
    ok(&args);
    assert_eq!(starts_of(&out.join("ppl-bvr/run-000")), want);

    let out = dir.path().join("sweep");
    let mut args = vec![
        "sweep",
        scenario,
        "--algorithms",
        "ppl-bvr,expert-only",
        "--runs",
        "2",
        "--queries",
        "2",
        "--jobs",
        "1",
        "--transport",
        "local",
    ];
    args.extend(set);
    args.extend(["--out", out.to_str().unwrap()]);
    ok(&args);
    for alg in ["ppl-bvr", "expert-only"] {
        for run in 0..2 {
            assert_eq!(starts_of(&out.join(format!("{alg}/run-{run:03}"))), want);
        }
    }
    // A resume with random starts is another experiment: refused.
    let mut resume = args.clone();
    resume.retain(|a| !a.starts_with("starts.") && *a != "--set");
    let refused = common::refused(&resume);
    assert!(refused.contains("scenario"), "{refused}");
}
