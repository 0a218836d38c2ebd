//! The RankSVM on the problems that stalled it: the first refit of each
//! kind that ran to the old solver's 100 000-pass limit (main 1d14f91),
//! captured from real runs as SVM^rank files (`tests/fixtures/rank/`, each
//! file's header says which run and call). A noisy teacher's archives must
//! certify, quickly in work (passes), at an objective no worse than dlib's
//! `svm_rank_trainer`; PPL_param's archives under the unbounded ES (θ
//! norms spanning 18–65 orders of magnitude) must certify too, within an
//! exact bound of the optimum (DESIGN §4, *Pairs that span many orders
//! of magnitude*). Times are measured by `cargo bench -p swarm-ppl-shared
//! --bench rank` and reported in docs/PERFORMANCE.md, not asserted here.

use std::path::PathBuf;
use swarm_ppl_shared::rank::{
    fit_within_limit, objective, svmlight, CConvention, Fitted, RankModel, RankParams, RankProblem,
};

fn fixture(name: &str) -> RankProblem {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/rank")
        .join(name);
    svmlight::read_problem(&path).unwrap()
}

/// C = 1 as in the runs: the files hold one ranking per pair.
fn params() -> RankParams {
    RankParams {
        convention: CConvention::Sum,
        ..RankParams::default()
    }
}

/// Passes a certified fit of a fixture may take: the switch to the
/// interior-point method comes after 20 to a few dozen; the old solver
/// took all 100 000.
const MOST_PASSES: usize = 200;

/// (P)'s objective at dlib 19.24's `svm_rank_trainer` solution (c = pairs,
/// its per-pair convention, i.e. C = 1 here; default epsilon 0.001),
/// computed from its w with (P)'s formula: `/work/cap/peers.py`-style
/// script in docs/PERFORMANCE.md, "RankSVM on the stalled fixtures".
const DLIB: [(&str, f64); 2] = [
    ("maze-mistake0.1-call74.dat", 384.159_731_952_238_9),
    ("maze-mistake0.3-call62.dat", 462.473_867_725_560_5),
];

/// The fixture's fit, certified within [`MOST_PASSES`], at an objective
/// that (P)'s formula recomputes from w — for the PPL_param fixtures that
/// says every long pair's margin is far above 1 (its hinge exactly 0).
fn certified(name: &str) -> RankModel {
    let problem = fixture(name);
    let model = match fit_within_limit(&problem, &params(), None).unwrap() {
        Fitted::Converged(model) => model,
        Fitted::PassLimit { error, .. } => panic!("{name}: {error}"),
    };
    assert!(
        model.iterations <= MOST_PASSES,
        "{name}: {} passes",
        model.iterations
    );
    assert!(
        model.gap <= 1e-9 * model.objective,
        "{name}: gap {} of {}",
        model.gap,
        model.objective
    );
    let recomputed = objective(&problem, &model.w, model.c_effective);
    assert!(
        (recomputed - model.objective).abs() <= 1e-9 * recomputed,
        "{name}: {recomputed} against {}",
        model.objective
    );
    model
}

#[test]
fn a_noisy_teachers_archives_certify_below_dlibs_objective() {
    for (name, dlib) in DLIB {
        let model = certified(name);
        assert!(
            model.objective <= dlib * (1.0 + 1e-6),
            "{name}: {} against dlib's {dlib}",
            model.objective
        );
    }
}

#[test]
fn a_warm_start_from_the_fit_before_certifies_the_grown_archive() {
    // The PPL loop's path: the fixture's problem less its last item's
    // pairs, then the whole, warm.
    let whole = fixture("maze-mistake0.3-call62.dat");
    let mut before = whole.clone();
    let cut = whole.pairs.len() - 40;
    before.pairs.truncate(cut);
    let first = match fit_within_limit(&before, &params(), None).unwrap() {
        Fitted::Converged(model) => model,
        Fitted::PassLimit { error, .. } => panic!("{error}"),
    };
    let warm = match fit_within_limit(&whole, &params(), Some(&first)).unwrap() {
        Fitted::Converged(model) => model,
        Fitted::PassLimit { error, .. } => panic!("{error}"),
    };
    let cold = match fit_within_limit(&whole, &params(), None).unwrap() {
        Fitted::Converged(model) => model,
        Fitted::PassLimit { error, .. } => panic!("{error}"),
    };
    // The optimum is unique: both are within the tolerance of it.
    let tolerance = 2e-9 * cold.objective;
    assert!((warm.objective - cold.objective).abs() <= tolerance);
}

/// A lower bound on (P)'s optimum for each PPL_param fixture: the dual
/// Σα − ½‖Σα_p d_p‖² at the α of a certified fit, evaluated in exact
/// rational arithmetic from the file's decimal values (weak duality makes
/// any α in the box a lower bound; `scripts/exact-certificate.py`, run as
/// docs/PERFORMANCE.md's "RankSVM on the stalled fixtures" says). dlib's `svm_rank_trainer` reached
/// 45.0536 on the maze fixture in 56.7 s and did not finish the two-robot
/// one in 15 minutes; w = 0 gives the number of pairs, 52 and 72.
const EXACT_LOWER_BOUND: [(&str, f64); 2] = [
    ("maze-ppl-param-call53.dat", 0.023_193_187_932),
    ("two-robot-ppl-param-call26.dat", 0.020_970_663_357_1),
];

#[test]
fn ppl_params_runaway_archives_certify_within_an_exact_bound_of_the_optimum() {
    for (name, bound) in EXACT_LOWER_BOUND {
        let model = certified(name);
        assert!(
            model.objective <= bound * (1.0 + 1e-6),
            "{name}: {} against the optimum's lower bound {bound}",
            model.objective
        );
        assert!(model.objective >= bound * (1.0 - 1e-6), "{name}");
    }
}
