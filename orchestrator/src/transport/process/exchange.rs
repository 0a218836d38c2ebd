//! Sending requests, routing what comes back, and waiting (DESIGN §10's wait
//! policy) while watching the agents' liveness.

use super::peer::{Awaiting, Exchange, Fault, Peer};
use super::services::{iox, Link};
use super::ProcessAgents;
use iceoryx2::port::listener::ListenerWaitError;
use std::time::{Duration, Instant};
use swarm_ppl_shared::codec;
use swarm_ppl_shared::wire::hot::{MotorBatch, WAKE_ME};
use swarm_ppl_shared::wire::to_agent::ToAgent;
use swarm_ppl_shared::wire::to_orchestrator::ToOrchestrator;
use swarm_ppl_shared::wire::wait::Phase;
use swarm_ppl_shared::wire::{
    decode_frame, frame_version, Envelope, FRAME_HEADER_LEN, PROTOCOL_VERSION,
};
use swarm_ppl_shared::{Error, Result};

/// Liveness of the agents is checked at least this often while waiting, so
/// a killed agent is detected well within the 1 s.
pub const LIVENESS_INTERVAL: Duration = Duration::from_millis(2);

/// Longest block of the orchestrator on its wake-up Event once its budget
/// is spent: hot-path replies are not notified (only control replies),
/// so this bounds the extra latency of a parked orchestrator.
pub const ORCHESTRATOR_PARK_SLICE: Duration = Duration::from_millis(1);

/// Polls between two drains of the control replies in a hot wait.
const REPLIES_EVERY_POLLS: u32 = 32;

/// Polls between two clock reads for the liveness interval.
const CLOCK_EVERY_POLLS: u32 = 16;

/// Whose liveness a wait watches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// Every agent.
    All,
    /// One agent (while it is being restarted or replayed).
    One(usize),
}

impl ProcessAgents {
    fn await_from(&mut self, agent: usize, awaiting: Awaiting) {
        let p = &mut self.peers[agent];
        p.awaiting = Some(awaiting);
        p.reply = None;
    }

    /// Send control request `body` to `agent` (always notified).
    pub(super) fn send_control(&mut self, agent: usize, body: ToAgent) -> Exchange<()> {
        let timeout = match body {
            ToAgent::Configure { .. } => self.options.start_timeout(),
            _ => self.options.request_timeout(),
        };
        let p = &mut self.peers[agent];
        let seq = p.next_seq;
        p.next_seq += 1;
        p.parked = false;
        let envelope = Envelope {
            agent: agent as u32,
            incarnation: p.incarnation,
            seq,
            body,
        };
        let what = envelope.body.name();
        self.await_from(
            agent,
            Awaiting {
                seq: Some(seq),
                what,
                deadline: Instant::now() + timeout,
            },
        );
        if matches!(envelope.body, ToAgent::Stop) {
            self.peers[agent].awaiting = None;
        }
        self.link.send_request(&envelope)?;
        Ok(())
    }

    /// Send `agent` its readings of `step`, lane group `group` (notified
    /// only if it parked).
    pub(super) fn send_sensors(
        &mut self,
        agent: usize,
        step: u32,
        group: u32,
        readings: &[f64],
    ) -> Exchange<()> {
        let lanes = readings.len() / swarm_ppl_shared::policy::SENSORS;
        let timeout = self.options.request_timeout();
        let p = &mut self.peers[agent];
        let seq = p.next_seq;
        p.next_seq += 1;
        let b = &mut self.batch;
        b.seq = seq;
        b.agent = agent as u32;
        b.incarnation = p.incarnation;
        b.step = step;
        b.group = group;
        b.lanes = lanes as u32;
        b.sensors[..readings.len()].copy_from_slice(readings);
        let wake = self.policy.always_notify || p.parked;
        p.parked = false;
        // Asked only when this wait may park (blocking, or yields seen
        // handing the core away): a notification costs the agent a call.
        b.flags = if self.observed.may_park() { WAKE_ME } else { 0 };
        let slot = &mut p.hot[group as usize];
        slot.seq = Some(seq);
        slot.step = step;
        slot.lanes = lanes as u32;
        slot.deadline = Instant::now() + timeout;
        slot.done = false;
        slot.failure = None;
        self.link.send_sensors(&self.batch)?;
        if wake {
            self.link.notify(agent)?;
        }
        Ok(())
    }

    /// Drain what arrived (motors always, control replies if `replies`);
    /// true if anything did.
    pub(super) fn pump(&mut self, replies: bool) -> Exchange<bool> {
        let mut got = false;
        let Self { link, peers, .. } = self;
        while let Some(sample) = iox!(link.motors.receive(), "receive motors")? {
            got = true;
            accept_motors(peers, sample.payload())?;
        }
        if !replies {
            return Ok(got);
        }
        let mut wake = false;
        while let Some(sample) = iox!(link.replies.receive(), "receive replies")? {
            got = true;
            wake |= accept_reply(peers, sample.payload())?;
        }
        if wake {
            wake_parked(link, peers)?;
        }
        Ok(got)
    }

    /// Poll until `done(peers)`, by the wait policy; watch the liveness of
    /// `scope`, the deadlines and the shutdown flag.
    pub(super) fn wait(
        &mut self,
        phase: Phase,
        scope: Scope,
        done: impl Fn(&[Peer]) -> bool,
    ) -> Exchange<()> {
        let mut poller = self.observed.poller(&self.policy, phase);
        let mut checked = Instant::now();
        let mut parking = false;
        loop {
            let replies = parking || poller.polls().is_multiple_of(REPLIES_EVERY_POLLS);
            self.pump(replies)?;
            if done(&self.peers) {
                if parking {
                    // The poller's clock ran on while parked.
                    self.observed
                        .record_parked(&self.policy, phase, poller.elapsed(), &poller);
                } else {
                    self.observed.record(&self.policy, phase, &poller);
                }
                return Ok(());
            }
            if parking {
                self.check_liveness(scope)?;
                match self.link.wake.timed_wait(|_| {}, ORCHESTRATOR_PARK_SLICE) {
                    // A signal (Ctrl-C) cut the block short: a wake-up like
                    // any other; the liveness check above sees the shutdown
                    // flag on the next turn and ends the wait as interrupted.
                    Ok(_) | Err(ListenerWaitError::InterruptSignal) => {}
                    Err(e) => {
                        return Err(Fault::Fatal(Error::agent(format!(
                            "iceoryx2: cannot wait on the wake-up event: {e:?}"
                        ))))
                    }
                }
                continue;
            }
            if poller.polls().is_multiple_of(CLOCK_EVERY_POLLS)
                && checked.elapsed() >= LIVENESS_INTERVAL
            {
                self.check_liveness(scope)?;
                checked = Instant::now();
            }
            if !poller.pause() {
                // Budget spent: drain the notes (an agent may have parked
                // waiting for a wake-up), then block in short slices.
                self.pump(true)?;
                parking = true;
            }
        }
    }

    /// Fail on a shutdown request; detect dead or hung agents of `scope`.
    pub(super) fn check_liveness(&mut self, scope: Scope) -> Exchange<()> {
        if super::domain::tearing_down() {
            // A second Ctrl-C: leave iceoryx2 so its files can be removed.
            return Err(Fault::Fatal(Error::interrupted(
                "stopping at once: the agents were killed",
            )));
        }
        if let Some(flag) = &self.options.shutdown {
            if flag.load(std::sync::atomic::Ordering::SeqCst) {
                return Err(Fault::Fatal(Error::interrupted(
                    "interrupted by a signal: stopping the agents",
                )));
            }
        }
        let range = match scope {
            Scope::All => 0..self.peers.len(),
            Scope::One(a) => a..a + 1,
        };
        let now = Instant::now();
        for agent in range {
            let p = &mut self.peers[agent];
            let answered = p.answered();
            let hung_hot = p
                .hot
                .iter()
                .find(|h| h.outstanding() && now > h.deadline)
                .map(|h| h.step);
            let Some(child) = p.child.as_mut() else {
                return Err(Fault::Died(agent));
            };
            if let Some(how) = child.exited() {
                p.death = Some(how);
                return Err(Fault::Died(agent));
            }
            if let Some(a) = p.awaiting {
                if now > a.deadline && !answered {
                    child.kill();
                    p.death = Some(format!("did not answer {} in time and was killed", a.what));
                    return Err(Fault::Died(agent));
                }
            }
            if let Some(step) = hung_hot {
                child.kill();
                p.death = Some(format!(
                    "did not answer the sensors of step {step} in time and was killed"
                ));
                return Err(Fault::Died(agent));
            }
        }
        Ok(())
    }

    /// Send `build(a)` to every agent and collect the replies in agent
    /// order; an agent that dies meanwhile is respawned, replayed, and
    /// sent its request again.
    pub(super) fn control_round(
        &mut self,
        build: &dyn Fn(usize) -> ToAgent,
    ) -> Result<Vec<ToOrchestrator>> {
        let n = self.peers.len();
        let mut unsent: Vec<usize> = (0..n).collect();
        loop {
            for agent in std::mem::take(&mut unsent) {
                match self.send_control(agent, build(agent)) {
                    Ok(()) => {}
                    Err(Fault::Died(a)) => unsent.push(a),
                    Err(Fault::Fatal(e)) => return Err(e),
                }
            }
            if !unsent.is_empty() {
                continue;
            }
            match self.wait(Phase::Busy, Scope::All, |peers| {
                peers.iter().all(|p| p.reply.is_some())
            }) {
                Ok(()) => break,
                Err(Fault::Died(a)) => {
                    self.recover(a)?;
                    unsent.push(a);
                }
                Err(Fault::Fatal(e)) => return Err(e),
            }
        }
        Ok(self
            .peers
            .iter_mut()
            .map(|p| {
                p.awaiting = None;
                p.reply.take().unwrap_or(ToOrchestrator::Ack)
            })
            .collect())
    }
}

fn wake_parked(link: &Link, peers: &mut [Peer]) -> Exchange<()> {
    for (agent, p) in peers.iter_mut().enumerate() {
        if std::mem::take(&mut p.wake_now) {
            link.notify(agent)?;
        }
    }
    Ok(())
}

/// The peer a `what` (motor batch or message) from `agent` of
/// `incarnation` is for: an error when the run has no such agent, `None`
/// (logged, dropped) when it comes from an incarnation that died since.
fn live_peer<'a>(
    peers: &'a mut [Peer],
    agent: usize,
    incarnation: u32,
    what: &str,
) -> Exchange<Option<&'a mut Peer>> {
    let count = peers.len();
    let Some(p) = peers.get_mut(agent) else {
        return Err(Fault::Fatal(Error::protocol(format!(
            "a {what} from agent {agent}, but the run has {count} agents"
        ))));
    };
    if incarnation != p.incarnation {
        tracing::debug!(agent, incarnation, "dropped a {what} of a dead agent");
        return Ok(None);
    }
    Ok(Some(p))
}

fn accept_motors(peers: &mut [Peer], b: &MotorBatch) -> Exchange<()> {
    let agent = b.agent as usize;
    let Some(p) = live_peer(peers, agent, b.incarnation, "motor batch")? else {
        return Ok(());
    };
    let group = b.group as usize;
    let in_flight = p.hot.get(group).filter(|s| s.outstanding());
    let Some(slot) = in_flight.filter(|s| s.seq == Some(b.seq)) else {
        let outstanding: Vec<String> = p
            .hot
            .iter()
            .enumerate()
            .filter(|(_, s)| s.outstanding())
            .map(|(g, s)| {
                format!(
                    "request {} (step {}, group {g})",
                    s.seq.unwrap_or(0),
                    s.step
                )
            })
            .collect();
        return Err(Fault::Fatal(Error::protocol(format!(
            "agent {agent} sent a motor batch for request {} (step {}, group {}), but {} was outstanding",
            b.seq,
            b.step,
            b.group,
            if outstanding.is_empty() {
                "none".to_string()
            } else {
                outstanding.join(" and ")
            }
        ))));
    };
    let (step, lanes) = (slot.step, slot.lanes);
    if b.step != step || b.lanes != lanes {
        return Err(Fault::Fatal(Error::protocol(format!(
            "agent {agent} answered step {step} ({lanes} lanes, group {group}) with step {} ({} lanes, group {})",
            b.step, b.lanes, b.group
        ))));
    }
    let outputs = b.outputs()?;
    let slot = &mut p.hot[group];
    slot.motors[..outputs.len()].copy_from_slice(outputs);
    slot.done = true;
    Ok(())
}

fn unexpected(agent: usize, what: &str, seq: u64, p: &Peer) -> Fault {
    let expected = p.awaiting.and_then(|a| a.seq);
    Fault::Fatal(Error::protocol(format!(
        "agent {agent} sent {what} for request {seq}, but {} was outstanding",
        expected.map_or("none".to_string(), |s| format!("request {s}"))
    )))
}

/// Route one control frame; true if a parked agent must be woken.
fn accept_reply(peers: &mut [Peer], bytes: &[u8]) -> Exchange<bool> {
    let envelope: Envelope<ToOrchestrator> = match decode_frame(bytes, "agent message") {
        Ok(e) => e,
        Err(e) => return Err(Fault::Fatal(name_the_sender(bytes).unwrap_or(e))),
    };
    let agent = envelope.agent as usize;
    let Some(p) = live_peer(peers, agent, envelope.incarnation, "message")? else {
        return Ok(false);
    };
    match envelope.body {
        ToOrchestrator::Register { version, pid, .. } => {
            if version != PROTOCOL_VERSION {
                return Err(Fault::Fatal(version_error(agent, pid, version)));
            }
            p.registered = Some(pid);
            Ok(false)
        }
        ToOrchestrator::Parked => {
            p.parked = true;
            let waiting = p.owes();
            p.wake_now |= waiting;
            Ok(waiting)
        }
        ToOrchestrator::Heartbeat => Ok(false),
        body @ ToOrchestrator::Failed { .. }
            if p.hot
                .iter()
                .any(|h| h.outstanding() && h.seq == Some(envelope.seq)) =>
        {
            // The agent refused a sensor batch.
            if let Some(h) = p.hot.iter_mut().find(|h| h.seq == Some(envelope.seq)) {
                h.failure = Some(body);
            }
            Ok(false)
        }
        body => match p.awaiting.and_then(|a| a.seq) {
            Some(seq) if seq == envelope.seq => {
                p.reply = Some(body);
                Ok(false)
            }
            Some(seq) if envelope.seq < seq => {
                tracing::debug!(agent, seq = envelope.seq, "dropped a late reply");
                Ok(false)
            }
            _ => Err(unexpected(agent, body.name(), envelope.seq, p)),
        },
    }
}

/// For a frame of another protocol version: who sent it, if it is the
/// registration (whose layout every version keeps).
fn name_the_sender(bytes: &[u8]) -> Option<Error> {
    let version = frame_version(bytes)?;
    if version == PROTOCOL_VERSION {
        return None;
    }
    match codec::decode::<Envelope<ToOrchestrator>>(&bytes[FRAME_HEADER_LEN..], "registration") {
        Ok(Envelope {
            body: ToOrchestrator::Register { agent, pid, .. },
            ..
        }) => Some(version_error(agent as usize, pid, version)),
        _ => Some(
            Error::protocol(format!(
            "an agent speaks wire protocol version {version}, this orchestrator {PROTOCOL_VERSION}"
        ))
            .with_hint("build robot-agent and swarm-ppl from the same source"),
        ),
    }
}

fn version_error(agent: usize, pid: u32, version: u32) -> Error {
    Error::protocol(format!(
        "agent {agent} (pid {pid}) speaks wire protocol version {version}, \
         this orchestrator speaks version {PROTOCOL_VERSION}"
    ))
    .with_hint("build robot-agent and swarm-ppl from the same source (or point SWARM_PPL_AGENT_BIN at the matching binary)")
}
