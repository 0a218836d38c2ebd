//! What the orchestrator knows of one agent process, and the internal
//! fault type of the process transport.

use super::spawn::AgentChild;
use std::time::Instant;
use swarm_ppl_shared::policy::MOTORS;
use swarm_ppl_shared::wire::to_orchestrator::ToOrchestrator;
use swarm_ppl_shared::wire::MAX_LANES;
use swarm_ppl_shared::Error;

use super::services::MAX_LANE_GROUPS;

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

/// The control reply the orchestrator waits for from an agent.
#[derive(Debug, Clone, Copy)]
pub struct Awaiting {
    /// Sequence number of the request, `None` while awaiting registration.
    pub seq: Option<u64>,
    /// Name of the request (for errors).
    pub what: &'static str,
    /// When the agent counts as hung.
    pub deadline: Instant,
}

/// A sensor batch of one lane group in flight to an agent, and what came
/// back for it (DESIGN §10: one per group, so up to G at once).
#[derive(Debug, Clone)]
pub struct HotSlot {
    /// Sequence number of the batch; `None` when nothing is in flight.
    pub seq: Option<u64>,
    /// Its step and lanes, echoed by the motor batch.
    pub step: u32,
    /// Lanes carried.
    pub lanes: u32,
    /// When the agent counts as hung.
    pub deadline: Instant,
    /// True once the motors arrived.
    pub done: bool,
    /// The agent's `Failed` for this batch, if it refused it.
    pub failure: Option<ToOrchestrator>,
    /// The motors.
    pub motors: [f64; MAX_LANES * MOTORS],
}

impl HotSlot {
    fn new() -> Self {
        HotSlot {
            seq: None,
            step: 0,
            lanes: 0,
            deadline: Instant::now(),
            done: false,
            failure: None,
            motors: [0.0; MAX_LANES * MOTORS],
        }
    }

    /// True once the motors or a failure arrived.
    pub fn answered(&self) -> bool {
        self.done || self.failure.is_some()
    }

    /// In flight and not answered yet.
    pub fn outstanding(&self) -> bool {
        self.seq.is_some() && !self.answered()
    }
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
    /// The control reply we wait for from it.
    pub awaiting: Option<Awaiting>,
    /// Its reply to the awaited request (or `Failed`).
    pub reply: Option<ToOrchestrator>,
    /// Sensor batches in flight, one slot per lane group.
    pub hot: [HotSlot; MAX_LANE_GROUPS],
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
            hot: std::array::from_fn(|_| HotSlot::new()),
            parked: false,
            wake_now: false,
            registered: None,
            death: None,
        }
    }

    /// True once the awaited control reply (or a failure) is in.
    pub fn answered(&self) -> bool {
        self.reply.is_some()
    }

    /// True while it owes us a control reply or a motor batch.
    pub fn owes(&self) -> bool {
        (self.awaiting.is_some() && !self.answered()) || self.hot.iter().any(HotSlot::outstanding)
    }

    /// Forget every sensor batch in flight (a new incarnation starts).
    pub fn clear_hot(&mut self) {
        for slot in &mut self.hot {
            slot.seq = None;
            slot.done = false;
            slot.failure = None;
        }
    }
}
