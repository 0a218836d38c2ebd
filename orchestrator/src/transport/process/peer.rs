//! What the orchestrator knows of one agent process, and the internal
//! fault type of the process transport.

use super::spawn::AgentChild;
use std::time::Instant;
use swarm_ppl_shared::policy::MOTORS;
use swarm_ppl_shared::wire::to_orchestrator::ToOrchestrator;
use swarm_ppl_shared::wire::MAX_LANES;
use swarm_ppl_shared::Error;

/// Why an exchange with the agents stopped.
#[derive(Debug)]
pub enum Fault {
    /// Agent `0` died (or hung and was killed): respawn and replay it.
    Died(usize),
    /// Anything else: the operation fails with this error.
    Fatal(Error),
}

impl From<Error> for Fault {
    fn from(e: Error) -> Self {
        Fault::Fatal(e)
    }
}

/// Result of an exchange.
pub type Exchange<T> = std::result::Result<T, Fault>;

/// What the orchestrator waits for from an agent.
#[derive(Debug, Clone, Copy)]
pub struct Awaiting {
    /// Sequence number of the request, `None` while awaiting registration.
    pub seq: Option<u64>,
    /// Name of the request (for errors).
    pub what: &'static str,
    /// For a sensor batch: its step and lanes, echoed by the motor batch.
    pub hot: Option<(u32, u32)>,
    /// When the agent counts as hung.
    pub deadline: Instant,
}

/// One agent process.
#[derive(Debug)]
pub struct Peer {
    /// The process (None between a death and its respawn).
    pub child: Option<AgentChild>,
    /// Its pid (kept after it died, for errors).
    pub pid: u32,
    /// Its incarnation; messages of older ones are dropped.
    pub incarnation: u32,
    /// Sequence number of the next request to it.
    pub next_seq: u64,
    /// What we wait for from it.
    pub awaiting: Option<Awaiting>,
    /// Its reply to the awaited request (or `Failed`).
    pub reply: Option<ToOrchestrator>,
    /// Its motors for the awaited sensor batch.
    pub motors: [f64; MAX_LANES * MOTORS],
    /// True once those motors arrived.
    pub hot_done: bool,
    /// It said it parked: notify it after the next message.
    pub parked: bool,
    /// It parked while a request was outstanding: notify it now.
    pub wake_now: bool,
    /// The pid it registered with.
    pub registered: Option<u32>,
    /// How it died, once detected.
    pub death: Option<String>,
}

impl Peer {
    /// An agent not started yet.
    pub fn new() -> Self {
        Peer {
            child: None,
            pid: 0,
            incarnation: 0,
            next_seq: 0,
            awaiting: None,
            reply: None,
            motors: [0.0; MAX_LANES * MOTORS],
            hot_done: false,
            parked: false,
            wake_now: false,
            registered: None,
            death: None,
        }
    }

    /// True once the awaited reply (control, motors or a failure) is in.
    pub fn answered(&self) -> bool {
        self.hot_done || self.reply.is_some()
    }
}
