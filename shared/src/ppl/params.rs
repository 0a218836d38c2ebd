//! The learning parameters of a run (DESIGN §4–§6 defaults), as they appear in
//! a scenario's `[learning]` table.

use super::selection::Selection;
use crate::es::EsParams;
pub use crate::rank::CConvention;
use serde::{Deserialize, Serialize};

crate::named_enum! { Algorithm:
    PplBvr = "ppl-bvr", PplParam = "ppl-param", ExpertOnly = "expert-only", Novelty = "novelty",
    PplNoinit = "ppl-noinit", PplBvrNoExploration = "ppl-bvr-no-exploration",
    PplParamNoExploration = "ppl-param-no-exploration",
}

/// Which algorithm a run uses (paper §4.1). `ALL` is in the paper's
/// order (the variants without exploration last, so shards of older
/// sweeps keep their shares); each name is the one used on the command
/// line and in files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// PPL with the behavioural representation, entropy init, exploration term.
    PplBvr,
    /// PPL learning J on θ instead of μ.
    PplParam,
    /// The same ES, every candidate ranked by the expert.
    ExpertOnly,
    /// The ES on novelty (mean Δ to k nearest archived) only.
    Novelty,
    /// PPL_BvR with two uniformly random initial policies.
    PplNoinit,
    /// PPL_BvR without exploration: α ≡ 0, F = J_t (paper Fig. 4 right).
    PplBvrNoExploration,
    /// PPL_param without exploration: α ≡ 0, F = J_t(θ) (paper Fig. 4 right).
    PplParamNoExploration,
}

/// What an algorithm is, as the learner's toolkit asks.
#[derive(Debug, Clone, Copy)]
struct Traits {
    /// PPL or a variant: learns J_t, starts with two initial calls, has an α.
    ppl: bool,
    /// J_t is learned on θ instead of μ.
    on_theta: bool,
    /// F has the exploration term (α not ≡ 0).
    explores: bool,
}

impl Algorithm {
    /// Each algorithm's traits, one row per algorithm: an exhaustive
    /// `match`, so a new algorithm does not compile until it has its row.
    const fn traits(self) -> Traits {
        let (ppl, on_theta, explores) = match self {
            // (PPL, on θ, explores)
            Algorithm::PplBvr => (true, false, true),
            Algorithm::PplParam => (true, true, true),
            Algorithm::ExpertOnly => (false, false, true),
            Algorithm::Novelty => (false, false, true),
            Algorithm::PplNoinit => (true, false, true),
            Algorithm::PplBvrNoExploration => (true, false, false),
            Algorithm::PplParamNoExploration => (true, true, false),
        };
        Traits {
            ppl,
            on_theta,
            explores,
        }
    }

    /// True for PPL and its variants (they learn J_t, start with two
    /// initial calls and have an α).
    pub const fn is_ppl(self) -> bool {
        self.traits().ppl
    }

    /// True when J_t is learned on θ instead of μ (PPL_param).
    pub const fn learns_on_theta(self) -> bool {
        self.traits().on_theta
    }

    /// False for the variants without exploration (α ≡ 0: see
    /// [`crate::ppl::AlphaSchedule::new`]).
    pub const fn explores(self) -> bool {
        self.traits().explores
    }
}

/// When α grows (DESIGN §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AlphaRule {
    /// α ×c when the new policy beats every archived one (paper's text).
    BeatsAll,
    /// α ×c when the new policy beats the previous one (paper's formula).
    BeatsPrevious,
}

/// Parameters of the learner. Every default cites docs/DESIGN.md; a scenario's
/// `[learning]` table may override any of them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PplParams {
    /// ε of the BvR clustering (DESIGN §3: 0.45).
    pub epsilon: f64,
    /// C of problem (P) (DESIGN §4: 1.0).
    pub c: f64,
    /// How C is scaled (DESIGN §4: SVM^rank's).
    pub c_convention: CConvention,
    /// Initial α (DESIGN §5: 1).
    pub alpha0: f64,
    /// α's factor c (DESIGN §5: 1.5).
    pub alpha_factor: f64,
    /// α's p: p failures cancel one success (DESIGN §5: 4).
    pub alpha_p: f64,
    /// When α grows (DESIGN §7: beats every archived policy).
    pub alpha_rule: AlphaRule,
    /// ES iterations per self-training phase, n_g (DESIGN §5: maze 10,
    /// two-robot and swarm 5).
    pub generations: usize,
    /// ES iterations of each initial policy (DESIGN §5: 20).
    pub init_generations: usize,
    /// k of Novelty-Search (DESIGN §6: 5 for the robot tasks).
    pub knn: u32,
    /// The ES.
    pub es: EsParams,
    /// Passes of the RankSVM's coordinate descent before a fit may go to
    /// the interior-point method (DESIGN §4: 20; 100000 keeps coordinate
    /// descent alone, as the runs published before it were made). Absent
    /// from written files at its default, so they read as before.
    #[serde(skip_serializing_if = "is_default_interior_after")]
    pub rank_interior_after: usize,
    /// Which candidate a PPL call shows (DESIGN §13: PPL's J_t + α·E_t).
    /// Absent from written files at its default, as the next two.
    #[serde(skip_serializing_if = "Selection::is_default")]
    pub selection: Selection,
    /// K, the ensemble's rankers (`selection = "ensemble"`; DESIGN §13: 5).
    #[serde(skip_serializing_if = "super::selection::is_default_k")]
    pub ensemble_k: usize,
    /// κ, the weight of the ensemble's sd (DESIGN §13: 1).
    #[serde(skip_serializing_if = "super::selection::is_default_kappa")]
    pub ensemble_kappa: f64,
}

fn is_default_interior_after(v: &usize) -> bool {
    *v == crate::rank::DEFAULT_INTERIOR_AFTER
}

/// ε = 0.45 (DESIGN §3).
pub const DEFAULT_EPSILON: f64 = crate::bvr::DEFAULT_EPSILON;

impl Default for PplParams {
    fn default() -> Self {
        PplParams {
            epsilon: DEFAULT_EPSILON,
            c: 1.0,
            c_convention: CConvention::Svmrank,
            alpha0: 1.0,
            alpha_factor: 1.5,
            alpha_p: 4.0,
            alpha_rule: AlphaRule::BeatsAll,
            generations: 10,
            init_generations: 20,
            knn: 5,
            es: EsParams::default(),
            rank_interior_after: crate::rank::DEFAULT_INTERIOR_AFTER,
            selection: Selection::Ppl,
            ensemble_k: super::selection::DEFAULT_ENSEMBLE_K,
            ensemble_kappa: super::selection::DEFAULT_ENSEMBLE_KAPPA,
        }
    }
}
