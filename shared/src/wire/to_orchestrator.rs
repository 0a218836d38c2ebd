//! Control messages from an agent to the orchestrator. The per-step motor
//! batch is a hot-path type ([`super::hot::MotorBatch`]), not one of these.

use crate::agent::AgentSnapshot;
use crate::bvr::Mu;
use crate::demonstrator::AgentScores;
use crate::ErrorKind;
use serde::{Deserialize, Serialize};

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
        mu: Mu,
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

    /// True for the notes an agent sends on its own (not replies).
    pub fn is_note(&self) -> bool {
        matches!(
            self,
            ToOrchestrator::Register { .. } | ToOrchestrator::Parked | ToOrchestrator::Heartbeat
        )
    }
}
