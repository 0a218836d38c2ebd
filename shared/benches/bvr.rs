//! Per-step cost of `StateTable::observe` (DESIGN §3's ε-clustering), fast
//! table against the naive reference, at tables of 10, 100 and 1000 states.
//!
//! Data: robot-like streams (a disc robot in the maze driven by random
//! policy nets, `tests/bvr_support/robot.rs`: sensors mostly 0, motors often
//! saturated, runs of identical x) and uniform random x (sensors in [0, 1],
//! motors in [−1, 1]). Streams of 2000 steps:
//! - `miss`: no x equals the one before, so every step is a full lookup;
//! - `typical`: ten robot policies × 200 steps as they come (their runs of
//!   repeated x hit the per-lane cache); for uniform data, uniform values
//!   with the same run lengths.
//!
//! Each iteration replays the batch on a fresh copy of the table, so the
//! size is what the name says plus the states the batch itself creates
//! (printed once per case: uniform data keeps creating states at 10 and 100).
//! Short measurement times: `cargo bench -p swarm-ppl-shared --bench bvr`
//! takes 1–2 minutes, a few seconds of it growing a robot table to 1000
//! states (≈ 3 M steps).

// The bench uses part of the test support only.
#[allow(dead_code)]
#[path = "../tests/bvr_support/naive.rs"]
mod naive;
#[path = "../tests/bvr_support/robot.rs"]
mod robot;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use naive::{NaiveCounts, NaiveTable};
use rand::Rng;
use robot::{RobotStream, DIM};
use std::hint::black_box;
use std::time::Duration;
use swarm_ppl_shared::bvr::{EpisodeCounts, StateTable, DEFAULT_EPSILON};
use swarm_ppl_shared::policy::SENSORS;
use swarm_ppl_shared::rng::{stream, Role};

const SIZES: [usize; 3] = [10, 100, 1000];
/// Steps per iteration: one episode of the maze (H = 2000, DESIGN §9).
const BATCH: usize = 2000;

type X = [f64; DIM];

fn uniform_x(rng: &mut impl Rng) -> X {
    let mut x = [0.0; DIM];
    for (k, v) in x.iter_mut().enumerate() {
        *v = if k < SENSORS {
            rng.random_range(0.0..1.0)
        } else {
            rng.random_range(-1.0..1.0)
        };
    }
    x
}

/// Lengths of the runs of identical consecutive x.
fn run_lengths(xs: &[X]) -> Vec<usize> {
    let mut runs: Vec<usize> = Vec::new();
    for (i, x) in xs.iter().enumerate() {
        if i > 0 && xs[i - 1] == *x {
            *runs.last_mut().expect("a run is open") += 1;
        } else {
            runs.push(1);
        }
    }
    runs
}

/// Fast tables of each size in [`SIZES`]: the first states `warm` creates
/// (one episode every `horizon` steps).
fn tables(warm: impl Iterator<Item = X>, horizon: usize) -> Vec<StateTable> {
    let mut table = StateTable::new(DIM, DEFAULT_EPSILON);
    let mut counts = EpisodeCounts::new();
    let mut out = Vec::new();
    for (h, x) in warm.enumerate() {
        if h % horizon == 0 {
            counts.clear();
        }
        table.observe(&x, &mut counts);
        if SIZES.get(out.len()) == Some(&table.len()) {
            out.push(table.clone());
            if out.len() == SIZES.len() {
                return out;
            }
        }
    }
    unreachable!("the warm-up streams are endless")
}

/// The naive reference holding the same states.
fn naive_of(table: &StateTable) -> NaiveTable {
    NaiveTable {
        epsilon: table.epsilon(),
        states: (0..table.len()).map(|i| table.state(i).to_vec()).collect(),
    }
}

struct Case {
    name: &'static str,
    tables: Vec<StateTable>,
    steps: Vec<X>,
}

fn cases() -> Vec<Case> {
    // Warm-up: many short episodes, so that many policies and wall
    // configurations fill the table (a run reaches 1000 states after
    // millions of steps of evolving policies).
    let robot_tables = tables(RobotStream::new(7, 20), 20);
    // Ten policies, 200 steps each: one policy's episode may be a single
    // run (a robot spinning in open space), ten give the average mix.
    let typical: Vec<X> = RobotStream::new(8, BATCH / 10).take(BATCH).collect();
    let mut miss: Vec<X> = Vec::with_capacity(BATCH);
    for x in RobotStream::new(8, BATCH) {
        if miss.len() == BATCH {
            break;
        }
        if miss.last() != Some(&x) {
            miss.push(x);
        }
    }

    let mut rng = stream(7, Role::Sweep, 99);
    let uniform_tables = tables(std::iter::repeat_with(|| uniform_x(&mut rng)), BATCH);
    let uniform_miss: Vec<X> = (0..BATCH).map(|_| uniform_x(&mut rng)).collect();
    let mut uniform_typical = Vec::with_capacity(BATCH);
    for run in run_lengths(&typical) {
        let x = uniform_x(&mut rng);
        uniform_typical.extend(std::iter::repeat_n(x, run));
    }
    vec![
        Case {
            name: "robot/miss",
            tables: robot_tables.clone(),
            steps: miss,
        },
        Case {
            name: "robot/typical",
            tables: robot_tables,
            steps: typical,
        },
        Case {
            name: "uniform/miss",
            tables: uniform_tables.clone(),
            steps: uniform_miss,
        },
        Case {
            name: "uniform/typical",
            tables: uniform_tables,
            steps: uniform_typical,
        },
    ]
}

fn observe(c: &mut Criterion) {
    for case in cases() {
        let mut group = c.benchmark_group(format!("observe/{}", case.name));
        group.throughput(Throughput::Elements(case.steps.len() as u64));
        for fast in &case.tables {
            let n = fast.len();
            let slow = naive_of(fast);
            let mut grown = fast.clone();
            let mut counts = EpisodeCounts::new();
            for x in &case.steps {
                grown.observe(x, &mut counts);
            }
            eprintln!(
                "{}: {} steps ({} distinct runs), table {} -> {} states",
                case.name,
                case.steps.len(),
                run_lengths(&case.steps).len(),
                n,
                grown.len()
            );
            group.bench_function(format!("fast/{n}"), |b| {
                b.iter_batched(
                    || (fast.clone(), EpisodeCounts::new()),
                    |(mut t, mut c)| {
                        for x in &case.steps {
                            t.observe(black_box(x), &mut c);
                        }
                        (t, c)
                    },
                    BatchSize::LargeInput,
                )
            });
            group.bench_function(format!("naive/{n}"), |b| {
                b.iter_batched(
                    || (slow.clone(), NaiveCounts::default()),
                    |(mut t, mut c)| {
                        for x in &case.steps {
                            t.observe(black_box(x), &mut c);
                        }
                        (t, c)
                    },
                    BatchSize::LargeInput,
                )
            });
        }
        group.finish();
    }
}

fn quick() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
}

criterion_group! {
    name = benches;
    config = quick();
    targets = observe
}
criterion_main!(benches);
