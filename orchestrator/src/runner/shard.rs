//! `sweep --shard I/N`: which (algorithm, run) pairs shard I of N makes.
//!
//! A cluster runs one sweep as N independent jobs (a Slurm array, GNU
//! parallel, …), each told only its index. Of a sweep of A algorithms, the
//! one at rank p (in `Algorithm::ALL`'s order) starts at shard
//! o_p = ⌊p·N/A⌋ and deals its runs out from there: run r goes to shard
//! (r + o_p) mod N. So:
//! - a share is a function of the pair list alone: any shard can be re-run
//!   by itself and makes exactly the same pairs, and the order of
//!   `--algorithms` does not matter;
//! - shards 0..N together make every pair once;
//! - each algorithm's runs are spread evenly (per algorithm, shard sizes
//!   differ by at most one), so a cheap and an expensive algorithm do not
//!   pile up on one shard; the evenly spaced starts keep the totals within
//!   one as well;
//! - raising `--runs` only adds pairs: no pair changes shard (`runs` is not
//!   an input), so a sweep extended shard by shard stays mergeable.

use std::fmt;
use std::str::FromStr;
use swarm_ppl_shared::ppl::Algorithm;

/// One of `count` deterministic shares of a sweep's (algorithm, run) pairs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

/// Why a `--shard` value was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardError {
    /// Not of the form `I/N` with two unsigned integers.
    Syntax,
    /// `N` is 0.
    NoShards,
    /// `I` is not below `N`.
    IndexOutOfRange {
        /// The index given.
        index: usize,
        /// The shard count given.
        count: usize,
    },
}

impl fmt::Display for ShardError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShardError::Syntax => write!(
                f,
                "expected I/N, shard I (counted from 0) of N, e.g. --shard 0/4"
            ),
            ShardError::NoShards => write!(f, "N must be at least 1 (e.g. --shard 0/1)"),
            ShardError::IndexOutOfRange { index, count } => write!(
                f,
                "shard {index} of {count} does not exist: I counts from 0 to N-1 = {} \
                 (a Slurm array --array=0-{} gives these)",
                count - 1,
                count - 1
            ),
        }
    }
}

impl std::error::Error for ShardError {}

impl Shard {
    /// The whole sweep: one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`.
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 {
            return Err(ShardError::NoShards);
        }
        if index >= count {
            return Err(ShardError::IndexOutOfRange { index, count });
        }
        Ok(Shard { index, count })
    }

    /// This shard's index, from 0.
    pub fn index(self) -> usize {
        self.index
    }

    /// How many shards the sweep is split into.
    pub fn count(self) -> usize {
        self.count
    }

    /// Does this shard make run `run` of `algorithm`, in a sweep of
    /// `algorithms` (in any order; repeats count once)?
    pub fn owns(self, algorithms: &[Algorithm], algorithm: Algorithm, run: usize) -> bool {
        let position = |a: Algorithm| {
            Algorithm::ALL
                .iter()
                .position(|&b| b == a)
                .expect("Algorithm::ALL lists every algorithm")
        };
        let mut present = [false; Algorithm::ALL.len()];
        for &a in algorithms.iter().chain([&algorithm]) {
            present[position(a)] = true;
        }
        let swept = present.iter().filter(|&&p| p).count();
        let rank = present[..position(algorithm)]
            .iter()
            .filter(|&&p| p)
            .count();
        let start = rank * self.count / swept;
        (run % self.count + start) % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Shard, ShardError> {
        let (i, n) = s.trim().split_once('/').ok_or(ShardError::Syntax)?;
        let parse = |t: &str| t.trim().parse::<usize>().map_err(|_| ShardError::Syntax);
        Shard::new(parse(i)?, parse(n)?)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pairs(algorithms: &[Algorithm], runs: usize) -> Vec<(Algorithm, usize)> {
        algorithms
            .iter()
            .flat_map(|&a| (0..runs).map(move |r| (a, r)))
            .collect()
    }

    /// Shard of each pair of the sweep, by pair.
    fn owners(algorithms: &[Algorithm], runs: usize, count: usize) -> Vec<Vec<usize>> {
        pairs(algorithms, runs)
            .into_iter()
            .map(|(a, r)| {
                (0..count)
                    .filter(|&i| Shard::new(i, count).unwrap().owns(algorithms, a, r))
                    .collect()
            })
            .collect()
    }

    fn spread(sizes: &[usize]) -> usize {
        sizes.iter().max().unwrap() - sizes.iter().min().unwrap()
    }

    fn algorithm_subset() -> impl Strategy<Value = Vec<Algorithm>> {
        proptest::sample::subsequence(Algorithm::ALL.to_vec(), 1..=Algorithm::ALL.len())
    }

    proptest! {
        #[test]
        fn shards_partition_the_pair_list(
            algorithms in algorithm_subset(),
            runs in 0usize..60,
            count in 1usize..50,
        ) {
            // Every pair is made by exactly one shard: union = list, disjoint.
            for owner in owners(&algorithms, runs, count) {
                prop_assert_eq!(owner.len(), 1);
            }
        }

        #[test]
        fn algorithms_and_totals_are_spread_evenly(
            algorithms in algorithm_subset(),
            runs in 0usize..60,
            count in 1usize..50,
        ) {
            let owner = owners(&algorithms, runs, count);
            let mut totals = vec![0; count];
            for (k, &a) in algorithms.iter().enumerate() {
                let mut sizes = vec![0; count];
                for o in &owner[k * runs..(k + 1) * runs] {
                    sizes[o[0]] += 1;
                    totals[o[0]] += 1;
                }
                prop_assert!(spread(&sizes) <= 1, "{a}: {sizes:?}");
            }
            prop_assert!(spread(&totals) <= 1, "{totals:?}");
        }

        #[test]
        fn the_order_of_algorithms_does_not_matter(
            algorithms in algorithm_subset().prop_shuffle(),
            runs in 0usize..30,
            count in 1usize..20,
        ) {
            let mut sorted = algorithms.clone();
            sorted.sort_by_key(|a| Algorithm::ALL.iter().position(|b| b == a));
            for (a, r) in pairs(&algorithms, runs) {
                for i in 0..count {
                    let shard = Shard::new(i, count).unwrap();
                    prop_assert_eq!(shard.owns(&algorithms, a, r), shard.owns(&sorted, a, r));
                }
            }
        }

        #[test]
        fn parse_and_display_round_trip(index in 0usize..1000, extra in 1usize..1000) {
            let shard = Shard::new(index, index + extra).unwrap();
            prop_assert_eq!(shard.to_string().parse::<Shard>(), Ok(shard));
        }
    }

    #[test]
    fn bad_values_are_refused_with_their_kind() {
        assert_eq!(
            "3/3".parse::<Shard>(),
            Err(ShardError::IndexOutOfRange { index: 3, count: 3 })
        );
        assert_eq!("0/0".parse::<Shard>(), Err(ShardError::NoShards));
        for bad in ["", "3", "1/", "/2", "a/b", "-1/3", "1/2/3", "1.5/3"] {
            assert_eq!(bad.parse::<Shard>(), Err(ShardError::Syntax), "{bad:?}");
        }
        assert_eq!(" 2 / 5 ".parse::<Shard>(), Ok(Shard::new(2, 5).unwrap()));
        assert_eq!("0/1".parse::<Shard>(), Ok(Shard::WHOLE));
    }

    #[test]
    fn three_algorithms_four_runs_three_shards_split_four_each() {
        let algorithms = [Algorithm::PplBvr, Algorithm::Novelty, Algorithm::PplParam];
        let mut sizes = [0; 3];
        for owner in owners(&algorithms, 4, 3) {
            sizes[owner[0]] += 1;
        }
        assert_eq!(sizes, [4, 4, 4]);
    }
}
