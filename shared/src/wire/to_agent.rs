//! Control messages from the orchestrator to one agent. The per-step sensor
//! batch is a hot-path type ([`super::hot::SensorBatch`]), not one of these.

use super::to_orchestrator::AgentSnapshot;
use super::wait::WaitPolicy;
use crate::limits;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Settings of an agent, fixed for a run (what `Configure` carries).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AgentConfig {
    /// ε of the clustering.
    pub epsilon: f64,
    /// Episode length H (μ = counts / H).
    pub horizon: u32,
    /// k of Novelty-Search's k nearest neighbours.
    pub knn: u32,
}

impl AgentConfig {
    /// Check the settings against the scenario's bounds: an agent answers
    /// a `Configure` it cannot run with an error reply, not a panic (ε ≤ 0
    /// or NaN would trip the state table's assertion).
    pub fn check(&self) -> Result<()> {
        let checks = [
            ("epsilon", limits::learning::EPSILON.check(self.epsilon)),
            ("horizon", limits::HORIZON.check(self.horizon as usize)),
            ("knn", limits::learning::KNN.check(self.knn as usize)),
        ];
        for (field, verdict) in checks {
            if let Err(m) = verdict {
                return Err(Error::input(format!("configure: {field}: {m}"))
                    .with_hint("the scenario's learning settings reach the agents unchanged: check the scenario"));
            }
        }
        Ok(())
    }
}

/// One lane of an episode batch: which candidate runs there, and its θ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LaneStart {
    /// The candidate's id (to archive it later; the loop's `CandidateId`).
    pub id: u64,
    /// Its policy weights θ.
    pub theta: Vec<f64>,
}

/// A request to an agent. Every request gets exactly one reply
/// ([`super::to_orchestrator::ToOrchestrator`]), except [`ToAgent::Stop`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ToAgent {
    /// First request after registration: the run's agent settings and how
    /// to wait. Reply: `Ready` once every port is open.
    Configure {
        /// ε, H and k of the run.
        config: AgentConfig,
        /// Spin or yield, budgets before parking.
        wait: WaitPolicy,
    },
    /// Start an episode batch: lane l runs `lanes[l]`. Reply: `Ack`.
    Begin {
        /// One entry per lane.
        lanes: Vec<LaneStart>,
    },
    /// End the batch. Reply: `Scores`, one per lane.
    End,
    /// Archive pending candidate `id`. Reply: `Archived` with its μ.
    Archive {
        /// The candidate (its `LaneStart::id`).
        id: u64,
    },
    /// Forget every pending candidate. Reply: `Ack`.
    DiscardPending,
    /// Install this agent's weight slice w_a. Reply: `Ack`.
    SetWeights {
        /// w_a.
        weights: Vec<f64>,
    },
    /// Snapshot the agent's state. Reply: `Snapshot`.
    Checkpoint,
    /// Restore a snapshot (after a respawn). Reply: `Ack`.
    Restore {
        /// What [`ToAgent::Checkpoint`] returned before the crash (boxed:
        /// it dwarfs the other requests).
        snapshot: Box<AgentSnapshot>,
    },
    /// Exit cleanly. No reply.
    Stop,
    /// Install this agent's slices of the extra vectors a selection rule
    /// scores candidates with (DESIGN §13; empty: none). Reply: `Ack`.
    SetExtra {
        /// One slice per vector, in the learner's order.
        vectors: Vec<Vec<f64>>,
    },
}

impl ToAgent {
    /// Short name for logs and errors.
    pub fn name(&self) -> &'static str {
        match self {
            ToAgent::Configure { .. } => "configure",
            ToAgent::Begin { .. } => "begin",
            ToAgent::End => "end",
            ToAgent::Archive { .. } => "archive",
            ToAgent::DiscardPending => "discard_pending",
            ToAgent::SetWeights { .. } => "set_weights",
            ToAgent::SetExtra { .. } => "set_extra",
            ToAgent::Checkpoint => "checkpoint",
            ToAgent::Restore { .. } => "restore",
            ToAgent::Stop => "stop",
        }
    }
}
