//! The learning parameters of a run (DESIGN §4–§6 defaults), as they appear in
//! a scenario's `[learning]` table.

use crate::es::EsParams;
pub use crate::rank::CConvention;
use serde::{Deserialize, Serialize};

crate::named_enum! {
    serde:
    /// Which algorithm a run uses (paper §4.1). `ALL` is in the paper's
    /// order (the variants without exploration last, so shards of older
    /// sweeps keep their shares); each name is the one used on the command
    /// line and in files.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
    pub enum Algorithm {
        /// PPL with the behavioural representation, entropy init, exploration term.
        PplBvr = "ppl-bvr",
        /// PPL learning J on θ instead of μ.
        PplParam = "ppl-param",
        /// The same ES, every candidate ranked by the expert.
        ExpertOnly = "expert-only",
        /// The ES on novelty (mean Δ to k nearest archived) only.
        Novelty = "novelty",
        /// PPL_BvR with two uniformly random initial policies.
        PplNoinit = "ppl-noinit",
        /// PPL_BvR without exploration: α ≡ 0, F = J_t (paper Fig. 4 right).
        PplBvrNoExploration = "ppl-bvr-no-exploration",
        /// PPL_param without exploration: α ≡ 0, F = J_t(θ) (paper Fig. 4 right).
        PplParamNoExploration = "ppl-param-no-exploration",
    }
}

// The predicates below are exhaustive matches, not `matches!` with a
// default: a new algorithm must say, in each, what it is.
impl Algorithm {
    /// True for PPL and its variants (they learn J_t, start with two
    /// initial calls and have an α).
    pub fn is_ppl(self) -> bool {
        match self {
            Algorithm::PplBvr
            | Algorithm::PplParam
            | Algorithm::PplNoinit
            | Algorithm::PplBvrNoExploration
            | Algorithm::PplParamNoExploration => true,
            Algorithm::ExpertOnly | Algorithm::Novelty => false,
        }
    }

    /// True when J_t is learned on θ instead of μ (PPL_param).
    pub fn learns_on_theta(self) -> bool {
        match self {
            Algorithm::PplParam | Algorithm::PplParamNoExploration => true,
            Algorithm::PplBvr
            | Algorithm::ExpertOnly
            | Algorithm::Novelty
            | Algorithm::PplNoinit
            | Algorithm::PplBvrNoExploration => false,
        }
    }

    /// False for the variants without exploration (α ≡ 0: see
    /// [`crate::ppl::AlphaSchedule::new`]).
    pub fn explores(self) -> bool {
        match self {
            Algorithm::PplBvrNoExploration | Algorithm::PplParamNoExploration => false,
            Algorithm::PplBvr
            | Algorithm::PplParam
            | Algorithm::ExpertOnly
            | Algorithm::Novelty
            | Algorithm::PplNoinit => true,
        }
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
        }
    }
}
