//! Noisy scripted experts (DESIGN §6 "Noisy experts"): the scenario's
//! `expert.noise`, in the terms of B-Pref (Lee et al. 2021), wrapping the
//! honest [`Expert`] as an [`Answerer`]. The protocols and the person's
//! page never see it; a person is never noised.
//!
//! Each model draws from its own stream (`rng::Role::Noise`, indexed by the
//! model) derived from the run seed, so the noise depends only on the
//! sequence of questions: not on the transport, the threads, the jobs of a
//! sweep or the ES's draws.

use super::answer::{Answer, Answerer, Question};
use crate::expert::Expert;
use crate::rng::{stream, Rng, Role};
use crate::Result;
use rand::Rng as _;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// How the scripted expert departs from its honest answers
/// (`[expert] noise = { model = "…", … }`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Noise {
    /// The honest, deterministic expert (the default).
    #[default]
    None,
    /// Bradley–Terry on the true returns: a strict preference of the tie
    /// rule is kept with probability σ(β·|R_a − R_b|); ties stay ties.
    Stochastic {
        /// Rationality β > 0; β → ∞ is `none`.
        beta: f64,
    },
    /// A strict preference is flipped with probability ε.
    Mistake {
        /// ε ∈ [0, 1].
        epsilon: f64,
    },
    /// With probability ε a call gets no answer: its first question answers
    /// Skip, so no pair is added.
    Skip {
        /// ε ∈ [0, 1].
        epsilon: f64,
    },
    /// A strict preference between true returns closer than the threshold
    /// becomes a tie (on top of the task's tie rule).
    Equal {
        /// The threshold on |R_a − R_b|, in the true return's unit.
        threshold: f64,
    },
    /// The expert judges by a γ-discounted view that favours the end of the
    /// trajectory ([`crate::expert::Outcome::myopic`], computed by the world
    /// only under this model) instead of the whole episode.
    Myopic {
        /// γ ∈ (0, 1]: the weight of step t is γ^(T−t).
        gamma: f64,
    },
}

crate::named_enum! { NoiseModel:
    None = "none", Stochastic = "stochastic", Mistake = "mistake", Skip = "skip",
    Equal = "equal", Myopic = "myopic",
}

/// Which model a [`Noise`] is, without its parameters: its name is the
/// `model` tag of `expert.noise` (serde's `rename_all` on [`Noise`];
/// `shared/tests/names_match_serde.rs` checks the two agree).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NoiseModel {
    /// [`Noise::None`].
    None,
    /// [`Noise::Stochastic`].
    Stochastic,
    /// [`Noise::Mistake`].
    Mistake,
    /// [`Noise::Skip`].
    Skip,
    /// [`Noise::Equal`].
    Equal,
    /// [`Noise::Myopic`].
    Myopic,
}

impl Noise {
    /// Which model this is.
    pub fn model(&self) -> NoiseModel {
        match self {
            Noise::None => NoiseModel::None,
            Noise::Stochastic { .. } => NoiseModel::Stochastic,
            Noise::Mistake { .. } => NoiseModel::Mistake,
            Noise::Skip { .. } => NoiseModel::Skip,
            Noise::Equal { .. } => NoiseModel::Equal,
            Noise::Myopic { .. } => NoiseModel::Myopic,
        }
    }

    /// The kebab-case model name used in files.
    pub fn name(&self) -> &'static str {
        self.model().name()
    }

    /// The index of the model's own stream.
    fn stream_index(&self) -> u64 {
        match self {
            Noise::None => 0,
            Noise::Stochastic { .. } => 1,
            Noise::Mistake { .. } => 2,
            Noise::Skip { .. } => 3,
            Noise::Equal { .. } => 4,
            Noise::Myopic { .. } => 5,
        }
    }
}

/// What the noise did over a run (summary.json's `noise`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct NoiseCounts {
    /// Questions answered.
    pub questions: u64,
    /// Of those, strict preferences of the honest expert.
    pub strict: u64,
    /// Strict preferences answered the other way (`stochastic`, `mistake`,
    /// `myopic`).
    pub flipped: u64,
    /// Strict preferences answered as a tie (`equal`, `myopic`).
    pub tied: u64,
    /// Ties of the honest expert answered as a preference (`myopic`).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub untied: u64,
    /// Calls that got no answer (`skip`).
    pub skipped_calls: u64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

/// The honest expert under a noise model, with its own random stream.
#[derive(Debug, Clone)]
pub struct NoisyExpert {
    expert: Expert,
    noise: Noise,
    rng: Rng,
    counts: NoiseCounts,
}

impl NoisyExpert {
    /// `expert` under `noise`, drawing from the run's noise stream.
    pub fn new(expert: Expert, noise: Noise, run_seed: u64) -> Self {
        NoisyExpert {
            expert,
            noise,
            rng: stream(run_seed, Role::Noise, noise.stream_index()),
            counts: NoiseCounts::default(),
        }
    }

    /// What the noise did so far.
    pub fn counts(&self) -> NoiseCounts {
        self.counts
    }

    /// `true` with probability `p` (one draw, whatever `p`, so the stream
    /// advances the same way for every parameter value).
    fn chance(&mut self, p: f64) -> bool {
        self.rng.random::<f64>() < p
    }
}

impl NoisyExpert {
    /// The myopic expert's answer, counted against the honest one.
    fn myopic(&mut self, q: &Question<'_>, honest: Ordering) -> Result<Answer> {
        let (new, other) = (&q.new.outcome, &q.other.outcome);
        let seen = self.expert.compare_myopic(new, other).ok_or_else(|| {
            crate::Error::input(format!(
                "call {} against call {}: an outcome carries no myopic view; the world computes \
                 it only when the scenario's expert.noise.model is \"myopic\"",
                q.new.call, q.other.call
            ))
        })?;
        if honest != Ordering::Equal {
            self.counts.strict += 1;
        }
        match (honest, seen) {
            (h, s) if h == s => {}
            (_, Ordering::Equal) => self.counts.tied += 1,
            (Ordering::Equal, _) => self.counts.untied += 1,
            _ => self.counts.flipped += 1,
        }
        Ok(Answer::from_ordering(seen))
    }
}

/// The answer reversed (Same and Skip stay).
fn flip(a: Answer) -> Answer {
    match a {
        Answer::Better => Answer::Worse,
        Answer::Worse => Answer::Better,
        other => other,
    }
}

/// The logistic σ(x) = 1 / (1 + e^(−x)).
fn logistic(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

impl Answerer for NoisyExpert {
    fn answer(&mut self, q: &Question<'_>) -> Result<Answer> {
        if let Noise::Skip { epsilon } = self.noise {
            if q.index == 0 && self.chance(epsilon) {
                self.counts.skipped_calls += 1;
                return Ok(Answer::Skip);
            }
        }
        self.counts.questions += 1;
        let (new, other) = (&q.new.outcome, &q.other.outcome);
        let honest = self.expert.compare(new, other);
        if let Noise::Myopic { .. } = self.noise {
            return self.myopic(q, honest);
        }
        if honest == Ordering::Equal {
            return Ok(Answer::Same);
        }
        self.counts.strict += 1;
        let honest = Answer::from_ordering(honest);
        let gap = (new.true_return() - other.true_return()).abs();
        let answer = match self.noise {
            Noise::None | Noise::Skip { .. } | Noise::Myopic { .. } => honest,
            Noise::Stochastic { beta } => {
                if self.chance(logistic(beta * gap)) {
                    honest
                } else {
                    flip(honest)
                }
            }
            Noise::Mistake { epsilon } => {
                if self.chance(epsilon) {
                    flip(honest)
                } else {
                    honest
                }
            }
            Noise::Equal { threshold } => {
                if gap < threshold {
                    Answer::Same
                } else {
                    honest
                }
            }
        };
        if answer == Answer::Same {
            self.counts.tied += 1;
        } else if answer != honest {
            self.counts.flipped += 1;
        }
        Ok(answer)
    }

    fn noise_counts(&self) -> Option<NoiseCounts> {
        Some(self.counts)
    }
}

/// The scripted answerer of a run: the honest `expert` itself under
/// `Noise::None` (so the default is today's expert, draw for draw), else
/// the expert under `noise` seeded from `run_seed`.
pub fn scripted(expert: Expert, noise: Noise, run_seed: u64) -> Box<dyn Answerer> {
    match noise {
        Noise::None => Box::new(expert),
        _ => Box::new(NoisyExpert::new(expert, noise, run_seed)),
    }
}

#[cfg(test)]
mod tests;
