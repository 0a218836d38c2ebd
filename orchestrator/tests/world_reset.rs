//! Episodes depend only on their seeds (DESIGN §11): the same seeds give the
//! same starts and the same trajectories, whatever ran before; random starts
//! are distinct, collision-free and uniform-looking.

use orchestrator::world::arena::ArenaGeometry;
use orchestrator::world::World;
use swarm_ppl_shared::policy::{forward, random_theta};
use swarm_ppl_shared::rng::{derive_seed, stream, Role};
use swarm_ppl_shared::scenario::{parse, RobotScenario, MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};

fn run(world: &mut World, seeds: &[u64], theta: &[f64], steps: u32) -> Vec<(f64, f64, f64)> {
    world.reset(seeds);
    let n = world.robots() * world.active();
    let (mut ir, mut m) = (vec![0.0; n * 8], vec![0.0; n * 2]);
    let mut poses = Vec::new();
    for _ in 0..steps {
        world.sense(&mut ir);
        for (x, o) in ir.chunks_exact(8).zip(m.chunks_exact_mut(2)) {
            forward(theta, x, o);
        }
        world.step(&m);
    }
    for lane in 0..world.active() {
        for r in 0..world.robots() {
            poses.push(world.pose(lane, r));
        }
    }
    poses
}

fn starts(world: &mut World, seeds: &[u64]) -> Vec<(f64, f64, f64)> {
    world.reset(seeds);
    (0..seeds.len())
        .flat_map(|l| (0..world.robots()).map(move |r| (l, r)))
        .map(|(l, r)| world.pose(l, r))
        .collect()
}

#[test]
fn same_seeds_same_episode_whatever_ran_before() {
    let s = parse(TWO_ROBOT_TOML, "t.toml").unwrap();
    let theta = random_theta(&mut stream(9, Role::Init, 0));
    let other = random_theta(&mut stream(10, Role::Init, 0));
    let seeds = [
        derive_seed(4, Role::Starts, 0),
        derive_seed(4, Role::Starts, 1),
    ];
    let mut fresh = World::new(&s, 7).unwrap();
    let want = run(&mut fresh, &seeds, &theta, 800);
    // A used world: other episodes, other policy, more lanes, then the same.
    let mut used = World::new(&s, 7).unwrap();
    run(&mut used, &[1, 2, 3, 4, 5, 6, 7], &other, 500);
    run(&mut used, &[99], &theta, 300);
    assert_eq!(run(&mut used, &seeds, &theta, 800), want);
    assert_eq!(run(&mut used, &seeds, &theta, 800), want);
}

#[test]
fn random_starts_follow_the_seed() {
    let s = parse(TWO_ROBOT_TOML, "t.toml").unwrap();
    let mut world = World::new(&s, 7).unwrap();
    let a = starts(&mut world, &[1, 2]);
    let b = starts(&mut world, &[1, 3]);
    assert_eq!(a[..2], b[..2], "lane 0 has the same seed");
    assert_ne!(a[2..], b[2..], "lane 1 has another seed");
    assert_eq!(starts(&mut world, &[1, 2]), a);
}

#[test]
fn maze_start_is_fixed() {
    let s = parse(MAZE_TOML, "maze.toml").unwrap();
    let mut world = World::new(&s, 7).unwrap();
    let p = s.starts.poses[0];
    for seeds in [&[1u64][..], &[5, 6, 7]] {
        for pose in starts(&mut world, seeds) {
            assert!((pose.0 - p[0]).abs() < 1e-4 && (pose.1 - p[1]).abs() < 1e-4);
            assert!((pose.2 - p[2]).abs() < 1e-6);
        }
    }
}

fn check_starts(s: &RobotScenario, episodes: u64) -> Vec<(f64, f64, f64)> {
    let arena = ArenaGeometry::new(s);
    let r = s.robot.radius;
    let c = s.starts.clearance;
    let mut world = World::new(s, 1).unwrap();
    let mut all = Vec::new();
    for e in 0..episodes {
        let poses = starts(&mut world, &[derive_seed(77, Role::Starts, e)]);
        for (i, p) in poses.iter().enumerate() {
            // Positions are stored in f32 by the physics: allow its rounding.
            assert!(
                arena.clearance((p.0, p.1)) >= r + c - 1e-3,
                "robot {i} at {p:?}"
            );
            assert!((-std::f64::consts::PI..std::f64::consts::PI + 1e-6).contains(&p.2));
            for q in &poses[i + 1..] {
                assert!(
                    (p.0 - q.0).hypot(p.1 - q.1) >= 2.0 * r + c - 1e-3,
                    "{p:?} {q:?}"
                );
            }
        }
        all.extend(poses);
    }
    all
}

#[test]
fn random_starts_are_collision_free_and_spread() {
    let two = parse(TWO_ROBOT_TOML, "t.toml").unwrap();
    let poses = check_starts(&two, 400);
    // Uniform over the free area: each quadrant gets roughly a quarter.
    let (w, h) = (two.arena.size.width, two.arena.size.height);
    for (qx, qy) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
        let n = poses
            .iter()
            .filter(|p| ((p.0 >= w / 2.0) as i32, (p.1 >= h / 2.0) as i32) == (qx, qy))
            .count();
        assert!((140..260).contains(&n), "quadrant ({qx},{qy}): {n} of 800");
    }
    // Headings cover the circle.
    let left = poses.iter().filter(|p| p.2.cos() < 0.0).count();
    assert!((320..480).contains(&left), "{left} of 800 face west");
    let swarm = parse(SWARM_TOML, "t.toml")
        .unwrap()
        .with_robots(64, "t")
        .unwrap();
    check_starts(&swarm, 20);
}

#[test]
fn random_starts_cover_a_rectangular_arena() {
    // The two-robot arena widened to 400 cm: its walls stay where they are,
    // and starts must reach the added strip x > 253 and never leave the
    // rectangle (x up to 400 − r − c, y up to 253 − r − c).
    let text = TWO_ROBOT_TOML.replace("size = 253.0", "size = [400.0, 253.0]");
    let wide = parse(&text, "t.toml").unwrap();
    let poses = check_starts(&wide, 400);
    let edge = wide.robot.radius + wide.starts.clearance;
    for p in &poses {
        assert!((edge..=400.0 - edge).contains(&p.0), "{p:?}");
        assert!((edge..=253.0 - edge).contains(&p.1), "{p:?}");
    }
    // Uniform over the free area: the strip is ≈ 37 % of the arena.
    let strip = poses.iter().filter(|p| p.0 > 253.0).count();
    assert!((220..380).contains(&strip), "{strip} of 800 in the strip");
}
