//! What publishing telemetry costs the step loop: robot-steps per second of
//! the same episodes (embedded two-robot scenario, local agents) with no
//! hook, with the default pose decimation, and with a pose sample every
//! step, measured interleaved so machine noise hits all three alike.
//!
//! A 2 % difference is below this machine's run-to-run noise, so besides
//! the direct ratios (median over rounds of the ratio within a round) it
//! reports a bound built from parts that are large enough to measure: the
//! default adds one clock read per world step (timed over a million reads)
//! and at most [`MIN_POSE_INTERVAL`]⁻¹ samples per second, each costing
//! what a sample every step adds per step (every-step vs off).

use super::{RunTelemetry, TelemetryFlags, MIN_POSE_INTERVAL};
use crate::demonstrator::WorldDemonstrator;
use crate::transport::LocalAgents;
use crate::world::World;
use anyhow::Result;
use std::time::Instant;
use swarm_ppl_shared::demonstrator::Demonstrator;
use swarm_ppl_shared::policy::random_theta;
use swarm_ppl_shared::rng::{stream, Role};

/// Rounds of (off, default, every step), interleaved.
const ROUNDS: usize = 20;

/// Clock reads timed to price the default's per-step check.
const CLOCK_READS: u32 = 1_000_000;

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
    let (mut default_to_off, mut every_to_off) = (Vec::new(), Vec::new());
    for _ in 0..ROUNDS {
        let mut r = [0.0f64; 3];
        for (m, b) in benches.iter_mut().enumerate() {
            r[m] = b.rate(&thetas)?;
            best[m] = best[m].max(r[m]);
        }
        default_to_off.push(r[1] / r[0]);
        every_to_off.push(r[2] / r[0]);
    }
    drop(benches);
    let _ = std::fs::remove_dir_all(&dir);
    let robot_steps_per_world_step = (scenario.robots * lanes) as f64;
    let (default_ratio, every_ratio) = (median(&mut default_to_off), median(&mut every_to_off));
    // A sample's price from the paired ratio (robust to a round that ran
    // faster for every mode), the step's from the best round without.
    let step_off = robot_steps_per_world_step / best[0];
    let bound = default_cost_bound(step_off, step_off / every_ratio, clock_read_seconds());
    Ok(serde_json::json!({
        "telemetry_step_loop": {
            "lanes": lanes,
            "rounds": ROUNDS,
            "robot_steps_per_s_off": best[0],
            "robot_steps_per_s_default": best[1],
            "robot_steps_per_s_every_step": best[2],
            "ratio_default_to_off": default_ratio,
            "ratio_every_step_to_off": every_ratio,
            "default_cost_bound": bound,
        }
    }))
}

/// The default's share of the step loop's time, bounded from its parts:
/// `step_off` and `step_every` are seconds per world step without telemetry
/// and with a sample every step, `clock` the seconds of one clock read.
/// One world step second carries `1/step_off` clock reads and at most
/// `1/MIN_POSE_INTERVAL` samples of `step_every − step_off` each.
pub fn default_cost_bound(step_off: f64, step_every: f64, clock: f64) -> f64 {
    let per_sample = (step_every - step_off).max(0.0);
    let samples_per_s = 1.0 / MIN_POSE_INTERVAL.as_secs_f64();
    clock / step_off + samples_per_s * per_sample
}

/// Seconds of one `Instant::now()`, the default decimation's per-step check.
fn clock_read_seconds() -> f64 {
    let t0 = Instant::now();
    let mut last = t0;
    for _ in 0..CLOCK_READS {
        last = std::hint::black_box(Instant::now());
    }
    (last - t0).as_secs_f64() / f64::from(CLOCK_READS)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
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
        let config = scenario.agent_config();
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
        self.demo.memory().discard_pending()?;
        Ok((self.demo.robot_steps() - before) as f64 / seconds.max(1e-9))
    }
}

fn tempfile_dir() -> Result<std::path::PathBuf> {
    let dir =
        std::env::temp_dir().join(format!("swarm-ppl-telemetry-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    Ok(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bound_adds_a_clock_read_per_step_and_100_samples_per_second() {
        // 10 µs steps, 11 µs with a sample each step, 50 ns clock reads:
        // 0.5 % for the clock, 100 × 1 µs = 0.01 % for the samples.
        let b = default_cost_bound(10e-6, 11e-6, 50e-9);
        assert!((b - (0.005 + 1e-4)).abs() < 1e-12, "{b}");
        // Noise that makes every-step faster than off costs nothing.
        assert!((default_cost_bound(10e-6, 9e-6, 0.0)).abs() < 1e-15);
    }
}
