//! One `robot-agent` process per robot, over iceoryx2 shared memory.
//!
//! - **Spawning** ([`ProcessAgents::spawn`]): a fresh iceoryx2 domain per
//!   run ([`domain`]), every service created here with limits from N
//!   (`services.rs`), one process per agent, each registering with its
//!   protocol version before it is configured.
//! - **Lockstep**: one sensor batch per agent per step down, one motor batch
//!   up, waited for by DESIGN §10's policy (spin while busy processes ≤ cores,
//!   `sched_yield()` otherwise, park only after a long budget).
//! - **Faults**: a dead or hung agent is respawned, restored to the last
//!   checkpoint and replayed ([`journal`]), so a run with a crash gives the
//!   numbers of a run without. Checkpoints come after each expert call and,
//!   within a call, between episodes whenever the next episode could carry
//!   the journal past its limit, so any step of any call can be replayed.
//! - **Teardown**: on drop (also after an error or a Ctrl-C routed through
//!   `crate::test_support::signals`) agents are stopped, then killed, and the domain's files
//!   and shared memory removed.
//!
//! `ProcessAgents` holds single-threaded iceoryx2 ports, so it stays on the
//! thread that created it — which also makes the agents' parent-death
//! signal (tied to the spawning thread) safe.

pub mod domain;
mod exchange;
mod gather;
pub mod journal;
pub mod options;
mod peer;
mod services;
mod spawn;
mod supervisor;

pub use options::{
    find_agent_binary, LogFormat, ProcessOptions, AGENT_BIN_ENV, IPC_DIR_ENV, JOURNAL_LIMIT_ENV,
};
pub use supervisor::Restart;

use super::{replies, Agents, LaneGroup};
use domain::RunDomain;
use exchange::Scope;
use journal::Journal;
use peer::{Fault, Peer};
use services::Link;
use services::MAX_LANE_GROUPS;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentMemory, AgentScores, CandidateId};
use swarm_ppl_shared::policy::SENSORS;
use swarm_ppl_shared::wire::hot::SensorBatch;
use swarm_ppl_shared::wire::to_agent::AgentConfig;
use swarm_ppl_shared::wire::to_agent::ToAgent;
use swarm_ppl_shared::wire::to_orchestrator::AgentSnapshot;
use swarm_ppl_shared::wire::wait::{Observed, Phase, PollMode, WaitPolicy};
use swarm_ppl_shared::wire::MAX_LANES;
use swarm_ppl_shared::{Error, Result};

/// Cores online (DESIGN §10: `sysconf(_SC_NPROCESSORS_ONLN)`, since
/// `available_parallelism()` honours the affinity mask).
pub fn online_cores() -> usize {
    // SAFETY: sysconf has no preconditions.
    let n = unsafe { libc::sysconf(libc::_SC_NPROCESSORS_ONLN) };
    if n > 0 {
        n as usize
    } else {
        1
    }
}

/// Tasks running on the machine right now besides the caller: the
/// running count of `/proc/loadavg` (which includes the reader), 0 where
/// it cannot be read.
pub fn other_running_tasks() -> usize {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| {
            let running = s.split_whitespace().nth(3)?.split('/').next()?;
            running.parse::<usize>().ok()
        })
        .map_or(0, |n| n.saturating_sub(1))
}

/// DESIGN §10's wait policy for `ours` busy processes (agents + the
/// orchestrator), counting as busy also whatever else runs on the machine
/// now: on a shared machine, spinning on a core another process needs is
/// what "collapses" (measured in docs/TRANSPORT.md).
///
/// That count only decides where each waiter starts: the policy observes
/// ([`WaitPolicy::observing`]), so load that comes or goes during the run
/// moves a waiter between spinning and yielding.
pub fn default_policy(ours: usize) -> WaitPolicy {
    WaitPolicy::observing(ours + other_running_tasks(), online_cores())
}

/// A lane group's sensors sent to every agent and not yet answered by all:
/// resent to an agent that died meanwhile, journaled once answered.
#[derive(Debug)]
struct InFlight {
    step: u32,
    group: LaneGroup,
    /// Every agent's readings, as sent.
    sensors: Vec<f64>,
    /// Order of sending (groups are answered and journaled in this order).
    ordinal: u64,
}

/// The agents as processes.
#[derive(Debug)]
pub struct ProcessAgents {
    peers: Vec<Peer>,
    lanes: usize,
    max_lanes: usize,
    config: AgentConfig,
    policy: WaitPolicy,
    observed: Observed,
    /// Held on one core because CPU hogs hold every core (`gather.rs`).
    gathered: Option<crate::transport::gather::Gathered>,
    options: ProcessOptions,
    bin: PathBuf,
    journal: Journal,
    /// Its bound in bytes ([`ProcessOptions::journal_limit`]).
    journal_limit: usize,
    snapshots: Vec<Option<AgentSnapshot>>,
    /// Checkpoints taken within a call because the journal grew large.
    auto_checkpoints: usize,
    restarts: Vec<Restart>,
    batch: Box<SensorBatch>,
    in_flight: [Option<InFlight>; MAX_LANE_GROUPS],
    spare_sensors: [Vec<f64>; MAX_LANE_GROUPS],
    next_ordinal: u64,
    /// Not dropped after a forced teardown began: its ports' and node's
    /// drops would touch the domain being removed (the process exits).
    link: std::mem::ManuallyDrop<Link>,
    domain: RunDomain,
}

impl ProcessAgents {
    /// Spawn `count` agents for episode batches of up to `lanes` lanes, and
    /// wait until each registered (right protocol version) and connected.
    pub fn spawn(
        count: usize,
        agent_config: AgentConfig,
        lanes: usize,
        options: ProcessOptions,
    ) -> Result<Self> {
        if count == 0 {
            return Err(Error::input("a run needs at least one agent"));
        }
        if lanes == 0 || lanes > MAX_LANES {
            return Err(Error::input(format!(
                "{lanes} lanes per agent; the wire carries 1 to {MAX_LANES}"
            )));
        }
        let bin = find_agent_binary(options.agent_bin.as_deref())?;
        let journal_limit = options.journal_limit()?;
        let _in_use = domain::enter()?;
        let domain = RunDomain::create(&options.ipc_dir())?;
        let link = Link::create(domain.config(), count)?;
        swarm_ppl_shared::wire::ipc::quiet_iceoryx_logs();
        let policy = options.wait.unwrap_or_else(|| default_policy(count + 1));
        // This thread drives the agents (`ProcessAgents` is `!Send`) and
        // waits for them every step: a short slice lets it preempt a
        // CPU-bound neighbour when woken (issue 27). Children started from
        // it later (agents, restarts) inherit it; agents ask for it anyway.
        if let Err(e) = swarm_ppl_shared::wire::wait::request_short_slice() {
            tracing::debug!(%e, "cannot ask for a short scheduler slice");
        }
        tracing::info!(
            agents = count,
            domain = domain.name(),
            poll = ?policy.poll,
            bin = %bin.display(),
            "starting agent processes"
        );
        let mut agents = ProcessAgents {
            peers: (0..count).map(|_| Peer::new()).collect(),
            lanes: 0,
            max_lanes: lanes,
            config: agent_config,
            policy,
            observed: Observed::new(&policy),
            gathered: None,
            journal: Journal::new(journal_limit),
            journal_limit,
            options,
            bin,
            snapshots: vec![None; count],
            auto_checkpoints: 0,
            restarts: Vec::new(),
            batch: Box::new(SensorBatch::zeroed()),
            in_flight: Default::default(),
            spare_sensors: Default::default(),
            next_ordinal: 0,
            link: std::mem::ManuallyDrop::new(link),
            domain,
        };
        agents.start_all()?;
        Ok(agents)
    }

    /// Process ids of the agents, in agent order.
    pub fn pids(&self) -> Vec<u32> {
        self.peers.iter().map(|p| p.pid).collect()
    }

    /// Every recovery so far.
    pub fn restarts(&self) -> &[Restart] {
        &self.restarts
    }

    /// The wait policy of the run.
    pub fn policy(&self) -> &WaitPolicy {
        &self.policy
    }

    /// What the orchestrator's waits observed (the poll mode it is in now).
    pub fn observed(&self) -> &Observed {
        &self.observed
    }

    /// The run's iceoryx2 prefix (its shared-memory segments start so).
    pub fn prefix(&self) -> &str {
        self.domain.prefix()
    }

    /// The run's iceoryx2 root directory.
    pub fn root(&self) -> &Path {
        self.domain.root()
    }

    /// Set an environment variable of agents started from now on (tests
    /// use it to make respawns fail).
    pub fn set_agent_env(&mut self, key: &str, value: &str) {
        self.options.env.retain(|(k, _)| k != key);
        self.options.env.push((key.into(), value.into()));
    }

    /// Checkpoints taken between two episodes because the journal would
    /// otherwise have passed its limit within the next one.
    pub fn auto_checkpoints(&self) -> usize {
        self.auto_checkpoints
    }

    /// Bytes the journal takes for one episode of `lanes` lanes: every
    /// step's sensors of every agent (see [`Journal::act`]), one entry per
    /// lane group and step.
    fn episode_bytes(&self, lanes: usize) -> usize {
        let groups = lanes.clamp(1, MAX_LANE_GROUPS);
        let per_step = 8 * self.peers.len() * lanes * SENSORS + journal::ACT_OVERHEAD * groups;
        let begin = lanes * (16 + 8 * swarm_ppl_shared::policy::THETA_LEN) + 64;
        per_step * self.config.horizon as usize + begin
    }

    /// Checkpoint now if the next episode of `lanes` lanes could carry the
    /// journal past its limit: a crash at any step of any call stays
    /// recoverable (issue 16: at 64 robots the default start phase alone
    /// is larger than the default limit). Between episodes the agents'
    /// state is whole (pending candidates included), so the snapshot is a
    /// base as good as the one after a call.
    fn checkpoint_if_needed(&mut self, lanes: usize) -> Result<()> {
        let limit = self.journal_limit;
        let episode = self.episode_bytes(lanes);
        let overflowed = self.journal.overflowed();
        if self.journal.is_empty() && !overflowed {
            if episode > limit {
                tracing::warn!(
                    episode_bytes = episode,
                    limit,
                    "one episode is larger than the replay journal: an agent crash within it \
                     cannot be recovered (raise {JOURNAL_LIMIT_ENV})"
                );
            }
            return Ok(());
        }
        if !overflowed && self.journal.bytes() + episode <= limit {
            return Ok(());
        }
        tracing::debug!(
            journal_bytes = self.journal.bytes(),
            episode_bytes = episode,
            limit,
            "checkpointing within the call"
        );
        self.checkpoint()?;
        self.auto_checkpoints += 1;
        Ok(())
    }

    fn expect_slices(&self, slices: &[Vec<f64>]) -> Result<()> {
        if slices.len() != self.peers.len() {
            return Err(Error::input(format!(
                "set_weights: {} slices for {} agents",
                slices.len(),
                self.peers.len()
            )));
        }
        Ok(())
    }

    /// Send a just-restored `agent` the lane groups still in flight, in
    /// the order they were first sent: with the journal's completed ones
    /// before them it sees exactly what its predecessor saw.
    pub(super) fn resend_in_flight(&mut self, agent: usize) -> peer::Exchange<()> {
        let mut order: Vec<usize> = (0..MAX_LANE_GROUPS)
            .filter(|&g| self.in_flight[g].is_some())
            .collect();
        order.sort_by_key(|&g| self.in_flight[g].as_ref().map(|f| f.ordinal));
        for g in order {
            let f = self.in_flight[g].take().expect("filtered");
            let s = f.group.lanes * SENSORS;
            let sent = self.send_sensors(
                agent,
                f.step,
                f.group.index,
                &f.sensors[agent * s..(agent + 1) * s],
            );
            self.in_flight[g] = Some(f);
            sent?;
        }
        Ok(())
    }

    fn shutdown(&mut self) {
        // The driving thread goes on (the bench's next column, the run's
        // next phase) with its cores.
        self.scatter();
        for agent in 0..self.peers.len() {
            let alive = self.peers[agent]
                .child
                .as_mut()
                .is_some_and(|c| c.exited().is_none());
            if alive {
                if let Err(e) = self.send_control(agent, ToAgent::Stop) {
                    tracing::debug!(agent, ?e, "cannot send stop");
                }
            }
        }
        for p in &mut self.peers {
            if let Some(mut child) = p.child.take() {
                if !child.wait_for_exit(spawn::STOP_GRACE) {
                    tracing::warn!(pid = child.pid(), "agent did not stop: killing it");
                    child.kill();
                }
            }
        }
        self.domain.remove_dead_nodes();
    }
}

impl Agents for ProcessAgents {
    fn count(&self) -> usize {
        self.peers.len()
    }

    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
        let _in_use = domain::enter()?;
        if lanes.len() > self.max_lanes {
            return Err(Error::input(format!(
                "an episode batch of {} lanes; these agents were spawned for {}",
                lanes.len(),
                self.max_lanes
            )));
        }
        let starts = replies::lane_starts(lanes)?;
        self.scatter_if_a_core_idles();
        self.checkpoint_if_needed(lanes.len())?;
        let replies = self.control_round(&|_| ToAgent::Begin {
            lanes: starts.clone(),
        })?;
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "begin", r)?;
        }
        self.lanes = lanes.len();
        self.in_flight = Default::default();
        self.journal.begin(&starts);
        Ok(())
    }

    fn send(&mut self, step: u32, group: LaneGroup, sensors: &[f64]) -> Result<()> {
        let _in_use = domain::enter()?;
        let n = self.peers.len();
        let g = group.checked_index(self.lanes)?;
        if let Some(sent) = &self.in_flight[g] {
            return Err(Error::protocol(format!(
                "lane group {g} sent for step {step} while step {} is still in flight",
                sent.step
            )));
        }
        let s = group.agent_sensors(n, sensors)?;
        let mut kept = std::mem::take(&mut self.spare_sensors[g]);
        kept.clear();
        kept.extend_from_slice(sensors);
        self.next_ordinal += 1;
        self.in_flight[g] = Some(InFlight {
            step,
            group,
            sensors: kept,
            ordinal: self.next_ordinal,
        });
        if self.policy.observe || self.observed.mode() == PollMode::Block {
            // Agents that park (blocking ones, or observing ones at a slow
            // yield) announce it with a `Parked` note: read the notes
            // first, so the batch wakes exactly the parked ones.
            self.pump(true).map_err(fatal)?;
        }
        for agent in 0..n {
            self.send_sensors(
                agent,
                step,
                group.index,
                &sensors[agent * s..(agent + 1) * s],
            )
            .map_err(fatal)?;
        }
        Ok(())
    }

    fn receive(&mut self, step: u32, group: LaneGroup, motors: &mut [f64]) -> Result<()> {
        let _in_use = domain::enter()?;
        let g = group.index as usize;
        match self.in_flight.get(g).and_then(Option::as_ref) {
            Some(f) if f.step == step && f.group == group => {}
            other => {
                return Err(Error::protocol(format!(
                    "receive of step {step} lane group {g}, but {} was sent",
                    other.map_or("nothing".to_string(), |f| format!("step {}", f.step))
                )))
            }
        }
        let m = group.agent_motors(self.peers.len(), motors)?;
        loop {
            match self.wait(Phase::Step, Scope::All, |peers| {
                peers.iter().all(|p| p.hot[g].answered())
            }) {
                Ok(()) => {
                    self.gather_if_blocking();
                    break;
                }
                Err(Fault::Died(a)) => self.recover(a)?,
                Err(Fault::Fatal(e)) => return Err(e),
            }
        }
        for (agent, (p, out)) in self
            .peers
            .iter_mut()
            .zip(motors.chunks_exact_mut(m.max(1)))
            .enumerate()
        {
            let slot = &mut p.hot[g];
            slot.seq = None;
            if let Some(reply) = slot.failure.take() {
                return Err(replies::agent_failure(agent, "act", reply));
            }
            out.copy_from_slice(&slot.motors[..m]);
        }
        let done = self.in_flight[g].take().expect("checked above");
        self.journal
            .act(step, group.index, group.lanes, &done.sensors);
        self.spare_sensors[g] = done.sensors;
        Ok(())
    }

    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>> {
        let _in_use = domain::enter()?;
        let lanes = self.lanes;
        let replies = self.control_round(&|_| ToAgent::End)?;
        let scores = replies
            .into_iter()
            .enumerate()
            .map(|(agent, r)| replies::scores(agent, lanes, r))
            .collect::<Result<Vec<_>>>()?;
        self.journal.end();
        self.lanes = 0;
        Ok(scores)
    }
}

impl AgentMemory for ProcessAgents {
    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>> {
        let _in_use = domain::enter()?;
        let replies = self.control_round(&|_| ToAgent::Archive { id })?;
        let mus = replies
            .into_iter()
            .enumerate()
            .map(|(agent, r)| replies::archived(agent, r))
            .collect::<Result<Vec<_>>>()?;
        self.journal.archive(id);
        Ok(mus)
    }
    fn discard_pending(&mut self) -> Result<()> {
        let _in_use = domain::enter()?;
        let replies = self.control_round(&|_| ToAgent::DiscardPending)?;
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "discard_pending", r)?;
        }
        self.journal.discard();
        Ok(())
    }
    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()> {
        let _in_use = domain::enter()?;
        self.expect_slices(slices)?;
        let replies = self.control_round(&|agent| ToAgent::SetWeights {
            weights: slices[agent].clone(),
        })?;
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "set_weights", r)?;
        }
        self.journal.set_weights(slices);
        Ok(())
    }
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()> {
        let _in_use = domain::enter()?;
        if slices.len() != self.peers.len() {
            return Err(Error::input(format!(
                "set_extra: {} slices for {} agents",
                slices.len(),
                self.peers.len()
            )));
        }
        let replies = self.control_round(&|agent| ToAgent::SetExtra {
            vectors: slices[agent].clone(),
        })?;
        for (agent, r) in replies.into_iter().enumerate() {
            replies::ack(agent, "set_extra", r)?;
        }
        self.journal.set_extra(slices);
        Ok(())
    }
    /// Snapshot every agent; the snapshots become the base of the replay
    /// and the journal restarts. A snapshot holds the agent's whole state
    /// between episodes, pending candidates included, so it is a base
    /// whenever it is taken (the loop takes one after each expert call;
    /// `begin` takes more when the journal grows large).
    fn checkpoint(&mut self) -> Result<()> {
        let _in_use = domain::enter()?;
        let replies = self.control_round(&|_| ToAgent::Checkpoint)?;
        let snapshots = replies
            .into_iter()
            .enumerate()
            .map(|(agent, r)| replies::snapshot(agent, r))
            .collect::<Result<Vec<_>>>()?;
        self.snapshots = snapshots.into_iter().map(Some).collect();
        self.journal.clear();
        Ok(())
    }
}

impl Drop for ProcessAgents {
    fn drop(&mut self) {
        // After a forced teardown began, the agents are killed and the
        // domain's files are being removed: touch none of it.
        let Ok(_in_use) = domain::enter() else {
            return;
        };
        self.shutdown();
        // SAFETY: dropped once, here; `self.link` is not used after it.
        unsafe { std::mem::ManuallyDrop::drop(&mut self.link) };
    }
}

fn fatal(f: Fault) -> Error {
    match f {
        Fault::Fatal(e) => e,
        Fault::Died(a) => Error::agent(format!("agent {a} died")),
    }
}
