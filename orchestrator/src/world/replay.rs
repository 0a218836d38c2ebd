//! Running one whole episode outside the learning loop: replaying an archived
//! policy for a picture, or driving a hand-written controller in tests.

use super::World;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::policy::{forward, MOTORS, SENSORS, THETA_LEN};
use swarm_ppl_shared::scenario::RobotScenario;
use swarm_ppl_shared::{Error, Result};

/// One episode's trajectories and outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Per robot, its centre at steps 0..=H.
    pub paths: Vec<Vec<(f64, f64)>>,
    /// What the expert saw.
    pub outcome: Outcome,
}

/// Run one episode of `scenario` with lane seed `episode_seed` (alone in
/// its world), every robot driven by `controller(sensors, motors)` (8 IR
/// readings in, 2 motor outputs out), for H steps.
pub fn run_episode(
    scenario: &RobotScenario,
    episode_seed: u64,
    mut controller: impl FnMut(&[f64], &mut [f64]),
) -> Result<Replay> {
    let mut world = World::new(scenario, 1)?;
    world.try_reset(&[episode_seed])?;
    let n = world.robots();
    let horizon = world.horizon() as usize;
    let mut paths: Vec<Vec<(f64, f64)>> = (0..n)
        .map(|r| {
            let mut path = Vec::with_capacity(horizon + 1);
            let (x, y, _) = world.pose(0, r);
            path.push((x, y));
            path
        })
        .collect();
    let mut sensors = vec![0.0; n * SENSORS];
    let mut motors = vec![0.0; n * MOTORS];
    for _ in 0..horizon {
        world.step_scripted(&mut sensors, &mut motors, &mut controller);
        for (r, path) in paths.iter_mut().enumerate() {
            let (x, y, _) = world.pose(0, r);
            path.push((x, y));
        }
    }
    Ok(Replay {
        paths,
        outcome: world.outcome(0),
    })
}

/// Replay policy `theta` (all robots run it, DESIGN §6) for the episode with
/// lane seed `episode_seed`: each robot's path, steps 0..=H.
pub fn replay(
    world_scenario: &RobotScenario,
    theta: &[f64],
    episode_seed: u64,
) -> Result<Vec<Vec<(f64, f64)>>> {
    Ok(replay_policy(world_scenario, theta, episode_seed)?.paths)
}

/// [`replay`] with the outcome.
pub fn replay_policy(scenario: &RobotScenario, theta: &[f64], episode_seed: u64) -> Result<Replay> {
    if theta.len() != THETA_LEN {
        return Err(Error::input(format!(
            "theta has {} weights: a policy has {THETA_LEN}",
            theta.len()
        )));
    }
    run_episode(scenario, episode_seed, |s, m| forward(theta, s, m))
}
