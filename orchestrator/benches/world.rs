//! Speed of the physics world (DESIGN §10: budget ≤ 3 µs per robot-step).
//!
//! - `world/sense+step/*`: the world alone — 8 IR rays per robot, motors
//!   applied, one rapier step, outcomes updated — driven by a cheap fixed
//!   rule so the robots move, touch walls and each other. Throughput is in
//!   robot-steps (robots × lanes per iteration); resets every H steps are
//!   included.
//! - `world/ir/*`: the 8 IR rays of every robot alone, cast analytically
//!   (`World::sense`) or through rapier's query pipeline (the cross-check,
//!   `World::sense_with_rapier`), on the same poses.
//! - `world/episode/*`: whole episode batches as the learning loop runs
//!   them: one random policy per lane (`AgentCore`: policy net + BvR
//!   clustering per robot) for H steps, 7 lanes.
//!
//! Time is the benchmark thread's **CPU time** (`CLOCK_THREAD_CPUTIME_ID`),
//! not wall time: the 2-core machine is shared, and the budget is per core.
//! Set `WORLD_BENCH_WALL=1` to measure wall time instead.
//!
//! Run: `cargo bench -p orchestrator --bench world`.

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use orchestrator::world::World;
use robot_agent::core::AgentCore;
use std::time::{Duration, Instant};
use swarm_ppl_shared::policy::{random_theta, MOTORS, SENSORS};
use swarm_ppl_shared::rng::{stream, Role};
use swarm_ppl_shared::scenario::{parse, RobotScenario, MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};

/// CPU time of the calling thread.
fn thread_cpu() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec into `ts`, which outlives the call.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

/// Criterion measurement: the thread's CPU time, or wall time when
/// `WORLD_BENCH_WALL` is set.
struct CpuTime {
    wall: bool,
}

impl Measurement for CpuTime {
    type Intermediate = (Duration, Instant);
    type Value = Duration;

    fn start(&self) -> Self::Intermediate {
        (thread_cpu(), Instant::now())
    }
    fn end(&self, (cpu, wall): Self::Intermediate) -> Duration {
        if self.wall {
            wall.elapsed()
        } else {
            thread_cpu() - cpu
        }
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, value: &Duration) -> f64 {
        value.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        // Values are nanoseconds, as for wall time: reuse its formatting.
        WallTime.formatter()
    }
}

/// A cheap reactive rule: forward, turn away from the nearer side.
fn braitenberg(ir: &[f64], m: &mut [f64]) {
    let right = ir[0] + ir[1] + ir[2];
    let left = ir[5] + ir[6] + ir[7];
    m[0] = 1.0 - ir[0].max(ir[7]);
    m[1] = (right - left + 0.1).clamp(-1.0, 1.0);
}

fn cases() -> Vec<(&'static str, RobotScenario, usize)> {
    let maze = parse(MAZE_TOML, "maze.toml").unwrap();
    let two = parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap();
    let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
    vec![
        ("maze 1x1", maze.clone(), 1),
        ("maze 1x7", maze, 7),
        ("two-robot 2x7", two, 7),
        ("swarm 8x7", swarm, 7),
    ]
}

fn sense_step(c: &mut Criterion<CpuTime>) {
    let mut group = c.benchmark_group("world/sense+step");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    for (name, scenario, lanes) in cases() {
        let mut world = World::new(&scenario, lanes).unwrap();
        let seeds: Vec<u64> = (0..lanes as u64).collect();
        let n = scenario.robots * lanes;
        let (mut ir, mut motors) = (vec![0.0; n * SENSORS], vec![0.0; n * MOTORS]);
        let horizon = u64::from(scenario.horizon);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter_custom(|iters| {
                let start = CpuTime { wall: wall_clock() }.start();
                for i in 0..iters {
                    if i % horizon == 0 {
                        world.reset(&seeds);
                    }
                    world.step_scripted(&mut ir, &mut motors, braitenberg);
                }
                CpuTime { wall: wall_clock() }.end(start)
            })
        });
    }
    group.finish();
}

fn rays(c: &mut Criterion<CpuTime>) {
    let mut group = c.benchmark_group("world/ir");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for (name, scenario, lanes) in cases().into_iter().skip(1) {
        let mut world = World::new(&scenario, lanes).unwrap();
        let seeds: Vec<u64> = (0..lanes as u64).collect();
        world.reset(&seeds);
        let n = scenario.robots * lanes;
        let (mut ir, mut motors) = (vec![0.0; n * SENSORS], vec![0.0; n * MOTORS]);
        // Move away from the start so rays see walls and robots.
        for _ in 0..300 {
            world.step_scripted(&mut ir, &mut motors, braitenberg);
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::new("analytic", name), |b| {
            b.iter(|| world.sense(&mut ir))
        });
        group.bench_function(BenchmarkId::new("rapier", name), |b| {
            b.iter(|| {
                for lane in 0..lanes {
                    for r in 0..scenario.robots {
                        let at = (r * lanes + lane) * SENSORS;
                        world.sense_with_rapier(lane, r, &mut ir[at..at + SENSORS]);
                    }
                }
            })
        });
    }
    group.finish();
}

fn episodes(c: &mut Criterion<CpuTime>) {
    let mut group = c.benchmark_group("world/episode");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    for (name, scenario, lanes) in cases().into_iter().skip(1) {
        let robots = scenario.robots;
        let config = scenario.agent_config();
        let mut agents = vec![AgentCore::new(config); robots];
        let mut world = World::new(&scenario, lanes).unwrap();
        let n = robots * lanes;
        let (mut ir, mut motors) = (vec![0.0; n * SENSORS], vec![0.0; n * MOTORS]);
        let mut rng = stream(1, Role::Init, 0);
        let mut episode = 0u64;
        group.throughput(Throughput::Elements(n as u64 * u64::from(scenario.horizon)));
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                let thetas: Vec<Vec<f64>> = (0..lanes).map(|_| random_theta(&mut rng)).collect();
                let batch: Vec<(u64, &[f64])> = thetas
                    .iter()
                    .enumerate()
                    .map(|(l, t)| (episode * lanes as u64 + l as u64, t.as_slice()))
                    .collect();
                for a in &mut agents {
                    a.begin(&batch).unwrap();
                }
                let seeds: Vec<u64> = (0..lanes as u64).map(|l| episode * 100 + l).collect();
                world.reset(&seeds);
                for _ in 0..scenario.horizon {
                    world.sense(&mut ir);
                    for (a, (x, m)) in agents.iter_mut().zip(
                        ir.chunks_exact(lanes * SENSORS)
                            .zip(motors.chunks_exact_mut(lanes * MOTORS)),
                    ) {
                        a.act(x, m);
                    }
                    world.step(&motors);
                }
                for a in &mut agents {
                    a.end();
                    a.discard_pending();
                }
                episode += 1;
                world.outcome(0)
            })
        });
    }
    group.finish();
}

fn wall_clock() -> bool {
    std::env::var_os("WORLD_BENCH_WALL").is_some()
}

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(CpuTime { wall: wall_clock() });
    targets = sense_step, rays, episodes
}
criterion_main!(benches);
