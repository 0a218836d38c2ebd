//! The BvR of DESIGN §3 written the plain way, as the oracle the fast
//! [`swarm_ppl_shared::bvr::StateTable`] is checked against: for each x,
//! compute the L∞ distance to every state; create a state iff the smallest
//! is > ε; count x for every state closer than ε.
//!
//! No cache, no index, no early exit. A component whose difference is NaN
//! does not contribute to the distance (that is what `f64::max` does), so
//! non-finite inputs have a defined answer too.

/// L∞ distance, NaN differences ignored.
pub fn linf(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The growing state list.
#[derive(Debug, Clone, PartialEq)]
pub struct NaiveTable {
    /// ε of the clustering.
    pub epsilon: f64,
    /// The states, in creation order.
    pub states: Vec<Vec<f64>>,
}

/// One episode's counts (dense, index = state).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NaiveCounts {
    /// Steps counted for each state.
    pub counts: Vec<u32>,
}

impl NaiveTable {
    /// An empty table.
    pub fn new(epsilon: f64) -> Self {
        NaiveTable {
            epsilon,
            states: Vec::new(),
        }
    }

    /// One step x.
    pub fn observe(&mut self, x: &[f64], counts: &mut NaiveCounts) {
        let mut dist: Vec<f64> = self.states.iter().map(|s| linf(x, s)).collect();
        let min = dist.iter().copied().fold(f64::INFINITY, f64::min);
        if min > self.epsilon {
            self.states.push(x.to_vec());
            dist.push(linf(x, x));
        }
        if counts.counts.len() < dist.len() {
            counts.counts.resize(dist.len(), 0);
        }
        for (c, d) in counts.counts.iter_mut().zip(&dist) {
            if *d < self.epsilon {
                *c += 1;
            }
        }
    }
}

impl NaiveCounts {
    /// μ as (index, count / H) for the visited states, by index.
    pub fn mu(&self, horizon: usize) -> Vec<(u32, f64)> {
        self.counts
            .iter()
            .enumerate()
            .filter(|&(_, &c)| c > 0)
            .map(|(i, &c)| (i as u32, c as f64 / horizon as f64))
            .collect()
    }
}
