//! One robot's learner state (the core of a `robot-agent`): it runs the
//! policy net on its sensors, clusters its own (sensor, motor) stream into
//! its own [`StateTable`], keeps the μ's of its archived policies, and
//! scores each candidate it ran (J_a, E_a, novelty, entropy).
//!
//! The same [`AgentCore`] runs inside an agent process, an agent thread, or
//! the single-thread loop, so all three give the same numbers. Its settings
//! ([`AgentConfig`]) and its snapshot ([`AgentSnapshot`]) are the wire's
//! plain data; this module converts.

use serde::{Deserialize, Serialize};
use swarm_ppl_shared::bvr::{novelty_knn, novelty_min, EpisodeCounts, Mu, StateTable};
use swarm_ppl_shared::codec;
use swarm_ppl_shared::demonstrator::{AgentScores, CandidateId};
use swarm_ppl_shared::policy::{forward, MOTORS, SENSORS, THETA_LEN};
pub use swarm_ppl_shared::wire::to_agent::AgentConfig;
pub use swarm_ppl_shared::wire::to_orchestrator::AgentSnapshot;
use swarm_ppl_shared::{Error, Result};

/// What survives an agent crash: restored into a fresh agent it gives the
/// same numbers as the agent that died (snapshotted between episodes: after
/// each expert call, and within a call whenever the replay journal grows
/// large). Travels encoded inside an [`AgentSnapshot`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentState {
    /// The state table.
    pub table: StateTable,
    /// μ's of the archived policies.
    pub archive: Vec<Mu>,
    /// The agent's weight slice w_a.
    pub weights: Vec<f64>,
    /// Its slices of a selection rule's extra vectors (DESIGN §13; empty
    /// under PPL's rule, and then absent from the encoding's meaning).
    pub extra: Vec<Vec<f64>>,
    /// The candidates ended and not yet archived or discarded, with their
    /// μ's: a snapshot taken within a self-training phase restores them,
    /// so the phase's choice can still be archived after a crash.
    pub pending: Vec<(CandidateId, Mu)>,
}

impl AgentState {
    /// Encode for the wire.
    pub fn to_snapshot(&self) -> Result<AgentSnapshot> {
        Ok(AgentSnapshot {
            state: codec::encode(self)?,
        })
    }

    /// Decode what [`AgentState::to_snapshot`] wrote.
    pub fn from_snapshot(snapshot: &AgentSnapshot) -> Result<Self> {
        codec::decode(&snapshot.state, "agent snapshot")
    }
}

#[derive(Debug, Clone, Default)]
struct Lane {
    id: CandidateId,
    theta: Vec<f64>,
    counts: EpisodeCounts,
}

/// One robot's learner.
#[derive(Debug, Clone)]
pub struct AgentCore {
    config: AgentConfig,
    table: StateTable,
    archive: Vec<Mu>,
    weights: Vec<f64>,
    extra: Vec<Vec<f64>>,
    lanes: Vec<Lane>,
    active: usize,
    pending: Vec<(CandidateId, Mu)>,
    /// The last step's (sensor, motor) pair per lane, lane-major, until
    /// [`AgentCore::settle`] clusters it.
    unsettled: Vec<f64>,
    /// The lanes `first..end` of `unsettled` waiting for
    /// [`AgentCore::settle`] (one lane group's step, or all lanes'); empty
    /// when none waits.
    unsettled_lanes: std::ops::Range<usize>,
    /// The expert call whose ranking fit gave `weights` (the archive's
    /// length when they came): the version of the weights, for the log.
    weights_of_call: Option<usize>,
}

/// What one agent makes of the policy an expert call shows, for its log
/// line of that call (read before the call's μ joins the archive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShownNote {
    /// The expert call (1-based): archived μ's so far, plus this one.
    pub call: usize,
    /// States in the agent's BvR table.
    pub states: usize,
    /// J_t of the shown policy's μ under the weights the agent holds.
    pub j: f64,
    /// E_t: its novelty, the least Δ to the μ's archived before it.
    pub e: f64,
    /// The version of the weights held: the expert call whose fit gave
    /// them (none before the first fit, or for algorithms that never send any).
    pub weights_of_call: Option<usize>,
}

/// Values of one lane's (sensor, motor) pair.
const PAIR: usize = SENSORS + MOTORS;

impl AgentCore {
    /// A fresh agent with an empty table and archive.
    pub fn new(config: AgentConfig) -> Self {
        AgentCore {
            config,
            table: StateTable::new(SENSORS + MOTORS, config.epsilon),
            archive: Vec::new(),
            weights: Vec::new(),
            extra: Vec::new(),
            lanes: Vec::new(),
            active: 0,
            pending: Vec::new(),
            unsettled: Vec::new(),
            unsettled_lanes: 0..0,
            weights_of_call: None,
        }
    }

    /// The settings.
    pub fn config(&self) -> &AgentConfig {
        &self.config
    }

    /// The state table, as of the last settled step.
    pub fn table(&self) -> &StateTable {
        &self.table
    }

    /// Start one episode per lane: lane l runs candidate `lanes[l]`.
    pub fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
        self.settle();
        if self.lanes.len() < lanes.len() {
            self.lanes.resize_with(lanes.len(), Lane::default);
        }
        for (lane, &(id, theta)) in self.lanes.iter_mut().zip(lanes) {
            if theta.len() != THETA_LEN {
                return Err(Error::protocol(format!(
                    "candidate {id} has {} weights, a policy has {THETA_LEN}",
                    theta.len()
                )));
            }
            lane.id = id;
            lane.theta.clear();
            lane.theta.extend_from_slice(theta);
            lane.counts.clear();
        }
        self.active = lanes.len();
        Ok(())
    }

    /// Lanes of the current episode batch.
    pub fn active_lanes(&self) -> usize {
        self.active
    }

    /// One step of every active lane: `sensors` holds lanes × 8 readings,
    /// `motors` receives lanes × 2 outputs. Lanes are processed in order —
    /// the table grows in that order, so every transport must keep it.
    /// The same as [`AgentCore::respond`] then [`AgentCore::settle`].
    pub fn act(&mut self, sensors: &[f64], motors: &mut [f64]) {
        debug_assert_eq!(sensors.len(), self.active * SENSORS);
        self.act_lanes(0, sensors, motors);
    }

    /// One step of the active lanes `first..first + n` (one lane group,
    /// DESIGN §10): `sensors` holds n × 8 readings, `motors` receives n × 2
    /// outputs. Callers keep lane order within a step (group after group).
    /// The same as [`AgentCore::respond_lanes`] then [`AgentCore::settle`].
    pub fn act_lanes(&mut self, first: usize, sensors: &[f64], motors: &mut [f64]) {
        self.respond_lanes(first, sensors, motors);
        self.settle();
    }

    /// The reply half of a step of every active lane; see
    /// [`AgentCore::respond_lanes`].
    pub fn respond(&mut self, sensors: &[f64], motors: &mut [f64]) {
        debug_assert_eq!(sensors.len(), self.active * SENSORS);
        self.respond_lanes(0, sensors, motors);
    }

    /// The reply half of one step of the active lanes `first..first + n`
    /// (issue 9, "reply first"): run their nets and keep the (sensor,
    /// motor) pairs for [`AgentCore::settle`], so the caller can send the
    /// motors before the clustering. A step still unsettled (an earlier
    /// group, or the previous step) is settled first, and every method that
    /// reads the table or the counts settles too, so the table grows in the
    /// same order (lanes in order, groups in order, steps in order) whenever
    /// the caller settles.
    pub fn respond_lanes(&mut self, first: usize, sensors: &[f64], motors: &mut [f64]) {
        let n = sensors.len() / SENSORS;
        debug_assert!(first + n <= self.active);
        debug_assert_eq!(motors.len(), n * MOTORS);
        self.settle();
        if self.unsettled.len() < self.active * PAIR {
            self.unsettled.resize(self.active * PAIR, 0.0);
        }
        for (((lane, s), m), x) in self.lanes[first..first + n]
            .iter()
            .zip(sensors.chunks_exact(SENSORS))
            .zip(motors.chunks_exact_mut(MOTORS))
            .zip(self.unsettled[first * PAIR..(first + n) * PAIR].chunks_exact_mut(PAIR))
        {
            forward(&lane.theta, s, m);
            x[..SENSORS].copy_from_slice(s);
            x[SENSORS..].copy_from_slice(m);
        }
        self.unsettled_lanes = first..first + n;
    }

    /// The learning half of a step: cluster the pairs
    /// [`AgentCore::respond_lanes`] kept into the table and the lanes'
    /// counts, lanes in lane order. Does nothing when no step is waiting.
    pub fn settle(&mut self) {
        let lanes = std::mem::replace(&mut self.unsettled_lanes, 0..0);
        for (lane, x) in self.lanes[lanes.clone()]
            .iter_mut()
            .zip(self.unsettled[lanes.start * PAIR..lanes.end * PAIR].chunks_exact(PAIR))
        {
            self.table.observe(x, &mut lane.counts);
        }
    }

    /// End the episode batch: score each lane's candidate and keep its μ
    /// as pending.
    pub fn end(&mut self) -> Vec<AgentScores> {
        self.settle();
        let horizon = self.config.horizon as usize;
        let mut out = Vec::with_capacity(self.active);
        for lane in &self.lanes[..self.active] {
            let mu = lane.counts.to_mu(horizon);
            out.push(self.score(&mu));
            self.pending.push((lane.id, mu));
        }
        self.active = 0;
        out
    }

    /// Scores of a μ under the current weights, extra vectors and archive.
    pub fn score(&self, mu: &Mu) -> AgentScores {
        let sq_norm = if self.extra.is_empty() {
            0.0
        } else {
            mu.entries.iter().map(|&(_, v)| v * v).sum()
        };
        AgentScores {
            j: mu.dot(&self.weights),
            extra: self.extra.iter().map(|v| mu.dot(v)).collect(),
            sq_norm,
            e_min: novelty_min(mu, &self.archive),
            e_knn: novelty_knn(mu, &self.archive, self.config.knn as usize),
            entropy: mu.entropy(),
            states: self.table.len() as u32,
        }
    }

    /// What this agent makes of the pending candidate `id`, about to be
    /// shown and archived (None if it is not pending). Reads only: the
    /// numbers of the run do not depend on whether it is asked.
    pub fn shown_note(&self, id: CandidateId) -> Option<ShownNote> {
        let (_, mu) = self.pending.iter().find(|(p, _)| *p == id)?;
        let scores = self.score(mu);
        Some(ShownNote {
            call: self.archive.len() + 1,
            states: self.table.len(),
            j: scores.j,
            e: scores.e_min,
            weights_of_call: self.weights_of_call,
        })
    }

    /// Archive the pending candidate `id`; returns its μ.
    pub fn archive(&mut self, id: CandidateId) -> Result<Mu> {
        let mu = self
            .pending
            .iter()
            .find(|(p, _)| *p == id)
            .map(|(_, mu)| mu.clone())
            .ok_or_else(|| {
                Error::protocol(format!("candidate {id} is not pending on this agent"))
            })?;
        self.archive.push(mu.clone());
        Ok(mu)
    }

    /// Forget all pending candidates.
    pub fn discard_pending(&mut self) {
        self.pending.clear();
    }

    /// Install this agent's weight slice.
    pub fn set_weights(&mut self, w: Vec<f64>) {
        self.weights = w;
        self.weights_of_call = Some(self.archive.len());
    }

    /// Install this agent's slices of the extra vectors (DESIGN §13).
    pub fn set_extra(&mut self, vectors: Vec<Vec<f64>>) {
        self.extra = vectors;
    }

    /// Archived μ's.
    pub fn archived(&self) -> &[Mu] {
        &self.archive
    }

    /// The state to restore after a crash (as of the last settled step;
    /// the transports checkpoint between episodes, when none is waiting).
    pub fn state(&self) -> AgentState {
        AgentState {
            table: self.table.clone(),
            archive: self.archive.clone(),
            weights: self.weights.clone(),
            extra: self.extra.clone(),
            pending: self.pending.clone(),
        }
    }

    /// Restore a state, pending candidates included (the lanes of an
    /// interrupted episode are dropped: it is replayed). A state whose table does not fit
    /// this agent (another dimension or ε: a snapshot of another run) is
    /// refused with an error, the agent unchanged.
    pub fn restore(&mut self, state: AgentState) -> Result<()> {
        let (dim, eps) = (state.table.dim(), state.table.epsilon());
        if dim != PAIR || eps != self.config.epsilon {
            return Err(Error::protocol(format!(
                "restore: the snapshot's state table has {dim} components and ε = {eps}; \
                 this agent's has {PAIR} and ε = {}",
                self.config.epsilon
            ))
            .with_hint("a snapshot is restored only into an agent of the same run"));
        }
        self.table = state.table;
        self.archive = state.archive;
        self.weights = state.weights;
        self.extra = state.extra;
        self.pending = state.pending;
        // Weights arrive once per call, after its μ is archived, and the
        // agents are checkpointed after that: weights in a snapshot are
        // those of the fit of its last archived call.
        self.weights_of_call = (!self.weights.is_empty()).then_some(self.archive.len());
        self.active = 0;
        self.unsettled_lanes = 0..0;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshot_round_trips() {
        let state = AgentState {
            table: StateTable::new(10, 0.45),
            archive: vec![Mu::from_dense(&[0.25, 0.0, 0.75])],
            weights: vec![1.5, -2.0],
            extra: vec![vec![0.5], vec![]],
            pending: vec![(7, Mu::from_dense(&[0.0, 1.0]))],
        };
        let back = AgentState::from_snapshot(&state.to_snapshot().unwrap()).unwrap();
        assert_eq!(back, state);
    }

    fn stepped(settle_each_step: bool) -> (Vec<f64>, AgentCore) {
        let mut core = AgentCore::new(AgentConfig {
            epsilon: 0.3,
            horizon: 20,
            knn: 2,
        });
        let theta: Vec<Vec<f64>> = (0..3)
            .map(|l| {
                (0..THETA_LEN)
                    .map(|i| ((i * 7 + l * 3) % 11) as f64 / 5.0 - 1.0)
                    .collect()
            })
            .collect();
        let lanes: Vec<(CandidateId, &[f64])> = theta
            .iter()
            .enumerate()
            .map(|(l, t)| (l as u64, t.as_slice()))
            .collect();
        core.begin(&lanes).unwrap();
        let mut motors_seen = Vec::new();
        for step in 0..20 {
            let sensors: Vec<f64> = (0..3 * SENSORS)
                .map(|i| ((i * 13 + step * 5) % 17) as f64 / 17.0)
                .collect();
            let mut motors = vec![0.0; 3 * MOTORS];
            if settle_each_step {
                core.act(&sensors, &mut motors);
            } else {
                core.respond(&sensors, &mut motors);
            }
            motors_seen.extend_from_slice(&motors);
        }
        (motors_seen, core)
    }

    #[test]
    fn reply_first_grows_the_table_as_act_does() {
        let (motors_a, mut a) = stepped(true);
        let (motors_b, mut b) = stepped(false);
        assert_eq!(motors_a, motors_b);
        // `b` still holds its last step; `end` settles it.
        assert_ne!(a.table().len(), 0);
        assert_eq!(a.end(), b.end());
        assert_eq!(a.state(), b.state());
    }

    #[test]
    fn a_corrupt_snapshot_is_a_protocol_error() {
        let snap = AgentSnapshot {
            state: vec![0xff; 5],
        };
        let err = AgentState::from_snapshot(&snap).unwrap_err();
        assert_eq!(err.kind(), swarm_ppl_shared::ErrorKind::Protocol);
    }
}
