//! Outcomes (DESIGN §6) on hand-made trajectories, and the world's outcome
//! against an independent recount along its own trajectories.

use orchestrator::world::reach::ReachTracker;
use orchestrator::world::tiles::{TileTracker, Tiling};
use orchestrator::world::{run_episode, World};
use std::collections::HashSet;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::policy::{forward, random_theta};
use swarm_ppl_shared::rng::{stream, Role};
use swarm_ppl_shared::scenario::{parse, ArenaSize, Tiles, MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};

fn reach(arrival: Option<u32>, min_distance: f64, horizon: u32) -> Outcome {
    Outcome::Reach {
        arrival,
        min_distance,
        horizon,
        myopic: None,
    }
}

#[test]
fn arrival_is_the_first_step_inside_the_goal_disc() {
    let mut t = ReachTracker::new((0.0, 0.0), 15.0, 10);
    t.start((100.0, 0.0));
    assert_eq!(t.outcome(), reach(None, 85.0, 10));
    for x in [50.0, 20.0, 15.0] {
        t.observe((x, 0.0));
    }
    // On the edge is not inside.
    assert_eq!(t.outcome(), reach(None, 0.0, 10));
    t.observe((14.9, 0.0)); // step 4
    t.observe((100.0, 0.0)); // leaving does not undo it
    t.observe((0.0, 0.0));
    assert_eq!(t.outcome(), reach(Some(4), 0.0, 10));
}

#[test]
fn min_distance_is_to_the_disc_edge_over_the_whole_trajectory() {
    let mut t = ReachTracker::new((10.0, 10.0), 15.0, 5);
    t.start((10.0, 60.0)); // 50 from the centre: 35 from the edge
    t.observe((10.0, 40.0)); // 15
    t.observe((40.0, 50.0)); // 50 − 15 = 35
    assert_eq!(t.outcome(), reach(None, 15.0, 5));
    assert_eq!(t.outcome().true_return(), -15.0);
    // Past H, nothing counts.
    t.observe((10.0, 30.0));
    t.observe((10.0, 30.0));
    t.observe((10.0, 30.0)); // step 5
    t.observe((10.0, 10.0)); // step 6 > H: ignored
    assert_eq!(t.outcome(), reach(None, 5.0, 5));
    assert_eq!(t.steps(), 5);
}

const TILES: Tiles = Tiles {
    size: 25.0,
    proximity: 100.0,
};

#[test]
fn tiling_of_the_253_cm_arena() {
    let tiling = Tiling::new(ArenaSize::square(253.0), 25.0);
    assert_eq!((tiling.cols, tiling.rows), (11, 11));
    assert_eq!(tiling.index((0.0, 0.0)), 0);
    assert_eq!(tiling.index((24.99, 0.0)), 0);
    assert_eq!(tiling.index((25.0, 0.0)), 1);
    assert_eq!(tiling.index((252.0, 252.0)), 120);
    // Pressed into a wall: still the edge tile.
    assert_eq!(tiling.index((-0.1, 253.2)), 110);
}

#[test]
fn tiling_of_a_rectangular_arena_cuts_its_last_row_and_column() {
    // 380 × 172 cm (DESIGN §12): 16 columns, 7 rows, numbered row by row.
    let tiling = Tiling::new(ArenaSize::new(380.0, 172.0), 25.0);
    assert_eq!((tiling.cols, tiling.rows, tiling.count()), (16, 7, 112));
    assert_eq!(tiling.index((25.0, 0.0)), 1);
    assert_eq!(tiling.index((0.0, 25.0)), 16);
    assert_eq!(tiling.index((379.0, 171.0)), 111);
    // Pressed into the walls: the edge tiles, never past them.
    assert_eq!(tiling.index((380.5, -0.1)), 15);
    assert_eq!(tiling.index((-0.1, 172.5)), 96);
}

#[test]
fn two_robots_count_tiles_entered_while_close() {
    let mut t = TileTracker::new(&TILES, ArenaSize::square(253.0), 2, 100);
    t.start(&[(10.0, 10.0), (60.0, 10.0)]);
    // Start tiles are not entered.
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 0,
            myopic: None
        }
    );
    // Robot 0 enters tile 1 with robot 1 50 cm away: counts.
    t.observe(&[(30.0, 10.0), (60.0, 10.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 1,
            myopic: None
        }
    );
    // Moving inside a tile enters nothing.
    t.observe(&[(40.0, 20.0), (60.0, 10.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 1,
            myopic: None
        }
    );
    // Robot 1 enters tile 3 while 40 cm from robot 0: counts.
    t.observe(&[(40.0, 20.0), (80.0, 20.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 2,
            myopic: None
        }
    );
    // Robot 1 enters tile 8 at 160 cm: does not count.
    t.observe(&[(40.0, 20.0), (200.0, 20.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 2,
            myopic: None
        }
    );
    // Robot 0 comes back to its start tile, 190 cm away: no.
    t.observe(&[(10.0, 20.0), (200.0, 20.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 2,
            myopic: None
        }
    );
    // Robot 1 comes back near (tile 2, 30 cm away): counts; robot 0 re-entering
    // tile 1 (already counted) adds nothing.
    t.observe(&[(30.0, 20.0), (60.0, 20.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 3,
            myopic: None
        }
    );
    // Exactly 100 cm is not "< 100".
    t.observe(&[(30.0, 20.0), (130.0, 20.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 3,
            myopic: None
        }
    );
    assert!(t.is_counted(1) && t.is_counted(2) && t.is_counted(3) && !t.is_counted(5));
}

#[test]
fn swarm_counts_a_tile_when_the_entering_robot_is_near_any_other() {
    let mut t = TileTracker::new(&TILES, ArenaSize::square(253.0), 3, 100);
    t.start(&[(10.0, 10.0), (90.0, 10.0), (240.0, 240.0)]);
    // Robot 0 enters tile 1: robot 1 is 70 cm away, robot 2 far: counts.
    t.observe(&[(30.0, 10.0), (90.0, 10.0), (240.0, 240.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 1,
            myopic: None
        }
    );
    // Robot 2 enters a tile far from both others: does not count.
    t.observe(&[(30.0, 10.0), (90.0, 10.0), (220.0, 240.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 1,
            myopic: None
        }
    );
    // Robots 0 and 1 both enter new tiles in the same step, near each other.
    t.observe(&[(30.0, 30.0), (110.0, 10.0), (220.0, 240.0)]);
    assert_eq!(
        t.outcome(),
        Outcome::Tiles {
            tiles: 3,
            myopic: None
        }
    );
}

/// The tile rule re-implemented over recorded paths, with sets.
fn recount(paths: &[Vec<(f64, f64)>]) -> u32 {
    let tile = |p: (f64, f64)| {
        let c = |v: f64| (v / 25.0).floor().clamp(0.0, 10.0) as i64;
        (c(p.0), c(p.1))
    };
    let mut counted = HashSet::new();
    for h in 1..paths[0].len() {
        for (i, path) in paths.iter().enumerate() {
            if tile(path[h]) != tile(path[h - 1]) {
                let near = paths
                    .iter()
                    .enumerate()
                    .any(|(j, q)| j != i && (q[h].0 - path[h].0).hypot(q[h].1 - path[h].1) < 100.0);
                if near {
                    counted.insert(tile(path[h]));
                }
            }
        }
    }
    counted.len() as u32
}

#[test]
fn world_tile_outcomes_match_a_recount_of_their_trajectories() {
    let mut total = 0;
    for (text, robots) in [(TWO_ROBOT_TOML, 2), (SWARM_TOML, 8), (SWARM_TOML, 20)] {
        let s = parse(text, "t.toml")
            .unwrap()
            .with_robots(robots, "t")
            .unwrap();
        for k in 0..6 {
            let theta = random_theta(&mut stream(k, Role::Init, 0));
            let replay = run_episode(&s, 1000 + k, |x, m| forward(&theta, x, m)).unwrap();
            let Outcome::Tiles { tiles, .. } = replay.outcome else {
                panic!("not a tile outcome");
            };
            assert_eq!(
                tiles,
                recount(&replay.paths),
                "{} robots, policy {k}",
                robots
            );
            total += tiles;
        }
    }
    assert!(
        total > 0,
        "no policy counted any tile: the check is vacuous"
    );
}

#[test]
fn world_reach_outcome_matches_its_trajectory() {
    let s = parse(MAZE_TOML, "maze.toml").unwrap();
    let goal = s.goal.unwrap();
    for k in 0..4 {
        let theta = random_theta(&mut stream(k, Role::Init, 0));
        let replay = run_episode(&s, 0, |x, m| forward(&theta, x, m)).unwrap();
        let path = &replay.paths[0];
        let dist = |p: &(f64, f64)| (p.0 - goal.center[0]).hypot(p.1 - goal.center[1]);
        let arrival = path
            .iter()
            .position(|p| dist(p) < goal.radius)
            .map(|h| h as u32);
        let min = path
            .iter()
            .map(|p| (dist(p) - goal.radius).max(0.0))
            .fold(f64::INFINITY, f64::min);
        let want = reach(
            arrival,
            if arrival.is_some() { 0.0 } else { min },
            s.horizon,
        );
        assert_eq!(replay.outcome, want, "policy {k}");
    }
}

#[test]
fn outcome_of_each_lane_is_its_own() {
    // Lanes with different seeds give the outcomes of their solo runs.
    let s = parse(TWO_ROBOT_TOML, "t.toml").unwrap();
    let theta = random_theta(&mut stream(3, Role::Init, 0));
    let seeds = [21, 22, 23];
    let mut world = World::new(&s, 3).unwrap();
    world.reset(&seeds);
    let (mut ir, mut m) = (vec![0.0; 6 * 8], vec![0.0; 6 * 2]);
    for _ in 0..s.horizon {
        world.sense(&mut ir);
        for (x, o) in ir.chunks_exact(8).zip(m.chunks_exact_mut(2)) {
            forward(&theta, x, o);
        }
        world.step(&m);
    }
    for (lane, &seed) in seeds.iter().enumerate() {
        let solo = run_episode(&s, seed, |x, o| forward(&theta, x, o)).unwrap();
        assert_eq!(world.outcome(lane), solo.outcome, "lane {lane}");
    }
}
