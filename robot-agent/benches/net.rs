//! The policy net's forward pass with libm's `f64::tanh` against the net's
//! own [`tanh`](swarm_ppl_shared::policy::tanh::tanh) (issue 9: libm's tanh
//! was 19 % of the single-thread loop's cycles), and one agent step (net +
//! clustering) of 7 lanes as `AgentCore::act` runs it.
//!
//! Run on a quiet machine (`uptime` load < 1):
//! `cargo bench -p robot-agent --bench net`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use robot_agent::core::{AgentConfig, AgentCore};
use std::hint::black_box;
use swarm_ppl_shared::policy::{forward, forward_with, random_theta, MOTORS, SENSORS};
use swarm_ppl_shared::rng::{stream, Role};

const LANES: usize = 7;

fn inputs(n: usize) -> Vec<f64> {
    (0..n).map(|i| ((i * 37) % 101) as f64 / 101.0).collect()
}

fn bench_forward(c: &mut Criterion) {
    let mut rng = stream(1, Role::Init, 0);
    let theta = random_theta(&mut rng);
    let sensors = inputs(SENSORS);
    let mut out = [0.0; MOTORS];
    let mut group = c.benchmark_group("net_forward");
    group.throughput(Throughput::Elements(1));
    group.bench_function("libm_tanh", |b| {
        b.iter(|| {
            forward_with(black_box(&theta), black_box(&sensors), &mut out, f64::tanh);
            black_box(out)
        })
    });
    group.bench_function("policy_tanh", |b| {
        b.iter(|| {
            forward(black_box(&theta), black_box(&sensors), &mut out);
            black_box(out)
        })
    });
    group.finish();
}

fn bench_agent_step(c: &mut Criterion) {
    let mut rng = stream(2, Role::Init, 0);
    let thetas: Vec<Vec<f64>> = (0..LANES).map(|_| random_theta(&mut rng)).collect();
    let lanes: Vec<(u64, &[f64])> = thetas
        .iter()
        .enumerate()
        .map(|(l, t)| (l as u64, t.as_slice()))
        .collect();
    let config = AgentConfig {
        epsilon: 0.45,
        horizon: 2000,
        knn: 5,
    };
    let sensors = inputs(LANES * SENSORS);
    let mut motors = vec![0.0; LANES * MOTORS];
    let mut group = c.benchmark_group("agent_step");
    // 100 steps of 7 lanes from a fresh table.
    group.throughput(Throughput::Elements(100 * LANES as u64));
    group.bench_function("act_7_lanes_x100", |b| {
        b.iter_batched_ref(
            || {
                let mut core = AgentCore::new(config);
                core.begin(&lanes).unwrap();
                core
            },
            |core| {
                for _ in 0..100 {
                    core.act(black_box(&sensors), &mut motors);
                }
            },
            criterion::BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group!(benches, bench_forward, bench_agent_step);
criterion_main!(benches);
