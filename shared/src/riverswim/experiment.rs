//! The enumerative optimisation of the 2-D RiverSwim (DESIGN §7, paper §4.2).
//!
//! No ES: each call shows the argmax of a criterion over every distinct BvR
//! not yet in the archive ([`BvrSpace`]), so every call shows a new BvR.
//!
//! - PPL_BvR: call 1 = argmax entropy over all BvRs, call 2 = argmax Δ to
//!   call 1; then F = J_t + α_t·E_t with J_t the RankSVM fitted on the
//!   archive's preorder and E_t the min Δ to the archive. α is updated after
//!   each of these PPL selections (not after the two init calls).
//! - PPL w/o init: calls 1 and 2 are uniformly random policies with
//!   different BvRs, then as PPL_BvR.
//! - Novelty-Search (k = 1): call 1 is a uniformly random policy, then the
//!   argmax of E_t (the mean Δ to the one nearest archived BvR).
//! - Without exploration: PPL with α ≡ 0 (F = J_t).
//!
//! Ties in every argmax are broken uniformly at random from the run's
//! [`Role::Ties`] stream; random policies come from its [`Role::Init`]
//! stream. E_t is kept per BvR and lowered as the archive grows, so a call
//! costs one Δ and one ⟨w, μ⟩ per BvR plus the RankSVM fit. The archive,
//! the expert's verdict and the α rule are the robot tasks' own
//! ([`crate::ppl::Archive`], [`crate::ppl::Verdict`], [`AlphaSchedule`]).

use super::enumerate::{delta_masks, BvrSpace};
use super::grid::Policy;
use crate::expert::{Outcome, EXACT};
use crate::ppl::{
    Algorithm, AlphaRule, AlphaSchedule, Archive, CConvention, PplParams, Shown, Verdict,
};
use crate::rank::{fit, RankModel, RankParams, RankProblem};
use crate::rng::{argmax_ties, derive_seed, stream, Role};
use crate::{Error, Result};
use serde::Serialize;

/// Expert calls per run (the paper's Fig. 2 shows 100).
pub const DEFAULT_QUERIES: usize = 100;

/// Independent runs per experiment (DESIGN §6: the paper's 41).
pub const DEFAULT_RUNS: usize = 41;

/// How many random policies PPL w/o init may draw before it finds one whose
/// BvR differs from the first: a random policy differs from a given one
/// with probability well above 1/2, so this is never reached in practice.
pub const MAX_INIT_DRAWS: usize = 10_000;

/// One experiment's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunConfig {
    /// PPL_BvR, PPL w/o init or Novelty-Search.
    pub algorithm: Algorithm,
    /// false: α ≡ 0, F = J_t (PPL only).
    pub exploration: bool,
    /// Expert calls per run, the initial ones included.
    pub queries: usize,
    /// α₀, c, p and the α rule (the other fields are unused here).
    pub learning: PplParams,
    /// How the RankSVM is fitted.
    pub rank: RankParams,
}

impl RunConfig {
    /// DESIGN defaults for `algorithm`: exploration on, 100 calls, α₀ = 1,
    /// c = 1.5, p = 4, beats-all, C = 1 under SVM^rank's convention.
    pub fn new(algorithm: Algorithm) -> Self {
        let learning = PplParams::default();
        RunConfig {
            algorithm,
            exploration: true,
            queries: DEFAULT_QUERIES,
            learning,
            rank: RankParams {
                c: learning.c,
                convention: learning.c_convention,
                ..RankParams::default()
            },
        }
    }

    /// Check the settings against the space they will run on.
    pub fn validate(&self, space: &BvrSpace) -> Result<()> {
        match self.algorithm {
            Algorithm::PplBvr | Algorithm::PplNoinit | Algorithm::Novelty => {}
            other => {
                return Err(Error::input(format!(
                    "{other} has no enumerative 2-D RiverSwim version"
                ))
                .with_hint(
                    "use ppl-bvr, ppl-noinit or novelty (without exploration: --no-exploration)",
                ));
            }
        }
        if self.queries < 2 || self.queries > space.len() {
            return Err(Error::input(format!(
                "{} expert calls asked for, but a run needs at least 2 and there are only {} distinct BvRs",
                self.queries,
                space.len()
            ))
            .with_hint("every call shows a new BvR; the paper uses 100"));
        }
        self.rank.validate()
    }

    /// The name of the variant, e.g. `ppl-bvr`, `ppl-bvr/no-exploration`.
    pub fn label(&self) -> String {
        let mut s = self.algorithm.name().to_string();
        if self.algorithm != Algorithm::Novelty {
            if !self.exploration {
                s.push_str("/no-exploration");
            }
            if self.learning.alpha_rule == AlphaRule::BeatsPrevious {
                s.push_str("/beats-previous");
            }
            if self.rank.convention == CConvention::Dlib {
                s.push_str("/dlib");
            }
        }
        s
    }
}

/// One expert call.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CallRecord {
    /// 1-based call number.
    pub call: usize,
    /// Index of the BvR shown, in the [`BvrSpace`].
    pub bvr: usize,
    /// Its true return R (DESIGN §7).
    pub true_return: f64,
    /// The best R shown so far, this call included.
    pub best_so_far: f64,
    /// α_t after this call (the weight the next selection uses): α₀ for the
    /// init calls, 0 without exploration, `None` for Novelty-Search.
    pub alpha: Option<f64>,
    /// Optimal under definition A (t_arr = 6).
    pub optimal_a: bool,
    /// Optimal under definition B (t_arr = 6 and stays until H).
    pub optimal_b: bool,
}

/// One run: its seed and its calls.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRecord {
    /// The run's seed (the streams are derived from it).
    pub seed: u64,
    /// The calls, in order.
    pub calls: Vec<CallRecord>,
}

impl RunRecord {
    /// First call whose policy is optimal under A (`b` false) or B.
    pub fn first_optimum(&self, b: bool) -> Option<usize> {
        self.calls
            .iter()
            .find(|c| if b { c.optimal_b } else { c.optimal_a })
            .map(|c| c.call)
    }

    /// Number of distinct optimal BvRs shown (A or B).
    pub fn distinct_optima(&self, b: bool) -> usize {
        let mut seen: Vec<usize> = self
            .calls
            .iter()
            .filter(|c| if b { c.optimal_b } else { c.optimal_a })
            .map(|c| c.bvr)
            .collect();
        seen.sort_unstable();
        seen.dedup();
        seen.len()
    }
}

/// A BvR shown to the expert: the archive's item.
struct ShownBvr {
    outcome: Outcome,
}

impl Shown for ShownBvr {
    fn outcome(&self) -> &Outcome {
        &self.outcome
    }
    fn true_return(&self) -> f64 {
        self.outcome.true_return()
    }
}

/// The enumeration's state: the archive of shown BvRs (the loop's own
/// [`Archive`] type), the expert's preorder over them as RankSVM pairs,
/// and each BvR's E_t = min Δ to the archive.
struct Enumeration<'a> {
    space: &'a BvrSpace,
    archive: Archive<ShownBvr>,
    in_archive: Vec<bool>,
    /// E_t(μ_i) for every BvR i (+∞ while the archive is empty).
    e_min: Vec<f64>,
    problem: RankProblem,
}

impl<'a> Enumeration<'a> {
    fn new(space: &'a BvrSpace) -> Self {
        let mut problem = RankProblem::new();
        problem.dims = super::grid::STATES;
        Enumeration {
            space,
            archive: Archive::default(),
            in_archive: vec![false; space.len()],
            e_min: vec![f64::INFINITY; space.len()],
            problem,
        }
    }

    /// Show BvR `i` to the expert: it is compared with every archived
    /// policy (ties give no pair) and joins the archive.
    fn show(&mut self, i: usize) -> Verdict {
        debug_assert!(!self.in_archive[i], "BvR {i} shown twice");
        let outcome = self.space.outcome(i);
        let verdict = self.archive.judge(&EXACT, &outcome);
        self.problem
            .push_ranked(self.space.mu(i), |k| verdict.against[k]);
        let m = self.space.mask(i);
        for (e, &other) in self.e_min.iter_mut().zip(self.space.masks()) {
            *e = e.min(delta_masks(other, m));
        }
        self.in_archive[i] = true;
        self.archive.push(ShownBvr { outcome });
        verdict
    }

    /// `score(i)` for every BvR not archived, −∞ for the archived ones.
    fn scores(&self, score: impl Fn(usize) -> f64) -> Vec<f64> {
        (0..self.space.len())
            .map(|i| {
                if self.in_archive[i] {
                    f64::NEG_INFINITY
                } else {
                    score(i)
                }
            })
            .collect()
    }
}

/// The argmax of `values` with random tie breaking (DESIGN §7).
fn pick(values: &[f64], rng: &mut crate::rng::Rng) -> Result<usize> {
    argmax_ties(values, rng)
        .filter(|&i| values[i] > f64::NEG_INFINITY)
        .ok_or_else(|| Error::new(crate::ErrorKind::Numeric, "no BvR left to show"))
}

/// A uniformly random policy's BvR.
fn random_bvr(space: &BvrSpace, rng: &mut crate::rng::Rng) -> Result<usize> {
    space.find_policy(&Policy::random(rng)).ok_or_else(|| {
        Error::new(
            crate::ErrorKind::Numeric,
            "a random policy's BvR is missing from the enumeration",
        )
    })
}

/// One run of `config` on `space` from `run_seed`.
pub fn run(space: &BvrSpace, config: &RunConfig, run_seed: u64) -> Result<RunRecord> {
    config.validate(space)?;
    let mut ties = stream(run_seed, Role::Ties, 0);
    let mut init = stream(run_seed, Role::Init, 0);
    let mut state = Enumeration::new(space);
    let mut alpha = AlphaSchedule::new(&config.learning, config.exploration);
    let mut model: Option<RankModel> = None;
    let mut calls = Vec::with_capacity(config.queries);
    for call in 1..=config.queries {
        let (i, ppl_selection) = match (config.algorithm, call) {
            (Algorithm::PplBvr, 1) => (
                pick(&state.scores(|i| space.mu(i).entropy()), &mut ties)?,
                false,
            ),
            (Algorithm::PplBvr, 2) | (Algorithm::Novelty, 2..) => {
                (pick(&state.scores(|i| state.e_min[i]), &mut ties)?, false)
            }
            (Algorithm::Novelty, 1) | (Algorithm::PplNoinit, 1) => {
                (random_bvr(space, &mut init)?, false)
            }
            (Algorithm::PplNoinit, 2) => {
                let mut draws = 0;
                loop {
                    let i = random_bvr(space, &mut init)?;
                    if !state.in_archive[i] {
                        break (i, false);
                    }
                    draws += 1;
                    if draws == MAX_INIT_DRAWS {
                        return Err(Error::new(
                            crate::ErrorKind::Numeric,
                            format!("{MAX_INIT_DRAWS} random policies all had the first one's BvR"),
                        ));
                    }
                }
            }
            _ => {
                let fitted = fit(&state.problem, &config.rank, model.as_ref())?;
                let a = alpha.alpha;
                let e = &state.e_min;
                let values = state.scores(|i| {
                    let j = space.dot(i, &fitted.w);
                    if config.exploration {
                        j + a * e[i]
                    } else {
                        j
                    }
                });
                model = Some(fitted);
                (pick(&values, &mut ties)?, true)
            }
        };
        let verdict = state.show(i);
        if ppl_selection && config.exploration {
            alpha.update(&verdict);
        }
        calls.push(CallRecord {
            call,
            bvr: i,
            true_return: space.outcome(i).true_return(),
            best_so_far: state.archive.best_true_return(),
            alpha: (config.algorithm != Algorithm::Novelty).then_some(alpha.alpha),
            optimal_a: space.optimal_a(i),
            optimal_b: space.optimal_b(i),
        });
    }
    Ok(RunRecord {
        seed: run_seed,
        calls,
    })
}

/// The seed of run `run` of an experiment seeded `seed` (one stream per
/// run, DESIGN §11).
pub fn run_seed(seed: u64, run: usize) -> u64 {
    derive_seed(seed, Role::Sweep, run as u64)
}

/// Runs `runs` of `config`, one after the other; run k uses
/// [`run_seed`]`(seed, k)`.
pub fn run_all(
    space: &BvrSpace,
    config: &RunConfig,
    seed: u64,
    runs: usize,
) -> Result<Vec<RunRecord>> {
    (0..runs)
        .map(|k| run(space, config, run_seed(seed, k)))
        .collect()
}

/// Mean and sample standard deviation (n − 1; 0 for a single value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanSd {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
}

impl MeanSd {
    /// Of `values`; `None` when empty.
    pub fn of(values: &[f64]) -> Option<MeanSd> {
        if values.is_empty() {
            return None;
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = if values.len() > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        Some(MeanSd { mean, sd })
    }
}

/// The call at which an optimum is first shown, over the runs that show
/// one; runs that never do are counted and left out of the mean.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FirstOptimum {
    /// Mean and sd of the first optimal call over the runs that found one.
    pub call: Option<MeanSd>,
    /// Runs that found an optimum.
    pub found_runs: usize,
    /// Runs that never did (excluded from `call`).
    pub never_found_runs: usize,
    /// The call by which every run had shown one (the latest first call),
    /// `None` if some run never did. Under A this is where the mean
    /// best-so-far curve reaches the optimum R = 10, which is how one reads
    /// a "discovered at call t" off the paper's Fig. 2.
    pub all_runs_by_call: Option<usize>,
}

/// Results under one optimality definition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DefinitionSummary {
    /// What the definition is.
    pub definition: &'static str,
    /// When the first optimum appears.
    pub first_optimum: FirstOptimum,
    /// Distinct optimal BvRs shown per run (all runs).
    pub distinct_optima: MeanSd,
}

/// An experiment's summary (`summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The variant, e.g. `ppl-bvr/beats-previous`.
    pub variant: String,
    /// The algorithm.
    pub algorithm: Algorithm,
    /// Whether F has the exploration term (PPL).
    pub exploration: bool,
    /// The α rule (PPL).
    pub alpha_rule: AlphaRule,
    /// The C convention (PPL).
    pub c_convention: CConvention,
    /// C before the convention scales it.
    pub c: f64,
    /// The RankSVM's stopping tolerance (relative duality gap).
    pub rank_tolerance: f64,
    /// Runs.
    pub runs: usize,
    /// Expert calls per run.
    pub queries: usize,
    /// The experiment's seed (each run's is derived from it).
    pub seed: u64,
    /// Distinct BvRs the argmaxes range over.
    pub distinct_bvr: usize,
    /// Definition A: earliest arrival, t_arr = 6.
    pub optimal_a: DefinitionSummary,
    /// Definition B: earliest arrival, then at the goal until H.
    pub optimal_b: DefinitionSummary,
    /// Mean best true return so far after each call (index 0 = call 1).
    pub mean_best_so_far: Vec<f64>,
    /// Its sd.
    pub sd_best_so_far: Vec<f64>,
    /// Mean α_t after each call (PPL only).
    pub mean_alpha: Option<Vec<f64>>,
}

fn definition(records: &[RunRecord], b: bool) -> DefinitionSummary {
    let first_calls: Vec<usize> = records.iter().filter_map(|r| r.first_optimum(b)).collect();
    let firsts: Vec<f64> = first_calls.iter().map(|&c| c as f64).collect();
    let optima: Vec<f64> = records
        .iter()
        .map(|r| r.distinct_optima(b) as f64)
        .collect();
    DefinitionSummary {
        definition: if b {
            "B: arrives at t = 6 and stays at the goal until H"
        } else {
            "A: arrives at t = 6 (earliest possible)"
        },
        first_optimum: FirstOptimum {
            call: MeanSd::of(&firsts),
            found_runs: firsts.len(),
            never_found_runs: records.len() - firsts.len(),
            all_runs_by_call: if first_calls.len() == records.len() {
                first_calls.iter().copied().max()
            } else {
                None
            },
        },
        distinct_optima: MeanSd::of(&optima).unwrap_or(MeanSd { mean: 0.0, sd: 0.0 }),
    }
}

/// Summarise the runs of one experiment (all with `config`'s queries).
pub fn summarize(
    config: &RunConfig,
    seed: u64,
    space: &BvrSpace,
    records: &[RunRecord],
) -> Summary {
    let per_call = |f: &dyn Fn(&CallRecord) -> f64| -> Vec<MeanSd> {
        (0..config.queries)
            .filter_map(|k| {
                let v: Vec<f64> = records
                    .iter()
                    .filter_map(|r| r.calls.get(k))
                    .map(f)
                    .collect();
                MeanSd::of(&v)
            })
            .collect()
    };
    let best = per_call(&|c| c.best_so_far);
    Summary {
        variant: config.label(),
        algorithm: config.algorithm,
        exploration: config.exploration,
        alpha_rule: config.learning.alpha_rule,
        c_convention: config.rank.convention,
        c: config.rank.c,
        rank_tolerance: config.rank.tolerance,
        runs: records.len(),
        queries: config.queries,
        seed,
        distinct_bvr: space.len(),
        optimal_a: definition(records, false),
        optimal_b: definition(records, true),
        mean_best_so_far: best.iter().map(|m| m.mean).collect(),
        sd_best_so_far: best.iter().map(|m| m.sd).collect(),
        mean_alpha: (config.algorithm != Algorithm::Novelty).then(|| {
            per_call(&|c| c.alpha.unwrap_or(0.0))
                .iter()
                .map(|m| m.mean)
                .collect()
        }),
    }
}
