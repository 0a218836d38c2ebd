//! RankSVM (DESIGN §4): learns J(μ) = ⟨w, μ⟩ from pairwise preferences.
//!
//! Problem (P): min ½‖w‖² + C_eff·Σ_p ξ_p subject to
//! ⟨w, f\[preferred\] − f\[other\]⟩ ≥ 1 − ξ_p, ξ_p ≥ 0, one constraint per pair
//! of [`RankProblem`]; C_eff is C under one of the [`CConvention`]s
//! ([`effective_c`]). [`fit`] solves it to a certified relative duality gap
//! ([`RankParams::tolerance`]) and can warm-start from the previous model
//! when the archive grows. [`svmlight`] reads and writes SVM^rank's files.
//!
//! The solver is dual coordinate descent (Hsieh et al. 2008) with exact
//! working sets, finished by an active-set solve of the dual on the free
//! pairs; see the `solver` source for why each piece is there.
//!
//! ```
//! use swarm_ppl_shared::bvr::Mu;
//! use swarm_ppl_shared::rank::{fit, RankParams, RankProblem};
//! let mut problem = RankProblem::new();
//! let returns: [f64; 3] = [0.0, 2.0, 1.0];
//! for (i, r) in returns.iter().enumerate() {
//!     let mut mu = vec![0.0; 3];
//!     mu[i] = 1.0;
//!     problem.push_ranked(Mu::from_dense(&mu), |k| r.total_cmp(&returns[k]));
//! }
//! let model = fit(&problem, &RankParams::default(), None)?;
//! assert!(model.w[1] > model.w[2] && model.w[2] > model.w[0]);
//! # Ok::<(), swarm_ppl_shared::Error>(())
//! ```

mod boxqp;
mod dense;
mod interior;
mod problem;
mod solver;
pub mod svmlight;

pub use problem::RankProblem;
pub use solver::{fit, fit_cancellable, fit_within_limit, Fitted, MAX_EPOCHS};

use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// How C of problem (P) is scaled (DESIGN §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CConvention {
    /// SVM^rank's `-c`: C divided by the number of rankings (qids).
    Svmrank,
    /// C exactly as written in (P).
    Sum,
    /// dlib's svm_rank_trainer: C divided by the number of pairs.
    Dlib,
}

/// C of problem (P) (DESIGN §4: 1.0, the paper's SVM^rank C).
pub const DEFAULT_C: f64 = 1.0;

/// Default relative tolerance: [`fit`] stops when its duality gap is at
/// most this fraction of the primal objective, so the objective is within
/// this of the optimum (DESIGN §4: solve (P) exactly, to a stated tolerance).
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// The smallest tolerance accepted: below it the gap drowns in the rounding
/// of sums over tens of thousands of pairs (DESIGN §4's problem sizes).
pub const MIN_TOLERANCE: f64 = 1e-14;

/// How to fit problem (P).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RankParams {
    /// C as given by the user, before the convention scales it.
    pub c: f64,
    /// How C is scaled into C_eff (DESIGN §4).
    pub convention: CConvention,
    /// Relative duality gap at which [`fit`] stops (see [`DEFAULT_TOLERANCE`]).
    pub tolerance: f64,
    /// Most passes of coordinate descent before [`fit`] gives up
    /// ([`MAX_EPOCHS`] by default).
    #[serde(default = "default_max_passes")]
    pub max_passes: usize,
    /// Passes of coordinate descent before a fit that has not certified
    /// may go to the interior-point method ([`DEFAULT_INTERIOR_AFTER`];
    /// [`MAX_EPOCHS`] keeps coordinate descent alone, as before the
    /// interior-point method existed).
    #[serde(default = "default_interior_after")]
    pub interior_after: usize,
}

fn default_max_passes() -> usize {
    MAX_EPOCHS
}

fn default_interior_after() -> usize {
    DEFAULT_INTERIOR_AFTER
}

/// Passes of coordinate descent before the interior-point method may take
/// a fit over (DESIGN §4): every fit of the golden runs certifies within
/// them; an honest teacher's two-robot fits take up to ~3000, a noisy
/// teacher's ran to the 100 000-pass limit.
pub const DEFAULT_INTERIOR_AFTER: usize = 20;

impl Default for RankParams {
    /// C = 1 under SVM^rank's convention, tolerance 1e-9 (DESIGN §4).
    fn default() -> Self {
        RankParams {
            c: DEFAULT_C,
            convention: CConvention::Svmrank,
            tolerance: DEFAULT_TOLERANCE,
            max_passes: MAX_EPOCHS,
            interior_after: DEFAULT_INTERIOR_AFTER,
        }
    }
}

impl RankParams {
    /// Check C and the tolerance.
    pub fn validate(&self) -> Result<()> {
        if !(self.c.is_finite() && self.c > 0.0) {
            return Err(
                Error::input(format!("C = {} is not a positive number", self.c))
                    .with_hint("C of problem (P) must be > 0; DESIGN §4's default is 1"),
            );
        }
        if !(self.tolerance.is_finite() && self.tolerance >= MIN_TOLERANCE && self.tolerance < 1.0)
        {
            return Err(Error::input(format!(
                "tolerance = {} is outside [{MIN_TOLERANCE:e}, 1)",
                self.tolerance
            ))
            .with_hint(format!(
                "the default, {DEFAULT_TOLERANCE:e}, certifies the objective to 9 digits"
            )));
        }
        if self.interior_after == 0 {
            return Err(
                Error::input("interior_after = 0: coordinate descent needs a pass")
                    .with_hint(format!("the default is {DEFAULT_INTERIOR_AFTER}")),
            );
        }
        if self.max_passes == 0 {
            return Err(Error::input("max_passes = 0: no pass could run")
                .with_hint(format!("the default is {MAX_EPOCHS}")));
        }
        Ok(())
    }
}

/// A solution of problem (P), with what a warm start needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RankModel {
    /// The weights, length `dims`: J(μ) = ⟨w, μ⟩, w\[0\] is feature 1's.
    pub w: Vec<f64>,
    /// (P)'s objective at `w`, with C = `c_effective`.
    pub objective: f64,
    /// Passes of coordinate descent, each over the pairs that could move.
    pub iterations: usize,
    /// Dual variables, one per pair, in \[0, C_eff\]; w = Σ α_p (f\[p\] − f\[o\]).
    pub alpha: Vec<f64>,
    /// C_eff the model was fitted with.
    pub c_effective: f64,
    /// Duality gap at `w`: objective − optimum ≤ gap.
    pub gap: f64,
}

impl RankModel {
    /// The learned return J(μ) = ⟨w, μ⟩; states past `w` weigh 0.
    pub fn score(&self, mu: &crate::bvr::Mu) -> f64 {
        mu.dot(&self.w)
    }
}

/// C_eff of problem (P) under `params.convention` (DESIGN §4): `svmrank`
/// divides C by the number of rankings, `sum` keeps it, `dlib` divides it
/// by the number of pairs. A problem with no rankings or no pairs counts as
/// one, so C_eff is always finite.
pub fn effective_c(params: &RankParams, problem: &RankProblem) -> f64 {
    match params.convention {
        CConvention::Sum => params.c,
        CConvention::Svmrank => params.c / problem.queries.max(1) as f64,
        CConvention::Dlib => params.c / problem.pairs.len().max(1) as f64,
    }
}

/// (P)'s objective ½‖w‖² + c_eff·Σ_p max(0, 1 − ⟨w, f\[p\] − f\[o\]⟩).
/// Coordinates of a feature past `w` weigh 0.
///
/// # Panics
/// If a pair names an item past `problem.features`
/// ([`RankProblem::validate`] checks this).
pub fn objective(problem: &RankProblem, w: &[f64], c_eff: f64) -> f64 {
    let scores: Vec<f64> = problem.features.iter().map(|f| f.dot(w)).collect();
    let hinge: f64 = problem
        .pairs
        .iter()
        .map(|&(p, o)| (1.0 - (scores[p] - scores[o])).max(0.0))
        .sum();
    0.5 * w.iter().map(|x| x * x).sum::<f64>() + c_eff * hinge
}
