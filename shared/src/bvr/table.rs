//! The state table: ε-clustering of one robot's (sensor, motor) stream.

use super::index::{test_state, BoxIndex};
use super::EpisodeCounts;
use crate::Error;
use serde::{Deserialize, Serialize, Serializer};

/// Tables smaller than this are scanned: below it the index costs more
/// than it saves (measured with the `bvr` bench).
const SCAN_BELOW: usize = 64;

/// The growing set of sensori-motor states of one robot.
///
/// Serialised as its dimension, ε and states; the lookup index is rebuilt
/// on load, and two tables are equal when those three are.
#[derive(Debug, Clone, Deserialize)]
#[serde(try_from = "TableData")]
pub struct StateTable {
    dim: usize,
    epsilon: f64,
    /// States, row-major: state i is `states[i*dim..(i+1)*dim]`.
    states: Vec<f64>,
    /// The lookup index; `None` for an ε the grid cannot handle, and then
    /// every lookup scans.
    index: Option<BoxIndex>,
}

/// The serialised form of a [`StateTable`].
#[derive(Deserialize)]
struct TableData {
    dim: usize,
    epsilon: f64,
    states: Vec<f64>,
}

/// [`TableData`] by reference, so serialising does not copy the states.
#[derive(Serialize)]
struct TableView<'a> {
    dim: usize,
    epsilon: f64,
    states: &'a [f64],
}

impl Serialize for StateTable {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        TableView {
            dim: self.dim,
            epsilon: self.epsilon,
            states: &self.states,
        }
        .serialize(serializer)
    }
}

impl TryFrom<TableData> for StateTable {
    type Error = Error;

    fn try_from(data: TableData) -> Result<Self, Error> {
        let bad = |what: String| {
            Error::protocol(format!("state table: {what}"))
                .with_hint("the snapshot is corrupt or from another version: start the run afresh")
        };
        if data.dim == 0 {
            return Err(bad("dimension 0".into()));
        }
        if data.epsilon.is_nan() || data.epsilon <= 0.0 {
            return Err(bad(format!("ε = {} is not positive", data.epsilon)));
        }
        if !data.states.len().is_multiple_of(data.dim) {
            return Err(bad(format!(
                "{} numbers are not whole states of {}",
                data.states.len(),
                data.dim
            )));
        }
        if data.states.len() / data.dim > u32::MAX as usize {
            return Err(bad("more states than u32 indices".into()));
        }
        let mut table = StateTable::new(data.dim, data.epsilon);
        for s in data.states.chunks_exact(data.dim) {
            table.push(s);
        }
        Ok(table)
    }
}

impl PartialEq for StateTable {
    fn eq(&self, other: &Self) -> bool {
        self.dim == other.dim && self.epsilon == other.epsilon && self.states == other.states
    }
}

impl StateTable {
    /// An empty table for vectors of `dim` components, clustering radius `epsilon`.
    pub fn new(dim: usize, epsilon: f64) -> Self {
        assert!(dim > 0, "BvR vectors need at least one component");
        assert!(epsilon > 0.0, "ε must be positive");
        StateTable {
            dim,
            epsilon,
            states: Vec::new(),
            index: BoxIndex::new(dim, epsilon),
        }
    }

    /// Number of states discovered so far (the BvR dimension n_t).
    pub fn len(&self) -> usize {
        self.states.len() / self.dim
    }

    /// True when no state exists yet.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Components of one vector x.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The clustering radius ε.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// State `i`.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.dim..(i + 1) * self.dim]
    }

    /// Append state `s`.
    fn push(&mut self, s: &[f64]) {
        let i = self.len();
        self.states.extend_from_slice(s);
        if let Some(index) = &mut self.index {
            index.insert(&self.states, self.dim, i);
        }
    }

    /// Test states `from..` one by one: push those closer than ε to `hits`
    /// and say whether one lies at exactly ε.
    fn scan(&self, x: &[f64], from: usize, hits: &mut Vec<u32>) -> bool {
        let mut blocked = false;
        for (i, s) in self.states.chunks_exact(self.dim).enumerate().skip(from) {
            match test_state(x, s, self.epsilon) {
                Some(true) => hits.push(i as u32),
                Some(false) => blocked = true,
                None => {}
            }
        }
        blocked
    }

    /// All states against x: the index when it can, else a scan.
    fn lookup(&mut self, x: &[f64], hits: &mut Vec<u32>) -> bool {
        if self.len() < SCAN_BELOW {
            return self.scan(x, 0, hits);
        }
        if let Some(index) = &mut self.index {
            if let Some(blocked) = index.query(x, &self.states, self.dim, self.epsilon, hits) {
                return blocked;
            }
        }
        self.scan(x, 0, hits)
    }

    /// Observe one step x: create a state if x is farther than ε from all of
    /// them, then count x for every state closer than ε. A state at exactly
    /// ε blocks the creation without being counted.
    pub fn observe(&mut self, x: &[f64], counts: &mut EpisodeCounts) {
        assert_eq!(
            x.len(),
            self.dim,
            "x has {} components, the table {}",
            x.len(),
            self.dim
        );
        let len = self.len();
        let mut hits = std::mem::take(&mut counts.last_hits);
        if counts.last_len <= len && counts.last_x.as_slice() == x {
            // Same x as last step: only states added since can be new hits.
            counts.last_blocked |= self.scan(x, counts.last_len, &mut hits);
        } else {
            counts.last_x.clear();
            counts.last_x.extend_from_slice(x);
            hits.clear();
            counts.last_blocked = self.lookup(x, &mut hits);
        }
        counts.last_len = len;
        if hits.is_empty() && !counts.last_blocked {
            self.push(x);
            hits.push(len as u32);
            counts.last_len = len + 1;
        }
        counts.last_hits = hits;
        counts.count_last();
    }
}
