//! The replay journal: every input the agents got since the last
//! checkpoint. A respawned agent is restored to the checkpoint's snapshot
//! and re-fed these inputs (its outputs discarded) until it is where the
//! dead one was; as AgentCore is deterministic, it then holds the same
//! state, bit for bit.
//!
//! Only completed operations are journaled; the interrupted one is retried
//! after the replay.
//!
//! The journal is bounded (`ProcessOptions::journal_limit_bytes`, or
//! `SWARM_PPL_JOURNAL_LIMIT_MIB`); `ProcessAgents` checkpoints between two
//! episodes whenever the next one could pass the bound, so it only
//! overflows within an episode larger than the bound on its own. Spilling
//! to a file was the other way out; a checkpoint was chosen because it
//! costs one snapshot round per ~limit bytes of steps instead of writing
//! every step's sensors to disk (1 GiB per 37 000 steps at 64 robots), and
//! keeps a recovery's replay short.

use swarm_ppl_shared::demonstrator::CandidateId;
use swarm_ppl_shared::policy::SENSORS;
use swarm_ppl_shared::wire::to_agent::{LaneStart, ToAgent};

/// Bytes an `act` entry counts beyond its sensors.
pub const ACT_OVERHEAD: usize = 32;

/// One journaled operation.
#[derive(Debug, Clone, PartialEq)]
pub enum Entry {
    /// `begin` with these lanes.
    Begin(Vec<LaneStart>),
    /// `act` at `step` of lane group `group`: the sensors of all agents,
    /// `len` values at `offset` in the journal's sensor store, `lanes` per
    /// agent.
    Act {
        /// World step.
        step: u32,
        /// Lane group.
        group: u32,
        /// Lanes per agent.
        lanes: usize,
        /// Where the step's sensors start in the store.
        offset: usize,
        /// How many values (agents × lanes × 8).
        len: usize,
    },
    /// `end`.
    End,
    /// `archive(id)`.
    Archive(CandidateId),
    /// `discard_pending`.
    Discard,
    /// `set_weights`: one slice per agent.
    SetWeights(Vec<Vec<f64>>),
    /// `set_extra`: one list of slices per agent.
    SetExtra(Vec<Vec<Vec<f64>>>),
}

/// What to send one agent to replay one entry.
#[derive(Debug, Clone, PartialEq)]
// Replays are produced one at a time while recovering an agent.
#[allow(clippy::large_enum_variant)]
pub enum Replay<'a> {
    /// A control request.
    Control(ToAgent),
    /// A sensor batch of `step` and lane group `group` with the agent's
    /// own readings.
    Act {
        /// World step.
        step: u32,
        /// Lane group.
        group: u32,
        /// The agent's readings, lanes × 8.
        sensors: &'a [f64],
    },
}

/// The journal.
#[derive(Debug, Clone)]
pub struct Journal {
    entries: Vec<Entry>,
    sensors: Vec<f64>,
    bytes: usize,
    limit: usize,
    overflowed: bool,
}

impl Journal {
    /// An empty journal holding at most `limit` bytes.
    pub fn new(limit: usize) -> Self {
        Journal {
            entries: Vec::new(),
            sensors: Vec::new(),
            bytes: 0,
            limit,
            overflowed: false,
        }
    }

    /// Forget everything (a checkpoint was taken).
    pub fn clear(&mut self) {
        self.entries.clear();
        self.sensors.clear();
        self.bytes = 0;
        self.overflowed = false;
    }

    /// Whether entries were dropped because the journal grew past its
    /// limit (then a crash since the last checkpoint cannot be replayed).
    pub fn overflowed(&self) -> bool {
        self.overflowed
    }

    /// Entries since the last checkpoint.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True when nothing happened since the last checkpoint.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    fn push(&mut self, entry: Entry, bytes: usize) {
        if self.overflowed {
            return;
        }
        if self.bytes + bytes > self.limit {
            self.entries.clear();
            self.sensors = Vec::new();
            self.overflowed = true;
            return;
        }
        self.bytes += bytes;
        self.entries.push(entry);
    }

    /// Journal a `begin`.
    pub fn begin(&mut self, lanes: &[LaneStart]) {
        let bytes = lanes.iter().map(|l| 16 + 8 * l.theta.len()).sum();
        self.push(Entry::Begin(lanes.to_vec()), bytes);
    }

    /// Journal an `act` of one lane group (all agents' sensors, `lanes`
    /// per agent), once every agent answered it.
    pub fn act(&mut self, step: u32, group: u32, lanes: usize, sensors: &[f64]) {
        if self.overflowed {
            return;
        }
        let offset = self.sensors.len();
        self.push(
            Entry::Act {
                step,
                group,
                lanes,
                offset,
                len: sensors.len(),
            },
            8 * sensors.len() + ACT_OVERHEAD,
        );
        if !self.overflowed {
            self.sensors.extend_from_slice(sensors);
        }
    }

    /// Journal an `end`.
    pub fn end(&mut self) {
        self.push(Entry::End, 8);
    }

    /// Journal an `archive`.
    pub fn archive(&mut self, id: CandidateId) {
        self.push(Entry::Archive(id), 16);
    }

    /// Journal a `discard_pending`.
    pub fn discard(&mut self) {
        self.push(Entry::Discard, 8);
    }

    /// Journal a `set_weights`.
    pub fn set_weights(&mut self, slices: &[Vec<f64>]) {
        let bytes = slices.iter().map(|w| 24 + 8 * w.len()).sum();
        self.push(Entry::SetWeights(slices.to_vec()), bytes);
    }

    /// Journal a `set_extra`.
    pub fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) {
        let bytes = slices
            .iter()
            .flatten()
            .map(|v| 24 + 8 * v.len())
            .sum::<usize>()
            + 24 * slices.len();
        self.push(Entry::SetExtra(slices.to_vec()), bytes);
    }

    /// The requests that replay the journal to agent `agent`, in order.
    pub fn replay(&self, agent: usize) -> impl Iterator<Item = Replay<'_>> + '_ {
        self.entries.iter().map(move |e| match e {
            Entry::Begin(lanes) => Replay::Control(ToAgent::Begin {
                lanes: lanes.clone(),
            }),
            &Entry::Act {
                step,
                group,
                lanes,
                offset,
                ..
            } => {
                let n = lanes * SENSORS;
                let start = offset + agent * n;
                Replay::Act {
                    step,
                    group,
                    sensors: &self.sensors[start..start + n],
                }
            }
            Entry::End => Replay::Control(ToAgent::End),
            &Entry::Archive(id) => Replay::Control(ToAgent::Archive { id }),
            Entry::Discard => Replay::Control(ToAgent::DiscardPending),
            Entry::SetWeights(slices) => Replay::Control(ToAgent::SetWeights {
                weights: slices[agent].clone(),
            }),
            Entry::SetExtra(slices) => Replay::Control(ToAgent::SetExtra {
                vectors: slices[agent].clone(),
            }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replays_each_agent_its_own_inputs() {
        let mut j = Journal::new(1 << 20);
        let lanes = vec![LaneStart {
            id: 4,
            theta: vec![0.5; 3],
        }];
        j.begin(&lanes);
        // 2 agents × 1 lane × 8 readings.
        let sensors: Vec<f64> = (0..16).map(f64::from).collect();
        j.act(0, 0, 1, &sensors);
        j.end();
        j.archive(4);
        j.set_weights(&[vec![1.0], vec![2.0]]);
        j.discard();
        let got: Vec<Replay> = j.replay(1).collect();
        assert_eq!(got.len(), 6);
        assert_eq!(got[0], Replay::Control(ToAgent::Begin { lanes }));
        assert_eq!(
            got[1],
            Replay::Act {
                step: 0,
                group: 0,
                sensors: &sensors[8..16]
            }
        );
        assert_eq!(got[3], Replay::Control(ToAgent::Archive { id: 4 }));
        assert_eq!(
            got[4],
            Replay::Control(ToAgent::SetWeights { weights: vec![2.0] })
        );
        j.clear();
        assert!(j.is_empty());
    }

    #[test]
    fn past_its_limit_it_says_so_until_cleared() {
        let mut j = Journal::new(100);
        j.act(0, 0, 1, &[0.0; 8]);
        assert!(!j.overflowed());
        j.act(1, 0, 1, &[0.0; 8]);
        assert!(j.overflowed());
        assert!(j.is_empty());
        j.end();
        assert!(j.is_empty());
        j.clear();
        assert!(!j.overflowed());
    }
}
