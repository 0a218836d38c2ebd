//! Agents as OS threads: the same lockstep protocol and wait policy as the
//! agent processes, over in-memory mailboxes instead of iceoryx2. It puts
//! the cost of the process boundary in a column of its own (DESIGN §10: "the
//! same trait has an in-process implementation … measured side by side").
//!
//! Each agent thread serves an [`AgentServer`], exactly like `robot-agent`,
//! so its numbers are those of [`LocalAgents`](super::LocalAgents).

use super::gather::Gathered;
use super::replies;
use super::{Agents, LaneGroup};
use crate::world::groups::MAX_LANE_GROUPS;
use robot_agent::handle::AgentServer;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::{self, JoinHandle, Thread};
use std::time::{Duration, Instant};
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentMemory, AgentScores, CandidateId};
use swarm_ppl_shared::wire::hot::{MotorBatch, SensorBatch};
use swarm_ppl_shared::wire::to_agent::AgentConfig;
use swarm_ppl_shared::wire::to_agent::ToAgent;
use swarm_ppl_shared::wire::to_orchestrator::ToOrchestrator;
use swarm_ppl_shared::wire::wait::affinity::{set_thread_cpus, thread_cpus, CpuSet};
use swarm_ppl_shared::wire::wait::{Observed, Phase, PollMode, WaitPolicy};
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
    fn park(&self, slice: Duration, ready: impl Fn() -> bool) {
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

/// A request; sensor batches are recycled through the mailbox's spares.
#[derive(Debug)]
// Requests are moved through a short queue; boxing the control variant
// would only add an allocation to the rare case.
#[allow(clippy::large_enum_variant)]
enum Request {
    Act(Box<SensorBatch>),
    Control(ToAgent),
}

#[derive(Debug)]
enum Reply {
    Motors(Box<MotorBatch>),
    Control(ToOrchestrator),
}

/// One agent's queues: requests in, replies out, in order (up to one per
/// lane group in flight), and counters of both.
#[derive(Debug)]
struct Mailbox {
    posted: AtomicU64,
    served: AtomicU64,
    inbox: Mutex<VecDeque<Request>>,
    outbox: Mutex<VecDeque<Reply>>,
    // Boxes moved between the queues and these pools, never copied.
    #[allow(clippy::vec_box)]
    spare_sensors: Mutex<Vec<Box<SensorBatch>>>,
    #[allow(clippy::vec_box)]
    spare_motors: Mutex<Vec<Box<MotorBatch>>>,
    agent: Parking,
}

impl Mailbox {
    fn new() -> Self {
        Mailbox {
            posted: AtomicU64::new(0),
            served: AtomicU64::new(0),
            inbox: Mutex::new(VecDeque::with_capacity(MAX_LANE_GROUPS + 1)),
            outbox: Mutex::new(VecDeque::with_capacity(MAX_LANE_GROUPS + 1)),
            spare_sensors: Mutex::new(Vec::new()),
            spare_motors: Mutex::new(Vec::new()),
            agent: Parking::default(),
        }
    }
}

/// What an agent thread shares with the orchestrator.
#[derive(Debug)]
struct Shared {
    policy: WaitPolicy,
    orchestrator: Parking,
    /// The core the driving thread is held on ([`NOT_HELD`]: none); agent
    /// threads follow it (issue 27's gathering, `gather.rs`).
    held: AtomicUsize,
}

/// [`Shared::held`] when the run is not held on one core.
const NOT_HELD: usize = usize::MAX;

/// The agents as threads.
#[derive(Debug)]
pub struct ThreadAgents {
    mailboxes: Vec<Arc<Mailbox>>,
    handles: Vec<Option<JoinHandle<()>>>,
    shared: Arc<Shared>,
    /// Requests posted to every mailbox so far.
    posted: u64,
    observed: Observed,
    /// The driving thread is held on one core for this run (`gather.rs`).
    gathered: Option<Gathered>,
    lanes: usize,
    /// Per lane group in flight: its step, the group, and its request's
    /// ordinal.
    in_flight: [Option<(u32, LaneGroup, u64)>; MAX_LANE_GROUPS],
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
        // As an agent process answers `Configure`: refused, not a panic.
        config.check()?;
        let shared = Arc::new(Shared {
            policy,
            orchestrator: Parking::default(),
            held: AtomicUsize::new(NOT_HELD),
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
            posted: 0,
            observed: Observed::new(&policy),
            gathered: None,
            lanes: 0,
            in_flight: Default::default(),
        })
    }

    /// The wait policy of the run.
    pub fn policy(&self) -> &WaitPolicy {
        &self.shared.policy
    }

    /// After a per-step wait: once the driving thread's waits moved it to
    /// blocking (CPU hogs on every core), hold it on its core and let the
    /// agent threads follow, as the process transport does
    /// (`process/gather.rs`).
    fn gather_if_blocking(&mut self) {
        if self.gathered.is_some() {
            return;
        }
        if let Some(g) = Gathered::if_blocking(&self.shared.policy, &mut self.observed) {
            self.shared.held.store(g.cpu(), Ordering::SeqCst);
            self.gathered = Some(g);
        }
    }

    /// Give the run its cores back: the agent threads follow at their
    /// next wait.
    fn scatter(&mut self) {
        if let Some(g) = self.gathered.take() {
            self.shared.held.store(NOT_HELD, Ordering::SeqCst);
            g.release(&mut self.observed);
        }
    }

    fn post(&self, agent: usize, request: Request) {
        let mb = &self.mailboxes[agent];
        lock(&mb.inbox).push_back(request);
        mb.posted.store(self.posted, Ordering::SeqCst);
        mb.agent.wake(self.shared.policy.always_notify);
    }

    /// Post `request(agent)` to every agent; the ordinal of the requests.
    fn post_all(&mut self, mut request: impl FnMut(usize) -> Request) -> u64 {
        self.posted += 1;
        for agent in 0..self.mailboxes.len() {
            let r = request(agent);
            self.post(agent, r);
        }
        self.posted
    }

    /// Wait until every agent served request `ordinal`.
    fn await_all(&mut self, ordinal: u64, phase: Phase) -> Result<()> {
        let done = |mb: &Arc<Mailbox>| mb.served.load(Ordering::SeqCst) >= ordinal;
        let policy = self.shared.policy;
        let mut poller = self.observed.poller(&policy, phase);
        // Time spent before and in parking, when this wait parked.
        let mut parked: Option<Duration> = None;
        let mut first = 0;
        loop {
            while first < self.mailboxes.len() && done(&self.mailboxes[first]) {
                first += 1;
            }
            if first == self.mailboxes.len() {
                self.observed.record_wait(&policy, phase, &poller, parked);
                return Ok(());
            }
            if poller.polls().is_multiple_of(LIVENESS_EVERY_POLLS) {
                self.check_alive()?;
            }
            if !poller.pause() {
                let before = poller.elapsed();
                let at = Instant::now();
                let pending = &self.mailboxes[first..];
                self.shared
                    .orchestrator
                    .park(self.shared.policy.park_slice, || pending.iter().all(done));
                *parked.get_or_insert(Duration::ZERO) += before + at.elapsed();
                self.check_alive()?;
                poller = self.observed.resumed(&policy, phase, &poller);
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

    /// The oldest reply of `agent`.
    fn next_reply(&self, agent: usize) -> Result<Reply> {
        lock(&self.mailboxes[agent].outbox)
            .pop_front()
            .ok_or_else(|| {
                Error::protocol(format!("agent {agent} served a request but sent no reply"))
            })
    }

    /// Send `request(agent)` to every agent; their replies, in agent order.
    fn control(&mut self, request: impl Fn(usize) -> ToAgent) -> Result<Vec<ToOrchestrator>> {
        if let Some(g) = self.in_flight.iter().position(Option::is_some) {
            return Err(Error::protocol(format!(
                "a control request while lane group {g} is in flight"
            )));
        }
        let ordinal = self.post_all(|agent| Request::Control(request(agent)));
        self.await_all(ordinal, Phase::Busy)?;
        (0..self.mailboxes.len())
            .map(|agent| match self.next_reply(agent)? {
                Reply::Control(r) => Ok(r),
                Reply::Motors(_) => Err(Error::protocol(format!(
                    "agent {agent} answered a control request with motors"
                ))),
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
        if self
            .gathered
            .as_mut()
            .is_some_and(Gathered::core_idle_beside)
        {
            self.scatter();
        }
        let replies = self.control(|_| ToAgent::Begin {
            lanes: starts.clone(),
        })?;
        self.lanes = lanes.len();
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "begin", r)?;
        }
        Ok(())
    }

    fn send(&mut self, step: u32, group: LaneGroup, sensors: &[f64]) -> Result<()> {
        let n = self.mailboxes.len();
        let g = group.checked_index(self.lanes)?;
        if self.in_flight[g].is_some() {
            return Err(Error::protocol(format!(
                "lane group {g} sent for step {step} while it is still in flight"
            )));
        }
        let s = group.agent_sensors(n, sensors)?;
        let lanes = group.lanes as u32;
        self.posted += 1;
        for agent in 0..n {
            let mut b = lock(&self.mailboxes[agent].spare_sensors)
                .pop()
                .unwrap_or_else(|| Box::new(SensorBatch::zeroed()));
            b.seq = 0;
            b.agent = agent as u32;
            b.step = step;
            b.group = group.index;
            b.lanes = lanes;
            b.sensors[..s].copy_from_slice(&sensors[agent * s..(agent + 1) * s]);
            self.post(agent, Request::Act(b));
        }
        self.in_flight[g] = Some((step, group, self.posted));
        Ok(())
    }

    fn receive(&mut self, step: u32, group: LaneGroup, motors: &mut [f64]) -> Result<()> {
        let g = group.index as usize;
        let ordinal = match self.in_flight.get_mut(g).and_then(Option::take) {
            Some((s, gr, ordinal)) if s == step && gr == group => ordinal,
            other => {
                return Err(Error::protocol(format!(
                    "receive of step {step} lane group {g}, but {} was sent",
                    other.map_or("nothing".to_string(), |(s, _, _)| format!("step {s}"))
                )))
            }
        };
        let m = group.agent_motors(self.mailboxes.len(), motors)?;
        self.await_all(ordinal, Phase::Step)?;
        self.gather_if_blocking();
        for (agent, out) in motors.chunks_exact_mut(m.max(1)).enumerate() {
            match self.next_reply(agent)? {
                Reply::Motors(b) if b.step == step && b.group == group.index => {
                    out.copy_from_slice(&b.motors[..m]);
                    lock(&self.mailboxes[agent].spare_motors).push(b);
                }
                Reply::Motors(b) => {
                    return Err(Error::protocol(format!(
                        "agent {agent} answered step {step} group {g} with step {} group {}",
                        b.step, b.group
                    )))
                }
                Reply::Control(failure) => {
                    return Err(replies::agent_failure(agent, "act", failure))
                }
            }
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
}

impl AgentMemory for ThreadAgents {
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
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()> {
        if slices.len() != self.mailboxes.len() {
            return Err(Error::input(format!(
                "set_extra: {} slices for {} agents",
                slices.len(),
                self.mailboxes.len()
            )));
        }
        let replies = self.control(|agent| ToAgent::SetExtra {
            vectors: slices[agent].clone(),
        })?;
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "set_extra", r)?;
        }
        Ok(())
    }
}

impl Drop for ThreadAgents {
    fn drop(&mut self) {
        self.scatter();
        self.post_all(|_| Request::Control(ToAgent::Stop));
        for h in self.handles.iter_mut().filter_map(Option::take) {
            let _ = h.join();
        }
    }
}

/// The agent thread: serve requests in order until `Stop` or until the
/// orchestrator's side of the mailbox is gone.
fn serve(agent: usize, config: AgentConfig, mb: &Arc<Mailbox>, shared: &Shared) {
    let _span = tracing::error_span!("agent", id = agent).entered();
    let mut server = AgentServer::new(config);
    let mut seen = 0u64;
    let mut phase = Phase::Idle;
    let policy = shared.policy;
    let mut observed = Observed::new(&policy);
    // This thread's CPUs while it follows a held driving thread.
    let mut own_cpus: Option<CpuSet> = None;
    loop {
        let mut poller = observed.poller(&policy, phase);
        // Time spent before and in parking, when this wait parked.
        let mut parked: Option<Duration> = None;
        while mb.posted.load(Ordering::SeqCst) == seen {
            if !poller.pause() {
                if Arc::strong_count(mb) == 1 {
                    return;
                }
                let before = poller.elapsed();
                let at = Instant::now();
                mb.agent.park(policy.park_slice, || {
                    mb.posted.load(Ordering::SeqCst) != seen
                });
                *parked.get_or_insert(Duration::ZERO) += before + at.elapsed();
                poller = observed.resumed(&policy, phase, &poller);
            }
        }
        // Inside an episode the next request is a sensor batch.
        let waited = if phase == Phase::Busy {
            Phase::Step
        } else {
            phase
        };
        observed.record_wait(&policy, waited, &poller, parked);
        follow_the_driving_thread(&shared.held, &mut observed, &mut own_cpus);
        seen += 1;
        let Some(request) = lock(&mb.inbox).pop_front() else {
            continue;
        };
        let reply = match request {
            Request::Act(batch) => {
                let mut out = lock(&mb.spare_motors)
                    .pop()
                    .unwrap_or_else(|| Box::new(MotorBatch::zeroed()));
                let reply = match server.act(&batch, &mut out) {
                    Ok(()) => Reply::Motors(out),
                    Err(e) => Reply::Control(failed(e)),
                };
                lock(&mb.spare_sensors).push(batch);
                reply
            }
            Request::Control(ToAgent::Stop) => return,
            Request::Control(req) => {
                phase = match req {
                    ToAgent::Begin { .. } => Phase::Busy,
                    _ => Phase::Idle,
                };
                Reply::Control(server.handle(req).unwrap_or_else(failed))
            }
        };
        lock(&mb.outbox).push_back(reply);
        mb.served.store(seen, Ordering::SeqCst);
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

/// An agent thread follows the driving thread (issue 27's gathering): once
/// its own waits moved it to blocking while the driving thread is held on
/// a core, it holds itself there and yields; when the driving thread is
/// given its cores back, it takes its own back (`own`: its CPUs before).
fn follow_the_driving_thread(
    held: &AtomicUsize,
    observed: &mut Observed,
    own: &mut Option<CpuSet>,
) {
    let cpu = held.load(Ordering::Relaxed);
    if cpu != NOT_HELD && own.is_none() && observed.mode() == PollMode::Block {
        if let Ok(before) = thread_cpus(0) {
            if set_thread_cpus(0, &CpuSet::one(cpu)).is_ok() {
                *own = Some(before);
                observed.set_gathered(true);
            }
        }
    } else if cpu == NOT_HELD {
        if let Some(before) = own.take() {
            let _ = set_thread_cpus(0, &before);
            observed.set_gathered(false);
        }
    }
}
