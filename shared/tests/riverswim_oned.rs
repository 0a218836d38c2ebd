//! The 1-D RiverSwim (paper §3.6, DESIGN §8): the RankSVM on random archives
//! against Prop. 1's closed form, and E_t = −1 on archived policies.

use rand::Rng;
use swarm_ppl_shared::bvr::{delta, novelty_min, Mu};
use swarm_ppl_shared::rank::{
    effective_c, fit, objective, CConvention, RankParams, RankProblem, MIN_TOLERANCE,
};
use swarm_ppl_shared::riverswim::oned::{
    boolean_mu, closed_form_delta, closed_form_objective, closed_form_sum, closed_form_w,
    compare_levels, level, visited, zero_slack_min_c, Move,
};
use swarm_ppl_shared::rng::{stream, Role};

/// Agreement required by DESIGN §8.
const TOL: f64 = 1e-9;

/// A random policy of `n` states, biased to the right so that levels
/// spread over the chain.
fn random_policy(n: usize, rng: &mut impl Rng) -> Vec<Move> {
    let p_left = rng.random_range(0.05..0.5);
    (0..n)
        .map(|_| {
            if rng.random::<f64>() < p_left {
                Move::Left
            } else {
                Move::Right
            }
        })
        .collect()
}

/// The archive's problem (P): boolean BvRs, the expert's preorder.
fn problem(levels: &[usize], n: usize) -> RankProblem {
    let mut p = RankProblem::new();
    for (k, &l) in levels.iter().enumerate() {
        p.push_ranked(boolean_mu(l), |j| compare_levels(l, levels[j]));
        assert_eq!(p.features.len(), k + 1);
    }
    p.dims = n;
    p
}

fn params(c: f64, convention: CConvention) -> RankParams {
    RankParams {
        c,
        convention,
        tolerance: MIN_TOLERANCE,
        ..RankParams::default()
    }
}

#[test]
fn boolean_bvr_is_the_visited_states() {
    let mut rng = stream(11, Role::Init, 0);
    for _ in 0..200 {
        let n = rng.random_range(2..30);
        let p = random_policy(n, &mut rng);
        let l = level(&p);
        let v = visited(&p, 2 * n);
        let expect: Vec<bool> = (0..n).map(|k| k < l).collect();
        assert_eq!(v, expect);
        assert_eq!(
            boolean_mu(l),
            Mu::from_dense(
                &v.iter()
                    .map(|&b| f64::from(u8::from(b)))
                    .collect::<Vec<_>>()
            )
        );
    }
}

/// Prop. 1: with C = 1 (SVM^rank's default, = `sum` for one ranking) the
/// RankSVM's w is the closed form, Σ w is the number of distinct levels
/// minus one (the paper says t), no slack is paid, and every archived μ has
/// E_t = −1.
#[test]
fn ranksvm_on_random_archives_is_the_closed_form() {
    let mut rng = stream(12, Role::Init, 0);
    for case in 0..60 {
        let n = rng.random_range(4..40);
        let t = rng.random_range(2..12);
        let levels: Vec<usize> = (0..t).map(|_| level(&random_policy(n, &mut rng))).collect();
        let prob = problem(&levels, n);
        assert!(zero_slack_min_c(&levels) <= 1.0);
        let model = fit(&prob, &params(1.0, CConvention::Svmrank), None).unwrap();
        let w = closed_form_w(&levels, n);
        assert_eq!(model.w.len(), n);
        for (k, (&got, &want)) in model.w.iter().zip(&w).enumerate() {
            assert!(
                (got - want).abs() < TOL,
                "case {case}, levels {levels:?}: w[{k}] = {got} vs {want}"
            );
        }
        let distinct = {
            let mut l = levels.clone();
            l.sort_unstable();
            l.dedup();
            l
        };
        let sum: f64 = model.w.iter().sum();
        assert!((sum - closed_form_sum(&levels)).abs() < TOL);
        assert_eq!(closed_form_sum(&levels), (distinct.len() - 1) as f64);
        assert!((model.objective - closed_form_objective(&levels)).abs() < TOL);
        // No slack: every pair's margin is at least 1.
        for &(a, b) in &prob.pairs {
            let margin = prob.features[a].dot(&model.w) - prob.features[b].dot(&model.w);
            assert!(margin > 1.0 - TOL, "margin {margin}");
        }
        // w[k] > 1/N on ]ℓ₁, ℓ_t], 0 elsewhere (Prop. 1's other claims).
        let (lo, hi) = (distinct[0], *distinct.last().unwrap());
        for (k, &wk) in w.iter().enumerate() {
            let state = k + 1;
            if state > lo && state <= hi {
                assert!(wk > 1.0 / n as f64);
            } else {
                assert_eq!(wk, 0.0);
            }
        }
        // J of the i-th distinct level is i − 1 (Prop. 2 uses it as t).
        for (i, &l) in distinct.iter().enumerate() {
            assert!((boolean_mu(l).dot(&model.w) - i as f64).abs() < TOL);
        }
        let archive: Vec<Mu> = levels.iter().map(|&l| boolean_mu(l)).collect();
        for mu in &archive {
            assert!((novelty_min(mu, &archive) + 1.0).abs() < TOL);
        }
    }
}

/// The closed form needs C_eff ≥ max over gaps of 1/(gap·n_i·n_{i+1}); just
/// below it the RankSVM pays slack and w shrinks. dlib's per-pair C misses it.
#[test]
fn closed_form_needs_large_enough_c() {
    let levels = [3, 4, 9];
    let n = 10;
    let prob = problem(&levels, n);
    let need = zero_slack_min_c(&levels);
    assert_eq!(need, 1.0);
    let w = closed_form_w(&levels, n);
    let at = fit(&prob, &params(need, CConvention::Sum), None).unwrap();
    let dist = |m: &[f64]| {
        m.iter()
            .zip(&w)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    assert!(dist(&at.w) < TOL);
    // Gap 3→4 (one state) with C = ½: w[4] = C·gap = ½ minimises
    // ½w² + C(1 − w), the objective of that gap's constraint alone.
    let below = fit(&prob, &params(0.5, CConvention::Sum), None).unwrap();
    assert!((below.w[3] - 0.5).abs() < TOL, "{:?}", below.w);
    let dlib = params(1.0, CConvention::Dlib);
    assert!(effective_c(&dlib, &prob) < need);
    let d = fit(&prob, &dlib, None).unwrap();
    assert!(dist(&d.w) > 0.1);
    assert!(objective(&prob, &d.w, d.c_effective) <= d.objective + TOL);
}

#[test]
fn delta_of_boolean_bvrs_has_the_papers_closed_form() {
    for l in 1..30 {
        for lu in 1..30 {
            let d = delta(&boolean_mu(l), &boolean_mu(lu));
            assert!((d - closed_form_delta(l, lu)).abs() < 1e-12, "{l} {lu}");
            if l != lu {
                assert!(d > -1.0);
            }
        }
        assert_eq!(delta(&boolean_mu(l), &boolean_mu(l)), -1.0);
    }
}

/// Prop. 2's selection step: with a small α, the policy one step right of
/// the archive's best beats every archived policy and every non-archived
/// policy to its left under F = J + α·E.
#[test]
fn one_step_further_wins_the_selection() {
    let n = 20;
    let levels = [2, 5, 6, 11];
    let model = fit(
        &problem(&levels, n),
        &params(1.0, CConvention::Svmrank),
        None,
    )
    .unwrap();
    let archive: Vec<Mu> = levels.iter().map(|&l| boolean_mu(l)).collect();
    let alpha = 0.01;
    let f = |l: usize| {
        let mu = boolean_mu(l);
        mu.dot(&model.w) + alpha * novelty_min(&mu, &archive)
    };
    let star = f(12);
    for l in 1..12 {
        assert!(f(l) < star, "ℓ = {l}: {} ≥ {star}", f(l));
    }
    // Farther right is better still (E grows with ℓ past the best).
    for l in 13..=n {
        assert!(f(l) > f(l - 1));
    }
}
