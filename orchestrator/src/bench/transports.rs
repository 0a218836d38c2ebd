//! Side-by-side throughput of the transports (DESIGN §10: "the
//! multi-process/in-process ratio is measured side by side; report the
//! single-thread loop as a third column"), for `swarm-ppl bench`.
//!
//! Every column drives the production step loop, [`WorldDemonstrator`], in
//! the physics world of a shipped scenario — the hard maze for 1 robot, the
//! two-robot task for 2, the swarm for N — with its horizon set to the
//! bench's steps. One measurement is one episode batch of `lanes` random
//! policies (one `demonstrate` call); robot-steps = robots × lanes × steps.
//! Columns: the single-thread loop (`local`, G = 1), agent threads
//! (`threads`, default G), agent processes with G = 1 and G = 2
//! (`processes_g1`, `processes_g2`), and optionally processes under each
//! wait strategy of docs/TRANSPORT.md.

use crate::demonstrator::{StepSplit, WorldDemonstrator};
use crate::transport::process::{
    default_policy, find_agent_binary, online_cores, other_running_tasks,
};
use crate::transport::{Agents, LocalAgents, ProcessAgents, ProcessOptions, ThreadAgents};
use crate::world::groups::default_groups;
use crate::world::World;
use serde_json::{json, Value};
use std::time::{Duration, Instant};
use swarm_ppl_shared::demonstrator::Demonstrator;
use swarm_ppl_shared::policy::random_theta;
use swarm_ppl_shared::rng::{stream, Role};
use swarm_ppl_shared::scenario::{parse, RobotScenario, MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};
use swarm_ppl_shared::wire::wait::stats::{self, WaitStats};
use swarm_ppl_shared::wire::wait::{WaitPolicy, SPIN_THEN_BLOCK_BUDGET};
use swarm_ppl_shared::{Error, Result};

/// Timed repetitions per column; the median is reported.
pub const REPETITIONS: usize = 5;

/// Seed of the bench's candidates and start positions.
const SEED: u64 = 2011;

/// The bench checkpoints between batches; this bounds the replay journal
/// within one.
const JOURNAL_LIMIT: usize = 256 << 20;

/// What one `bench` measures.
#[derive(Debug, Clone)]
pub struct BenchSpec {
    /// Lanes (episodes side by side).
    pub lanes: usize,
    /// World steps per timed batch.
    pub steps: u32,
    /// Also measure processes under each wait strategy (spin, yield,
    /// spin-then-yield, spin-then-block).
    pub wait_strategies: bool,
    /// How the agent processes are started (binary, environment).
    pub process: ProcessOptions,
}

/// The scenario of `robots` robots: the maze (1), two-robot (2), swarm (N),
/// with horizon `steps`.
pub fn scenario_for(robots: usize, steps: u32) -> Result<RobotScenario> {
    let mut s = match robots {
        1 => parse(MAZE_TOML, "maze.toml")?,
        2 => parse(TWO_ROBOT_TOML, "two-robot.toml")?,
        n => parse(SWARM_TOML, "swarm.toml")?.with_robots(n, "swarm.toml")?,
    };
    s.horizon = steps;
    Ok(s)
}

/// Process options for the bench: the `robot-agent` binary if there is
/// one, else — when this is the `swarm-ppl` executable — itself in agent
/// mode (the same fallback as `run`).
pub fn bench_process_options(as_agent_env: &str) -> ProcessOptions {
    let mut options = ProcessOptions {
        journal_limit_bytes: Some(JOURNAL_LIMIT),
        ..ProcessOptions::default()
    };
    if find_agent_binary(None).is_err() {
        let exe = std::env::current_exe().ok();
        let is_orchestrator = exe
            .as_ref()
            .and_then(|e| e.file_stem())
            .is_some_and(|n| n == "swarm-ppl");
        if let (Some(exe), true) = (exe, is_orchestrator) {
            options.agent_bin = Some(exe);
            options.env.push((as_agent_env.into(), "1".into()));
        }
    }
    options
}

/// The step loop over any transport.
type BenchDemo = WorldDemonstrator<Box<dyn Agents>>;

/// One column: its name, G, and its agents (or why they could not start).
struct Column {
    name: String,
    demo: Result<BenchDemo>,
    rates: Vec<f64>,
    /// Where the timed batches' step time went, summed.
    split: StepSplit,
    /// What this process's per-step waits did in the timed batches.
    waits: WaitStats,
}

/// `stats` as JSON: per mode the waits begun in it and their mean µs,
/// then the parked ones, the ones with a slow yield, the long ones.
fn waits_json(s: &WaitStats) -> Value {
    let mean = |n: u64, t: Duration| {
        if n == 0 {
            Value::Null
        } else {
            json!(t.as_secs_f64() * 1e6 / n as f64)
        }
    };
    let mode = |i: usize| json!({ "waits": s.waits[i], "mean_us": mean(s.waits[i], s.time[i]) });
    json!({
        "spin": mode(0),
        "yield": mode(1),
        "block": mode(2),
        "parked": { "waits": s.parked, "mean_us": mean(s.parked, s.parked_time) },
        "slow_yield_waits": s.slow_yields,
        "long_waits": s.long,
    })
}

fn column_json(c: &Column) -> Value {
    match &c.demo {
        Err(e) => json!({ "error": e.to_string() }),
        Ok(demo) => {
            let mut rates = c.rates.clone();
            rates.sort_by(f64::total_cmp);
            let median = rates.get(rates.len() / 2).copied();
            let (wait, world, send) = c.split.per_step_us();
            json!({
                "robot_steps_per_s": median,
                "groups": demo.groups(),
                "all_rates": rates,
                // Mean µs per world step over the timed batches (all G
                // groups of a step together): see `StepSplit`.
                "us_per_step": { "wait": wait, "world": world, "send": send },
                // This process's per-step waits (for `threads`, the agent
                // threads' too): the orchestrator side of issue 27.
                "waits": waits_json(&c.waits),
            })
        }
    }
}

fn rate(v: &Value) -> Option<f64> {
    v.get("robot_steps_per_s").and_then(Value::as_f64)
}

fn ratio(a: Option<f64>, b: Option<f64>) -> Value {
    match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => json!(a / b),
        _ => Value::Null,
    }
}

/// The wait strategies of docs/TRANSPORT.md's table, as process columns.
/// `observing` is the default policy of the run (which observes).
fn strategies(observing: WaitPolicy) -> Vec<(&'static str, WaitPolicy)> {
    let mut spin = WaitPolicy::adaptive(1, 1);
    spin.spin_before_yield = Duration::MAX;
    spin.observe = false;
    let mut yield_ = WaitPolicy::adaptive(usize::MAX, 1);
    yield_.observe = false;
    let mut spin_then_yield = WaitPolicy::adaptive(1, 1);
    spin_then_yield.observe = false;
    vec![
        ("processes_spin", spin),
        ("processes_yield", yield_),
        ("processes_spin_then_yield", spin_then_yield),
        ("processes_observing", observing),
        (
            "processes_spin_then_block",
            WaitPolicy::spin_then_block(SPIN_THEN_BLOCK_BUDGET),
        ),
        ("processes_block", WaitPolicy::blocking()),
    ]
}

/// Measure `robots` robots: every column, interleaved (after an untimed warm-up
/// batch, one timed batch of each in turn, [`REPETITIONS`] rounds), so a change of the machine's load
/// hits all columns alike. `stop()` is asked between batches.
pub fn bench_robots(spec: &BenchSpec, robots: usize, stop: &dyn Fn() -> bool) -> Value {
    let scenario = match scenario_for(robots, spec.steps) {
        Ok(s) => s,
        Err(e) => return json!({ "robots": robots, "error": e.to_string() }),
    };
    // Counted before this bench's agents start.
    let others = other_running_tasks();
    let policy = default_policy(robots + 1);
    let mut columns = columns(spec, &scenario, robots, policy);
    let interrupted = measure(&mut columns, spec.lanes, robots, stop);
    let mut cols = serde_json::Map::new();
    for c in &columns {
        cols.insert(c.name.clone(), column_json(c));
    }
    let r = |name: &str| cols.get(name).and_then(rate);
    let (g1, g2) = (r("processes_g1"), r("processes_g2"));
    let (best_groups, best) = match (g1, g2) {
        (Some(a), Some(b)) if b > a => (Some(2), Some(b)),
        (Some(a), _) => (Some(1), Some(a)),
        (None, Some(b)) => (Some(2), Some(b)),
        (None, None) => (None, None),
    };
    let ratios = ratios(&cols, best, g1, g2);
    let mut out = serde_json::Map::new();
    out.insert("robots".into(), json!(robots));
    out.insert("workload".into(), json!(scenario.name));
    out.insert("lanes".into(), json!(spec.lanes));
    out.insert("steps".into(), json!(spec.steps));
    out.insert("cores".into(), json!(online_cores()));
    out.insert("other_running_tasks".into(), json!(others));
    out.insert("poll".into(), json!(format!("{:?}", policy.poll)));
    out.insert("groups".into(), json!(best_groups));
    out.insert("columns".into(), Value::Object(cols));
    out.insert("ratios".into(), Value::Object(ratios));
    if interrupted {
        out.insert("interrupted".into(), json!(true));
    }
    Value::Object(out)
}

/// Every column of `robots` robots on `scenario`, its agents started (or
/// why they could not be): local, threads, processes with one lane group
/// and with two, then, when asked, each wait strategy.
fn columns(
    spec: &BenchSpec,
    scenario: &RobotScenario,
    robots: usize,
    policy: WaitPolicy,
) -> Vec<Column> {
    let config = scenario.agent_config();
    let lanes = spec.lanes;
    let demo = |agents: Result<Box<dyn Agents>>, groups: usize| {
        let world = World::new(scenario, lanes)?;
        WorldDemonstrator::with_groups(world, agents?, SEED, groups)
    };
    let process = |wait: Option<WaitPolicy>| -> Result<Box<dyn Agents>> {
        let mut options = spec.process.clone();
        options.wait = wait;
        Ok(Box::new(ProcessAgents::spawn(
            robots, config, lanes, options,
        )?))
    };
    let g = default_groups(lanes);
    let mut named: Vec<(String, Result<BenchDemo>)> = vec![
        (
            "local".into(),
            demo(Ok(Box::new(LocalAgents::new(robots, config))), 1),
        ),
        (
            "threads".into(),
            demo(
                ThreadAgents::new(robots, config).map(|a| Box::new(a) as Box<dyn Agents>),
                g,
            ),
        ),
        ("processes_g1".into(), demo(process(None), 1)),
    ];
    if lanes >= 2 {
        named.push(("processes_g2".into(), demo(process(None), 2)));
    }
    if spec.wait_strategies {
        for (name, p) in strategies(policy) {
            named.push((name.into(), demo(process(Some(p)), g)));
        }
    }
    named
        .into_iter()
        .map(|(name, demo)| Column {
            name,
            demo,
            rates: Vec::new(),
            split: StepSplit::default(),
            waits: WaitStats::default(),
        })
        .collect()
}

/// The untimed warm-up batch, then [`REPETITIONS`] rounds of one timed
/// batch per column; a column whose batch fails keeps its error. Whether
/// `stop()` cut the rounds short.
fn measure(columns: &mut [Column], lanes: usize, robots: usize, stop: &dyn Fn() -> bool) -> bool {
    let mut rng = stream(SEED, Role::Es, robots as u64);
    let mut thetas =
        |n: usize| -> Vec<Vec<f64>> { (0..n).map(|_| random_theta(&mut rng)).collect() };
    let warm = thetas(lanes);
    stats::enable();
    for c in columns.iter_mut() {
        if let Ok(d) = &mut c.demo {
            // The warm-up batch is not split: measuring starts after it.
            match batch(d, &warm) {
                Ok(_) => d.measure_split(),
                Err(e) => c.demo = Err(e),
            }
        }
    }
    for _ in 0..REPETITIONS {
        let candidates = thetas(lanes);
        for c in columns.iter_mut() {
            if stop() {
                return true;
            }
            let Ok(d) = &mut c.demo else { continue };
            stats::take();
            match batch(d, &candidates) {
                Ok(r) => {
                    c.rates.push(r);
                    c.split += d.take_split().unwrap_or_default();
                    c.waits += stats::take();
                }
                Err(e) => c.demo = Err(e),
            }
        }
    }
    false
}

/// The columns' rates against each other: the best process column against
/// local and threads, threads against local, two lane groups against one,
/// and each process column against local.
fn ratios(
    cols: &serde_json::Map<String, Value>,
    best: Option<f64>,
    g1: Option<f64>,
    g2: Option<f64>,
) -> serde_json::Map<String, Value> {
    let r = |name: &str| cols.get(name).and_then(rate);
    let mut ratios = serde_json::Map::new();
    ratios.insert("process_vs_local".into(), ratio(best, r("local")));
    ratios.insert("process_vs_threads".into(), ratio(best, r("threads")));
    ratios.insert("threads_vs_local".into(), ratio(r("threads"), r("local")));
    ratios.insert("g2_vs_g1".into(), ratio(g2, g1));
    for (name, v) in cols {
        if name.starts_with("processes_") {
            ratios.insert(format!("{name}_vs_local"), ratio(rate(v), r("local")));
        }
    }
    ratios
}

/// One batch of `thetas` through `demo`, then the PPL loop's bookkeeping
/// (untimed: checkpoint, discard); robot-steps per second of the batch.
fn batch(demo: &mut WorldDemonstrator<Box<dyn Agents>>, thetas: &[Vec<f64>]) -> Result<f64> {
    let before = demo.robot_steps();
    let t = Instant::now();
    let shown = demo.demonstrate(thetas)?;
    let elapsed = t.elapsed().as_secs_f64();
    if shown.len() != thetas.len() {
        return Err(Error::agent("the bench batch lost candidates"));
    }
    demo.memory().checkpoint()?;
    demo.memory().discard_pending()?;
    Ok((demo.robot_steps() - before) as f64 / elapsed.max(1e-9))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bench whose process columns cannot start (no such binary).
    fn spec_without_agent_binary(lanes: usize, steps: u32) -> BenchSpec {
        BenchSpec {
            lanes,
            steps,
            wait_strategies: false,
            process: ProcessOptions {
                agent_bin: Some("/nonexistent/robot-agent".into()),
                ..ProcessOptions::default()
            },
        }
    }

    #[test]
    fn reports_every_column_even_without_the_agent_binary() {
        let run = bench_robots(&spec_without_agent_binary(2, 20), 1, &|| false);
        let cols = &run["columns"];
        assert!(rate(&cols["local"]).is_some_and(|r| r > 0.0), "{run}");
        assert!(rate(&cols["threads"]).is_some_and(|r| r > 0.0), "{run}");
        for col in ["processes_g1", "processes_g2"] {
            assert!(cols[col]["error"].is_string(), "{col}: {}", cols[col]);
        }
        assert!(run["ratios"]["threads_vs_local"].is_f64());
        // Where the step time went: the world always takes some; local
        // agents never wait, threads do.
        let split = |col: &str, part: &str| cols[col]["us_per_step"][part].as_f64().unwrap();
        assert!(split("local", "world") > 0.0, "{run}");
        assert!(split("local", "send") > 0.0, "{run}");
        assert!(split("threads", "wait") > 0.0, "{run}");
        assert!(run["ratios"]["process_vs_local"].is_null());
        assert_eq!(
            cols["local"]["all_rates"].as_array().unwrap().len(),
            REPETITIONS
        );
    }

    #[test]
    fn a_stop_request_ends_the_rounds() {
        let run = bench_robots(&spec_without_agent_binary(1, 10), 1, &|| true);
        assert_eq!(run["interrupted"], json!(true));
    }
}
