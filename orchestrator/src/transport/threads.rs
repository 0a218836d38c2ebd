//! Agents as OS threads: the same lockstep protocol and wait policy as the
//! agent processes, over in-memory mailboxes instead of iceoryx2. It puts
//! the cost of the process boundary in a column of its own (DESIGN §10: "the
//! same trait has an in-process implementation … measured side by side").
//!
//! Each agent thread serves an [`AgentServer`], exactly like `robot-agent`,
//! so its numbers are those of [`LocalAgents`](super::LocalAgents).

use super::replies;
use super::Agents;
use robot_agent::handle::AgentServer;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::{self, JoinHandle, Thread};
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentScores, CandidateId};
use swarm_ppl_shared::wire::hot::{MotorBatch, SensorBatch};
use swarm_ppl_shared::wire::to_agent::AgentConfig;
use swarm_ppl_shared::wire::to_agent::ToAgent;
use swarm_ppl_shared::wire::to_orchestrator::ToOrchestrator;
use swarm_ppl_shared::wire::wait::{Phase, Poller, WaitPolicy};
use swarm_ppl_shared::{Error, Result};

/// Polls between two checks that the agent threads are still running.
const LIVENESS_EVERY_POLLS: u32 = 1024;

/// A waiter that may block, and how to wake it (Dekker-style: the waiter
/// raises `parked` before re-checking its condition, the waker publishes
/// before reading `parked`; both SeqCst, so no wake-up is lost).
#[derive(Debug, Default)]
struct Parking {
    parked: AtomicBool,
    thread: Mutex<Option<Thread>>,
}

impl Parking {
    /// Block up to `slice` unless `ready()` turns true after parking.
    fn park(&self, slice: std::time::Duration, ready: impl Fn() -> bool) {
        *lock(&self.thread) = Some(thread::current());
        self.parked.store(true, Ordering::SeqCst);
        if !ready() {
            thread::park_timeout(slice);
        }
        self.parked.store(false, Ordering::SeqCst);
    }

    /// Wake the waiter if it parked (or always).
    fn wake(&self, always: bool) {
        if always || self.parked.load(Ordering::SeqCst) {
            if let Some(t) = lock(&self.thread).as_ref() {
                t.unpark();
            }
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A panicking agent thread is reported through its join handle; the
    // data behind a poisoned lock is still a plain value.
    m.lock().unwrap_or_else(|p| p.into_inner())
}

#[derive(Debug)]
// Requests are reused in place, never moved around: size differences
// between variants cost nothing.
#[allow(clippy::large_enum_variant)]
enum RequestKind {
    Empty,
    Act,
    Control(ToAgent),
}

/// A request; the sensor batch stays allocated across steps.
#[derive(Debug)]
struct Request {
    kind: RequestKind,
    sensors: Box<SensorBatch>,
}

#[derive(Debug)]
struct Reply {
    motors: Box<MotorBatch>,
    control: Option<ToOrchestrator>,
}

/// One agent's two slots and their sequence numbers.
#[derive(Debug)]
struct Mailbox {
    request_seq: AtomicU64,
    reply_seq: AtomicU64,
    request: Mutex<Request>,
    reply: Mutex<Reply>,
    agent: Parking,
}

impl Mailbox {
    fn new() -> Self {
        Mailbox {
            request_seq: AtomicU64::new(0),
            reply_seq: AtomicU64::new(0),
            request: Mutex::new(Request {
                kind: RequestKind::Empty,
                sensors: Box::new(SensorBatch::zeroed()),
            }),
            reply: Mutex::new(Reply {
                motors: Box::new(MotorBatch::zeroed()),
                control: None,
            }),
            agent: Parking::default(),
        }
    }
}

/// What an agent thread shares with the orchestrator.
#[derive(Debug)]
struct Shared {
    policy: WaitPolicy,
    orchestrator: Parking,
}

/// The agents as threads.
#[derive(Debug)]
pub struct ThreadAgents {
    mailboxes: Vec<Arc<Mailbox>>,
    handles: Vec<Option<JoinHandle<()>>>,
    shared: Arc<Shared>,
    seq: u64,
    lanes: usize,
}

impl ThreadAgents {
    /// `count` agent threads with DESIGN §10's adaptive wait policy for
    /// `count + 1` busy threads (plus what else runs) on this machine.
    pub fn new(count: usize, config: AgentConfig) -> Result<Self> {
        let policy = super::process::default_policy(count + 1);
        Self::with_policy(count, config, policy)
    }

    /// `count` agent threads waiting by `policy`.
    pub fn with_policy(count: usize, config: AgentConfig, policy: WaitPolicy) -> Result<Self> {
        let shared = Arc::new(Shared {
            policy,
            orchestrator: Parking::default(),
        });
        let mut mailboxes = Vec::with_capacity(count);
        let mut handles = Vec::with_capacity(count);
        for agent in 0..count {
            let mailbox = Arc::new(Mailbox::new());
            let (mb, sh) = (mailbox.clone(), shared.clone());
            let handle = thread::Builder::new()
                .name(format!("agent-{agent}"))
                .spawn(move || serve(agent, config, &mb, &sh))
                .map_err(|e| Error::agent(format!("cannot start agent thread {agent}: {e}")))?;
            mailboxes.push(mailbox);
            handles.push(Some(handle));
        }
        Ok(ThreadAgents {
            mailboxes,
            handles,
            shared,
            seq: 0,
            lanes: 0,
        })
    }

    /// The wait policy of the run.
    pub fn policy(&self) -> &WaitPolicy {
        &self.shared.policy
    }

    fn post(&self, agent: usize, fill: impl FnOnce(&mut Request)) {
        let mb = &self.mailboxes[agent];
        fill(&mut lock(&mb.request));
        mb.request_seq.store(self.seq, Ordering::SeqCst);
        mb.agent.wake(self.shared.policy.always_notify);
    }

    /// Wait until every agent answered request `self.seq`.
    fn await_all(&self, phase: Phase) -> Result<()> {
        let seq = self.seq;
        let done = |mb: &Arc<Mailbox>| mb.reply_seq.load(Ordering::SeqCst) == seq;
        let mut poller = Poller::new(&self.shared.policy, phase);
        let mut first = 0;
        loop {
            while first < self.mailboxes.len() && done(&self.mailboxes[first]) {
                first += 1;
            }
            if first == self.mailboxes.len() {
                return Ok(());
            }
            if poller.polls().is_multiple_of(LIVENESS_EVERY_POLLS) {
                self.check_alive()?;
            }
            if !poller.pause() {
                let pending = &self.mailboxes[first..];
                self.shared
                    .orchestrator
                    .park(self.shared.policy.park_slice, || pending.iter().all(done));
                self.check_alive()?;
                poller = Poller::new(&self.shared.policy, phase);
            }
        }
    }

    fn check_alive(&self) -> Result<()> {
        for (agent, h) in self.handles.iter().enumerate() {
            if h.as_ref().is_none_or(|h| h.is_finished()) {
                return Err(Error::agent(format!(
                    "agent thread {agent} ended unexpectedly (it panicked)"
                )));
            }
        }
        Ok(())
    }

    /// Send `request(agent)` to every agent; their replies, in agent order.
    fn control(&mut self, request: impl Fn(usize) -> ToAgent) -> Result<Vec<ToOrchestrator>> {
        self.seq += 1;
        for agent in 0..self.mailboxes.len() {
            let body = request(agent);
            self.post(agent, |r| r.kind = RequestKind::Control(body));
        }
        self.await_all(Phase::Busy)?;
        self.mailboxes
            .iter()
            .enumerate()
            .map(|(agent, mb)| {
                lock(&mb.reply).control.take().ok_or_else(|| {
                    Error::protocol(format!("agent {agent} answered without a control reply"))
                })
            })
            .collect()
    }
}

impl Agents for ThreadAgents {
    fn count(&self) -> usize {
        self.mailboxes.len()
    }

    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
        let starts = replies::lane_starts(lanes)?;
        let replies = self.control(|_| ToAgent::Begin {
            lanes: starts.clone(),
        })?;
        self.lanes = lanes.len();
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "begin", r)?;
        }
        Ok(())
    }

    fn act(&mut self, step: u32, sensors: &[f64], motors: &mut [f64]) -> Result<()> {
        let n = self.mailboxes.len();
        let (s, m) = replies::act_shape(n, self.lanes, sensors, motors)?;
        self.seq += 1;
        let (seq, lanes) = (self.seq, self.lanes as u32);
        for agent in 0..n {
            let chunk = &sensors[agent * s..(agent + 1) * s];
            self.post(agent, |r| {
                let b = &mut r.sensors;
                b.seq = seq;
                b.agent = agent as u32;
                b.step = step;
                b.lanes = lanes;
                b.sensors[..s].copy_from_slice(chunk);
                r.kind = RequestKind::Act;
            });
        }
        self.await_all(Phase::Busy)?;
        for (agent, (mb, out)) in self
            .mailboxes
            .iter()
            .zip(motors.chunks_exact_mut(m.max(1)))
            .enumerate()
        {
            let mut reply = lock(&mb.reply);
            if let Some(failure) = reply.control.take() {
                return Err(replies::agent_failure(agent, "act", failure));
            }
            out.copy_from_slice(&reply.motors.motors[..m]);
        }
        Ok(())
    }

    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>> {
        let lanes = self.lanes;
        let replies = self.control(|_| ToAgent::End)?;
        replies
            .into_iter()
            .enumerate()
            .map(|(agent, r)| replies::scores(agent, lanes, r))
            .collect()
    }

    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>> {
        let replies = self.control(|_| ToAgent::Archive { id })?;
        replies
            .into_iter()
            .enumerate()
            .map(|(agent, r)| replies::archived(agent, r))
            .collect()
    }

    fn discard_pending(&mut self) -> Result<()> {
        let replies = self.control(|_| ToAgent::DiscardPending)?;
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "discard_pending", r)?;
        }
        Ok(())
    }

    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()> {
        if slices.len() != self.mailboxes.len() {
            return Err(Error::input(format!(
                "set_weights: {} slices for {} agents",
                slices.len(),
                self.mailboxes.len()
            )));
        }
        let replies = self.control(|agent| ToAgent::SetWeights {
            weights: slices[agent].clone(),
        })?;
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "set_weights", r)?;
        }
        Ok(())
    }
}

impl Drop for ThreadAgents {
    fn drop(&mut self) {
        self.seq += 1;
        for agent in 0..self.mailboxes.len() {
            self.post(agent, |r| r.kind = RequestKind::Control(ToAgent::Stop));
        }
        for h in self.handles.iter_mut().filter_map(Option::take) {
            let _ = h.join();
        }
    }
}

/// The agent thread: serve requests until `Stop` or until the
/// orchestrator's side of the mailbox is gone.
fn serve(agent: usize, config: AgentConfig, mb: &Arc<Mailbox>, shared: &Shared) {
    let _span = tracing::error_span!("agent", id = agent).entered();
    let mut server = AgentServer::new(config);
    let mut seen = 0u64;
    let mut phase = Phase::Idle;
    let policy = shared.policy;
    loop {
        let mut poller = Poller::new(&policy, phase);
        loop {
            let s = mb.request_seq.load(Ordering::SeqCst);
            if s != seen {
                seen = s;
                break;
            }
            if !poller.pause() {
                if Arc::strong_count(mb) == 1 {
                    return;
                }
                mb.agent.park(policy.park_slice, || {
                    mb.request_seq.load(Ordering::SeqCst) != seen
                });
                poller = Poller::new(&policy, phase);
            }
        }
        let mut request = lock(&mb.request);
        let mut reply = lock(&mb.reply);
        match std::mem::replace(&mut request.kind, RequestKind::Empty) {
            RequestKind::Empty => {}
            RequestKind::Act => {
                if let Err(e) = server.act(&request.sensors, &mut reply.motors) {
                    reply.control = Some(failed(e));
                }
            }
            RequestKind::Control(ToAgent::Stop) => return,
            RequestKind::Control(req) => {
                phase = match req {
                    ToAgent::Begin { .. } => Phase::Busy,
                    _ => Phase::Idle,
                };
                reply.control = Some(server.handle(req).unwrap_or_else(failed));
            }
        }
        drop((request, reply));
        mb.reply_seq.store(seen, Ordering::SeqCst);
        shared.orchestrator.wake(policy.always_notify);
        server.settle(); // reply first: cluster the step after replying
    }
}

fn failed(e: Error) -> ToOrchestrator {
    ToOrchestrator::Failed {
        kind: e.kind().into(),
        message: e.message().to_string(),
    }
}
