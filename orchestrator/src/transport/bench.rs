//! Side-by-side throughput of the transports on one workload (DESIGN §10:
//! "the multi-process/in-process ratio is measured side by side; report the
//! single-thread loop as a third column"), for `swarm-ppl bench`.
//!
//! Workload: the physics world ([`crate::world::World`]) with the shipped
//! scenarios — the hard maze for 1 robot, the two-robot task for 2, the
//! swarm for N — or the synthetic fake world of [`super::synthetic`]; one
//! episode batch of `lanes` random policies and `steps` steps per
//! measurement, robot-steps = robots × lanes × steps.

use super::process::{
    default_policy, find_agent_binary, online_cores, other_running_tasks, ProcessOptions,
};
use super::synthetic::{run_episode, FakeWorld, LockstepWorld, Workload};
use super::{Agents, LocalAgents, ProcessAgents, ThreadAgents};
use crate::world::World;
use serde_json::{json, Value};
use std::time::Instant;
use swarm_ppl_shared::scenario::{parse, RobotScenario, MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};
use swarm_ppl_shared::wire::wait::{WaitPolicy, SPIN_THEN_BLOCK_BUDGET};
use swarm_ppl_shared::Result;

/// Timed repetitions per transport; the median is reported.
const REPETITIONS: usize = 5;

/// Seed of the bench's candidates and start positions.
const SEED: u64 = 2011;

/// Steps of the untimed warm-up episode.
const WARM_UP_STEPS: u32 = 200;

fn column(rates: Result<Vec<f64>>, robot_lanes: usize) -> Value {
    match rates {
        Err(e) => json!({ "error": e.to_string() }),
        Ok(mut rates) => {
            rates.sort_by(f64::total_cmp);
            let median = rates[rates.len() / 2];
            json!({
                "robot_steps_per_s": median,
                "us_per_step": 1e6 * robot_lanes as f64 / median,
                "all_rates": rates,
            })
        }
    }
}

fn rate(v: &Value) -> Option<f64> {
    v.get("robot_steps_per_s").and_then(Value::as_f64)
}

fn ratio(a: &Value, b: &Value) -> Value {
    match (rate(a), rate(b)) {
        (Some(a), Some(b)) if b > 0.0 => json!(a / b),
        _ => Value::Null,
    }
}

/// A transport under test, its own world, and its measured rates so far.
struct Column {
    name: String,
    agents: Result<Box<dyn Agents>>,
    world: Box<dyn LockstepWorld>,
    rates: Vec<f64>,
}

/// Which world the bench steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BenchWorld {
    /// The physics world with the shipped scenarios.
    Physics,
    /// The synthetic fake world (no physics cost).
    Synthetic,
}

/// The scenario of `robots` robots: the maze (1), two-robot (2), swarm (N).
fn scenario_for(robots: usize) -> Result<RobotScenario> {
    match robots {
        1 => parse(MAZE_TOML, "maze.toml"),
        2 => parse(TWO_ROBOT_TOML, "two-robot.toml"),
        n => parse(SWARM_TOML, "swarm.toml")?.with_robots(n, "swarm.toml"),
    }
}

fn make_world(
    kind: BenchWorld,
    scenario: Option<&RobotScenario>,
    robots: usize,
    lanes: usize,
) -> Result<Box<dyn LockstepWorld>> {
    match (kind, scenario) {
        (BenchWorld::Physics, Some(s)) => Ok(Box::new(World::new(s, lanes)?)),
        _ => Ok(Box::new(FakeWorld::new(robots, lanes))),
    }
}

/// Robot-steps per second of the single-thread loop, agent threads,
/// agent processes (DESIGN §10 policy) and agent processes with
/// spin-then-block, for each robot count, with their ratios.
pub fn bench_transports(robots: &[usize], lanes: usize, steps: u32) -> Value {
    bench_transports_with(robots, lanes, steps, BenchWorld::Physics, &[])
}

/// [`bench_transports`] plus agent-process columns of other wait policies.
///
/// The transports of one robot count are measured interleaved (one timed
/// episode of each in turn, 5 rounds, medians reported), so a
/// change of the machine's load hits all columns alike; idle agents park.
pub fn bench_transports_with(
    robots: &[usize],
    lanes: usize,
    steps: u32,
    world: BenchWorld,
    extra: &[(&str, WaitPolicy)],
) -> Value {
    let cores = online_cores();
    let bin = find_agent_binary(None);
    let runs: Vec<Value> = robots
        .iter()
        .map(|&n| {
            let scenario = match world {
                BenchWorld::Physics => match scenario_for(n) {
                    Ok(s) => Some(s),
                    Err(e) => return json!({ "robots": n, "error": e.to_string() }),
                },
                BenchWorld::Synthetic => None,
            };
            let workload = scenario
                .as_ref()
                .map_or("synthetic".to_string(), |s| s.name.clone());
            let config = Workload {
                robots: n,
                lanes,
                steps,
                batches: 1,
                seed: SEED,
            }
            .agent_config();
            // Decided once, before anything of this run is busy, and used by
            // the threads and the process column alike.
            let policy = default_policy(n + 1);
            let others = other_running_tasks();
            let process = |wait: Option<WaitPolicy>| -> Result<Box<dyn Agents>> {
                let bin = bin.as_ref().map_err(clone_error)?;
                let options = ProcessOptions {
                    agent_bin: Some(bin.clone()),
                    wait,
                    ..ProcessOptions::default()
                };
                Ok(Box::new(ProcessAgents::spawn(n, config, lanes, options)?))
            };
            let mut named = vec![
                (
                    "local".to_string(),
                    Ok(Box::new(LocalAgents::new(n, config)) as Box<dyn Agents>),
                ),
                (
                    "threads".to_string(),
                    ThreadAgents::with_policy(n, config, policy)
                        .map(|a| Box::new(a) as Box<dyn Agents>),
                ),
                ("process".to_string(), process(Some(policy))),
                (
                    "process_spin_then_block".to_string(),
                    process(Some(WaitPolicy::spin_then_block(SPIN_THEN_BLOCK_BUDGET))),
                ),
            ];
            named.extend(
                extra
                    .iter()
                    .map(|(name, p)| (name.to_string(), process(Some(*p)))),
            );
            let mut columns: Vec<Column> = Vec::with_capacity(named.len());
            for (name, agents) in named {
                match make_world(world, scenario.as_ref(), n, lanes) {
                    Ok(w) => columns.push(Column {
                        name,
                        agents,
                        world: w,
                        rates: Vec::new(),
                    }),
                    Err(e) => return json!({ "robots": n, "error": e.to_string() }),
                }
            }
            for c in &mut columns {
                if let Ok(a) = &mut c.agents {
                    let warm = steps.min(WARM_UP_STEPS);
                    if let Err(e) = run_episode(a.as_mut(), c.world.as_mut(), lanes, warm, SEED) {
                        c.agents = Err(e);
                    }
                }
            }
            for rep in 0..REPETITIONS {
                for c in &mut columns {
                    let Ok(a) = &mut c.agents else { continue };
                    // Untimed: keeps the process transport's replay journal short.
                    let timed = a.checkpoint().and_then(|()| {
                        let t = Instant::now();
                        let seed = SEED + 1 + rep as u64;
                        let done = run_episode(a.as_mut(), c.world.as_mut(), lanes, steps, seed)?;
                        Ok(done as f64 / t.elapsed().as_secs_f64())
                    });
                    match timed {
                        Ok(r) => c.rates.push(r),
                        Err(e) => c.agents = Err(e),
                    }
                }
            }
            let mut out = serde_json::Map::new();
            for c in columns {
                let rates = match c.agents {
                    Ok(_) => Ok(c.rates),
                    Err(e) => Err(e),
                };
                out.insert(c.name, column(rates, n * lanes));
            }
            let mut ratios = serde_json::Map::new();
            let local = out["local"].clone();
            for (name, v) in &out {
                if name != "local" {
                    ratios.insert(format!("{name}_vs_local"), ratio(v, &local));
                }
            }
            ratios.insert(
                "process_vs_threads".into(),
                ratio(&out["process"], &out["threads"]),
            );
            out.insert("robots".into(), json!(n));
            out.insert("workload".into(), json!(workload));
            out.insert("busy_processes".into(), json!(n + 1));
            out.insert("other_running_tasks".into(), json!(others));
            out.insert("poll".into(), json!(format!("{:?}", policy.poll)));
            out.insert("ratios".into(), Value::Object(ratios));
            Value::Object(out)
        })
        .collect();
    json!({
        "world": format!("{world:?}"),
        "lanes": lanes,
        "steps": steps,
        "cores": cores,
        "repetitions": REPETITIONS,
        "runs": runs,
    })
}

fn clone_error(e: &swarm_ppl_shared::Error) -> swarm_ppl_shared::Error {
    swarm_ppl_shared::Error::new(e.kind(), e.message())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_every_column_even_without_the_agent_binary() {
        let v = bench_transports(&[1], 2, 20);
        let run = &v["runs"][0];
        assert!(rate(&run["local"]).is_some_and(|r| r > 0.0));
        assert!(rate(&run["threads"]).is_some_and(|r| r > 0.0));
        // The unit tests run without robot-agent next to them: the process
        // columns then carry an error rather than a number.
        for col in ["process", "process_spin_then_block"] {
            assert!(
                rate(&run[col]).is_some() || run[col]["error"].is_string(),
                "{col}: {}",
                run[col]
            );
        }
        assert!(run["ratios"]["threads_vs_local"].is_f64());
        assert_eq!(
            run["local"]["all_rates"].as_array().unwrap().len(),
            REPETITIONS
        );
    }

    /// `cargo test --release -p orchestrator --lib -- --ignored --nocapture
    /// print_bench` (after `cargo build --release -p robot-agent`); robot
    /// counts, lanes and steps from `BENCH_ROBOTS` (e.g. "1,2,8"),
    /// `BENCH_LANES`, `BENCH_STEPS`; `BENCH_WORLD=synthetic` for the fake
    /// world; extra process columns: `BENCH_BUDGETS_US` (yield, then park
    /// after that budget), `BENCH_BLOCK_US` (the same, every message
    /// notified) and `BENCH_SPIN_US` (spin that long, then yield).
    #[test]
    #[ignore = "a measurement, not a test"]
    fn print_bench() {
        let env = |k: &str, d: &str| std::env::var(k).unwrap_or_else(|_| d.to_string());
        let robots: Vec<usize> = env("BENCH_ROBOTS", "1,2,8")
            .split(',')
            .map(|s| s.trim().parse().expect("BENCH_ROBOTS"))
            .collect();
        let lanes = env("BENCH_LANES", "7").parse().expect("BENCH_LANES");
        let steps = env("BENCH_STEPS", "2000").parse().expect("BENCH_STEPS");
        let budgets: Vec<u64> = env("BENCH_BUDGETS_US", "")
            .split(',')
            .filter(|s| !s.trim().is_empty())
            .map(|s| s.trim().parse().expect("BENCH_BUDGETS_US"))
            .collect();
        let extra: Vec<(String, WaitPolicy)> = budgets
            .iter()
            .map(|&us| {
                let mut p = WaitPolicy::adaptive(usize::MAX, 1);
                p.busy_budget = std::time::Duration::from_micros(us);
                (format!("process_yield_{us}us"), p)
            })
            .collect();
        let mut extra = extra;
        for us in env("BENCH_BLOCK_US", "")
            .split(',')
            .filter(|s| !s.trim().is_empty())
            .map(|s| s.trim().parse::<u64>().expect("BENCH_BLOCK_US"))
        {
            let mut p = WaitPolicy::adaptive(usize::MAX, 1);
            p.busy_budget = std::time::Duration::from_micros(us);
            p.always_notify = true;
            extra.push((format!("process_yield_then_block_{us}us"), p));
        }
        for us in env("BENCH_SPIN_US", "")
            .split(',')
            .filter(|s| !s.trim().is_empty())
            .map(|s| s.trim().parse::<u64>().expect("BENCH_SPIN_US"))
        {
            let mut p = WaitPolicy::adaptive(1, 1);
            p.spin_before_yield = std::time::Duration::from_micros(us);
            extra.push((format!("process_spin_{us}us_then_yield"), p));
        }
        let extra: Vec<(&str, WaitPolicy)> = extra.iter().map(|(n, p)| (n.as_str(), *p)).collect();
        let kind = match env("BENCH_WORLD", "physics").as_str() {
            "synthetic" => BenchWorld::Synthetic,
            _ => BenchWorld::Physics,
        };
        let v = bench_transports_with(&robots, lanes, steps, kind, &extra);
        println!("{}", serde_json::to_string_pretty(&v).unwrap());
    }
}
