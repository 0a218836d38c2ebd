//! Per-run random starts (`starts.mode = "random-per-run"`, DESIGN §6): every
//! episode of a run starts where its first one does, that place is the one
//! random starts draw for episode 0, it differs between runs, and `render`
//! replays a per-run run's shown policies to the returns it recorded.

mod common;

use common::{local_run, run_info, short_scenario, swarm_ppl};
use orchestrator::demonstrator::WorldDemonstrator;
use orchestrator::transport::LocalAgents;
use orchestrator::world::World;
use std::cell::RefCell;
use std::rc::Rc;
use swarm_ppl_shared::demonstrator::Demonstrator;
use swarm_ppl_shared::policy::random_theta;
use swarm_ppl_shared::rng::{derive_seed, stream, Role};
use swarm_ppl_shared::scenario::{parse, StartMode, TWO_ROBOT_TOML};

/// Every robot's pose after the first step of each episode, in episode
/// order, when `batches` batches of one policy run under `mode` in the run
/// with `seed`.
fn first_poses(mode: &str, seed: u64, batches: usize) -> Vec<Vec<(f64, f64, f64)>> {
    let text = TWO_ROBOT_TOML
        .replace("horizon = 2000", "horizon = 5")
        .replace("mode = \"random\"", &format!("mode = \"{mode}\""));
    let s = parse(&text, "two-robot.toml").unwrap();
    let config = s.agent_config();
    let world = World::new(&s, s.lanes).unwrap();
    let mut demo = WorldDemonstrator::new(world, LocalAgents::new(s.robots, config), seed).unwrap();
    let seen = Rc::new(RefCell::new(Vec::new()));
    let record = Rc::clone(&seen);
    demo.set_step_hook(Box::new(move |step, world| {
        if step == 0 {
            let w = world.world(0);
            for lane in 0..w.active() {
                let robots = (0..w.robots()).map(|r| w.pose(lane, r)).collect();
                record.borrow_mut().push(robots);
            }
        }
    }));
    let theta = random_theta(&mut stream(5, Role::Es, 0));
    for _ in 0..batches {
        demo.demonstrate(&vec![theta.clone(); s.lanes]).unwrap();
    }
    let poses = seen.borrow().clone();
    assert_eq!(poses.len(), batches * s.lanes);
    poses
}

#[test]
fn every_episode_of_a_run_starts_where_its_first_does() {
    let per_run = first_poses("random-per-run", 11, 2);
    assert!(per_run.iter().all(|p| *p == per_run[0]), "{per_run:?}");
    // The place is random starts' episode 0, and random starts move on.
    let random = first_poses("random", 11, 2);
    assert_eq!(random[0], per_run[0]);
    assert!(random[1..].iter().all(|p| *p != random[0]), "{random:?}");
    // Another run, another place.
    assert_ne!(first_poses("random-per-run", 12, 1)[0], per_run[0]);
}

#[test]
fn the_seed_of_an_episode_follows_the_mode() {
    for episode in [0, 1, 7, 1000] {
        let own = derive_seed(3, Role::Starts, episode);
        assert_eq!(StartMode::Random.episode_seed(3, episode), own);
        assert_eq!(StartMode::Fixed.episode_seed(3, episode), own);
        assert_eq!(
            StartMode::RandomPerRun.episode_seed(3, episode),
            derive_seed(3, Role::Starts, 0)
        );
    }
}

#[test]
fn render_replays_a_per_run_run_to_its_recorded_returns() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_scenario(dir.path(), "two-robot.toml", 300);
    let run = local_run(
        scenario.to_str().unwrap(),
        3,
        &["--set", "starts.mode=random-per-run"],
        &dir.path().join("run"),
    );
    assert_eq!(
        run_info(&run)["parameters"]["starts"]["mode"],
        "random-per-run"
    );
    let png = dir.path().join("best.png");
    let done = swarm_ppl(&[
        "render",
        "--run",
        run.to_str().unwrap(),
        "--output",
        png.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert!(done.status.success(), "{stderr}");
    assert!(!stderr.contains("replays to a true return"), "{stderr}");
    assert!(png.exists());
}
