//! Which demonstration a PPL call shows (DESIGN §13): the rule the
//! self-training ES maximises, and its constants' one home.

use serde::{Deserialize, Serialize};

/// What the self-training ES maximises, so which candidate is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Selection {
    /// PPL's F = J_t + α_t·E_t (paper §3.4). The default: the numbers the
    /// project has always produced.
    #[default]
    Ppl,
    /// APRIL's approximate expected utility of selection (DESIGN §13
    /// "aeus"): per candidate, the rankers with the candidate better and
    /// worse than the best so far, weighted by their margins.
    Aeus,
    /// An ensemble of RankSVMs on bootstrap resamples of (P)'s pairs
    /// (DESIGN §13 "ensemble"): F = mean + κ·sd of their J's.
    Ensemble,
}

crate::named_enum! { Selection: Ppl = "ppl", Aeus = "aeus", Ensemble = "ensemble" }

impl Selection {
    /// True for the default (left out of written files, so that files and
    /// sweep manifests made before the option existed stay the same).
    pub fn is_default(&self) -> bool {
        *self == Selection::default()
    }
}

/// K, the ensemble's rankers (DESIGN §13: 5, as PEBBLE's and Christiano
/// et al.'s ensembles of 3–7 reward models).
pub const DEFAULT_ENSEMBLE_K: usize = 5;

/// κ, the weight of the ensemble's standard deviation (DESIGN §13: 1).
pub const DEFAULT_ENSEMBLE_KAPPA: f64 = 1.0;

pub(super) fn is_default_k(k: &usize) -> bool {
    *k == DEFAULT_ENSEMBLE_K
}

pub(super) fn is_default_kappa(kappa: &f64) -> bool {
    *kappa == DEFAULT_ENSEMBLE_KAPPA
}
