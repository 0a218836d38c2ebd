//! One episode batch of the production step loop (`WorldDemonstrator`'s,
//! the loop of runs and `swarm-ppl bench`) in the physics world through
//! each transport: the single-thread loop, agent threads, agent processes
//! with DESIGN §10's wait policy, and agent processes with spin-then-block.
//! Workloads: the maze (1 robot), two-robot (2), swarm of 8 and of 64, all
//! with 7 lanes and episodes of [`HORIZON`] steps; each iteration
//! demonstrates one batch and discards it, as the learning loop's
//! self-training does. Throughput is in robot-steps (robots × lanes ×
//! steps).
//!
//! Build the agent first: `cargo build --release -p robot-agent`, then
//! `cargo bench -p orchestrator --bench transport`.

use criterion::measurement::WallTime;
use criterion::{
    criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion, Throughput,
};
use orchestrator::demonstrator::WorldDemonstrator;
use orchestrator::transport::process::{default_policy, find_agent_binary, ProcessOptions};
use orchestrator::transport::{Agents, LocalAgents, ProcessAgents, ThreadAgents};
use orchestrator::world::World;
use std::time::Duration;
use swarm_ppl_shared::demonstrator::Demonstrator;
use swarm_ppl_shared::policy::random_theta;
use swarm_ppl_shared::rng::{stream, Role};
use swarm_ppl_shared::scenario::{parse, RobotScenario, MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};
use swarm_ppl_shared::wire::wait::{WaitPolicy, SPIN_THEN_BLOCK_BUDGET};

const LANES: usize = 7;

/// Steps per bench episode: short, so that one iteration of swarm-64 (about
/// a millisecond per world step) fits a sample many times.
const HORIZON: u32 = 200;

/// The bench never checkpoints between batches it measures; past this the
/// replay journal stops growing.
const JOURNAL_LIMIT: usize = 256 << 20;

fn scenarios() -> Vec<(&'static str, RobotScenario)> {
    let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
    let mut all = vec![
        ("maze", parse(MAZE_TOML, "maze.toml").unwrap()),
        (
            "two-robot",
            parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap(),
        ),
        ("swarm-8", swarm.with_robots(8, "swarm.toml").unwrap()),
        ("swarm-64", swarm.with_robots(64, "swarm.toml").unwrap()),
    ];
    for (_, s) in &mut all {
        s.horizon = HORIZON;
    }
    all
}

/// Bench one transport: episode batches of the same random candidates
/// (new start positions each batch), through `WorldDemonstrator`.
fn bench_transport<A: Agents>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    id: BenchmarkId,
    scenario: &RobotScenario,
    agents: A,
) {
    let world = World::new(scenario, LANES).expect("world");
    let mut demo = WorldDemonstrator::new(world, agents, 1).expect("demonstrator");
    let mut rng = stream(1, Role::Es, 0);
    let thetas: Vec<Vec<f64>> = (0..LANES).map(|_| random_theta(&mut rng)).collect();
    group.bench_function(id, |b| {
        b.iter(|| {
            demo.demonstrate(&thetas).expect("demonstrate");
            demo.memory().discard_pending().expect("discard");
        })
    });
}

fn bench(c: &mut Criterion) {
    let bin = find_agent_binary(None);
    if let Err(e) = &bin {
        eprintln!("process transports skipped: {e}");
    }
    let mut group = c.benchmark_group("transport_batch");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (name, scenario) in scenarios() {
        let robots = scenario.robots;
        group.throughput(Throughput::Elements(
            (robots * LANES) as u64 * u64::from(HORIZON),
        ));
        let config = scenario.agent_config();
        let policy = default_policy(robots + 1);
        let id = |transport: &str| BenchmarkId::new(transport, name);
        bench_transport(
            &mut group,
            id("local"),
            &scenario,
            LocalAgents::new(robots, config),
        );
        bench_transport(
            &mut group,
            id("threads"),
            &scenario,
            ThreadAgents::with_policy(robots, config, policy).expect("threads"),
        );
        if let Ok(bin) = &bin {
            for (transport, wait) in [
                ("process", policy),
                (
                    "process_spin_then_block",
                    WaitPolicy::spin_then_block(SPIN_THEN_BLOCK_BUDGET),
                ),
            ] {
                let options = ProcessOptions {
                    agent_bin: Some(bin.clone()),
                    wait: Some(wait),
                    journal_limit_bytes: Some(JOURNAL_LIMIT),
                    ..ProcessOptions::default()
                };
                let agents =
                    ProcessAgents::spawn(robots, config, LANES, options).expect("spawn agents");
                bench_transport(&mut group, id(transport), &scenario, agents);
            }
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
