//! The hard maze (DESIGN §9): geometry, oracle bounds, reactive solvability.

use orchestrator::commands::scenario::summary;
use orchestrator::world::arena::ArenaGeometry;
use orchestrator::world::oracle::maze_oracle;
use orchestrator::world::run_episode;
use orchestrator::world::wall_follower::WallFollower;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::scenario::{parse, ArenaSize, MAZE_TOML};

/// DESIGN §9's walls in Lehman & Stanley's units (y down).
const LS_WALLS: [((f64, f64), (f64, f64)); 7] = [
    ((5.0, 49.0), (57.0, 53.0)),
    ((56.0, 54.0), (56.0, 157.0)),
    ((57.0, 106.0), (158.0, 162.0)),
    ((77.0, 200.0), (108.0, 164.0)),
    ((5.0, 80.0), (33.0, 121.0)),
    ((200.0, 146.0), (87.0, 91.0)),
    ((56.0, 55.0), (133.0, 30.0)),
];

/// Subtract 5, scale by 253/195, flip y (DESIGN §9, scenarios/maze.toml).
fn map(p: (f64, f64)) -> (f64, f64) {
    let k = 253.0 / 195.0;
    ((p.0 - 5.0) * k, (200.0 - p.1) * k)
}

fn close(a: [f64; 2], b: (f64, f64)) -> bool {
    (a[0] - b.0).abs() < 1e-4 && (a[1] - b.1).abs() < 1e-4
}

#[test]
fn maze_toml_is_spec_geometry_mapped() {
    let s = parse(MAZE_TOML, "maze.toml").unwrap();
    assert_eq!(s.arena.size, ArenaSize::square(253.0));
    assert_eq!(s.arena.walls.len(), LS_WALLS.len());
    for (w, &(a, b)) in s.arena.walls.iter().zip(&LS_WALLS) {
        assert!(
            close(w.from, map(a)) && close(w.to, map(b)),
            "{w:?} vs {a:?}–{b:?}"
        );
        assert_eq!(s.wall_thickness(w), 2.0);
    }
    assert!(s.arena.boxes.is_empty());
    let start = s.starts.poses[0];
    assert!(close([start[0], start[1]], map((36.0, 184.0))) && start[2] == 0.0);
    let goal = s.goal.unwrap();
    assert!(close(goal.center, map((31.0, 20.0))) && goal.radius == 15.0);
    assert_eq!(s.horizon, 2000);
}

#[test]
fn narrowest_corridor_is_about_28_cm() {
    let s = parse(MAZE_TOML, "maze.toml").unwrap();
    let gap = ArenaGeometry::new(&s).narrowest_gap().unwrap();
    // DESIGN §9 measured 27.8 cm with a prototype; square wall caps make it a
    // little narrower here.
    assert!((26.5..28.5).contains(&gap), "{gap}");
}

#[test]
fn oracle_needs_900_to_1100_steps() {
    let s = parse(MAZE_TOML, "maze.toml").unwrap();
    let j = summary(&s).unwrap();
    let steps = j["oracle_steps"].as_u64().unwrap();
    assert!((900..=1100).contains(&steps), "{steps}");
    let len = j["oracle_path_cm"].as_f64().unwrap();
    // DESIGN §9: ≈ 554 cm to the goal's centre.
    assert!((540.0..570.0).contains(&len), "{len}");
    // The path is collision-free for the disc and ends at the goal.
    let oracle = maze_oracle(&s).unwrap();
    let arena = ArenaGeometry::new(&s);
    for w in oracle.points.windows(2) {
        assert!(arena.segment_clearance(w[0], w[1]) >= s.robot.radius - 1e-9);
    }
    let g = s.goal.unwrap().center;
    assert_eq!(*oracle.points.last().unwrap(), (g[0], g[1]));
    // Arrival is 15 cm before the centre on the last straight stretch.
    assert!((oracle.length_cm - oracle.arrival_cm - 15.0).abs() < 1e-6);
}

#[test]
fn a_reactive_wall_follower_reaches_the_goal_within_h() {
    let s = parse(MAZE_TOML, "maze.toml").unwrap();
    let follower = WallFollower::default();
    let replay = run_episode(&s, 0, |ir, m| follower.control(ir, m)).unwrap();
    match replay.outcome {
        Outcome::Reach {
            arrival: Some(t),
            horizon,
            ..
        } => assert!(t <= horizon, "{t} > {horizon}"),
        other => panic!("the wall follower did not arrive: {other:?}"),
    }
    // It never drives through a wall (its centre keeps ≥ r − 0.5 cm away).
    let arena = ArenaGeometry::new(&s);
    for p in &replay.paths[0] {
        assert!(arena.clearance(*p) > s.robot.radius - 0.5, "{p:?}");
    }
}

#[test]
fn random_policies_rarely_solve_the_maze() {
    // The maze is deceptive: a straight dash ends against walls.
    use swarm_ppl_shared::policy::{forward, random_theta};
    use swarm_ppl_shared::rng::{stream, Role};
    let s = parse(MAZE_TOML, "maze.toml").unwrap();
    let mut arrived = 0;
    for k in 0..20 {
        let theta = random_theta(&mut stream(k, Role::Init, 0));
        let r = run_episode(&s, 0, |x, m| forward(&theta, x, m)).unwrap();
        if let Outcome::Reach {
            arrival: Some(_), ..
        } = r.outcome
        {
            arrived += 1;
        }
    }
    assert!(
        arrived <= 2,
        "{arrived} of 20 random policies solved the maze"
    );
}
