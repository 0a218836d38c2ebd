//! A ranking problem: items (sparse feature vectors) and the preference
//! pairs among them, the data of problem (P) of DESIGN §4.

use crate::bvr::Mu;
use crate::{Error, Result};
use std::cmp::Ordering;

/// One or more rankings of items, as the constraints of problem (P).
///
/// Pair `(p, o)` says item `p` is preferred to item `o`: the constraint
/// ⟨w, f\[p\] − f\[o\]⟩ ≥ 1 − ξ. Ties give no pair (DESIGN §4).
#[derive(Debug, Clone, PartialEq)]
pub struct RankProblem {
    /// The items' feature vectors; index 0 of a [`Mu`] is feature 1.
    pub features: Vec<Mu>,
    /// (preferred, other) pairs of indices into `features`.
    pub pairs: Vec<(usize, usize)>,
    /// Length of w (at least every feature's [`Mu::support_end`]).
    pub dims: usize,
    /// Number of rankings (qids); 1 for PPL's archive. It scales C under
    /// the `svmrank` convention.
    pub queries: usize,
}

impl Default for RankProblem {
    /// An empty single ranking (PPL's archive before the first call).
    fn default() -> Self {
        RankProblem {
            features: Vec::new(),
            pairs: Vec::new(),
            dims: 0,
            queries: 1,
        }
    }
}

impl RankProblem {
    /// An empty single ranking, the same as [`RankProblem::default`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Append `feature` to a single ranking (a total preorder) and one pair
    /// against every existing item it is not tied with;
    /// `compare_with_existing(k)` says how the new item compares with item
    /// `k`: `Greater` means the new item is preferred, `Equal` a tie (no
    /// pair). Pairs are appended after the existing ones, so a model of the
    /// problem before the push is a warm start for the problem after it.
    /// `dims` grows to cover the new feature. Returns the new item's index.
    ///
    /// ```
    /// use swarm_ppl_shared::bvr::Mu;
    /// use swarm_ppl_shared::rank::RankProblem;
    /// let mut p = RankProblem::new();
    /// let returns: [f64; 3] = [1.0, 3.0, 1.0];
    /// for (i, r) in returns.iter().enumerate() {
    ///     p.push_ranked(Mu::from_dense(&[i as f64, 1.0]), |k| r.total_cmp(&returns[k]));
    /// }
    /// assert_eq!(p.pairs, vec![(1, 0), (1, 2)]);
    /// assert_eq!(p.dims, 2);
    /// ```
    pub fn push_ranked(
        &mut self,
        feature: Mu,
        mut compare_with_existing: impl FnMut(usize) -> Ordering,
    ) -> usize {
        let new = self.features.len();
        for k in 0..new {
            match compare_with_existing(k) {
                Ordering::Greater => self.pairs.push((new, k)),
                Ordering::Less => self.pairs.push((k, new)),
                Ordering::Equal => {}
            }
        }
        self.dims = self.dims.max(feature.support_end());
        self.features.push(feature);
        new
    }

    /// Append one ranking: `items` are (feature, target) and a higher target
    /// is preferred, equal targets give no pair (SVM^rank's rule). Pairs are
    /// made in the order of [`RankProblem::push_ranked`]: each item against
    /// the earlier items of its ranking. The first ranking appended to an
    /// empty problem makes `queries` 1, each further one adds 1; an empty
    /// `items` changes nothing.
    pub fn push_query(&mut self, items: impl IntoIterator<Item = (Mu, f64)>) {
        let first = self.features.len();
        let mut targets = Vec::new();
        for (feature, target) in items {
            let new = self.features.len();
            for (k, &t) in targets.iter().enumerate() {
                match target.total_cmp(&t) {
                    Ordering::Greater => self.pairs.push((new, first + k)),
                    Ordering::Less => self.pairs.push((first + k, new)),
                    Ordering::Equal => {}
                }
            }
            targets.push(target);
            self.dims = self.dims.max(feature.support_end());
            self.features.push(feature);
        }
        if targets.is_empty() {
            return;
        }
        // An empty problem already counts its one (empty) ranking.
        self.queries = if first == 0 { 1 } else { self.queries + 1 };
    }

    /// Check what the solver relies on: pairs name existing items, every
    /// feature index is below `dims`, every value is finite.
    pub fn validate(&self) -> Result<()> {
        let n = self.features.len();
        if let Some((i, &(p, o))) = self
            .pairs
            .iter()
            .enumerate()
            .find(|(_, &(p, o))| p >= n || o >= n)
        {
            return Err(Error::input(format!(
                "pair {i} is ({p}, {o}), but there are only {n} items"
            ))
            .with_hint("pairs index into `features`, from 0"));
        }
        for (k, f) in self.features.iter().enumerate() {
            if let Some(&(i, v)) = f
                .entries
                .iter()
                .find(|&&(i, v)| i as usize >= self.dims || !v.is_finite())
            {
                let what = if v.is_finite() {
                    format!("has index {i}, past dims = {}", self.dims)
                } else {
                    format!("has the non-finite value {v} at index {i}")
                };
                return Err(Error::input(format!("item {k} {what}")).with_hint(
                    "set `dims` to at least every feature's support_end(), use finite values",
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn push_query_counts_rankings_and_pairs_within_them() {
        let mut p = RankProblem::new();
        p.push_query([(Mu::from_dense(&[1.0]), 2.0), (Mu::from_dense(&[0.5]), 1.0)]);
        assert_eq!(p.queries, 1);
        p.push_query([
            (Mu::from_dense(&[0.0, 1.0]), 1.0),
            (Mu::from_dense(&[1.0]), 1.0),
            (Mu::from_dense(&[2.0]), 3.0),
        ]);
        assert_eq!(p.queries, 2);
        assert_eq!(p.pairs, vec![(0, 1), (4, 2), (4, 3)]);
        assert_eq!(p.dims, 2);
    }

    #[test]
    fn validate_names_the_bad_pair_and_the_bad_item() {
        let mut p = RankProblem::new();
        p.push_ranked(Mu::from_dense(&[1.0]), |_| Ordering::Equal);
        p.pairs.push((0, 3));
        let e = p.validate().unwrap_err();
        assert!(e.message().contains("pair 0"), "{e}");
        p.pairs.clear();
        p.dims = 0;
        let e = p.validate().unwrap_err();
        assert!(e.message().contains("item 0"), "{e}");
    }
}
