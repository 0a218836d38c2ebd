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
/// same numbers as the agent that died (snapshotted after each expert
/// call). Travels encoded inside an [`AgentSnapshot`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentState {
    /// The state table.
    pub table: StateTable,
    /// μ's of the archived policies.
    pub archive: Vec<Mu>,
    /// The agent's weight slice w_a.
    pub weights: Vec<f64>,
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
    lanes: Vec<Lane>,
    active: usize,
    pending: Vec<(CandidateId, Mu)>,
    x: [f64; SENSORS + MOTORS],
}

impl AgentCore {
    /// A fresh agent with an empty table and archive.
    pub fn new(config: AgentConfig) -> Self {
        AgentCore {
            config,
            table: StateTable::new(SENSORS + MOTORS, config.epsilon),
            archive: Vec::new(),
            weights: Vec::new(),
            lanes: Vec::new(),
            active: 0,
            pending: Vec::new(),
            x: [0.0; SENSORS + MOTORS],
        }
    }

    /// The settings.
    pub fn config(&self) -> &AgentConfig {
        &self.config
    }

    /// The state table.
    pub fn table(&self) -> &StateTable {
        &self.table
    }

    /// Start one episode per lane: lane l runs candidate `lanes[l]`.
    pub fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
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
    pub fn act(&mut self, sensors: &[f64], motors: &mut [f64]) {
        debug_assert_eq!(sensors.len(), self.active * SENSORS);
        self.act_lanes(0, sensors, motors);
    }

    /// One step of the active lanes `first..first + n` (one lane group,
    /// DESIGN §10): `sensors` holds n × 8 readings, `motors` receives n × 2
    /// outputs. Callers keep lane order within a step (group after group).
    pub fn act_lanes(&mut self, first: usize, sensors: &[f64], motors: &mut [f64]) {
        let n = sensors.len() / SENSORS;
        debug_assert!(first + n <= self.active);
        debug_assert_eq!(motors.len(), n * MOTORS);
        for ((lane, s), m) in self.lanes[first..first + n]
            .iter_mut()
            .zip(sensors.chunks_exact(SENSORS))
            .zip(motors.chunks_exact_mut(MOTORS))
        {
            forward(&lane.theta, s, m);
            self.x[..SENSORS].copy_from_slice(s);
            self.x[SENSORS..].copy_from_slice(m);
            self.table.observe(&self.x, &mut lane.counts);
        }
    }

    /// End the episode batch: score each lane's candidate and keep its μ
    /// as pending.
    pub fn end(&mut self) -> Vec<AgentScores> {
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

    /// Scores of a μ under the current weights and archive.
    pub fn score(&self, mu: &Mu) -> AgentScores {
        AgentScores {
            j: mu.dot(&self.weights),
            e_min: novelty_min(mu, &self.archive),
            e_knn: novelty_knn(mu, &self.archive, self.config.knn as usize),
            entropy: mu.entropy(),
            states: self.table.len() as u32,
        }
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
    }

    /// Archived μ's.
    pub fn archived(&self) -> &[Mu] {
        &self.archive
    }

    /// The state to restore after a crash.
    pub fn state(&self) -> AgentState {
        AgentState {
            table: self.table.clone(),
            archive: self.archive.clone(),
            weights: self.weights.clone(),
        }
    }

    /// Restore a state (pending candidates and lanes are dropped: the
    /// interrupted episode is replayed).
    pub fn restore(&mut self, state: AgentState) {
        self.table = state.table;
        self.archive = state.archive;
        self.weights = state.weights;
        self.pending.clear();
        self.active = 0;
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
        };
        let back = AgentState::from_snapshot(&state.to_snapshot().unwrap()).unwrap();
        assert_eq!(back, state);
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
