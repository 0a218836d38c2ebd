//! The medium maze (DESIGN §12) on its rectangular arena: the geometry
//! mapped from Lehman & Stanley's units, what `scenario check` reports
//! (the oracle, the wall follower), a short run end to end, and its picture.

mod common;

use common::{local_run, ok, repo_root, run_info, short_scenario};
use orchestrator::commands::scenario::summary;
use orchestrator::world::arena::ArenaGeometry;
use orchestrator::world::oracle::maze_oracle;
use swarm_ppl_shared::scenario::{parse, ArenaSize, MEDIUM_MAZE_TOML};

/// DESIGN §12's walls in Lehman & Stanley's units (y down): the skewed box
/// first, then the inner walls.
const LS_WALLS: [((f64, f64), (f64, f64)); 11] = [
    ((293.0, 7.0), (289.0, 130.0)),
    ((289.0, 130.0), (6.0, 134.0)),
    ((6.0, 134.0), (8.0, 5.0)),
    ((8.0, 5.0), (292.0, 7.0)),
    ((241.0, 130.0), (58.0, 65.0)),
    ((114.0, 7.0), (73.0, 42.0)),
    ((130.0, 91.0), (107.0, 46.0)),
    ((196.0, 8.0), (139.0, 51.0)),
    ((219.0, 122.0), (182.0, 63.0)),
    ((267.0, 9.0), (214.0, 63.0)),
    ((271.0, 129.0), (237.0, 88.0)),
];

/// x = (X − 5)·s + 1, y = (135 − Y)·s + 1, s = √(64000/37023) (DESIGN §12).
fn map(p: (f64, f64)) -> (f64, f64) {
    let s = (64000.0f64 / 37023.0).sqrt();
    ((p.0 - 5.0) * s + 1.0, (135.0 - p.1) * s + 1.0)
}

fn close(a: [f64; 2], b: (f64, f64)) -> bool {
    (a[0] - b.0).abs() < 1e-4 && (a[1] - b.1).abs() < 1e-4
}

#[test]
fn medium_maze_toml_is_design_geometry_mapped() {
    let s = parse(MEDIUM_MAZE_TOML, "medium-maze.toml").unwrap();
    assert_eq!(s.arena.size, ArenaSize::new(380.0, 172.0));
    assert_eq!(s.arena.walls.len(), LS_WALLS.len());
    for (w, &(a, b)) in s.arena.walls.iter().zip(&LS_WALLS) {
        assert!(
            close(w.from, map(a)) && close(w.to, map(b)),
            "{w:?} vs {a:?}–{b:?}"
        );
        assert_eq!(s.wall_thickness(w), 2.0);
    }
    // The box has the paper's 6.4 m²: 287 × 129 units at s cm per unit.
    let s_cm = (64000.0f64 / 37023.0).sqrt();
    assert!((287.0 * s_cm * 129.0 * s_cm - 64000.0).abs() < 1e-6);
    let start = s.starts.poses[0];
    assert!(close([start[0], start[1]], map((30.0, 22.0))) && start[2] == 0.0);
    let goal = s.goal.unwrap();
    assert!(close(goal.center, map((270.0, 100.0))) && goal.radius == 15.0);
    // The hard maze's robot, speed and horizon (DESIGN §12).
    let hard = parse(swarm_ppl_shared::scenario::MAZE_TOML, "maze.toml").unwrap();
    assert_eq!(s.robot, hard.robot);
    assert_eq!(
        (s.horizon, s.lanes, s.task),
        (hard.horizon, hard.lanes, hard.task)
    );
    assert_eq!(s.learning, hard.learning);
}

#[test]
fn scenario_check_reports_the_oracle_and_the_wall_follower() {
    let s = parse(MEDIUM_MAZE_TOML, "medium-maze.toml").unwrap();
    let j = summary(&s).unwrap();
    assert_eq!(j["arena_cm"], serde_json::json!([380.0, 172.0]));
    // DESIGN §12's prototype: ≈ 339 cm, ≈ 590 steps at v_max = 0.55 — far
    // below the paper's "circa 1,000 moves" (900–1100 for the hard maze);
    // reported, not tuned (one v_max for every scenario).
    let steps = j["oracle_steps"].as_u64().unwrap();
    assert!((550..=650).contains(&steps), "{steps}");
    let len = j["oracle_path_cm"].as_f64().unwrap();
    assert!((330.0..350.0).contains(&len), "{len}");
    let oracle = maze_oracle(&s).unwrap();
    let arena = ArenaGeometry::new(&s);
    for w in oracle.points.windows(2) {
        assert!(arena.segment_clearance(w[0], w[1]) >= s.robot.radius - 1e-9);
        for p in [w[0], w[1]] {
            assert!(s.arena.size.strictly_contains(p), "{p:?}");
        }
    }
    // The wall follower's result is reported whatever it is: an arrival
    // step, or none and how close it came.
    let arrival = &j["wall_follower_arrival"];
    let closest = j["wall_follower_min_distance_cm"].as_f64().unwrap();
    match arrival.as_u64() {
        Some(t) => assert!(t <= u64::from(s.horizon) && closest == 0.0),
        None => assert!(arrival.is_null() && closest > 0.0, "{j}"),
    }
}

#[test]
fn scenario_check_prints_the_same_fields_as_for_the_hard_maze() {
    let keys = |name: &str| {
        let out = ok(&[
            "scenario",
            "check",
            repo_root().join("scenarios").join(name).to_str().unwrap(),
        ]);
        let j: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
        let mut k: Vec<String> = j.as_object().unwrap().keys().cloned().collect();
        k.sort();
        (j, k)
    };
    let (medium, medium_keys) = keys("medium-maze.toml");
    let (_, hard_keys) = keys("maze.toml");
    assert_eq!(medium_keys, hard_keys);
    assert!(medium["oracle_steps"].is_u64(), "{medium}");
    // The bare name is the embedded copy, the same scenario.
    let embedded = ok(&["scenario", "check", "medium-maze"]);
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(embedded.trim()).unwrap(),
        medium
    );
}

#[test]
fn a_short_run_on_the_rectangular_arena_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path(), "medium-maze.toml", 150);
    let run = local_run(scenario.to_str().unwrap(), 3, &[], &dir.path().join("out"));
    let calls = std::fs::read_to_string(run.join("calls.csv")).unwrap();
    assert_eq!(calls.lines().count(), 1 + 3, "{calls}");
    assert_eq!(
        run_info(&run)["parameters"]["arena"]["size"],
        serde_json::json!([380.0, 172.0])
    );
    // The run's best replays and draws in the arena's aspect.
    let png = dir.path().join("best.png");
    ok(&[
        "render",
        "--run",
        run.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    let (w, h) = png_size(&png);
    assert!(h < w, "{w} × {h}");
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(path: &std::path::Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[1..4], b"PNG");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

#[test]
fn the_picture_keeps_the_arena_aspect() {
    let dir = tempfile::tempdir().unwrap();
    let draw = |name: &str| {
        let png = dir.path().join(format!("{name}.png"));
        let file = repo_root().join("scenarios").join(name);
        ok(&[
            "render",
            file.to_str().unwrap(),
            "--width",
            "800",
            "-o",
            png.to_str().unwrap(),
        ]);
        png_size(&png)
    };
    // A square arena is drawn in a square below the legend band.
    let (sw, sh) = draw("maze.toml");
    assert_eq!(sw, 800);
    let band = sh - sw;
    // The rectangle: its drawing area (8 px margins) has as many px per cm
    // along x as along y, padded by 2 % of the longer side all round.
    let (w, h) = draw("medium-maze.toml");
    let pad: f64 = 380.0 * 0.02;
    let inner = (800.0 - 16.0) * (172.0 + 2.0 * pad) / (380.0 + 2.0 * pad);
    assert_eq!((w, h), (800, band + 16 + inner.round() as u32));
}
