//! How the expert is asked: the scenario's `[expert]` table.

use super::noise::Noise;
use crate::expert::Comparison;
use serde::{Deserialize, Serialize};

/// Which comparisons a call asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Protocol {
    /// The new demonstration against every archived one, in call order
    /// (t − 1 comparisons at call t). The default: the paper's setting and
    /// the numbers the project has always produced.
    #[default]
    AllPairs,
    /// Binary insertion of the new demonstration into the archive's current
    /// order (⌈log₂(tiers + 1)⌉ comparisons at most); every pair the order
    /// then implies goes to the RankSVM. Meant for a person.
    Insertion,
    /// APRIL's (DESIGN §13 "versus-best"): the new demonstration against the
    /// best so far only — one comparison per call after the first; the
    /// answer is one more pair for the RankSVM, every earlier one kept. The
    /// best so far is the champion: the new one takes its place when it is
    /// answered better, whatever earlier answers said.
    VersusBest,
}

crate::named_enum! { Protocol: AllPairs = "all-pairs", Insertion = "insertion", VersusBest = "versus-best" }

/// How Expert-Only spends its expert calls (DESIGN §6 "Expert-Only's
/// counting"); the other algorithms show one policy per call whatever it
/// says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Counting {
    /// Every ES candidate is one call, compared with the parent (λ calls
    /// per ES iteration). The default: the numbers the project has always
    /// produced.
    #[default]
    PerCandidate,
    /// One call per ES iteration: the expert ranks the λ candidates, the
    /// one it puts first is shown and compared with the parent.
    PerIteration,
}

crate::named_enum! { Counting: PerCandidate = "per-candidate", PerIteration = "per-iteration" }

impl Counting {
    /// True for the default (left out of written files, so that files and
    /// sweep manifests made before the option existed stay the same).
    pub fn is_default(&self) -> bool {
        *self == Counting::default()
    }
}

/// A scenario's `[expert]` table (DESIGN §6). The comparison and the tie
/// thresholds default to the task's (`scenario::Task::default_expert`);
/// loading a scenario fills them in, so a parsed scenario states them.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExpertSettings {
    /// How the expert is asked (default: all-pairs).
    pub protocol: Protocol,
    /// How Expert-Only's calls are counted (default: per-candidate; not
    /// written when default, so manifests of older sweeps still match).
    #[serde(skip_serializing_if = "Counting::is_default")]
    pub counting: Counting,
    /// What the expert compares; must be the task's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comparison: Option<Comparison>,
    /// Arrival steps closer than this tie (reach; maze default 50).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tie_steps: Option<f64>,
    /// Distances closer than this tie, cm (reach; maze default 50).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tie_distance: Option<f64>,
    /// The scripted expert's noise (default: none).
    pub noise: Noise,
}
