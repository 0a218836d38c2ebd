//! One episode's running counts against a state table.

use super::Mu;

/// One episode's running counts against a [`StateTable`](super::StateTable),
/// plus a cache of the last lookup: a reactive policy in open space sees the
/// same x for many steps in a row, and then only states added since need
/// checking.
///
/// Several `EpisodeCounts` may share one table (one per lane); each keeps
/// its own cache, and sees the states other lanes add through `last_len`.
#[derive(Debug, Clone, Default)]
pub struct EpisodeCounts {
    /// Steps counted for each state (dense; only `touched` entries are > 0).
    counts: Vec<u32>,
    /// States with a non-zero count, in the order they were first counted.
    touched: Vec<u32>,
    steps: u32,
    /// The x of the last step, and its lookup result against the first
    /// `last_len` states.
    pub(super) last_x: Vec<f64>,
    pub(super) last_hits: Vec<u32>,
    pub(super) last_blocked: bool,
    pub(super) last_len: usize,
}

impl EpisodeCounts {
    /// Empty counts.
    pub fn new() -> Self {
        Self::default()
    }

    /// Forget everything (start of a new episode), keeping the allocations.
    pub fn clear(&mut self) {
        for &i in &self.touched {
            self.counts[i as usize] = 0;
        }
        self.touched.clear();
        self.steps = 0;
        self.forget_last();
    }

    /// Drop the cached lookup (the next step does a full one).
    pub(super) fn forget_last(&mut self) {
        self.last_x.clear();
        self.last_hits.clear();
        self.last_blocked = false;
        self.last_len = 0;
    }

    /// Steps observed so far.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// Count one step: +1 for each state in `last_hits`.
    pub(super) fn count_last(&mut self) {
        self.steps += 1;
        for &i in &self.last_hits {
            let i_us = i as usize;
            if self.counts.len() <= i_us {
                self.counts.resize(i_us + 1, 0);
            }
            if self.counts[i_us] == 0 {
                self.touched.push(i);
            }
            self.counts[i_us] += 1;
        }
    }

    /// The histogram μ with counts divided by `horizon` (the paper's H).
    pub fn to_mu(&self, horizon: usize) -> Mu {
        let mut idx = self.touched.clone();
        idx.sort_unstable();
        let h = horizon as f64;
        Mu {
            entries: idx
                .into_iter()
                .map(|i| (i, self.counts[i as usize] as f64 / h))
                .collect(),
        }
    }
}
