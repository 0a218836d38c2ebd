//! Starting, restarting and replaying agents.
//!
//! A dead agent (SIGKILL, crash, or hung past its deadline) is respawned
//! as the next incarnation, restored to the snapshot of the last
//! checkpoint, and re-fed the journal since then; the interrupted request
//! is then retried by the caller. An agent that cannot be brought back in
//! [`MAX_RESTART_ATTEMPTS`] attempts fails the run with an error naming it.

use super::journal::{Journal, Replay};
use super::options::{JOURNAL_LIMIT_ENV, MAX_RESTART_ATTEMPTS};
use super::peer::{Awaiting, Exchange, Fault};
use super::spawn::{AgentChild, Launch};
use super::{replies, ProcessAgents};
use std::time::{Duration, Instant};
use swarm_ppl_shared::wire::to_agent::ToAgent;
use swarm_ppl_shared::wire::to_orchestrator::ToOrchestrator;
use swarm_ppl_shared::wire::wait::Phase;
use swarm_ppl_shared::{Error, ErrorKind, Result};

use super::exchange::Scope;

/// One recovery of an agent, for reports and tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Restart {
    /// The agent index.
    pub agent: usize,
    /// Pid of the process that died.
    pub old_pid: u32,
    /// Pid of its successor.
    pub new_pid: u32,
    /// How the old one ended.
    pub reason: String,
    /// When the death was detected.
    pub detected_at: Instant,
    /// Time from detection to the successor being where the old one was.
    pub recovery: Duration,
    /// Journal entries replayed.
    pub replayed: usize,
    /// Attempts it took (1 = the first respawn worked).
    pub attempts: u32,
}

impl ProcessAgents {
    /// Start the process of `agent` (its next incarnation).
    pub(super) fn launch(&mut self, agent: usize) -> Result<()> {
        if super::domain::tearing_down() {
            return Err(Error::interrupted(
                "stopping at once: no agent is started any more",
            ));
        }
        let log_file = self
            .options
            .log_dir
            .as_ref()
            .map(|d| d.join(format!("agent-{agent}.log")));
        let p = &mut self.peers[agent];
        let launch = Launch {
            bin: &self.bin,
            agent,
            incarnation: p.incarnation,
            prefix: self.domain.prefix(),
            root: self.domain.root(),
            log_file,
            log_format: self.options.log_format,
            log_verbosity: self.options.log_verbosity,
            env: &self.options.env,
        };
        let child = AgentChild::spawn(&launch)?;
        tracing::debug!(
            agent,
            pid = child.pid(),
            incarnation = p.incarnation,
            "agent started"
        );
        p.pid = child.pid();
        self.domain.set_agent_pid(agent, p.pid);
        p.child = Some(child);
        p.next_seq = 0;
        p.registered = None;
        p.parked = false;
        p.wake_now = false;
        p.death = None;
        p.clear_hot();
        p.awaiting = Some(Awaiting {
            seq: None,
            what: "registration",
            deadline: Instant::now() + self.options.start_timeout(),
        });
        Ok(())
    }

    /// Wait for `agent` to register, configure it, and check its ports.
    pub(super) fn finish_start(&mut self, agent: usize) -> Exchange<()> {
        self.wait(Phase::Idle, Scope::One(agent), |peers| {
            peers[agent].registered.is_some()
        })?;
        let p = &self.peers[agent];
        if p.registered != Some(p.pid) {
            tracing::warn!(agent, pid = p.pid, registered = ?p.registered, "agent registered with another pid");
        }
        let configure = ToAgent::Configure {
            config: self.config,
            wait: self.policy,
        };
        match self.request_one(agent, configure)? {
            ToOrchestrator::Ready => {}
            other => {
                return Err(Fault::Fatal(replies::agent_failure(
                    agent,
                    "configure",
                    other,
                )))
            }
        }
        // The agent opened its ports before answering; the services
        // count them (DESIGN §10 handshake).
        let deadline = Instant::now() + self.options.start_timeout();
        while !self.link.agent_connected(agent) {
            if Instant::now() > deadline {
                return Err(Fault::Fatal(Error::agent(format!(
                    "agent {agent} (pid {}) said it is ready but its ports are not connected",
                    self.peers[agent].pid
                ))));
            }
            self.check_liveness(Scope::One(agent))?;
            std::thread::yield_now();
        }
        self.peers[agent].awaiting = None;
        tracing::debug!(agent, pid = self.peers[agent].pid, "agent ready");
        Ok(())
    }

    /// One control request to one agent; its reply.
    pub(super) fn request_one(&mut self, agent: usize, body: ToAgent) -> Exchange<ToOrchestrator> {
        self.send_control(agent, body)?;
        self.wait(Phase::Busy, Scope::One(agent), |peers| {
            peers[agent].reply.is_some()
        })?;
        let p = &mut self.peers[agent];
        p.awaiting = None;
        Ok(p.reply.take().unwrap_or(ToOrchestrator::Ack))
    }

    /// Bring dead `agent` back to where it was; an error naming it if it
    /// cannot be restarted [`MAX_RESTART_ATTEMPTS`] times.
    pub(super) fn recover(&mut self, agent: usize) -> Result<()> {
        let detected_at = Instant::now();
        let p = &mut self.peers[agent];
        let old_pid = p.pid;
        let reason = p.death.take().unwrap_or_else(|| "stopped".to_string());
        if super::domain::tearing_down() {
            // A second Ctrl-C killed it (`domain::force_teardown`): not a
            // death to report or recover from.
            return Err(Error::interrupted(format!(
                "agent {agent} (pid {old_pid}) stopped by the shutdown"
            )));
        }
        tracing::warn!(agent, pid = old_pid, %reason, "agent died: respawning it");
        if self.journal.overflowed() {
            // Only an episode larger than the whole journal gets here: the
            // agents are checkpointed between episodes before it fills.
            return Err(Error::agent(format!(
                "agent {agent} (pid {old_pid}) {reason}, and the episode it was in exceeded \
                 the replay journal ({} bytes): it cannot be restored",
                self.journal_limit
            ))
            .with_hint(format!(
                "raise the limit with {JOURNAL_LIMIT_ENV}=MIB, or use fewer lanes or a shorter horizon"
            )));
        }
        let mut failures = Vec::new();
        for attempt in 1..=MAX_RESTART_ATTEMPTS {
            match self.restart(agent) {
                Ok(replayed) => {
                    let new_pid = self.peers[agent].pid;
                    tracing::info!(agent, old_pid, new_pid, replayed, attempt, "agent restored");
                    self.restarts.push(Restart {
                        agent,
                        old_pid,
                        new_pid,
                        reason,
                        detected_at,
                        recovery: detected_at.elapsed(),
                        replayed,
                        attempts: attempt,
                    });
                    return Ok(());
                }
                Err(Fault::Died(_)) => {
                    let p = &mut self.peers[agent];
                    let how = p.death.take().unwrap_or_else(|| "stopped".to_string());
                    tracing::warn!(agent, pid = p.pid, attempt, %how, "restart failed");
                    failures.push(format!("attempt {attempt}: pid {} {how}", p.pid));
                }
                Err(Fault::Fatal(e)) if e.kind() == ErrorKind::Agent => {
                    failures.push(format!("attempt {attempt}: {e}"));
                }
                Err(Fault::Fatal(e)) => return Err(e),
            }
        }
        Err(Error::agent(format!(
            "agent {agent} (pid {old_pid}) {reason} and could not be restarted \
             ({MAX_RESTART_ATTEMPTS} attempts): {}",
            failures.join("; ")
        ))
        .with_hint("run the agent binary by hand, or set RUST_LOG=debug and a log directory to see why it fails"))
    }

    /// One restart attempt: respawn, restore, replay; entries replayed.
    fn restart(&mut self, agent: usize) -> Exchange<usize> {
        let p = &mut self.peers[agent];
        if let Some(mut child) = p.child.take() {
            child.kill();
        }
        p.incarnation += 1;
        let removed = self.domain.remove_dead_nodes();
        tracing::debug!(agent, removed, "removed resources of dead nodes");
        self.launch(agent)?;
        self.finish_start(agent)?;
        if let Some(snapshot) = self.snapshots[agent].clone() {
            let snapshot = Box::new(snapshot);
            let r = self.request_one(agent, ToAgent::Restore { snapshot })?;
            replies::ack(agent, "restore", r)?;
        }
        let journal = std::mem::replace(&mut self.journal, Journal::new(0));
        let replayed = self.replay(agent, &journal);
        self.journal = journal;
        replayed
    }

    /// Re-feed `journal` to `agent`, discarding its outputs.
    fn replay(&mut self, agent: usize, journal: &Journal) -> Exchange<usize> {
        let mut n = 0;
        for item in journal.replay(agent) {
            match item {
                Replay::Control(req) => {
                    let what = req.name();
                    let reply = self.request_one(agent, req)?;
                    if let ToOrchestrator::Failed { .. } = reply {
                        return Err(Fault::Fatal(replies::agent_failure(
                            agent,
                            &format!("{what} (replayed)"),
                            reply,
                        )));
                    }
                }
                Replay::Act {
                    step,
                    group,
                    sensors,
                } => {
                    let g = group as usize;
                    self.send_sensors(agent, step, group, sensors)?;
                    self.wait(Phase::Busy, Scope::One(agent), |peers| {
                        peers[agent].hot[g].answered()
                    })?;
                    let slot = &mut self.peers[agent].hot[g];
                    slot.seq = None;
                    if let Some(reply) = slot.failure.take() {
                        return Err(Fault::Fatal(replies::agent_failure(
                            agent,
                            "act (replayed)",
                            reply,
                        )));
                    }
                }
            }
            n += 1;
        }
        self.peers[agent].awaiting = None;
        self.resend_in_flight(agent)?;
        Ok(n)
    }

    /// Start every agent: all processes first (they start in parallel),
    /// then each one's registration; failures are retried like deaths.
    pub(super) fn start_all(&mut self) -> Result<()> {
        for agent in 0..self.peers.len() {
            self.launch(agent)?;
        }
        for agent in 0..self.peers.len() {
            match self.finish_start(agent) {
                Ok(()) => {}
                Err(Fault::Died(a)) => {
                    debug_assert_eq!(a, agent);
                    self.recover(agent)?;
                }
                Err(Fault::Fatal(e)) => return Err(e),
            }
        }
        Ok(())
    }
}
