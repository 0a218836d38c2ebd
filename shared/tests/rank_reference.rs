//! The RankSVM solver against independent oracles (DESIGN §4): objectives
//! agree to 1e-6 relative under every C convention.
//!
//! Two references, both dense and slow, sharing no code with the solver:
//! - `exact_optimum`: enumerate, for ≤ 7 pairs, every assignment of the dual
//!   variables to {0, C, free}; for the free ones solve the KKT equations
//!   Q_FF α_F = 1 − C·Q_FU·1 by SVD. Every assignment gives some w, so
//!   P(w) ≥ P*; the true assignment gives w* (any solution of the equations
//!   does, since w is unique), so the minimum of P over them is P*.
//! - `projected_gradient`: full-gradient projected steps of size 1/λ_max(Q)
//!   on the dual, until its own duality gap is below 1e-12 relative. On an
//!   ill-conditioned dual (nearly parallel pairs) it runs out of iterations;
//!   then its dual value is a lower bound on P*, and the fit is checked by
//!   weak duality from scratch (`assert_certified`).

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use std::cmp::Ordering;
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::rank::{
    effective_c, fit, fit_within_limit, objective, svmlight, CConvention, Fitted, RankModel,
    RankParams, RankProblem,
};
use swarm_ppl_shared::ErrorKind;

const CONVENTIONS: [CConvention; 3] = [CConvention::Sum, CConvention::Svmrank, CConvention::Dlib];

/// The pair differences as dense rows, m × dims.
fn differences(problem: &RankProblem) -> DMatrix<f64> {
    let dense: Vec<Vec<f64>> = problem
        .features
        .iter()
        .map(|f| f.to_dense(problem.dims))
        .collect();
    DMatrix::from_fn(problem.pairs.len(), problem.dims, |r, j| {
        let (p, o) = problem.pairs[r];
        dense[p][j] - dense[o][j]
    })
}

/// (P)'s objective, written out densely.
fn primal(d: &DMatrix<f64>, w: &DVector<f64>, c: f64) -> f64 {
    let margins = d * w;
    0.5 * w.norm_squared() + c * margins.iter().map(|&m| (1.0 - m).max(0.0)).sum::<f64>()
}

/// P* by enumerating the dual's active sets (≤ 7 pairs: 3^7 assignments).
fn exact_optimum(problem: &RankProblem, c: f64) -> f64 {
    let d = differences(problem);
    let m = d.nrows();
    assert!(m <= 7, "enumeration is for tiny problems");
    let q = &d * d.transpose();
    let mut best = f64::INFINITY;
    for code in 0..3usize.pow(m as u32) {
        // state[i]: 0 → α = 0, 1 → α = C, 2 → free
        let state: Vec<usize> = (0..m).map(|i| code / 3usize.pow(i as u32) % 3).collect();
        let free: Vec<usize> = (0..m).filter(|&i| state[i] == 2).collect();
        let upper: Vec<usize> = (0..m).filter(|&i| state[i] == 1).collect();
        let mut alpha = DVector::zeros(m);
        for &i in &upper {
            alpha[i] = c;
        }
        if !free.is_empty() {
            let qff = DMatrix::from_fn(free.len(), free.len(), |a, b| q[(free[a], free[b])]);
            let rhs = DVector::from_fn(free.len(), |a, _| {
                1.0 - c * upper.iter().map(|&u| q[(free[a], u)]).sum::<f64>()
            });
            let svd = qff.svd(true, true);
            let eps = 1e-11 * svd.singular_values.max().max(1e-300);
            let x = svd.solve(&rhs, eps).expect("SVD with both factors");
            for (a, &i) in free.iter().enumerate() {
                alpha[i] = x[a];
            }
        }
        let w = d.transpose() * alpha;
        best = best.min(primal(&d, &w, c));
    }
    best
}

/// What projected gradient on the dual reached.
enum Reference {
    /// P* (to 1e-12 relative) and w*.
    Converged(f64, DVector<f64>),
    /// Out of iterations (an ill-conditioned dual): a lower bound on P*.
    LowerBound(f64),
}

/// P* and w* by projected gradient on the dual, with its own duality gap.
fn projected_gradient(problem: &RankProblem, c: f64) -> Reference {
    let d = differences(problem);
    let m = d.nrows();
    if m == 0 {
        return Reference::Converged(0.0, DVector::zeros(problem.dims));
    }
    let q = &d * d.transpose();
    let lmax = q.clone().symmetric_eigenvalues().max();
    let mut alpha = DVector::<f64>::zeros(m);
    if lmax <= 0.0 {
        // Every difference is zero: each α goes to C, w stays 0.
        alpha.fill(c);
    }
    let mut dual = 0.0;
    for _ in 0..200_000 {
        let w = d.transpose() * &alpha;
        let p = primal(&d, &w, c);
        dual = alpha.sum() - 0.5 * w.norm_squared();
        if p - dual <= 1e-12 * p.max(1e-300) {
            return Reference::Converged(p, w);
        }
        let grad = &q * &alpha - DVector::from_element(m, 1.0);
        alpha = (alpha - grad / lmax).map(|a| a.clamp(0.0, c));
    }
    Reference::LowerBound(dual)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

fn params(convention: CConvention, c: f64) -> RankParams {
    RankParams {
        c,
        convention,
        ..RankParams::default()
    }
}

/// Random rankings: `queries` groups of items, integer targets (ties
/// happen), features with zeros and occasional duplicates.
fn problems(
    max_queries: usize,
    max_items: usize,
    max_dims: usize,
) -> impl Strategy<Value = RankProblem> {
    (1..=max_dims).prop_flat_map(move |dims| {
        let value = prop_oneof![3 => -2.0f64..2.0, 1 => Just(0.0)];
        let item = (0u8..4, prop::collection::vec(value, dims), 0u8..6);
        let query = prop::collection::vec(item, 1..=max_items);
        prop::collection::vec(query, 1..=max_queries).prop_map(move |queries| {
            let mut problem = RankProblem::new();
            let mut previous: Option<Vec<f64>> = None;
            for query in queries {
                let items = query.into_iter().map(|(target, dense, dup)| {
                    // Now and then repeat the previous vector: zero differences.
                    let dense = match (&previous, dup) {
                        (Some(prev), 0) => prev.clone(),
                        _ => dense,
                    };
                    previous = Some(dense.clone());
                    (Mu::from_dense(&dense), f64::from(target))
                });
                problem.push_query(items.collect::<Vec<_>>());
            }
            problem.dims = dims;
            problem
        })
    })
}

fn c_values() -> impl Strategy<Value = f64> {
    (-2.0f64..1.0).prop_map(|e| 10f64.powf(e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn matches_exact_enumeration(problem in problems(2, 4, 3), c in c_values()) {
        prop_assume!(problem.pairs.len() <= 7);
        for convention in CONVENTIONS {
            let params = params(convention, c);
            let c_eff = effective_c(&params, &problem);
            let model = fit(&problem, &params, None).unwrap();
            let expect = exact_optimum(&problem, c_eff);
            prop_assert!(rel(model.objective, expect) < 1e-6,
                "{convention:?}: fit {} vs exact {expect}", model.objective);
            prop_assert_eq!(model.w.len(), problem.dims);
        }
    }

    #[test]
    fn matches_projected_gradient(problem in problems(3, 6, 5), c in c_values()) {
        for convention in CONVENTIONS {
            let params = params(convention, c);
            let c_eff = effective_c(&params, &problem);
            let model = fit(&problem, &params, None).unwrap();
            match projected_gradient(&problem, c_eff) {
                Reference::Converged(expect, w_ref) => {
                    prop_assert!(rel(model.objective, expect) < 1e-6,
                        "{convention:?}: fit {} vs reference {expect}", model.objective);
                    // (P) is 1-strongly convex: ½‖w − w*‖² ≤ P(w) − P*.
                    let dist: f64 =
                        model.w.iter().zip(w_ref.iter()).map(|(a, b)| (a - b).powi(2)).sum();
                    prop_assert!(dist.sqrt() <= 1e-3 * (1.0 + w_ref.norm()),
                        "‖w − w_ref‖ = {}", dist.sqrt());
                }
                Reference::LowerBound(dual) => {
                    // Too ill-conditioned for the reference: check weak
                    // duality both ways instead.
                    prop_assert!(dual <= model.objective * (1.0 + 1e-12));
                    assert_certified(&problem, &model, c_eff);
                }
            }
        }
    }

    #[test]
    fn reports_its_own_objective_and_gap(problem in problems(3, 8, 6), c in c_values()) {
        let params = params(CConvention::Sum, c);
        let model = fit(&problem, &params, None).unwrap();
        let recomputed = objective(&problem, &model.w, model.c_effective);
        prop_assert!(rel(model.objective, recomputed) < 1e-12);
        prop_assert!(model.gap <= params.tolerance * model.objective);
        prop_assert!(model.alpha.iter().all(|&a| (0.0..=model.c_effective).contains(&a)));
    }

    #[test]
    fn warm_start_reaches_the_cold_optimum(
        items in prop::collection::vec((prop::collection::vec(0.0f64..1.0, 6), 0u8..5), 2..14),
        c in c_values(),
        convention in prop::sample::select(CONVENTIONS.to_vec()),
    ) {
        // Archive-like growth: one item at a time, dims growing with it.
        let params = params(convention, c);
        let mut problem = RankProblem::new();
        let mut targets = Vec::new();
        let mut warm: Option<RankModel> = None;
        for (k, (dense, target)) in items.iter().enumerate() {
            let visible = (k + 1).min(dense.len());
            problem.push_ranked(Mu::from_dense(&dense[..visible]), |j| target.cmp(&targets[j]));
            targets.push(*target);
            warm = Some(fit(&problem, &params, warm.as_ref()).unwrap());
        }
        let warm = warm.unwrap();
        let cold = fit(&problem, &params, None).unwrap();
        prop_assert!(rel(warm.objective, cold.objective) < 1e-8,
            "warm {} cold {}", warm.objective, cold.objective);
        let dist: f64 = warm.w.iter().zip(&cold.w).map(|(a, b)| (a - b).powi(2)).sum();
        prop_assert!(dist.sqrt() <= 1e-3 * (1.0 + cold.w.iter().map(|x| x * x).sum::<f64>().sqrt()));
    }
}

#[test]
fn one_pair_in_one_dimension_has_the_textbook_solution() {
    // P(w) = ½w² + C·max(0, 1 − a·w): w* = min(C·a, 1/a).
    for (a, c) in [(2.0, 1.0), (0.5, 1.0), (0.1, 3.0), (1.0, 1.0)] {
        let mut problem = RankProblem::new();
        problem.push_ranked(Mu::from_dense(&[0.0]), |_| Ordering::Equal);
        problem.push_ranked(Mu::from_dense(&[a]), |_| Ordering::Greater);
        problem.dims = 1;
        let model = fit(&problem, &params(CConvention::Sum, c), None).unwrap();
        let w = f64::min(c * a, 1.0 / a);
        let p = 0.5 * w * w + c * (1.0 - a * w).max(0.0);
        assert!(
            rel(model.w[0], w) < 1e-6,
            "a={a} c={c}: w {} vs {w}",
            model.w[0]
        );
        assert!(rel(model.objective, p) < 1e-9, "a={a} c={c}");
    }
}

#[test]
fn no_pairs_gives_zero_weights() {
    let mut problem = RankProblem::new();
    for x in [[1.0, 0.0], [0.0, 1.0]] {
        problem.push_ranked(Mu::from_dense(&x), |_| Ordering::Equal);
    }
    let model = fit(&problem, &RankParams::default(), None).unwrap();
    assert_eq!(model.w, vec![0.0, 0.0]);
    assert_eq!((model.objective, model.iterations), (0.0, 0));
    let empty = fit(&RankProblem::new(), &RankParams::default(), None).unwrap();
    assert!(empty.w.is_empty() && empty.alpha.is_empty());
}

#[test]
fn identical_features_cost_c_each_and_do_not_move_w() {
    let mut problem = RankProblem::new();
    let same = Mu::from_dense(&[0.3, 0.7]);
    problem.push_ranked(same.clone(), |_| Ordering::Equal);
    problem.push_ranked(same, |_| Ordering::Greater);
    problem.push_ranked(Mu::from_dense(&[1.0, 0.0]), |_| Ordering::Greater);
    let params = params(CConvention::Sum, 2.0);
    let model = fit(&problem, &params, None).unwrap();
    // Pair 0 has d = 0: hinge 1 whatever w, α = C.
    assert_eq!(model.alpha[0], 2.0);
    let without: RankProblem = RankProblem {
        pairs: problem.pairs[1..].to_vec(),
        ..problem.clone()
    };
    let rest = fit(&without, &params, None).unwrap();
    assert!(rel(model.objective, rest.objective + 2.0) < 1e-9);
}

#[test]
fn effective_c_follows_the_conventions() {
    let mut problem = RankProblem::new();
    problem.push_query([(Mu::from_dense(&[1.0]), 1.0), (Mu::from_dense(&[2.0]), 2.0)]);
    problem.push_query([
        (Mu::from_dense(&[1.0]), 1.0),
        (Mu::from_dense(&[2.0]), 2.0),
        (Mu::from_dense(&[3.0]), 3.0),
    ]);
    assert_eq!((problem.queries, problem.pairs.len()), (2, 4));
    assert_eq!(effective_c(&params(CConvention::Sum, 3.0), &problem), 3.0);
    assert_eq!(
        effective_c(&params(CConvention::Svmrank, 3.0), &problem),
        1.5
    );
    assert_eq!(effective_c(&params(CConvention::Dlib, 3.0), &problem), 0.75);
    // PPL's archive is one ranking: svmrank equals sum there (DESIGN §4).
    let single = RankProblem::new();
    assert_eq!(
        effective_c(&params(CConvention::Svmrank, 3.0), &single),
        3.0
    );
    assert_eq!(effective_c(&params(CConvention::Dlib, 3.0), &single), 3.0);
}

#[test]
fn warm_start_from_an_unrelated_model_is_still_exact() {
    let mut problem = RankProblem::new();
    let scores: [f64; 4] = [0.2, 0.9, 0.5, 0.1];
    for (i, s) in scores.iter().enumerate() {
        let mut x = vec![0.1; 4];
        x[i] = 1.0;
        problem.push_ranked(Mu::from_dense(&x), |k| s.total_cmp(&scores[k]));
    }
    let cold = fit(&problem, &RankParams::default(), None).unwrap();
    let junk = RankModel {
        w: vec![5.0; 2],
        objective: 0.0,
        iterations: 0,
        alpha: vec![f64::NAN, -3.0, 1e9, 0.5, 0.25, 7.0, 1.0, 1.0, 1.0],
        c_effective: 0.01,
        gap: 0.0,
    };
    let warm = fit(&problem, &RankParams::default(), Some(&junk)).unwrap();
    assert!(rel(warm.objective, cold.objective) < 1e-8);
}

#[test]
fn bad_parameters_and_problems_are_input_errors() {
    let mut problem = RankProblem::new();
    problem.push_ranked(Mu::from_dense(&[1.0]), |_| Ordering::Equal);
    problem.push_ranked(Mu::from_dense(&[2.0]), |_| Ordering::Greater);
    for (c, tolerance) in [
        (0.0, 1e-9),
        (-1.0, 1e-9),
        (f64::NAN, 1e-9),
        (1.0, 0.0),
        (1.0, 2.0),
    ] {
        let params = RankParams {
            c,
            tolerance,
            ..RankParams::default()
        };
        let e = fit(&problem, &params, None).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Input, "c={c} tol={tolerance}");
        assert!(e.hint().is_some());
    }
    let mut bad = problem.clone();
    bad.pairs.push((1, 9));
    assert_eq!(
        fit(&bad, &RankParams::default(), None).unwrap_err().kind(),
        ErrorKind::Input
    );
    let mut bad = problem.clone();
    bad.features[0] = Mu {
        entries: vec![(0, f64::INFINITY)],
    };
    assert_eq!(
        fit(&bad, &RankParams::default(), None).unwrap_err().kind(),
        ErrorKind::Input
    );
    let mut bad = problem;
    bad.dims = 0;
    assert_eq!(
        fit(&bad, &RankParams::default(), None).unwrap_err().kind(),
        ErrorKind::Input
    );
}

#[test]
fn the_example_file_fits_to_the_reference_optimum() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/rank_small.dat");
    let problem = svmlight::read_problem(path).unwrap();
    assert_eq!((problem.queries, problem.dims), (3, 5));
    for convention in CONVENTIONS {
        let params = params(convention, 3.0);
        let model = fit(&problem, &params, None).unwrap();
        let Reference::Converged(expect, _) =
            projected_gradient(&problem, effective_c(&params, &problem))
        else {
            panic!("the reference did not converge on the example file");
        };
        assert!(rel(model.objective, expect) < 1e-6, "{convention:?}");
    }
}

/// Optimality to 1e-9 by weak duality, checked from scratch: α in the box,
/// w = Σ α_p d_p, and P(w) − D(α) ≤ 1e-9·P(w) with D(α) = Σα − ½‖w‖².
fn assert_certified(problem: &RankProblem, model: &RankModel, c: f64) {
    let d = differences(problem);
    assert_eq!(model.alpha.len(), problem.pairs.len());
    assert!(model.alpha.iter().all(|&a| (0.0..=c).contains(&a)));
    let alpha = DVector::from_column_slice(&model.alpha);
    let w_alpha = d.transpose() * &alpha;
    let w = DVector::from_column_slice(&model.w);
    let scale = 1.0 + w.amax();
    assert!((&w - &w_alpha).amax() <= 1e-9 * scale, "w is not Σ α d");
    let p = primal(&d, &w, c);
    let dual = alpha.sum() - 0.5 * w_alpha.norm_squared();
    assert!(p - dual <= 1e-9 * p + 1e-12, "gap {} at P = {p}", p - dual);
    assert!(rel(p, model.objective) < 1e-10);
}

/// A PPL-like archive: histograms over a growing state table, ranked by
/// a hidden score rounded so that ties occur.
fn archive(seed: u64, items: usize, dims: usize) -> Vec<(Mu, i64)> {
    use rand::Rng as _;
    let mut rng = swarm_ppl_shared::rng::stream(seed, swarm_ppl_shared::rng::Role::Sweep, 0);
    let hidden: Vec<f64> = (0..dims).map(|_| rng.random_range(-1.0..1.0)).collect();
    (0..items)
        .map(|k| {
            let known = ((k + 1) * dims / items).max(8);
            let mut counts = vec![0u32; known];
            let mut s = rng.random_range(0..known);
            for _ in 0..200 {
                counts[s] += 1;
                if rng.random::<f64>() < 0.1 {
                    s = (s + rng.random_range(1..5)) % known;
                }
            }
            let mu = Mu::from_dense(
                &counts
                    .iter()
                    .map(|&c| f64::from(c) / 200.0)
                    .collect::<Vec<_>>(),
            );
            let score = mu.dot(&hidden);
            (mu, (score * 10.0).round() as i64)
        })
        .collect()
}

#[test]
fn archive_sized_fits_are_certified_cold_and_warm() {
    for (seed, items, dims, c) in [(1, 40, 120, 1.0), (2, 60, 300, 0.1), (3, 30, 30, 10.0)] {
        let data = archive(seed, items, dims);
        let mut problem = RankProblem::new();
        let mut warm: Option<RankModel> = None;
        for (k, (mu, r)) in data.iter().enumerate() {
            problem.push_ranked(mu.clone(), |j| r.cmp(&data[j].1));
            let model = fit(&problem, &params(CConvention::Svmrank, c), warm.as_ref()).unwrap();
            if k % 10 == 9 {
                assert_certified(&problem, &model, c);
                let cold = fit(&problem, &params(CConvention::Svmrank, c), None).unwrap();
                assert_certified(&problem, &cold, c);
                assert!(rel(cold.objective, model.objective) < 2e-9);
            }
            warm = Some(model);
        }
    }
}

#[test]
fn heavily_tied_and_duplicated_archives_are_certified() {
    // Few distinct returns and repeated μ's: many ties, zero differences,
    // and a very redundant set of pairs.
    let base = archive(9, 12, 20);
    let mut problem = RankProblem::new();
    let mut returns = Vec::new();
    for k in 0..48 {
        let (mu, r) = &base[k % base.len()];
        let r = r.rem_euclid(3) + (k % 2) as i64;
        problem.push_ranked(mu.clone(), |j| r.cmp(&returns[j]));
        returns.push(r);
    }
    for convention in CONVENTIONS {
        let params = params(convention, 2.0);
        let model = fit(&problem, &params, None).unwrap();
        assert_certified(&problem, &model, effective_c(&params, &problem));
    }
}

/// Two nearly identical items both preferred to the same ones give nearly
/// parallel differences, where coordinate descent zigzags (a proptest
/// found this one: 1-D, d = 1.501795 and 1.501805).
#[test]
fn nearly_parallel_differences_converge() {
    let f = |v: f64| Mu::from_dense(&[v]);
    let problem = RankProblem {
        features: vec![
            f(0.0),
            f(0.0),
            f(-1.6546427979141582),
            f(1.501795285678917),
            f(-0.1528373204596628),
        ],
        pairs: vec![(3, 1), (3, 2), (4, 1), (4, 2)],
        dims: 1,
        queries: 2,
    };
    for convention in CONVENTIONS {
        let params = params(convention, 2.886495588750891);
        let c_eff = effective_c(&params, &problem);
        let model = fit(&problem, &params, None).unwrap();
        assert_certified(&problem, &model, c_eff);
        assert!(rel(model.objective, exact_optimum(&problem, c_eff)) < 1e-9);
    }
}

#[test]
fn near_duplicate_policies_in_an_archive_converge() {
    // Every policy shown twice, the copy perturbed by 1e-7 and ranked
    // apart from the original: many nearly parallel pairs.
    let base = archive(4, 20, 40);
    let mut problem = RankProblem::new();
    let mut returns = Vec::new();
    for (k, (mu, r)) in base.iter().enumerate() {
        let twin = Mu::from_entries(
            mu.entries
                .iter()
                .map(|&(i, v)| (i, v * (1.0 + 1e-7 * ((i as f64) + k as f64).sin())))
                .collect(),
        );
        for (m, ret) in [(mu.clone(), 2 * r), (twin, 2 * r + 1)] {
            problem.push_ranked(m, |j| ret.cmp(&returns[j]));
            returns.push(ret);
        }
    }
    for c in [0.1, 1.0, 10.0] {
        let params = params(CConvention::Sum, c);
        let model = fit(&problem, &params, None).unwrap();
        assert_certified(&problem, &model, c);
    }
}

/// Out of passes: `fit` says so, `fit_within_limit` hands back the last
/// iterate, dual feasible and finite, with the gap it reached.
#[test]
fn pass_limit_is_an_error_for_fit_and_a_best_effort_model_within_limit() {
    let points = [
        [0.1, 0.7, 0.3],
        [0.9, 0.2, 0.4],
        [0.35, 0.65, 0.15],
        [0.2, 0.3, 0.8],
    ];
    let problem = ranked(&points, &[0.3, 1.7, 0.9, 1.1]);
    let params = RankParams {
        max_passes: 1,
        ..RankParams::default()
    };
    let e = fit(&problem, &params, None).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Numeric);
    assert!(e.to_string().contains("1 passes"), "{e}");
    let best = fit(&problem, &RankParams::default(), None).unwrap();
    match fit_within_limit(&problem, &params, None).unwrap() {
        Fitted::PassLimit { model, error } => {
            assert_eq!(error.kind(), ErrorKind::Numeric);
            assert_eq!(model.iterations, 1);
            assert!(model.w.iter().all(|x| x.is_finite()));
            assert!(model
                .alpha
                .iter()
                .all(|&a| (0.0..=model.c_effective).contains(&a)));
            assert!(model.gap > 0.0 && model.objective >= best.objective);
        }
        Fitted::Converged(m) => panic!("converged in one pass, gap {}", m.gap),
    }
    match fit_within_limit(&problem, &RankParams::default(), None).unwrap() {
        Fitted::Converged(m) => assert_eq!(m.w, best.w),
        Fitted::PassLimit { error, .. } => panic!("{error}"),
    }
}

/// Two problems found by `reports_its_own_objective_and_gap` (a CI run,
/// 2026-12-24), small and well scaled (11 pairs, norms 1.4–3.1), each of
/// which the fit reported as not converged after its interior-point
/// attempt: in the first the polish had certified the gap in the very
/// certificate after which that method became due, and the point kept was
/// the polished one, within the tolerance ("gap 1.3e-15" against 1e-9 ×
/// 1.97); in the second (one more feature of item 1) the method did not
/// certify and the fit ended there, at a relative gap of 1.3e-4, where
/// coordinate descent goes on now.
#[test]
fn well_scaled_fits_the_interior_method_did_not_certify_are_converged() {
    for (features, pairs) in [first_case(), second_case()] {
        let problem = RankProblem {
            features: features.into_iter().map(Mu::from_entries).collect(),
            pairs,
            dims: 6,
            queries: 1,
        };
        let params = params(CConvention::Sum, 0.5495564919414876);
        let model = fit(&problem, &params, None).expect("certified");
        assert!(model.gap <= params.tolerance * model.objective);
    }
}

type Case = (Vec<Vec<(u32, f64)>>, Vec<(usize, usize)>);

fn first_case() -> Case {
    let features: Vec<Vec<(u32, f64)>> = vec![
        vec![(1, -1.5371077639829989)],
        vec![
            (1, 1.3024079230970624),
            (3, 1.4802896622671147),
            (4, 0.21601024172193878),
        ],
        vec![
            (1, 0.6689385674387414),
            (2, -0.32242046876321295),
            (3, -1.0055456588957783),
            (4, -1.3653852953977321),
            (5, 0.43835523230282347),
        ],
        vec![(0, -0.5115494726398181), (5, 1.3486051198343114)],
        vec![
            (0, 1.221869542079737),
            (1, 1.9648746329057933),
            (2, -0.22691703488994386),
            (3, -0.8483284415512389),
            (4, 1.1547668685117716),
            (5, -1.3911204578051695),
        ],
        vec![
            (0, 1.3197993044545573),
            (1, 1.3304006115559173),
            (3, -0.7052521898006381),
            (4, 0.5650966620900328),
            (5, -1.972328943249992),
        ],
    ];
    let pairs = vec![
        (1, 0),
        (2, 0),
        (1, 3),
        (2, 3),
        (4, 0),
        (4, 1),
        (4, 2),
        (4, 3),
        (1, 5),
        (2, 5),
        (4, 5),
    ];
    (features, pairs)
}

/// The first with one more feature of item 1 (the case proptest met
/// first; the first is what it shrank to).
fn second_case() -> Case {
    let (mut features, pairs) = first_case();
    features[1].insert(0, (0, 0.34436461135747537));
    (features, pairs)
}

/// One ranking of `points` by `returns` (higher preferred).
fn ranked(points: &[[f64; 3]], returns: &[f64]) -> RankProblem {
    let mut problem = RankProblem::new();
    for (i, p) in points.iter().enumerate() {
        problem.push_ranked(Mu::from_dense(p), |k| returns[i].total_cmp(&returns[k]));
    }
    problem
}

/// The fit of `problem` is flagged within `most` passes, with a finite w
/// no worse than w = 0 (objective = pairs); its error is returned.
fn flagged_soon(problem: &RankProblem, most: usize) -> swarm_ppl_shared::Error {
    let pairs = problem.pairs.len() as f64;
    match fit_within_limit(problem, &RankParams::default(), None).unwrap() {
        Fitted::PassLimit { model, error } => {
            assert_eq!(error.kind(), ErrorKind::Numeric);
            assert!(model.iterations <= most, "{} passes", model.iterations);
            assert!(model.w.iter().all(|x| x.is_finite()), "{:?}", model.w);
            assert!(model.objective <= pairs, "{}", model.objective);
            error
        }
        Fitted::Converged(m) => panic!("certified: {m:?}"),
    }
}

/// Items whose squared norms overflow f64 (PPL_param's θ in the last calls
/// before its ES diverges, |θ| ≈ 10¹⁵⁴): no Gram entry is a number, so the
/// fit ends at once, flagged, with a finite w no worse than w = 0.
#[test]
fn items_whose_squared_norms_overflow_end_the_fit_at_once() {
    let points = [
        [0.1, 0.7, 0.3],
        [0.9, 0.2, 0.4],
        [3e160, -1e160, 2e160],
        [-2e170, 1e170, 4e169],
    ];
    let error = flagged_soon(&ranked(&points, &[0.3, 1.7, 0.9, 1.1]), 1000);
    assert!(error.message().contains("norms span"), "{error}");
}

/// An item of norm 10¹⁵⁰ ranked between two of norm ~1, along no axis:
/// its margins need its score to 10⁻¹⁵⁰ of its size, which f64 has not.
/// The fit ends soon after its interior-point attempt (not after 100 000
/// passes), flagged, with a finite w no worse than w = 0.
#[test]
fn a_huge_item_ranked_between_small_ones_ends_the_fit_soon() {
    let points = [
        [1.0, 0.2, -0.3],
        [0.6e150, 0.8e150, 0.3e150],
        [-0.4, 1.0, 0.5],
        [0.7e140, -0.2e140, 0.9e140],
    ];
    flagged_soon(&ranked(&points, &[3.0, 2.0, 1.0, 0.0]), 2000);
}
