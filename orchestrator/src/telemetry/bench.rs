//! What publishing telemetry costs the step loop: robot-steps per second of
//! the same episodes (embedded two-robot scenario, local agents) with no
//! hook, with the default pose decimation, and with a pose sample every
//! step, measured interleaved so machine noise hits all three alike.

use super::{RunTelemetry, TelemetryFlags};
use crate::demonstrator::WorldDemonstrator;
use crate::transport::LocalAgents;
use crate::world::World;
use anyhow::Result;
use std::time::Instant;
use swarm_ppl_shared::demonstrator::Demonstrator;
use swarm_ppl_shared::policy::random_theta;
use swarm_ppl_shared::rng::{stream, Role};
use swarm_ppl_shared::wire::to_agent::AgentConfig;

/// Rounds of (off, default, every step), interleaved.
const ROUNDS: usize = 10;

/// Seed of the bench's candidates and start positions.
const SEED: u64 = 7;

/// Measure on/off with `lanes` candidates side by side; one JSON object.
pub fn step_loop_cost(lanes: usize) -> Result<serde_json::Value> {
    let scenario =
        swarm_ppl_shared::scenario::parse(swarm_ppl_shared::scenario::TWO_ROBOT_TOML, "two-robot")?;
    let lanes = lanes.min(scenario.lanes.max(1));
    let mut rng = stream(SEED, Role::Init, 0);
    let thetas: Vec<Vec<f64>> = (0..lanes).map(|_| random_theta(&mut rng)).collect();
    let dir = tempfile_dir()?;
    let modes: [(&str, Option<TelemetryFlags>); 3] = [
        ("off", None),
        ("default", Some(TelemetryFlags::default())),
        (
            "every_step",
            Some(TelemetryFlags {
                no_telemetry: false,
                telemetry_every: Some(1),
            }),
        ),
    ];
    // One demonstrator per mode, set up and warmed up before timing: the
    // bench measures the step loop, not creating a domain or first touches.
    let mut benches = modes
        .iter()
        .map(|(_, flags)| ModeBench::new(&scenario, flags.as_ref(), &dir))
        .collect::<Result<Vec<_>>>()?;
    for b in &mut benches {
        b.rate(&thetas)?;
    }
    let mut best = [0.0f64; 3];
    for _ in 0..ROUNDS {
        for (m, b) in benches.iter_mut().enumerate() {
            best[m] = best[m].max(b.rate(&thetas)?);
        }
    }
    drop(benches);
    let _ = std::fs::remove_dir_all(&dir);
    Ok(serde_json::json!({
        "telemetry_step_loop": {
            "lanes": lanes,
            "rounds": ROUNDS,
            "robot_steps_per_s_off": best[0],
            "robot_steps_per_s_default": best[1],
            "robot_steps_per_s_every_step": best[2],
            "ratio_default_to_off": best[1] / best[0],
            "ratio_every_step_to_off": best[2] / best[0],
        }
    }))
}

/// One mode's demonstrator (and its telemetry, if on).
struct ModeBench {
    demo: WorldDemonstrator<LocalAgents>,
    _telemetry: Option<RunTelemetry>,
}

impl ModeBench {
    fn new(
        scenario: &swarm_ppl_shared::scenario::RobotScenario,
        flags: Option<&TelemetryFlags>,
        dir: &std::path::Path,
    ) -> Result<Self> {
        let world = World::new(scenario, scenario.lanes)?;
        let config = AgentConfig {
            epsilon: scenario.learning.epsilon,
            horizon: scenario.horizon,
            knn: scenario.learning.knn,
        };
        let agents = LocalAgents::new(world.robots(), config);
        let mut demo = WorldDemonstrator::new(world, agents, SEED)?;
        let telemetry = match flags {
            Some(f) => RunTelemetry::start(f, dir, demo.world(), 1, None)?,
            None => None,
        };
        if let Some(t) = &telemetry {
            let mut hook = t.pose_hook();
            demo.set_step_hook(Box::new(move |step, world| hook.after_step(step, world)));
        }
        Ok(ModeBench {
            demo,
            _telemetry: telemetry,
        })
    }

    /// Robot-steps per second of one batch of `thetas`.
    fn rate(&mut self, thetas: &[Vec<f64>]) -> Result<f64> {
        let before = self.demo.robot_steps();
        let t0 = Instant::now();
        self.demo.demonstrate(thetas)?;
        let seconds = t0.elapsed().as_secs_f64();
        self.demo.discard_pending()?;
        Ok((self.demo.robot_steps() - before) as f64 / seconds.max(1e-9))
    }
}

fn tempfile_dir() -> Result<std::path::PathBuf> {
    let dir =
        std::env::temp_dir().join(format!("swarm-ppl-telemetry-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}
