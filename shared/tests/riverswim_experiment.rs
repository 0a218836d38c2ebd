//! The enumerative optimisation of the 2-D RiverSwim (DESIGN §7): each call's
//! pick re-derived by brute force from the bvr and rank functions.

use swarm_ppl_shared::bvr::{delta, novelty_min, Mu};
use swarm_ppl_shared::expert::EXACT;
use swarm_ppl_shared::ppl::{Algorithm, AlphaRule, CConvention};
use swarm_ppl_shared::rank::{fit, RankProblem};
use swarm_ppl_shared::riverswim::enumerate::{enumerate, BvrSpace};
use swarm_ppl_shared::riverswim::experiment::{
    run, run_all, run_seed, summarize, CallRecord, RunConfig, RunRecord,
};
use swarm_ppl_shared::riverswim::grid::HORIZON;

fn space() -> BvrSpace {
    enumerate(HORIZON).unwrap().0
}

fn config(algorithm: Algorithm, queries: usize) -> RunConfig {
    RunConfig {
        queries,
        ..RunConfig::new(algorithm)
    }
}

/// Whether `value` is the max of `values` within DESIGN §7's tie tolerance.
fn is_argmax(value: f64, values: impl Iterator<Item = f64>) -> bool {
    let max = values.fold(f64::NEG_INFINITY, f64::max);
    value >= max - 1e-9 * max.abs().max(1.0)
}

/// Brute-force replay of a PPL run: each call after the init is a maximiser
/// of F = J + α·E over the BvRs not yet shown, with J refitted from the
/// archive's preorder and E = novelty_min over the archive's μ's; α follows
/// the recorded schedule.
fn check_ppl_calls(space: &BvrSpace, cfg: &RunConfig, record: &RunRecord) {
    let mut problem = RankProblem::new();
    problem.dims = swarm_ppl_shared::riverswim::grid::STATES;
    let mut archive: Vec<Mu> = Vec::new();
    let mut shown: Vec<usize> = Vec::new();
    let mut alpha = cfg.learning.alpha0;
    for c in &record.calls {
        if c.call > 2 {
            let model = fit(&problem, &cfg.rank, None).unwrap();
            let a = if cfg.exploration { alpha } else { 0.0 };
            let f = |i: usize| {
                let mu = space.mu(i);
                mu.dot(&model.w) + a * novelty_min(&mu, &archive)
            };
            let candidates = (0..space.len()).filter(|i| !shown.contains(i));
            // The run warm-starts its fits; the check fits cold. Both are
            // within the solver's tolerance, so allow for it.
            let max = candidates.map(f).fold(f64::NEG_INFINITY, f64::max);
            assert!(
                f(c.bvr) >= max - 1e-6,
                "call {}: F = {} but max {max}",
                c.call,
                f(c.bvr)
            );
        }
        let o = space.outcome(c.bvr);
        problem.push_ranked(space.mu(c.bvr), |k| {
            EXACT.compare(&o, &space.outcome(shown[k]))
        });
        archive.push(space.mu(c.bvr));
        shown.push(c.bvr);
        alpha = c.alpha.unwrap();
    }
}

fn distinct(calls: &[CallRecord]) -> bool {
    let mut b: Vec<usize> = calls.iter().map(|c| c.bvr).collect();
    b.sort_unstable();
    b.dedup();
    b.len() == calls.len()
}

#[test]
fn ppl_init_then_argmax_of_f() {
    let space = space();
    let cfg = config(Algorithm::PplBvr, 12);
    let r = run(&space, &cfg, run_seed(1, 0)).unwrap();
    assert_eq!(r.calls.len(), 12);
    assert!(distinct(&r.calls));
    let (c1, c2) = (r.calls[0].bvr, r.calls[1].bvr);
    // Call 1 maximises entropy: a path through 16 distinct cells, ln 16.
    let h1 = space.mu(c1).entropy();
    assert!(is_argmax(
        h1,
        (0..space.len()).map(|i| space.mu(i).entropy())
    ));
    assert!((h1 - 16f64.ln()).abs() < 1e-12);
    // Call 2 maximises Δ to call 1.
    let mu1 = space.mu(c1);
    let d2 = delta(&space.mu(c2), &mu1);
    assert!(is_argmax(
        d2,
        (0..space.len()).map(|i| delta(&space.mu(i), &mu1))
    ));
    // α is α₀ through the init calls, then moves by ×1.5 or ×1.5^(−1/4).
    assert_eq!(r.calls[0].alpha, Some(1.0));
    assert_eq!(r.calls[1].alpha, Some(1.0));
    let a3 = r.calls[2].alpha.unwrap();
    let beats_all = r.calls[..2]
        .iter()
        .all(|c| r.calls[2].true_return > c.true_return);
    let expect = if beats_all { 1.5 } else { 1.5f64.powf(-0.25) };
    assert!((a3 - expect).abs() < 1e-12);
    check_ppl_calls(&space, &cfg, &r);
}

#[test]
fn variants_pick_argmaxes_of_their_criteria() {
    let space = space();
    let mut cfgs = vec![config(Algorithm::PplNoinit, 8)];
    let mut c = config(Algorithm::PplBvr, 8);
    c.exploration = false;
    cfgs.push(c);
    let mut c = config(Algorithm::PplBvr, 8);
    c.learning.alpha_rule = AlphaRule::BeatsPrevious;
    cfgs.push(c);
    let mut c = config(Algorithm::PplBvr, 8);
    c.rank.convention = CConvention::Dlib;
    cfgs.push(c);
    for cfg in &cfgs {
        let r = run(&space, cfg, run_seed(2, 0)).unwrap();
        assert!(distinct(&r.calls), "{}", cfg.label());
        if !cfg.exploration {
            assert!(r.calls.iter().all(|c| c.alpha == Some(0.0)));
        }
        check_ppl_calls(&space, cfg, &r);
    }
}

#[test]
fn novelty_maximises_distance_to_the_nearest_archived() {
    let space = space();
    let r = run(&space, &config(Algorithm::Novelty, 10), run_seed(3, 0)).unwrap();
    assert!(distinct(&r.calls));
    let mut archive: Vec<Mu> = vec![space.mu(r.calls[0].bvr)];
    for c in &r.calls[1..] {
        let e = |i: usize| novelty_min(&space.mu(i), &archive);
        let shown: Vec<usize> = r.calls.iter().take(c.call - 1).map(|c| c.bvr).collect();
        assert!(is_argmax(
            e(c.bvr),
            (0..space.len()).filter(|i| !shown.contains(i)).map(e)
        ));
        assert_eq!(c.alpha, None);
        archive.push(space.mu(c.bvr));
    }
}

#[test]
fn best_so_far_and_flags_follow_the_true_returns() {
    let space = space();
    let r = run(&space, &config(Algorithm::PplBvr, 15), run_seed(4, 0)).unwrap();
    let mut best = f64::NEG_INFINITY;
    for c in &r.calls {
        let o = space.outcome(c.bvr);
        assert_eq!(c.true_return, o.true_return());
        best = best.max(c.true_return);
        assert_eq!(c.best_so_far, best);
        assert_eq!(c.optimal_a, c.true_return == 10.0);
        assert!(!c.optimal_b || c.optimal_a);
    }
}

#[test]
fn same_seed_same_runs() {
    let space = space();
    let cfg = config(Algorithm::PplBvr, 10);
    let a = run_all(&space, &cfg, 9, 3).unwrap();
    let b = run_all(&space, &cfg, 9, 3).unwrap();
    assert_eq!(a, b);
    assert_ne!(a[0].calls, a[1].calls);
    let c = run_all(&space, &config(Algorithm::Novelty, 10), 9, 2).unwrap();
    assert_eq!(
        c,
        run_all(&space, &config(Algorithm::Novelty, 10), 9, 2).unwrap()
    );
}

#[test]
fn summary_counts_runs_without_an_optimum() {
    let space = space();
    let cfg = config(Algorithm::PplBvr, 3);
    let call = |call, optimal_a, optimal_b, bvr| CallRecord {
        call,
        bvr,
        true_return: if optimal_a { 10.0 } else { -1.0 },
        best_so_far: 0.0,
        alpha: Some(1.0),
        optimal_a,
        optimal_b,
    };
    let records = vec![
        RunRecord {
            seed: 0,
            calls: vec![
                call(1, false, false, 0),
                call(2, true, false, 1),
                call(3, true, true, 2),
            ],
        },
        RunRecord {
            seed: 1,
            calls: vec![
                call(1, true, false, 0),
                call(2, false, false, 1),
                call(3, false, false, 2),
            ],
        },
        RunRecord {
            seed: 2,
            calls: vec![
                call(1, false, false, 0),
                call(2, false, false, 1),
                call(3, false, false, 2),
            ],
        },
    ];
    let s = summarize(&cfg, 0, &space, &records[..2]);
    assert_eq!(s.optimal_a.first_optimum.all_runs_by_call, Some(2));
    let s = summarize(&cfg, 0, &space, &records);
    let a = &s.optimal_a;
    assert_eq!(
        (a.first_optimum.found_runs, a.first_optimum.never_found_runs),
        (2, 1)
    );
    let m = a.first_optimum.call.unwrap();
    assert_eq!(m.mean, 1.5);
    assert_eq!(a.first_optimum.all_runs_by_call, None);
    assert!((m.sd - 0.5f64.sqrt()).abs() < 1e-12);
    assert_eq!(a.distinct_optima.mean, 1.0);
    let b = &s.optimal_b;
    assert_eq!(
        (b.first_optimum.found_runs, b.first_optimum.never_found_runs),
        (1, 2)
    );
    assert_eq!(b.first_optimum.call.unwrap().mean, 3.0);
    assert!((b.distinct_optima.mean - 1.0 / 3.0).abs() < 1e-12);
}

#[test]
fn rejects_what_it_cannot_run() {
    let space = space();
    assert!(run(&space, &config(Algorithm::ExpertOnly, 10), 0).is_err());
    assert!(run(&space, &config(Algorithm::PplBvr, 1), 0).is_err());
    assert!(run(&space, &config(Algorithm::PplBvr, space.len() + 1), 0).is_err());
}
