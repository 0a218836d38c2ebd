//! How the orchestrator reaches the robots' agents: the [`Agents`] seam.
//!
//! Three implementations give the same numbers for the same seed:
//! [`LocalAgents`] (the single-thread loop, agents called directly),
//! [`ThreadAgents`] (agent threads), and [`ProcessAgents`] (one
//! `robot-agent` process per robot over iceoryx2). docs/TRANSPORT.md
//! describes the protocol and what each costs.

pub mod bench;
pub mod process;
mod replies;
pub mod synthetic;
pub mod threads;

pub use process::{ProcessAgents, ProcessOptions};
pub use threads::ThreadAgents;

use robot_agent::core::{AgentConfig, AgentCore};
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentScores, CandidateId};
use swarm_ppl_shared::Result;

/// The robots' agents, as the orchestrator drives them in lockstep.
///
/// Array layouts are robot-major: agent a's lanes are contiguous, lane l of
/// agent a at `(a * lanes + l) * width`.
pub trait Agents {
    /// Number of agents (robots per lane).
    fn count(&self) -> usize;

    /// Start an episode batch: lane l runs candidate `lanes[l]` on every agent.
    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()>;

    /// One world step: every agent reads its lanes' sensors (8 each) and
    /// writes its lanes' motors (2 each).
    fn act(&mut self, step: u32, sensors: &[f64], motors: &mut [f64]) -> Result<()>;

    /// End the batch: scores per agent, per lane (`[agent][lane]`).
    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>>;

    /// Archive pending candidate `id` on every agent; its μ per agent.
    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>>;

    /// Forget the pending candidates on every agent.
    fn discard_pending(&mut self) -> Result<()>;

    /// Send agent a its weight slice `slices[a]`.
    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()>;

    /// Snapshot every agent's state (after an expert call).
    fn checkpoint(&mut self) -> Result<()> {
        Ok(())
    }
}

/// The single-thread loop: agents are plain values called in order.
#[derive(Debug, Clone)]
pub struct LocalAgents {
    cores: Vec<AgentCore>,
    lanes: usize,
}

impl LocalAgents {
    /// `count` fresh agents.
    pub fn new(count: usize, config: AgentConfig) -> Self {
        LocalAgents {
            cores: vec![AgentCore::new(config); count],
            lanes: 0,
        }
    }

    /// The agents, for inspection.
    pub fn cores(&self) -> &[AgentCore] {
        &self.cores
    }
}

impl Agents for LocalAgents {
    fn count(&self) -> usize {
        self.cores.len()
    }

    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
        self.lanes = lanes.len();
        self.cores.iter_mut().try_for_each(|c| c.begin(lanes))
    }

    fn act(&mut self, _step: u32, sensors: &[f64], motors: &mut [f64]) -> Result<()> {
        let (s, m) = (
            self.lanes * swarm_ppl_shared::policy::SENSORS,
            self.lanes * swarm_ppl_shared::policy::MOTORS,
        );
        for ((core, sens), mot) in self
            .cores
            .iter_mut()
            .zip(sensors.chunks_exact(s))
            .zip(motors.chunks_exact_mut(m))
        {
            core.act(sens, mot);
        }
        Ok(())
    }

    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>> {
        Ok(self.cores.iter_mut().map(|c| c.end()).collect())
    }

    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>> {
        self.cores.iter_mut().map(|c| c.archive(id)).collect()
    }

    fn discard_pending(&mut self) -> Result<()> {
        self.cores.iter_mut().for_each(|c| c.discard_pending());
        Ok(())
    }

    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()> {
        for (core, w) in self.cores.iter_mut().zip(slices) {
            core.set_weights(w.clone());
        }
        Ok(())
    }
}
