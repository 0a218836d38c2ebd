//! BvR vectors μ and what is computed from them: Δ, novelty, entropy
//! (DESIGN §3, paper §3.4–3.5).

use serde::{Deserialize, Serialize};

/// A BvR vector μ, sparse: (state index, fraction of the H steps), sorted
/// by index, zero elsewhere (zero padding of DESIGN §3 is implicit).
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

    /// Information quantity J₀(μ) = −Σ μ\[i\] log μ\[i\], 0 log 0 = 0 (paper §3.5).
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
    // √((a+c)(b+c)) rather than √(a+c)·√(b+c): the product is exact, so
    // Δ(μ, μ) = −c/√(c²) is exactly −1 (√3·√3 is not 3 in floating point).
    let denom = ((a + c) as f64 * (b + c) as f64).sqrt();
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
