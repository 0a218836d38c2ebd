//! Control messages from an agent to the orchestrator. The per-step motor
//! batch is a hot-path type ([`super::hot::MotorBatch`]), not one of these.

use crate::ErrorKind;
use serde::{Deserialize, Serialize};

/// What one robot's agent says of one candidate it ran (the loop reads it
/// as `demonstrator::AgentScores`, this type).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentScores {
    /// J_a = ⟨w_a, μ_a⟩ under the agent's current weight slice.
    pub j: f64,
    /// ⟨v_a, μ_a⟩ for each extra vector slice v_a the learner installed
    /// (`ToAgent::SetExtra`; DESIGN §13): the rankers of a selection rule
    /// other than PPL's. Empty when none is installed.
    pub extra: Vec<f64>,
    /// ‖μ_a‖², which AEUS needs (DESIGN §13); 0 when no extra vector is
    /// installed, so PPL's scores cost nothing more.
    pub sq_norm: f64,
    /// E_a = min over the agent's archive of Δ(μ_a, μ_u); +∞ when empty.
    pub e_min: f64,
    /// Mean Δ to the k nearest archived μ's (Novelty-Search); +∞ when empty.
    pub e_knn: f64,
    /// Information quantity J₀(μ_a) = −Σ μ log μ.
    pub entropy: f64,
    /// Size of the agent's state table after the episode.
    pub states: u32,
}

/// An archived candidate's μ_a as the wire carries it: (state index,
/// fraction of the H steps) pairs, sorted by index, zeros left out. The
/// orchestrator turns it into a `bvr::Mu` (same pairs).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MuEntries {
    /// (index, value) pairs with value > 0, sorted by index.
    pub entries: Vec<(u32, f64)>,
}

/// What survives an agent crash, opaque to the orchestrator: the agent's
/// own encoding of its state (table, archive, weights), which it stores
/// after each expert call and sends back verbatim in `Restore` to a
/// respawned agent of the same build (registration checked the version).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentSnapshot {
    /// The encoded state, read only by the agent that wrote it.
    pub state: Vec<u8>,
}

/// Why a request failed on the agent, as the orchestrator will report it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FailureKind {
    /// The request was malformed or out of sequence.
    Protocol,
    /// The request was well formed but its content was refused.
    Input,
    /// Anything else.
    Agent,
}

impl From<ErrorKind> for FailureKind {
    fn from(kind: ErrorKind) -> Self {
        match kind {
            ErrorKind::Protocol => FailureKind::Protocol,
            ErrorKind::Input => FailureKind::Input,
            _ => FailureKind::Agent,
        }
    }
}

impl From<FailureKind> for ErrorKind {
    fn from(kind: FailureKind) -> Self {
        match kind {
            FailureKind::Protocol => ErrorKind::Protocol,
            FailureKind::Input => ErrorKind::Input,
            FailureKind::Agent => ErrorKind::Agent,
        }
    }
}

/// A message from an agent: a reply to a request, or a note it sends on
/// its own (`Register`, `Parked`, `Heartbeat`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ToOrchestrator {
    /// First message of a new agent process. Kept first and with fixed
    /// fields so any version can read who is talking.
    Register {
        /// The protocol version the agent speaks.
        version: u32,
        /// Its agent index.
        agent: u32,
        /// Its process id.
        pid: u32,
    },
    /// Reply to `Configure`: every port is open, the agent is ready.
    Ready,
    /// Reply to `Begin`, `DiscardPending`, `SetWeights`, `Restore`.
    Ack,
    /// Reply to `End`: the scores of each lane's candidate.
    Scores {
        /// One per lane, in lane order.
        scores: Vec<AgentScores>,
    },
    /// Reply to `Archive`: the archived candidate's μ.
    Archived {
        /// μ_a of the candidate.
        mu: MuEntries,
    },
    /// Reply to `Checkpoint`.
    Snapshot {
        /// The agent's state (boxed: it dwarfs the other replies).
        snapshot: Box<AgentSnapshot>,
    },
    /// The agent is about to block on its wake-up event: the next message
    /// to it must be followed by a notification.
    Parked,
    /// Sign of life while parked.
    Heartbeat,
    /// The request `seq` failed.
    Failed {
        /// What sort of failure.
        kind: FailureKind,
        /// The agent's error message.
        message: String,
    },
}

impl ToOrchestrator {
    /// Short name for logs and errors.
    pub fn name(&self) -> &'static str {
        match self {
            ToOrchestrator::Register { .. } => "register",
            ToOrchestrator::Ready => "ready",
            ToOrchestrator::Ack => "ack",
            ToOrchestrator::Scores { .. } => "scores",
            ToOrchestrator::Archived { .. } => "archived",
            ToOrchestrator::Snapshot { .. } => "snapshot",
            ToOrchestrator::Parked => "parked",
            ToOrchestrator::Heartbeat => "heartbeat",
            ToOrchestrator::Failed { .. } => "failed",
        }
    }
}
