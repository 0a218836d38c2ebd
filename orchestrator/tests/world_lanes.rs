//! Lanes share one rapier world but never interact (DESIGN §10).

use orchestrator::world::World;
use swarm_ppl_shared::policy::{forward, random_theta};
use swarm_ppl_shared::rng::{stream, Role};
use swarm_ppl_shared::scenario::{parse, RobotScenario, SWARM_TOML, TWO_ROBOT_TOML};

const R: f64 = 3.5;

/// Two robots in an empty arena, at fixed poses.
fn open_pair(poses: &str) -> RobotScenario {
    let text = format!(
        "name = \"open\"\ntask = \"two-robot\"\nrobots = 2\nhorizon = 2000\n\
         [arena]\n[robot]\nv_max = 0.55\n[starts]\nmode = \"fixed\"\nposes = {poses}\n"
    );
    parse(&text, "open.toml").unwrap()
}

/// Reading of a ray from the edge of a robot at `c` (heading `h`, ray
/// angle `a`) against a disc of radius R at `other`: hand-computed.
fn ray_on_disc(c: (f64, f64), h: f64, a: f64, other: (f64, f64)) -> f64 {
    let (ux, uy) = ((h + a).cos(), (h + a).sin());
    let (ox, oy) = (c.0 + R * ux, c.1 + R * uy);
    let (fx, fy) = (ox - other.0, oy - other.1);
    let b = fx * ux + fy * uy;
    let cc = fx * fx + fy * fy - R * R;
    let disc = b * b - cc;
    if disc < 0.0 {
        return 0.0;
    }
    let t = -b - disc.sqrt();
    if !(0.0..=6.0).contains(&t) {
        return 0.0;
    }
    1.0 - t / 6.0
}

fn sense(world: &mut World) -> Vec<f64> {
    let mut out = vec![0.0; world.robots() * world.active() * 8];
    world.sense(&mut out);
    out
}

#[test]
fn a_robot_sees_another_robot_of_its_lane() {
    let s = open_pair("[[100.0, 100.0, 0.0], [109.0, 100.0, 3.141592653589793]]");
    let mut world = World::new(&s, 1).unwrap();
    world.reset(&[0]);
    let ir = sense(&mut world);
    let headings = &s.robot.ir.headings_deg;
    let mut seen = 0;
    for (k, a) in headings.iter().enumerate() {
        let want = ray_on_disc((100.0, 100.0), 0.0, a.to_radians(), (109.0, 100.0));
        let got = ir[k]; // robot 0, lane 0
        assert!((got - want).abs() < 1e-4, "ray {k} ({a}°): {got} vs {want}");
        if want > 0.0 {
            seen += 1;
        }
    }
    assert!(seen >= 2, "the front rays must see the other robot");
    // Symmetric for the other robot (robot 1, lane 0), which faces robot 0.
    for (k, a) in headings.iter().enumerate() {
        let want = ray_on_disc(
            (109.0, 100.0),
            std::f64::consts::PI,
            a.to_radians(),
            (100.0, 100.0),
        );
        assert!(
            (ir[8 + k] - want).abs() < 1e-4,
            "ray {k}: {} vs {want}",
            ir[8 + k]
        );
    }
}

#[test]
fn robots_of_other_lanes_are_invisible_and_intangible() {
    let s = open_pair("[[100.0, 100.0, 0.0], [109.0, 100.0, 3.141592653589793]]");
    let mut world = World::new(&s, 2).unwrap();
    world.reset(&[0, 0]);
    // Lane 0 keeps robot 0 at (100, 100); lane 1 keeps robot 1 at (109, 100),
    // 2 cm in front of it. The partners go far away.
    world.set_pose(0, 1, (200.0, 30.0, 0.0));
    world.set_pose(1, 0, (30.0, 200.0, 0.0));
    let ir = sense(&mut world);
    // Layout (robot * active + lane) * 8.
    let lane0_robot0 = &ir[0..8];
    let lane1_robot1 = &ir[(2 + 1) * 8..(2 + 1) * 8 + 8];
    assert!(lane0_robot0.iter().all(|&r| r == 0.0), "{lane0_robot0:?}");
    assert!(lane1_robot1.iter().all(|&r| r == 0.0), "{lane1_robot1:?}");

    // Drive lane 0's robot 0 straight through lane 1's robot 1.
    let mut motors = vec![0.0; 2 * 2 * 2];
    motors[0] = 1.0; // robot 0, lane 0: o1 = 1
    for _ in 0..40 {
        world.step(&motors);
        let (x, y, _) = world.pose(1, 1);
        assert_eq!((x, y), (109.0, 100.0), "lane 1's robot was pushed");
    }
    let (x, y, h) = world.pose(0, 0);
    assert!((x - (100.0 + 40.0 * 0.55)).abs() < 1e-3, "x = {x}");
    assert!((y - 100.0).abs() < 1e-4 && h.abs() < 1e-5, "({y}, {h})");
}

#[test]
fn robots_of_one_lane_collide() {
    // Robot 0 drives into robot 1: it must stop at contact (or push it).
    let s = open_pair("[[100.0, 100.0, 0.0], [110.0, 100.0, 0.0]]");
    let mut world = World::new(&s, 1).unwrap();
    world.reset(&[0]);
    let motors = [1.0, 0.0, 0.0, 0.0];
    for _ in 0..100 {
        world.step(&motors);
        let (a, b) = (world.pose(0, 0), world.pose(0, 1));
        let gap = (b.0 - a.0).hypot(b.1 - a.1) - 2.0 * R;
        assert!(gap > -0.1, "robots overlap by {}", -gap);
    }
    assert!(world.pose(0, 1).0 > 110.5, "robot 1 was not pushed");
}

/// Run `steps` steps of every lane with one random policy; lane poses per step.
fn trajectories(s: &RobotScenario, seeds: &[u64], steps: usize) -> Vec<Vec<(f64, f64, f64)>> {
    let theta = random_theta(&mut stream(11, Role::Init, 0));
    let mut world = World::new(s, 7).unwrap();
    world.reset(seeds);
    let n = world.robots() * world.active();
    let (mut ir, mut motors) = (vec![0.0; n * 8], vec![0.0; n * 2]);
    let mut out = vec![Vec::new(); seeds.len()];
    for _ in 0..steps {
        world.sense(&mut ir);
        for (x, m) in ir.chunks_exact(8).zip(motors.chunks_exact_mut(2)) {
            forward(&theta, x, m);
        }
        world.step(&motors);
        for (lane, t) in out.iter_mut().enumerate() {
            for r in 0..world.robots() {
                t.push(world.pose(lane, r));
            }
        }
    }
    out
}

fn check_lanes_independent(s: &RobotScenario) {
    let seeds = [5, 6, 7, 8, 9, 10, 11];
    let batch = trajectories(s, &seeds, 2000);
    for (lane, &seed) in seeds.iter().enumerate() {
        let alone = trajectories(s, &[seed], 2000);
        assert_eq!(
            alone[0], batch[lane],
            "lane {lane} differs from its solo run"
        );
        // Robot 0 moved: the comparison is not between two standing robots.
        let n = s.robots;
        let (first, last) = (batch[lane][0], batch[lane][batch[lane].len() - n]);
        assert!((first.0 - last.0).hypot(first.1 - last.1) > 1.0 || first.2 != last.2);
    }
}

#[test]
fn a_lane_runs_the_same_alone_or_in_a_batch() {
    check_lanes_independent(&parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap());
    // A crowded swarm: many contacts between robots and with walls.
    let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
    check_lanes_independent(&swarm.with_robots(24, "swarm.toml").unwrap());
}

#[test]
fn lane_capacity_is_checked() {
    let s = parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap();
    assert!(World::new(&s, 0).is_err());
    let e = World::new(&s, 33).unwrap_err();
    assert!(e.message().contains("accepted 1..=32"), "{}", e.message());
    let mut world = World::new(&s, 32).unwrap();
    let seeds: Vec<u64> = (0..32).collect();
    world.reset(&seeds);
    assert_eq!((world.active(), world.lanes(), world.robots()), (32, 32, 2));
    // Fewer episodes than lanes: only those lanes hold robots.
    world.reset(&seeds[..3]);
    let mut ir = vec![0.0; 2 * 3 * 8];
    world.sense(&mut ir);
    world.step(&[0.5; 2 * 3 * 2]);
    assert_eq!(world.steps(), 1);
}
