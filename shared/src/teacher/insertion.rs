//! The insertion protocol's state: the archive's current order, as tiers
//! of demonstrations the expert found about the same, best tier first.

use std::cmp::Ordering;

/// What binary insertion found out about a new demonstration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Placement {
    /// A tier of its own, before tier `at` (tiers `at..` are worse).
    NewTier {
        /// Its position among the tiers.
        at: usize,
    },
    /// About the same as tier `tier`: it joins it.
    Join {
        /// The tier it joins.
        tier: usize,
    },
    /// Skipped: it is better than tiers `hi..` and worse than tiers `..lo`
    /// by the answers given; it stays out of the order.
    Unranked {
        /// Tiers before `lo` are known better.
        lo: usize,
        /// Tiers from `hi` on are known worse.
        hi: usize,
    },
}

/// The archive's order: `tiers[0]` is the best tier; each tier lists
/// archive indices in call order. Skipped demonstrations are in no tier.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct Ranking {
    tiers: Vec<Vec<usize>>,
}

impl Ranking {
    /// Number of tiers.
    pub(crate) fn tiers(&self) -> usize {
        self.tiers.len()
    }

    /// The demonstration that stands for tier `t` in a comparison: its
    /// earliest member.
    pub(crate) fn representative(&self, t: usize) -> usize {
        self.tiers[t][0]
    }

    /// The best demonstration: the earliest of the best tier.
    pub(crate) fn best(&self) -> Option<usize> {
        self.tiers.first().map(|t| t[0])
    }

    /// The tier of each of the first `n` archive indices (None: unranked).
    fn tier_of(&self, n: usize) -> Vec<Option<usize>> {
        let mut of = vec![None; n];
        for (t, members) in self.tiers.iter().enumerate() {
            for &i in members {
                of[i] = Some(t);
            }
        }
        of
    }

    /// How the new demonstration (archive index `n`) compares with each of
    /// the `n` archived ones once placed: `Greater` when it is better,
    /// `Equal` for a tie or when the order does not say.
    pub(crate) fn verdict(&self, n: usize, placement: Placement) -> Vec<Ordering> {
        self.tier_of(n)
            .into_iter()
            .map(|tier| match (tier, placement) {
                (None, _) => Ordering::Equal,
                (Some(j), Placement::NewTier { at }) => {
                    if j < at {
                        Ordering::Less
                    } else {
                        Ordering::Greater
                    }
                }
                (Some(j), Placement::Join { tier }) => j.cmp(&tier),
                (Some(j), Placement::Unranked { lo, hi }) => {
                    if j < lo {
                        Ordering::Less
                    } else if j >= hi {
                        Ordering::Greater
                    } else {
                        Ordering::Equal
                    }
                }
            })
            .collect()
    }

    /// Put archive index `n` where `placement` says.
    pub(crate) fn place(&mut self, n: usize, placement: Placement) {
        match placement {
            Placement::NewTier { at } => self.tiers.insert(at, vec![n]),
            Placement::Join { tier } => self.tiers[tier].push(n),
            Placement::Unranked { .. } => {}
        }
    }
}
