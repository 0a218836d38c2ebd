//! One lockstep world step (sense, act, apply) in the physics world through
//! each transport: the single-thread loop, agent threads, agent processes
//! with DESIGN §10's wait policy, and agent processes with spin-then-block.
//! Workloads: the maze (1 robot), two-robot (2), swarm of 8 and of 64, all
//! with 7 lanes; every H steps the batch ends and a new one begins, as in
//! the learning loop. Throughput is in robot-steps (robots × lanes).
//!
//! Build the agent first: `cargo build --release -p robot-agent`, then
//! `cargo bench -p orchestrator --bench transport`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use orchestrator::test_support::synthetic::LockstepWorld;
use orchestrator::transport::process::{default_policy, find_agent_binary, ProcessOptions};
use orchestrator::transport::{Agents, LocalAgents, ProcessAgents, ThreadAgents};
use orchestrator::world::World;
use std::time::Duration;
use swarm_ppl_shared::policy::{random_theta, MOTORS, SENSORS};
use swarm_ppl_shared::rng::{derive_seed, stream, Role};
use swarm_ppl_shared::scenario::{parse, RobotScenario, MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};
use swarm_ppl_shared::wire::to_agent::AgentConfig;
use swarm_ppl_shared::wire::wait::{WaitPolicy, SPIN_THEN_BLOCK_BUDGET};

const LANES: usize = 7;

/// The bench never checkpoints between batches it measures; past this the
/// replay journal stops growing.
const JOURNAL_LIMIT: usize = 256 << 20;

fn scenarios() -> Vec<(&'static str, RobotScenario)> {
    let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
    vec![
        ("maze", parse(MAZE_TOML, "maze.toml").unwrap()),
        (
            "two-robot",
            parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap(),
        ),
        ("swarm-8", swarm.with_robots(8, "swarm.toml").unwrap()),
        ("swarm-64", swarm.with_robots(64, "swarm.toml").unwrap()),
    ]
}

/// Steps the world with one batch of random policies, restarting the batch
/// every H steps.
struct Stepper {
    world: World,
    horizon: u32,
    sensors: Vec<f64>,
    motors: Vec<f64>,
    thetas: Vec<Vec<f64>>,
    step: u32,
    batch: u64,
}

impl Stepper {
    fn new(scenario: &RobotScenario) -> Self {
        let mut rng = stream(1, Role::Es, 0);
        let n = scenario.robots * LANES;
        Stepper {
            world: World::new(scenario, LANES).unwrap(),
            horizon: scenario.horizon,
            sensors: vec![0.0; n * SENSORS],
            motors: vec![0.0; n * MOTORS],
            thetas: (0..LANES).map(|_| random_theta(&mut rng)).collect(),
            step: 0,
            batch: 0,
        }
    }

    fn begin(&mut self, agents: &mut dyn Agents) {
        let lanes: Vec<(u64, &[f64])> = self
            .thetas
            .iter()
            .enumerate()
            .map(|(l, t)| (self.batch * LANES as u64 + l as u64, t.as_slice()))
            .collect();
        agents.begin(&lanes).expect("begin");
        let seeds: Vec<u64> = (0..LANES as u64)
            .map(|l| derive_seed(1, Role::Starts, self.batch * LANES as u64 + l))
            .collect();
        LockstepWorld::reset(&mut self.world, &seeds).expect("reset");
        self.step = 0;
    }

    fn step(&mut self, agents: &mut dyn Agents) {
        if self.step == self.horizon {
            agents.end().expect("end");
            agents.discard_pending().expect("discard");
            self.batch += 1;
            self.begin(agents);
        }
        LockstepWorld::sense(&mut self.world, self.step, &mut self.sensors);
        agents
            .act(self.step, &self.sensors, &mut self.motors)
            .expect("act");
        LockstepWorld::step(&mut self.world, &self.motors);
        self.step += 1;
    }
}

fn bench(c: &mut Criterion) {
    let bin = find_agent_binary(None);
    if let Err(e) = &bin {
        eprintln!("process transports skipped: {e}");
    }
    let mut group = c.benchmark_group("transport_step");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (name, scenario) in scenarios() {
        let robots = scenario.robots;
        group.throughput(Throughput::Elements((robots * LANES) as u64));
        let config = AgentConfig {
            epsilon: scenario.learning.epsilon,
            horizon: scenario.horizon,
            knn: scenario.learning.knn,
        };
        let policy = default_policy(robots + 1);
        let mut run = |transport: &str, agents: &mut dyn Agents| {
            let mut s = Stepper::new(&scenario);
            s.begin(agents);
            group.bench_function(BenchmarkId::new(transport, name), |b| {
                b.iter(|| s.step(agents))
            });
        };
        run("local", &mut LocalAgents::new(robots, config));
        run(
            "threads",
            &mut ThreadAgents::with_policy(robots, config, policy).expect("threads"),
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
                let mut agents =
                    ProcessAgents::spawn(robots, config, LANES, options).expect("spawn agents");
                run(transport, &mut agents);
            }
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
