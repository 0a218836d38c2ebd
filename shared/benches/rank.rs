//! RankSVM on PPL-sized problems (DESIGN §4): an archive of 100 policies,
//! ~1000 sparse BvR dimensions, ~5000 pairs; a cold fit against a fit warm-
//! started from the 99-policy model, and a whole run of refits (one after
//! every expert call) cold against warm. Then DESIGN §4's upper end: 316
//! policies, ~50k pairs. Last, the real archives that stalled the old
//! solver (`tests/fixtures/rank/`, a noisy teacher's; C = 1 as in the runs).

use criterion::{criterion_group, criterion_main, Criterion};
use rand::Rng as _;
use std::hint::black_box;
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::rank::{
    fit, fit_within_limit, svmlight, CConvention, RankModel, RankParams, RankProblem,
};
use swarm_ppl_shared::rng::{stream, Role};

/// Archived policies.
const ITEMS: usize = 100;
/// Archived policies at DESIGN §4's upper end (316·315/2 ≈ 50k pairs).
const LARGE_ITEMS: usize = 316;
/// States discovered by the end of the run.
const DIMS: usize = 1000;
/// Steps per episode (μ's counts are divided by it).
const HORIZON: u32 = 1000;
/// States one episode visits, at most.
const VISITED: usize = 60;

/// A PPL-like archive: the state table grows with the run, each μ is an
/// episode's histogram over a few dozen states, the expert's return is a
/// hidden linear score plus a nonlinear term, rounded so that ties occur.
fn archive(items: usize) -> (Vec<Mu>, Vec<i64>) {
    let mut rng = stream(2011, Role::Sweep, 0);
    let hidden: Vec<f64> = (0..DIMS).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut mus = Vec::new();
    let mut returns = Vec::new();
    for k in 0..items {
        let known = ((k + 1) * DIMS / items).max(VISITED);
        let mut counts = vec![0u32; known];
        // Episodes stay near a few states: a random walk over state indices.
        let mut s = rng.random_range(0..known);
        for _ in 0..HORIZON {
            counts[s] += 1;
            if rng.random::<f64>() < 0.05 {
                s = (s + rng.random_range(1..VISITED / 4)) % known;
            }
        }
        let mu = Mu::from_dense(
            &counts
                .iter()
                .map(|&c| f64::from(c) / f64::from(HORIZON))
                .collect::<Vec<_>>(),
        );
        let linear = mu.dot(&hidden);
        let ret = linear + 0.3 * (5.0 * linear).sin();
        returns.push((ret * 20.0).round() as i64);
        mus.push(mu);
    }
    (mus, returns)
}

fn problem_of(mus: &[Mu], returns: &[i64], n: usize) -> RankProblem {
    let mut problem = RankProblem::new();
    for (k, mu) in mus[..n].iter().enumerate() {
        problem.push_ranked(mu.clone(), |j| returns[k].cmp(&returns[j]));
    }
    problem
}

fn bench(c: &mut Criterion) {
    let (mus, returns) = archive(ITEMS);
    let params = RankParams::default();
    let before = problem_of(&mus, &returns, ITEMS - 1);
    let full = problem_of(&mus, &returns, ITEMS);
    let previous = fit(&before, &params, None).expect("fit 99");
    let cold = fit(&full, &params, None).expect("cold fit");
    let warm = fit(&full, &params, Some(&previous)).expect("warm fit");
    eprintln!(
        "rank bench: {} items, {} dims, {} pairs; cold {} passes, warm {} passes, \
         objective {:.12} / {:.12}",
        full.features.len(),
        full.dims,
        full.pairs.len(),
        cold.iterations,
        warm.iterations,
        cold.objective,
        warm.objective
    );

    let mut group = c.benchmark_group("rank_fit_100_items");
    group.sample_size(20);
    group.bench_function("cold", |b| {
        b.iter(|| fit(black_box(&full), &params, None).expect("fit"))
    });
    group.bench_function("warm_from_99", |b| {
        b.iter(|| fit(black_box(&full), &params, Some(&previous)).expect("fit"))
    });
    group.finish();

    // A whole run: refit after each of the 100 expert calls.
    let prefixes: Vec<RankProblem> = (1..=ITEMS).map(|n| problem_of(&mus, &returns, n)).collect();
    let mut group = c.benchmark_group("rank_refit_every_call_100");
    group.sample_size(10);
    group.bench_function("cold", |b| {
        b.iter(|| {
            for p in &prefixes {
                black_box(fit(p, &params, None).expect("fit"));
            }
        })
    });
    group.bench_function("warm", |b| {
        b.iter(|| {
            let mut model: Option<RankModel> = None;
            for p in &prefixes {
                model = Some(fit(p, &params, model.as_ref()).expect("fit"));
            }
            black_box(model)
        })
    });
    group.finish();

    let (mus, returns) = archive(LARGE_ITEMS);
    let before = problem_of(&mus, &returns, LARGE_ITEMS - 1);
    let full = problem_of(&mus, &returns, LARGE_ITEMS);
    let previous = fit(&before, &params, None).expect("fit 315");
    let cold = fit(&full, &params, None).expect("cold fit");
    let warm = fit(&full, &params, Some(&previous)).expect("warm fit");
    eprintln!(
        "rank bench: {} items, {} dims, {} pairs; cold {} passes, warm {} passes, \
         objective {:.12} / {:.12}",
        full.features.len(),
        full.dims,
        full.pairs.len(),
        cold.iterations,
        warm.iterations,
        cold.objective,
        warm.objective
    );
    let mut group = c.benchmark_group("rank_fit_316_items");
    group.sample_size(10);
    group.bench_function("cold", |b| {
        b.iter(|| fit(black_box(&full), &params, None).expect("fit"))
    });
    group.bench_function("warm_from_315", |b| {
        b.iter(|| fit(black_box(&full), &params, Some(&previous)).expect("fit"))
    });
    group.finish();

    let sum = RankParams {
        convention: CConvention::Sum,
        ..RankParams::default()
    };
    let mut group = c.benchmark_group("rank_fit_stalled_fixtures");
    group.sample_size(10);
    for name in [
        "maze-mistake0.1-call74",
        "maze-mistake0.3-call62",
        "maze-ppl-param-call53",
        "two-robot-ppl-param-call26",
    ] {
        let path = format!(
            "{}/tests/fixtures/rank/{name}.dat",
            env!("CARGO_MANIFEST_DIR")
        );
        let problem = svmlight::read_problem(&path).expect("fixture");
        group.bench_function(name, |b| {
            b.iter(|| fit_within_limit(black_box(&problem), &sum, None).expect("fit"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
