//! The behavioural representation (SPEC §3, paper §3.2).
//!
//! A robot's (sensor, motor) stream x₁…x_H is compressed by online
//! ε-clustering under the L∞ norm into *sensori-motor states*: x_h creates a
//! new state when it is farther than ε from every state. States are never
//! moved or merged; the [`StateTable`] grows for the whole run and belongs to
//! one robot. A policy's BvR is the histogram
//! μ[i] = #{h : ‖x_h − s_i‖∞ < ε} / H ([`Mu`]); a step may count for several
//! states. Vectors computed before the table grew are implicitly
//! zero-padded, which is why [`Mu`] is sparse.

use serde::{Deserialize, Serialize};

/// ε of the clustering, in the units of x (SPEC §3).
pub const DEFAULT_EPSILON: f64 = 0.45;

/// The growing set of sensori-motor states of one robot.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct StateTable {
    dim: usize,
    epsilon: f64,
    /// States, row-major: state i is `states[i*dim..(i+1)*dim]`.
    states: Vec<f64>,
    /// Dimensions in the order the scan compares them. The last dimensions
    /// are the motors, which vary most between policies; comparing them
    /// first rejects most states after one or two comparisons.
    order: Vec<usize>,
}

/// One episode's running counts against a [`StateTable`], plus a cache of
/// the last lookup: a reactive policy in open space sees the same x for many
/// steps in a row, and then only states added since need checking.
#[derive(Debug, Clone, Default)]
pub struct EpisodeCounts {
    counts: Vec<u32>,
    touched: Vec<u32>,
    steps: u32,
    last_x: Vec<f64>,
    last_hits: Vec<u32>,
    last_blocked: bool,
    last_len: usize,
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
        self.last_x.clear();
        self.last_hits.clear();
        self.last_blocked = false;
        self.last_len = 0;
    }

    /// Steps observed so far.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    fn bump(&mut self, i: u32) {
        let i_us = i as usize;
        if self.counts.len() <= i_us {
            self.counts.resize(i_us + 1, 0);
        }
        if self.counts[i_us] == 0 {
            self.touched.push(i);
        }
        self.counts[i_us] += 1;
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

impl StateTable {
    /// An empty table for vectors of `dim` components, clustering radius `epsilon`.
    pub fn new(dim: usize, epsilon: f64) -> Self {
        assert!(dim > 0, "BvR vectors need at least one component");
        assert!(epsilon > 0.0, "ε must be positive");
        StateTable {
            dim,
            epsilon,
            states: Vec::new(),
            order: (0..dim).rev().collect(),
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

    /// Scan states `from..` for x: push the indices closer than ε to `hits`,
    /// and report whether some state lies at exactly ε (it blocks creation
    /// without counting).
    fn scan(&self, x: &[f64], from: usize, hits: &mut Vec<u32>) -> bool {
        let eps = self.epsilon;
        let mut blocked = false;
        'states: for (i, s) in self.states.chunks_exact(self.dim).enumerate().skip(from) {
            let mut dist = 0.0f64;
            for &k in &self.order {
                let d = (x[k] - s[k]).abs();
                if d > eps {
                    continue 'states;
                }
                dist = dist.max(d);
            }
            if dist < eps {
                hits.push(i as u32);
            } else {
                blocked = true;
            }
        }
        blocked
    }

    /// Observe one step x: create a state if x is farther than ε from all of
    /// them, then count x for every state closer than ε.
    pub fn observe(&mut self, x: &[f64], counts: &mut EpisodeCounts) {
        assert_eq!(
            x.len(),
            self.dim,
            "x has {} components, the table {}",
            x.len(),
            self.dim
        );
        let len = self.len();
        if counts.last_x.as_slice() == x {
            // Same x as last step: only states added since can be new hits.
            let from = counts.last_len;
            let mut hits = std::mem::take(&mut counts.last_hits);
            counts.last_blocked |= self.scan(x, from, &mut hits);
            counts.last_hits = hits;
        } else {
            counts.last_x.clear();
            counts.last_x.extend_from_slice(x);
            counts.last_hits.clear();
            let mut hits = std::mem::take(&mut counts.last_hits);
            counts.last_blocked = self.scan(x, 0, &mut hits);
            counts.last_hits = hits;
        }
        counts.last_len = len;
        if counts.last_hits.is_empty() && !counts.last_blocked {
            self.states.extend_from_slice(x);
            counts.last_hits.push(len as u32);
            counts.last_len = len + 1;
        }
        counts.steps += 1;
        for k in 0..counts.last_hits.len() {
            let i = counts.last_hits[k];
            counts.bump(i);
        }
    }
}

/// A BvR vector μ, sparse: (state index, fraction of the H steps), sorted
/// by index, zero elsewhere (zero padding of SPEC §3 is implicit).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Mu {
    /// (index, value) pairs with value > 0, sorted by index.
    pub entries: Vec<(u32, f64)>,
}

impl Mu {
    /// μ from (index, value) pairs in any order; zero values are dropped.
    pub fn from_entries(mut entries: Vec<(u32, f64)>) -> Self {
        entries.retain(|&(_, v)| v != 0.0);
        entries.sort_by_key(|&(i, _)| i);
        Mu { entries }
    }

    /// μ from a dense vector.
    pub fn from_dense(dense: &[f64]) -> Self {
        Self::from_entries(
            dense
                .iter()
                .enumerate()
                .map(|(i, &v)| (i as u32, v))
                .collect(),
        )
    }

    /// Dense μ of length `n` (zero-padded; entries past `n` are an error).
    pub fn to_dense(&self, n: usize) -> Vec<f64> {
        let mut d = vec![0.0; n];
        for &(i, v) in &self.entries {
            d[i as usize] = v;
        }
        d
    }

    /// One past the largest index with a value (0 if empty).
    pub fn support_end(&self) -> usize {
        self.entries.last().map_or(0, |&(i, _)| i as usize + 1)
    }

    /// Number of states visited.
    pub fn visited(&self) -> usize {
        self.entries.len()
    }

    /// ⟨w, μ⟩; coordinates of μ beyond `w` count as weight 0 (a state the
    /// model has not seen yet has weight 0, paper §3.3).
    pub fn dot(&self, w: &[f64]) -> f64 {
        self.entries
            .iter()
            .map(|&(i, v)| w.get(i as usize).map_or(0.0, |wi| wi * v))
            .sum()
    }

    /// Information quantity J₀(μ) = −Σ μ[i] log μ[i], 0 log 0 = 0 (paper §3.5).
    pub fn entropy(&self) -> f64 {
        -self
            .entries
            .iter()
            .map(|&(_, v)| if v > 0.0 { v * v.ln() } else { 0.0 })
            .sum::<f64>()
    }

    /// A new μ shifting every index by `offset` (concatenating robots' μ's).
    pub fn shifted(&self, offset: usize) -> Mu {
        Mu {
            entries: self
                .entries
                .iter()
                .map(|&(i, v)| (i + offset as u32, v))
                .collect(),
        }
    }
}

/// Diversity Δ(μ, μ') = (a + b − c) / (√(a+c)·√(b+c)) where a, b, c count the
/// states visited by μ only, μ' only, and both (paper §3.4).
///
/// Two empty vectors have no states to compare; Δ is then 0.
///
/// ```
/// use swarm_ppl_shared::bvr::{delta, Mu};
/// let m = Mu::from_dense(&[0.5, 0.5, 0.0]);
/// assert_eq!(delta(&m, &m), -1.0);
/// ```
pub fn delta(mu: &Mu, other: &Mu) -> f64 {
    let (mut i, mut j) = (0, 0);
    let (mut a, mut b, mut c) = (0usize, 0usize, 0usize);
    let (x, y) = (&mu.entries, &other.entries);
    while i < x.len() && j < y.len() {
        match x[i].0.cmp(&y[j].0) {
            std::cmp::Ordering::Less => {
                a += 1;
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                b += 1;
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                c += 1;
                i += 1;
                j += 1;
            }
        }
    }
    a += x.len() - i;
    b += y.len() - j;
    // √((a+c)(b+c)) rather than √(a+c)·√(b+c): exact when a+c = b+c, so
    // Δ(μ, μ) is exactly −1 (Prop. 1).
    let denom = (((a + c) * (b + c)) as f64).sqrt();
    if denom == 0.0 {
        return 0.0;
    }
    (a as f64 + b as f64 - c as f64) / denom
}

/// E(μ) = min over the archive of Δ(μ, μ_u) (paper §3.4). An empty archive
/// gives +∞: everything is new.
pub fn novelty_min(mu: &Mu, archive: &[Mu]) -> f64 {
    archive
        .iter()
        .map(|m| delta(mu, m))
        .fold(f64::INFINITY, f64::min)
}

/// Novelty-Search's score: the mean Δ to the `k` nearest archived vectors
/// (the k smallest Δ; all of them when the archive is smaller). An empty
/// archive gives +∞.
pub fn novelty_knn(mu: &Mu, archive: &[Mu], k: usize) -> f64 {
    if archive.is_empty() {
        return f64::INFINITY;
    }
    let mut d: Vec<f64> = archive.iter().map(|m| delta(mu, m)).collect();
    d.sort_by(f64::total_cmp);
    let k = k.clamp(1, d.len());
    d[..k].iter().sum::<f64>() / k as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn creates_and_counts() {
        let mut t = StateTable::new(2, 0.45);
        let mut c = EpisodeCounts::new();
        for x in [[0.0, 0.0], [0.1, 0.0], [1.0, 1.0], [0.0, 0.0]] {
            t.observe(&x, &mut c);
        }
        assert_eq!(t.len(), 2);
        let mu = c.to_mu(4);
        assert_eq!(mu.entries, vec![(0, 0.75), (1, 0.25)]);
    }

    #[test]
    fn exactly_epsilon_blocks_creation_without_counting() {
        let mut t = StateTable::new(1, 0.5);
        let mut c = EpisodeCounts::new();
        t.observe(&[0.0], &mut c);
        t.observe(&[0.5], &mut c);
        assert_eq!(t.len(), 1);
        assert_eq!(c.to_mu(2).entries, vec![(0, 0.5)]);
    }

    #[test]
    fn cache_sees_states_added_by_other_lanes() {
        let mut t = StateTable::new(1, 0.45);
        let (mut a, mut b) = (EpisodeCounts::new(), EpisodeCounts::new());
        t.observe(&[0.0], &mut a);
        t.observe(&[0.3], &mut b); // matches state 0, no new state
        t.observe(&[0.7], &mut b); // new state 1 at 0.7
        t.observe(&[0.0], &mut a); // repeat: state 1 is 0.7 away, no hit
        t.observe(&[0.7], &mut a);
        t.observe(&[0.7], &mut a);
        assert_eq!(t.len(), 2);
        assert_eq!(a.to_mu(4).entries, vec![(0, 0.5), (1, 0.5)]);
    }

    #[test]
    fn delta_matches_definition() {
        let m = Mu::from_dense(&[0.1, 0.2, 0.0, 0.7]);
        let n = Mu::from_dense(&[0.0, 0.5, 0.5, 0.0]);
        // a = {0,3} = 2, b = {2} = 1, c = {1} = 1
        let expect = (2.0 + 1.0 - 1.0) / (3f64.sqrt() * 2f64.sqrt());
        assert!((delta(&m, &n) - expect).abs() < 1e-15);
        assert_eq!(delta(&m, &n), delta(&n, &m));
    }

    #[test]
    fn entropy_of_uniform() {
        let m = Mu::from_dense(&[0.25; 4]);
        assert!((m.entropy() - 4f64.ln()).abs() < 1e-12);
    }
}
