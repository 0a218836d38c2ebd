//! The seam between the PPL loop and whatever runs episodes.
//!
//! The loop ([`crate::ppl`]) proposes candidate policies θ and needs, for
//! each, the robots' self-assessment ([`AgentScores`]) and what the expert
//! would see ([`Outcome`]). A [`Demonstrator`] provides that: in one process
//! over the physics world, over agent threads, or over one `robot-agent`
//! process per robot. The loop never sees μ's of candidates, only of the
//! policies it archives — as on a real robot, where the μ's stay on board.

use crate::bvr::Mu;
use crate::expert::Outcome;
use crate::Result;
use serde::{Deserialize, Serialize};

/// Identifies one candidate run (one episode of one θ) within a run.
pub type CandidateId = u64;

/// A batch of candidates numbered from `*next` on (which it advances): the
/// `(id, θ)` lanes an agent's batch begins with, in the candidates' order.
pub fn numbered<'a>(
    next: &mut CandidateId,
    thetas: &'a [Vec<f64>],
) -> Vec<(CandidateId, &'a [f64])> {
    let lanes = (*next..).zip(thetas.iter().map(Vec::as_slice)).collect();
    *next += thetas.len() as u64;
    lanes
}

/// What one robot's agent says of one candidate it ran: the agent sends
/// it as plain data, so its one home is the wire.
pub use crate::wire::to_orchestrator::AgentScores;

/// One candidate's demonstration: every robot's scores and the outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Demonstration {
    /// The candidate's id, to archive it later.
    pub id: CandidateId,
    /// Index of the episode: with the run seed it fixes the start positions,
    /// so the demonstration can be replayed (render, recovery).
    pub episode: u64,
    /// Per robot, in robot order.
    pub scores: Vec<AgentScores>,
    /// What the expert judges.
    pub outcome: Outcome,
}

impl Demonstration {
    /// J = Σ_a J_a (one RankSVM over the concatenated μ's, DESIGN §10).
    pub fn j(&self) -> f64 {
        self.scores.iter().map(|s| s.j).sum()
    }

    /// E = mean_a E_a (DESIGN §10).
    pub fn e_min(&self) -> f64 {
        mean(self.scores.iter().map(|s| s.e_min))
    }

    /// Mean over robots of the k-nearest novelty.
    pub fn e_knn(&self) -> f64 {
        mean(self.scores.iter().map(|s| s.e_knn))
    }

    /// Mean over robots of the entropy.
    pub fn entropy(&self) -> f64 {
        mean(self.scores.iter().map(|s| s.entropy))
    }

    /// Σ_a ⟨v_a, μ_a⟩ of extra vector `k` (the interleaved ⟨v, μ⟩, DESIGN
    /// §13); 0 when the agents hold no such vector.
    pub fn extra(&self, k: usize) -> f64 {
        self.scores
            .iter()
            .map(|s| s.extra.get(k).copied().unwrap_or(0.0))
            .sum()
    }

    /// Σ_a ‖μ_a‖² (‖μ‖² of the interleaved μ), reported while extra vectors
    /// are installed.
    pub fn sq_norm(&self) -> f64 {
        self.scores.iter().map(|s| s.sq_norm).sum()
    }

    /// Total states over robots.
    pub fn states(&self) -> u64 {
        self.scores.iter().map(|s| u64::from(s.states)).sum()
    }
}

fn mean(it: impl ExactSizeIterator<Item = f64>) -> f64 {
    let n = it.len();
    if n == 0 {
        return 0.0;
    }
    it.sum::<f64>() / n as f64
}

/// What the learner asks of the robots' own state between demonstrations:
/// each agent keeps the μ of the candidates it ran (pending) and of the
/// policies shown (its archive), and the weights of its slice of J_t. One
/// interface for the learner's side ([`Demonstrator::memory`]) and the
/// orchestrator's transports, which carry these requests to every agent.
pub trait AgentMemory {
    /// Add the pending candidate `id` to every agent's archive; returns the
    /// robots' μ's of it, in robot order.
    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>>;

    /// Forget all pending candidates (end of a self-training phase).
    fn discard_pending(&mut self) -> Result<()>;

    /// Install a new model: robot a gets the weight slice `slices[a]`.
    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()>;

    /// Install a selection rule's extra vectors (DESIGN §13): robot a gets
    /// `slices[a]`, one slice per vector, and from then on scores each
    /// candidate under each ([`AgentScores::extra`]) and reports ‖μ_a‖².
    /// Empty slices: none (PPL's rule).
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()>;

    /// A checkpoint after an expert call: agents snapshot their state so a
    /// crashed agent can be restored to it. Default: nothing to do.
    fn checkpoint(&mut self) -> Result<()> {
        Ok(())
    }
}

/// Any boxed memory (a boxed transport).
impl<M: AgentMemory + ?Sized> AgentMemory for Box<M> {
    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>> {
        (**self).archive(id)
    }
    fn discard_pending(&mut self) -> Result<()> {
        (**self).discard_pending()
    }
    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()> {
        (**self).set_weights(slices)
    }
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()> {
        (**self).set_extra(slices)
    }
    fn checkpoint(&mut self) -> Result<()> {
        (**self).checkpoint()
    }
}

/// Runs candidate policies and keeps the robots' learner state.
pub trait Demonstrator {
    /// Robots per episode (agents whose μ's are concatenated).
    fn robots(&self) -> usize;

    /// Run one episode per candidate θ (all robots run the same θ) and
    /// return their demonstrations, in order. The agents keep each
    /// candidate's μ as *pending* until the learner archives or discards
    /// it through [`Demonstrator::memory`].
    fn demonstrate(&mut self, candidates: &[Vec<f64>]) -> Result<Vec<Demonstration>>;

    /// The robots' own state: archive a candidate, forget the pending ones,
    /// take new weights, checkpoint.
    fn memory(&mut self) -> &mut dyn AgentMemory;

    /// Robot-steps simulated so far (robots × steps over all episodes).
    fn robot_steps(&self) -> u64;
}
