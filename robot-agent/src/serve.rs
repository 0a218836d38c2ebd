//! The agent's loop: register, get configured, then serve requests in
//! lockstep until told to stop or until the orchestrator is gone.

use crate::args::RunConfig;
use crate::fault::Fault;
use crate::handle::AgentServer;
use crate::ports::{ControlPorts, HotPorts};
use anyhow::{anyhow, bail, Result};
use iceoryx2::port::listener::ListenerWaitError;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use swarm_ppl_shared::wire::hot::{SensorBatch, WAKE_ME};
use swarm_ppl_shared::wire::to_agent::ToAgent;
use swarm_ppl_shared::wire::to_orchestrator::{FailureKind, ToOrchestrator};
use swarm_ppl_shared::wire::wait::{affinity, Observed, Phase, WaitPolicy};
use swarm_ppl_shared::wire::{decode_frame, encode_frame, Envelope, PROTOCOL_VERSION};

/// Polls between two checks of the parent and of the shutdown flag.
const LIVENESS_EVERY_POLLS: u32 = 1024;

/// Interval of heartbeats while parked.
pub const HEARTBEAT_INTERVAL: Duration = Duration::from_secs(1);

/// How the agent waits before it is configured: yield, and park soon.
fn startup_policy() -> WaitPolicy {
    WaitPolicy::adaptive(usize::MAX, 1)
}

/// What to do after handling a message.
enum Flow {
    Continue,
    Stop,
}

/// One agent's connection and state.
struct Agent<'a> {
    config: &'a RunConfig,
    node: iceoryx2::node::Node<crate::ports::Ipc>,
    control: ControlPorts,
    hot: Option<HotPorts>,
    server: Option<AgentServer>,
    policy: WaitPolicy,
    /// What this agent's waits for sensor batches observed (DESIGN §10
    /// wait policy, re-decided during the run).
    observed: Observed,
    expected: u64,
    phase: Phase,
    scratch: Vec<u8>,
    shutdown: &'a AtomicBool,
}

/// Run one agent until the orchestrator stops it (Ok) or it cannot go on.
pub fn run(config: &RunConfig, shutdown: &AtomicBool) -> Result<()> {
    // Error level: the span must be on whatever the filter, so every event
    // carries `agent{id=…}`.
    let _span = tracing::error_span!("agent", id = config.agent).entered();
    if config.fault == Some(Fault::FailAtStart) {
        bail!("fault injection: failing at start");
    }
    if !parent_alive(config.parent_pid) {
        bail!("the orchestrator (pid {}) is gone", config.parent_pid);
    }
    // This thread waits for the orchestrator on every step: a short slice
    // lets it preempt a CPU-bound neighbour when woken (issue 27).
    if let Err(e) = swarm_ppl_shared::wire::wait::request_short_slice() {
        tracing::debug!(%e, "cannot ask for a short scheduler slice");
    }
    swarm_ppl_shared::wire::ipc::quiet_iceoryx_logs();
    let iox = swarm_ppl_shared::wire::ipc::config(&config.prefix, &config.root)
        .map_err(|e| anyhow!("{e}"))?;
    let node = crate::ports::node(&iox, config.agent)?;
    let control = ControlPorts::open(&node, config.agent as usize)?;
    let mut agent = Agent {
        config,
        node,
        control,
        hot: None,
        server: None,
        policy: startup_policy(),
        observed: Observed::new(&startup_policy()),
        expected: 0,
        phase: Phase::Idle,
        scratch: Vec::new(),
        shutdown,
    };
    agent.register()?;
    if config.fault == Some(Fault::Hang) {
        return agent.hang();
    }
    tracing::debug!(incarnation = config.incarnation, "registered");
    let result = agent.serve();
    tracing::debug!(node = ?agent.node.id(), "leaving");
    result
}

impl Agent<'_> {
    fn send(&mut self, seq: u64, body: ToOrchestrator) -> Result<()> {
        let envelope = Envelope {
            agent: self.config.agent,
            incarnation: self.config.incarnation,
            seq,
            body,
        };
        encode_frame(&envelope, &mut self.scratch).map_err(|e| anyhow!("{e}"))?;
        self.control.send(&self.scratch)
    }

    fn register(&mut self) -> Result<()> {
        let body = ToOrchestrator::Register {
            version: PROTOCOL_VERSION,
            agent: self.config.agent,
            pid: std::process::id(),
        };
        match self.config.fault {
            Some(Fault::Garbage) => self.control.send(b"this is not a swarm-ppl frame"),
            Some(Fault::WrongVersion) => {
                let wrong = PROTOCOL_VERSION + 1;
                let envelope = Envelope {
                    agent: self.config.agent,
                    incarnation: self.config.incarnation,
                    seq: 0,
                    body: ToOrchestrator::Register {
                        version: wrong,
                        agent: self.config.agent,
                        pid: std::process::id(),
                    },
                };
                encode_frame(&envelope, &mut self.scratch).map_err(|e| anyhow!("{e}"))?;
                self.scratch[4..8].copy_from_slice(&wrong.to_le_bytes());
                self.control.send(&self.scratch)
            }
            _ => self.send(0, body),
        }
    }

    /// Fault injection: registered, but never answers; still leaves when
    /// the orchestrator is gone.
    fn hang(&mut self) -> Result<()> {
        while self.alive() {
            std::thread::sleep(Duration::from_millis(10));
        }
        Ok(())
    }

    fn alive(&self) -> bool {
        !self.shutdown.load(Ordering::SeqCst) && parent_alive(self.config.parent_pid)
    }

    fn serve(&mut self) -> Result<()> {
        loop {
            let waiting_in = self.phase;
            let mut poller = self.observed.poller(&self.policy, waiting_in);
            // Time spent before and in parking, when this wait parked.
            let mut parked: Option<Duration> = None;
            let flow = loop {
                if let Some(flow) = self.poll_once()? {
                    break flow;
                }
                if poller.polls().is_multiple_of(LIVENESS_EVERY_POLLS) && !self.alive() {
                    tracing::warn!("the orchestrator is gone: leaving");
                    return Ok(());
                }
                if !poller.pause() {
                    let before = poller.elapsed();
                    let at = Instant::now();
                    if !self.park()? {
                        tracing::warn!("the orchestrator is gone: leaving");
                        return Ok(());
                    }
                    *parked.get_or_insert(Duration::ZERO) += before + at.elapsed();
                    poller = self.observed.resumed(&self.policy, self.phase, &poller);
                }
            };
            if waiting_in == Phase::Busy {
                // Inside an episode the next message is a sensor batch.
                self.observed
                    .record_wait(&self.policy, Phase::Step, &poller, parked);
                self.notice_gathering();
            }
            if let Flow::Stop = flow {
                return Ok(());
            }
        }
    }

    /// Held on one core by the orchestrator (it gathers its run there when
    /// CPU hogs take every core, `orchestrator/src/transport/process/gather.rs`),
    /// this agent yields and never blocks.
    fn notice_gathering(&mut self) {
        let was = self.observed.gathered();
        self.observed.yield_if_on_one_cpu(&self.policy);
        if !was && self.observed.gathered() {
            tracing::debug!("gathered on one core: yielding");
        }
    }

    /// A new episode batch: the orchestrator gives the run its cores back
    /// at the start of a batch once the hogs are gone, and this agent may
    /// block again.
    fn notice_scattering(&mut self) {
        if self.observed.gathered() && !affinity::on_one_cpu() {
            self.observed.set_gathered(false);
        }
    }

    /// Handle one waiting message, if any.
    fn poll_once(&mut self) -> Result<Option<Flow>> {
        if let Some(hot) = &self.hot {
            if let Some(sample) = hot
                .sensors
                .receive()
                .map_err(|e| anyhow!("cannot receive sensors: {e:?}"))?
            {
                self.act(sample.payload())?;
                return Ok(Some(Flow::Continue));
            }
        }
        let Some(sample) = self
            .control
            .requests
            .receive()
            .map_err(|e| anyhow!("cannot receive requests: {e:?}"))?
        else {
            return Ok(None);
        };
        let flow = self.request(sample.payload())?;
        Ok(Some(flow))
    }

    fn act(&mut self, batch: &SensorBatch) -> Result<()> {
        let seq = batch.seq;
        let checked = self.check(batch.agent, batch.incarnation, seq);
        let (Some(hot), Some(server)) = (&self.hot, self.server.as_mut()) else {
            return Ok(());
        };
        let mut sample = hot
            .motors
            .loan()
            .map_err(|e| anyhow!("cannot loan a motor batch: {e:?}"))?;
        match checked.and_then(|()| {
            server
                .act(batch, sample.payload_mut())
                .map_err(|e| e.to_string())
        }) {
            Ok(()) => {
                sample
                    .send()
                    .map_err(|e| anyhow!("cannot send motors: {e:?}"))?;
                if self.policy.always_notify || batch.flags & WAKE_ME != 0 {
                    self.control.notify()?;
                }
                // Reply first: cluster this step while the orchestrator
                // steps its physics (issue 9); the table grows in the same
                // order, so the numbers do not change.
                server.settle();
                Ok(())
            }
            Err(message) => {
                drop(sample);
                self.fail(seq, FailureKind::Protocol, message)
            }
        }
    }

    /// Check the routing of a message; advance the expected sequence.
    fn check(&mut self, agent: u32, incarnation: u32, seq: u64) -> Result<(), String> {
        let expected = self.expected;
        self.expected = seq + 1;
        if agent != self.config.agent || incarnation != self.config.incarnation {
            return Err(format!(
                "a message for agent {agent} incarnation {incarnation} reached agent {} incarnation {}",
                self.config.agent, self.config.incarnation
            ));
        }
        if seq != expected {
            return Err(format!(
                "request {seq} arrived, request {expected} was expected"
            ));
        }
        Ok(())
    }

    fn fail(&mut self, seq: u64, kind: FailureKind, message: String) -> Result<()> {
        tracing::warn!(seq, %message, "request failed");
        self.send(seq, ToOrchestrator::Failed { kind, message })?;
        self.control.notify()
    }

    fn request(&mut self, bytes: &[u8]) -> Result<Flow> {
        let envelope: Envelope<ToAgent> = match decode_frame(bytes, "request") {
            Ok(e) => e,
            Err(e) => {
                let seq = self.expected;
                self.fail(seq, FailureKind::Protocol, e.to_string())?;
                return Ok(Flow::Continue);
            }
        };
        let seq = envelope.seq;
        let ours =
            envelope.agent == self.config.agent && envelope.incarnation == self.config.incarnation;
        if ours && envelope.body == ToAgent::Stop {
            // Honoured out of sequence too: teardown follows errors.
            return Ok(Flow::Stop);
        }
        if let Err(message) = self.check(envelope.agent, envelope.incarnation, seq) {
            self.fail(seq, FailureKind::Protocol, message)?;
            return Ok(Flow::Continue);
        }
        tracing::trace!(seq, request = envelope.body.name(), "request");
        let reply = match envelope.body {
            ToAgent::Stop => return Ok(Flow::Stop),
            ToAgent::Configure { config, .. }
                if self.server.is_none() && config.check().is_err() =>
            {
                let e = config.check().expect_err("checked in the guard");
                ToOrchestrator::Failed {
                    kind: e.kind().into(),
                    message: e.message().to_string(),
                }
            }
            ToAgent::Configure { config, wait } if self.server.is_none() => {
                self.hot = Some(HotPorts::open(&self.node, self.config.agent as usize)?);
                self.server = Some(AgentServer::new(config));
                self.policy = wait;
                self.observed = Observed::new(&wait);
                tracing::debug!(poll = ?wait.poll, "configured");
                ToOrchestrator::Ready
            }
            body => {
                self.phase = match body {
                    ToAgent::Begin { .. } => Phase::Busy,
                    _ => Phase::Idle,
                };
                if self.phase == Phase::Busy {
                    self.notice_scattering();
                }
                match self.server.as_mut() {
                    None => ToOrchestrator::Failed {
                        kind: FailureKind::Protocol,
                        message: format!("{} before configure", body.name()),
                    },
                    Some(server) => {
                        // One line per expert call (never per step): what
                        // this robot makes of the policy it is shown.
                        let note = match &body {
                            ToAgent::Archive { id } if tracing::enabled!(tracing::Level::INFO) => {
                                server.core().shown_note(*id)
                            }
                            _ => None,
                        };
                        let reply = server.handle(body);
                        if let (Some(n), Ok(_)) = (note, &reply) {
                            log_call(&n);
                        }
                        reply.unwrap_or_else(|e| ToOrchestrator::Failed {
                            kind: e.kind().into(),
                            message: e.message().to_string(),
                        })
                    }
                }
            }
        };
        self.send(seq, reply)?;
        self.control.notify()?;
        Ok(Flow::Continue)
    }

    /// Block on the wake-up event until a message arrives; false if the
    /// orchestrator is gone meanwhile.
    fn park(&mut self) -> Result<bool> {
        let last = self.expected.saturating_sub(1);
        tracing::trace!(phase = ?self.phase, "parking");
        self.send(last, ToOrchestrator::Parked)?;
        let mut beat = Instant::now();
        loop {
            // Re-check after announcing: a message published before the
            // orchestrator saw the note is already here.
            if self.has_messages()? {
                return Ok(true);
            }
            if !self.alive() {
                return Ok(false);
            }
            if beat.elapsed() >= HEARTBEAT_INTERVAL {
                self.send(last, ToOrchestrator::Heartbeat)?;
                beat = Instant::now();
            }
            match self.control.wake.timed_wait(|_| {}, self.policy.park_slice) {
                // A signal cut the block short: the loop re-checks the
                // messages and `alive()` (the shutdown flag) first.
                Ok(_) | Err(ListenerWaitError::InterruptSignal) => {}
                Err(e) => bail!("cannot wait on the wake-up event: {e:?}"),
            }
        }
    }

    fn has_messages(&self) -> Result<bool> {
        let hot = match &self.hot {
            Some(h) => h
                .sensors
                .has_samples()
                .map_err(|e| anyhow!("cannot poll sensors: {e:?}"))?,
            None => false,
        };
        Ok(hot
            || self
                .control
                .requests
                .has_samples()
                .map_err(|e| anyhow!("cannot poll requests: {e:?}"))?)
    }
}

/// The agent's line of one expert call: its BvR's size, J_t and E_t of
/// the shown policy, and which call's fit its weights come from.
fn log_call(n: &crate::core::ShownNote) {
    let weights = match n.weights_of_call {
        Some(call) => format!("fit of call {call}"),
        None => "none yet".to_string(),
    };
    tracing::info!(
        call = n.call,
        states = n.states,
        j_t = n.j,
        e_t = n.e,
        weights = %weights,
        "shown policy"
    );
}

/// Whether the orchestrator (our parent) still runs.
fn parent_alive(parent_pid: u32) -> bool {
    // SAFETY: getppid has no preconditions.
    let ppid = unsafe { libc::getppid() };
    ppid as u32 == parent_pid
}
