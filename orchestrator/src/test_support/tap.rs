//! [`Tap`]: agents as the step loop sees them, for tests that drive
//! [`crate::demonstrator::WorldDemonstrator`] and compare what the agents
//! said bit for bit: every motor value returned and every batch's scores
//! are recorded, and a hook runs before each step's readings go out (tests
//! kill agents there). The agents are borrowed, so a test still inspects
//! them (restarts, pids) after the run.

use crate::transport::{Agents, LaneGroup};
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentMemory, AgentScores, CandidateId};
use swarm_ppl_shared::Result;

/// What the agents answered: motor bits in the order returned, and scores
/// per batch, `[batch][agent][lane]`.
pub type Record = (Vec<u64>, Vec<Vec<Vec<AgentScores>>>);

/// Borrowed agents, recorded (see the module docs).
pub struct Tap<'a, A: Agents + ?Sized> {
    inner: &'a mut A,
    /// `hook(batch, step)`, batch counted from 0 by `begin`.
    hook: Option<&'a mut dyn FnMut(usize, u32)>,
    batches: usize,
    motors: Vec<u64>,
    scores: Vec<Vec<Vec<AgentScores>>>,
}

impl<'a, A: Agents + ?Sized> Tap<'a, A> {
    /// Record `inner`.
    pub fn new(inner: &'a mut A) -> Self {
        Tap {
            inner,
            hook: None,
            batches: 0,
            motors: Vec::new(),
            scores: Vec::new(),
        }
    }

    /// Record `inner`, calling `hook(batch, step)` before step `step`'s
    /// first lane group is sent (with one group: before the step).
    pub fn with_hook(inner: &'a mut A, hook: &'a mut dyn FnMut(usize, u32)) -> Self {
        Tap {
            hook: Some(hook),
            ..Tap::new(inner)
        }
    }

    /// The record; the agents are the caller's again.
    pub fn into_record(self) -> Record {
        (self.motors, self.scores)
    }
}

impl<A: Agents + ?Sized> Agents for Tap<'_, A> {
    fn count(&self) -> usize {
        self.inner.count()
    }
    fn overlaps(&self) -> bool {
        self.inner.overlaps()
    }
    fn begin(&mut self, lanes: &[(CandidateId, &[f64])]) -> Result<()> {
        self.batches += 1;
        self.inner.begin(lanes)
    }
    fn send(&mut self, step: u32, group: LaneGroup, sensors: &[f64]) -> Result<()> {
        if let (Some(hook), 0) = (&mut self.hook, group.index) {
            hook(self.batches.saturating_sub(1), step);
        }
        self.inner.send(step, group, sensors)
    }
    fn receive(&mut self, step: u32, group: LaneGroup, motors: &mut [f64]) -> Result<()> {
        self.inner.receive(step, group, motors)?;
        self.motors.extend(motors.iter().map(|m| m.to_bits()));
        Ok(())
    }
    fn end(&mut self) -> Result<Vec<Vec<AgentScores>>> {
        let scores = self.inner.end()?;
        self.scores.push(scores.clone());
        Ok(scores)
    }
}

impl<A: Agents + ?Sized> AgentMemory for Tap<'_, A> {
    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>> {
        self.inner.archive(id)
    }
    fn discard_pending(&mut self) -> Result<()> {
        self.inner.discard_pending()
    }
    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()> {
        self.inner.set_weights(slices)
    }
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()> {
        self.inner.set_extra(slices)
    }
    fn checkpoint(&mut self) -> Result<()> {
        self.inner.checkpoint()
    }
}
