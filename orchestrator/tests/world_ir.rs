//! IR readings against hand-computed geometry (DESIGN §1): rays start at the
//! body edge, range 6 cm, r = 1 − d/6.

use orchestrator::world::World;
use swarm_ppl_shared::scenario::{parse, RobotScenario};

const R: f64 = 3.5;
const RANGE: f64 = 6.0;
const SIZE: f64 = 253.0;

/// One robot alone in the empty arena at `pose` (a swarm-free "maze").
fn alone_at(pose: (f64, f64, f64), extra: &str) -> RobotScenario {
    let text = format!(
        "name = \"ir\"\ntask = \"maze\"\nrobots = 1\nhorizon = 10\n\
         [arena]\n{extra}\n[robot]\nv_max = 0.5\n[goal]\ncenter = [10.0, 10.0]\n\
         [starts]\nmode = \"fixed\"\nposes = [[{}, {}, {}]]\n",
        pose.0, pose.1, pose.2
    );
    parse(&text, "ir.toml").unwrap()
}

fn read(s: &RobotScenario) -> Vec<f64> {
    let mut world = World::new(s, 1).unwrap();
    world.reset(&[0]);
    let mut ir = vec![0.0; 8];
    world.sense(&mut ir);
    ir
}

/// Expected reading of a ray at world angle `phi` from the edge of a robot
/// centred `gap_centre` cm from a wall whose inward normal is opposite to
/// the direction `normal` (the ray's component along `normal` must be > 0).
fn to_plane(gap_centre: f64, along_normal: f64) -> f64 {
    if along_normal <= 1e-12 {
        return 0.0;
    }
    let d = (gap_centre - R * along_normal) / along_normal;
    if d > RANGE {
        0.0
    } else {
        (1.0 - d / RANGE).clamp(0.0, 1.0)
    }
}

#[test]
fn facing_the_east_wall() {
    for centre_gap in [3.6, 5.0, 6.0, 8.0, 9.4, 12.0] {
        for heading in [0.0f64, 0.3, -0.5] {
            let s = alone_at((SIZE - centre_gap, 126.5, heading), "");
            let ir = read(&s);
            for (k, a) in s.robot.ir.headings_deg.iter().enumerate() {
                let phi = heading + a.to_radians();
                let want = to_plane(centre_gap, phi.cos());
                assert!(
                    (ir[k] - want).abs() < 1e-4,
                    "gap {centre_gap}, heading {heading}, ray {k} ({a}°): {} vs {want}",
                    ir[k]
                );
            }
        }
    }
}

#[test]
fn known_values_facing_a_wall_6_cm_away() {
    // Centre 6 cm from the wall, facing it: the ±15° rays travel
    // (6 − 3.5 cos 15°)/cos 15° = 2.7117 cm, the ±45° rays 4.9853 cm.
    let s = alone_at((SIZE - 6.0, 126.5, 0.0), "");
    let ir = read(&s);
    let r15 = 1.0 - 2.711_665 / 6.0;
    let r45 = 1.0 - 4.985_281 / 6.0;
    let want = [r15, r45, 0.0, 0.0, 0.0, 0.0, r45, r15];
    for k in 0..8 {
        assert!(
            (ir[k] - want[k]).abs() < 1e-4,
            "ray {k}: {} vs {}",
            ir[k],
            want[k]
        );
    }
}

#[test]
fn the_convention_is_counter_clockwise() {
    // The north wall on the robot's left when it faces east: only the
    // positive (left) rays see it, the −90° ray never does.
    let s = alone_at((126.5, SIZE - 5.0, 0.0), "");
    let ir = read(&s);
    let left_90 = s
        .robot
        .ir
        .headings_deg
        .iter()
        .position(|&a| a == 90.0)
        .unwrap();
    let right_90 = s
        .robot
        .ir
        .headings_deg
        .iter()
        .position(|&a| a == -90.0)
        .unwrap();
    assert!((ir[left_90] - (1.0 - 1.5 / 6.0)).abs() < 1e-4, "{ir:?}");
    assert_eq!(ir[right_90], 0.0);
}

#[test]
fn slanted_inner_wall() {
    // A thick line wall along y = x + c; the robot below it, facing north.
    // Distance from the centre to the wall's face is computed by hand.
    let (x, y) = (100.0, 101.5);
    let wall = "[[arena.walls]]\nfrom = [50.0, 60.0]\nto = [150.0, 160.0]\nthickness = 2.0\n";
    let s = alone_at((x, y, std::f64::consts::FRAC_PI_2), wall);
    let ir = read(&s);
    // Line y = x + 10; unit normal towards the robot n = (1, −1)/√2; the
    // face is 1 cm (half the thickness) from the line.
    let line_dist: f64 = (x - y + 10.0_f64).abs() / 2f64.sqrt();
    let centre_gap = line_dist - 1.0;
    for (k, a) in s.robot.ir.headings_deg.iter().enumerate() {
        let phi = std::f64::consts::FRAC_PI_2 + a.to_radians();
        // Component of the ray along the normal pointing at the wall (−1, 1)/√2.
        let along = (-phi.cos() + phi.sin()) / 2f64.sqrt();
        let want = to_plane(centre_gap, along);
        assert!(
            (ir[k] - want).abs() < 1e-4,
            "ray {k} ({a}°): {} vs {want}",
            ir[k]
        );
    }
    assert!(ir.iter().any(|&r| r > 0.0), "the wall is in range: {ir:?}");
}

#[test]
fn touching_reads_one_and_open_space_zero() {
    let touching = alone_at((SIZE - R, 126.5, 0.0), "");
    let ir = read(&touching);
    // Touching the wall, the ±15° rays start 3.5·(1 − cos 15°) = 0.12 cm
    // from it and travel 0.12/cos 15°.
    let want = 1.0 - (R - R * 15f64.to_radians().cos()) / 15f64.to_radians().cos() / 6.0;
    assert!(
        (ir[0] - want).abs() < 1e-4 && (ir[7] - want).abs() < 1e-4,
        "{ir:?}"
    );
    let open = alone_at((126.5, 126.5, 1.0), "");
    assert!(read(&open).iter().all(|&r| r == 0.0));
}

#[test]
fn analytic_rays_agree_with_rapier_ray_casts() {
    // Random robot poses in the maze and in the crowded swarm arena (robots
    // of one lane see each other, other lanes' robots are filtered out).
    use rand::{Rng, SeedableRng};
    use swarm_ppl_shared::scenario::{MAZE_TOML, SWARM_TOML};
    let maze = parse(MAZE_TOML, "maze.toml").unwrap();
    let swarm = parse(SWARM_TOML, "swarm.toml")
        .unwrap()
        .with_robots(30, "swarm")
        .unwrap();
    let mut rng = rand_chacha::ChaCha12Rng::seed_from_u64(5);
    let mut hits = 0;
    for s in [maze, swarm] {
        let lanes = 3;
        let mut world = World::new(&s, lanes).unwrap();
        world.reset(&[1, 2, 3]);
        let n = s.robots * lanes;
        for round in 0..60 {
            // Scatter the robots, overlapping walls and each other at times.
            for lane in 0..lanes {
                for r in 0..s.robots {
                    let p = (rng.random_range(2.0..251.0), rng.random_range(2.0..251.0));
                    let h = rng.random_range(-3.2..3.2);
                    world.set_pose(lane, r, (p.0, p.1, h));
                }
            }
            let mut ir = vec![0.0; n * 8];
            world.sense(&mut ir);
            for lane in 0..lanes {
                for r in 0..s.robots {
                    let mut want = [0.0; 8];
                    world.sense_with_rapier(lane, r, &mut want);
                    let at = (r * lanes + lane) * 8;
                    for k in 0..8 {
                        let got = ir[at + k];
                        assert!(
                            (got - want[k]).abs() < 2e-4,
                            "{} round {round}, lane {lane}, robot {r}, ray {k}: {got} vs rapier {}",
                            s.name,
                            want[k]
                        );
                        hits += usize::from(got > 0.0);
                    }
                }
            }
        }
    }
    assert!(
        hits > 500,
        "too few rays hit anything ({hits}): the comparison is weak"
    );
}
