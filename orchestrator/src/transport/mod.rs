//! How the orchestrator reaches the robots' agents: the [`Agents`] seam.
//!
//! Three implementations give the same numbers for the same seed:
//! [`LocalAgents`] (the single-thread loop, agents called directly),
//! [`ThreadAgents`] (agent threads), and [`ProcessAgents`] (one
//! `robot-agent` process per robot over iceoryx2). docs/TRANSPORT.md
//! describes the protocol and what each costs.

mod gather;
mod kind;
pub mod process;
mod replies;
pub mod threads;

pub use kind::{busy_cores, TransportChoice, TransportKind};
pub use process::{ProcessAgents, ProcessOptions};
pub use threads::ThreadAgents;

use crate::world::groups::MAX_LANE_GROUPS;
use robot_agent::core::{AgentConfig, AgentCore};
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentMemory, AgentScores, CandidateId};
use swarm_ppl_shared::policy::{MOTORS, SENSORS};
use swarm_ppl_shared::{Error, Result};

/// Which lanes of the episode batch one exchange carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LaneGroup {
    /// Group index (0 when all lanes form one group).
    pub index: u32,
    /// First lane of the batch in the group.
    pub first: usize,
    /// Lanes in the group.
    pub lanes: usize,
}

impl LaneGroup {
    /// All `lanes` lanes as group 0 (the plain lockstep path).
    pub fn whole(lanes: usize) -> Self {
        LaneGroup {
            index: 0,
            first: 0,
            lanes,
        }
    }

    /// The group's index, after checking that it names one of the
    /// `MAX_LANE_GROUPS` slots and its lanes lie inside a batch of
    /// `batch_lanes` lanes (every transport's `send` checks this first).
    pub fn checked_index(&self, batch_lanes: usize) -> Result<usize> {
        let g = self.index as usize;
        if g >= MAX_LANE_GROUPS || self.first + self.lanes > batch_lanes {
            return Err(Error::input(format!(
                "lane group {g} (lanes {}..{}) of a batch of {batch_lanes} lanes; at most {MAX_LANE_GROUPS} groups",
                self.first,
                self.first + self.lanes,
            )));
        }
        Ok(g)
    }

    /// The sensor values one agent gets for this group, after checking that
    /// `sensors` holds exactly that many for each of `agents` agents.
    pub fn agent_sensors(&self, agents: usize, sensors: &[f64]) -> Result<usize> {
        self.per_agent(agents, sensors.len(), SENSORS, "send: sensor values")
    }

    /// The motor values one agent answers for this group, after checking
    /// that `motors` has room for exactly that many for each of `agents`.
    pub fn agent_motors(&self, agents: usize, motors: &[f64]) -> Result<usize> {
        self.per_agent(
            agents,
            motors.len(),
            MOTORS,
            "receive: room for motor values",
        )
    }

    /// `width` values per lane of this group for each of `agents` agents,
    /// checked against the `len` values there are (`what` names them).
    fn per_agent(&self, agents: usize, len: usize, width: usize, what: &str) -> Result<usize> {
        let per = self.lanes * width;
        if len != agents * per {
            return Err(Error::input(format!(
                "{what}: {len}, but {agents} agents × {} lanes need {}",
                self.lanes,
                agents * per
            )));
        }
        Ok(per)
    }
}

/// The robots' agents, as the orchestrator drives them in lockstep.
///
/// Array layouts are robot-major: agent a's lanes are contiguous, lane l of
/// agent a at `(a * lanes + l) * width`.
pub trait Agents: AgentMemory {
    /// Number of agents (robots per lane).
    fn count(&self) -> usize;

    /// Whether the agents compute while the caller steps the world (then
    /// lane groups pay: DESIGN §10 pipelining). The single-thread loop does
    /// not.
    fn overlaps(&self) -> bool {
        true
    }

    /// Start an episode batch: lane l runs candidate `lanes[l]` on every agent.
    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()>;

    /// Hand lane group `group` of world step `step` to the agents: every
    /// agent gets its lanes' sensors (8 each), robot-major over the group's
    /// lanes. The motors come back from [`Agents::receive`].
    ///
    /// Order (DESIGN §10 pipelining): within a step the groups are sent in
    /// index order, a group is sent for step t + 1 only after it was
    /// received for step t, and groups are received in the order sent. So
    /// every agent sees its lanes in lane order and the steps in order, and
    /// its state table grows as in the single-thread loop.
    fn send(&mut self, step: u32, group: LaneGroup, sensors: &[f64]) -> Result<()>;

    /// The motors (2 per robot and lane of the group, robot-major) of the
    /// group sent last under this step and group.
    fn receive(&mut self, step: u32, group: LaneGroup, motors: &mut [f64]) -> Result<()>;

    /// One world step of every lane as one group: [`Agents::send`], then
    /// [`Agents::receive`].
    fn act(&mut self, step: u32, sensors: &[f64], motors: &mut [f64]) -> Result<()> {
        let per_lane = self.count().max(1) * SENSORS;
        let group = LaneGroup::whole(sensors.len() / per_lane);
        self.send(step, group, sensors)?;
        self.receive(step, group, motors)
    }

    /// End the batch: scores per agent, per lane (`[agent][lane]`).
    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>>;
}

/// Any boxed transport (the bench picks one per column).
impl<A: Agents + ?Sized> Agents for Box<A> {
    fn count(&self) -> usize {
        (**self).count()
    }
    fn overlaps(&self) -> bool {
        (**self).overlaps()
    }
    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
        (**self).begin(lanes)
    }
    fn send(&mut self, step: u32, group: LaneGroup, sensors: &[f64]) -> Result<()> {
        (**self).send(step, group, sensors)
    }
    fn receive(&mut self, step: u32, group: LaneGroup, motors: &mut [f64]) -> Result<()> {
        (**self).receive(step, group, motors)
    }
    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>> {
        (**self).end()
    }
}

/// The single-thread loop: agents are plain values called in order.
#[derive(Debug, Clone)]
pub struct LocalAgents {
    cores: Vec<AgentCore>,
    lanes: usize,
    /// Motors computed at `send`, per group, until `receive`.
    motors: [Vec<f64>; MAX_LANE_GROUPS],
    /// (step, lanes) sent per group and not yet received.
    sent: [Option<(u32, usize)>; MAX_LANE_GROUPS],
}

impl LocalAgents {
    /// `count` fresh agents.
    pub fn new(count: usize, config: AgentConfig) -> Self {
        LocalAgents {
            cores: vec![AgentCore::new(config); count],
            lanes: 0,
            motors: Default::default(),
            sent: Default::default(),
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

    fn overlaps(&self) -> bool {
        false
    }

    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
        self.lanes = lanes.len();
        self.sent = Default::default();
        self.cores.iter_mut().try_for_each(|c| c.begin(lanes))
    }

    fn send(&mut self, step: u32, group: LaneGroup, sensors: &[f64]) -> Result<()> {
        let g = group.checked_index(self.lanes)?;
        if let Some((s, _)) = self.sent[g] {
            return Err(Error::protocol(format!(
                "lane group {g} sent for step {step} while step {s} is still in flight"
            )));
        }
        let s = group.agent_sensors(self.cores.len(), sensors)?;
        let m = group.lanes * MOTORS;
        let out = &mut self.motors[g];
        out.resize(self.cores.len() * m, 0.0);
        for ((core, sens), mot) in self
            .cores
            .iter_mut()
            .zip(sensors.chunks_exact(s.max(1)))
            .zip(out.chunks_exact_mut(m.max(1)))
        {
            core.act_lanes(group.first, sens, mot);
        }
        self.sent[g] = Some((step, group.lanes));
        Ok(())
    }

    fn receive(&mut self, step: u32, group: LaneGroup, motors: &mut [f64]) -> Result<()> {
        let g = group.index as usize;
        match self.sent.get_mut(g).and_then(Option::take) {
            Some((s, lanes)) if s == step && lanes == group.lanes => {}
            other => {
                return Err(Error::protocol(format!(
                    "receive of step {step} group {g}, but {} was sent",
                    other.map_or("nothing".to_string(), |(s, _)| format!("step {s}"))
                )))
            }
        }
        motors.copy_from_slice(&self.motors[g]);
        Ok(())
    }

    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>> {
        Ok(self.cores.iter_mut().map(|c| c.end()).collect())
    }
}

impl AgentMemory for LocalAgents {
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
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()> {
        for (core, v) in self.cores.iter_mut().zip(slices) {
            core.set_extra(v.clone());
        }
        Ok(())
    }
}
