//! Every distinct BvR of the 2-D RiverSwim (DESIGN §7: the paper's removed
//! figure), by depth-first search over the actions of the cells a
//! trajectory visits.
//!
//! A trajectory depends only on the actions of the cells it takes an action
//! in (p_0..p_{H−1}); the other cells' actions do not matter. The search
//! walks from the start and branches four ways the first time it takes an
//! action in a cell, and follows the assigned action when it comes back.
//! Each leaf is one *partial policy*, standing for the 4^(16 − visited)
//! full policies that agree with it; the leaves' counts sum to 4¹⁶, which
//! the tests check. Each leaf's μ is computed and deduplicated.

use super::grid::{self, Action, Cell, Policy, Trajectory, CELLS, MAX_HORIZON, START, STATES};
use crate::bvr::Mu;
use crate::expert::Outcome;
use crate::{Error, Result};
use serde::Serialize;
use std::collections::{HashMap, HashSet};

/// A BvR as at most [`CELLS`] (state, count) entries — a policy takes one
/// action per cell, so it visits at most one state per cell — packed as
/// `state << 8 | count`, sorted, padded with [`EMPTY`]. μ\[state\] = count / H.
pub type MuKey = [u16; CELLS];

/// Padding of a [`MuKey`].
pub const EMPTY: u16 = u16::MAX;

/// What [`enumerate`] reports (`swarm-ppl enumerate riverswim2d`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct EnumerationStats {
    /// The horizon H.
    pub horizon: usize,
    /// Number of deterministic policies, 4^16.
    pub policies_total: u64,
    /// Number of distinct BvR vectors μ.
    pub distinct_bvr: usize,
    /// Number of distinct cell sequences p_0..p_H (two policies that differ
    /// only in which wall they bump into have the same cells but different
    /// μ's, so this is at most `distinct_bvr`).
    pub distinct_trajectories: usize,
    /// Leaves of the search: partial policies (actions on visited cells).
    pub partial_policies: usize,
    /// Σ over leaves of the full policies each stands for; equals
    /// `policies_total` when the search covers every policy once.
    pub policies_covered: u64,
    /// Distinct BvRs optimal under definition A (t_arr = 6).
    pub optimal_a: usize,
    /// Distinct BvRs optimal under definition B (t_arr = 6, then stays).
    pub optimal_b: usize,
}

/// All distinct BvRs of the 2-D RiverSwim with what the expert sees of each,
/// in the (deterministic) order the search found them.
#[derive(Debug, Clone)]
pub struct BvrSpace {
    horizon: usize,
    keys: Vec<MuKey>,
    masks: Vec<u64>,
    arrivals: Vec<Option<u8>>,
    min_distances: Vec<u8>,
    optimal_a: Vec<bool>,
    optimal_b: Vec<bool>,
    index: HashMap<MuKey, u32>,
}

impl BvrSpace {
    /// The horizon H.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// Number of distinct BvRs.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// True when there is none (never: the search always finds one).
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// BvR `i`, packed.
    pub fn key(&self, i: usize) -> &MuKey {
        &self.keys[i]
    }

    /// BvR `i` as a [`Mu`] with canonical state indices.
    pub fn mu(&self, i: usize) -> Mu {
        key_to_mu(&self.keys[i], self.horizon)
    }

    /// The set of states BvR `i` visits, bit s = state s.
    pub fn mask(&self, i: usize) -> u64 {
        self.masks[i]
    }

    /// All visited-state masks, by BvR.
    pub fn masks(&self) -> &[u64] {
        &self.masks
    }

    /// What the expert sees of BvR `i` (DESIGN §7).
    pub fn outcome(&self, i: usize) -> Outcome {
        grid::outcome(
            self.arrivals[i].map(u32::from),
            u32::from(self.min_distances[i]),
            self.horizon,
        )
    }

    /// Optimal under definition A (t_arr = 6).
    pub fn optimal_a(&self, i: usize) -> bool {
        self.optimal_a[i]
    }

    /// Optimal under definition B (t_arr = 6 and stays until H).
    pub fn optimal_b(&self, i: usize) -> bool {
        self.optimal_b[i]
    }

    /// J(μ_i) = ⟨w, μ_i⟩; states past `w` weigh 0. Same sum, in the same
    /// order, as [`Mu::dot`].
    pub fn dot(&self, i: usize, w: &[f64]) -> f64 {
        let h = self.horizon as f64;
        let mut sum = 0.0;
        for &e in self.keys[i].iter().take_while(|&&e| e != EMPTY) {
            let (s, n) = unpack(e);
            sum += w.get(s).map_or(0.0, |ws| ws * (f64::from(n) / h));
        }
        sum
    }

    /// The index of `policy`'s BvR.
    pub fn find_policy(&self, policy: &Policy) -> Option<usize> {
        let t = Trajectory::of_policy(policy, self.horizon);
        let mut counts = [0u8; STATES];
        for (&c, &a) in t.cells.iter().zip(&t.actions) {
            counts[grid::state_index(c, a)] += 1;
        }
        self.index.get(&pack(&counts)).map(|&i| i as usize)
    }
}

/// Δ(μ, μ') from the visited-state sets alone (Δ only counts states).
/// The same arithmetic as [`crate::bvr::delta`], so the values are
/// identical bit for bit (tested).
pub fn delta_masks(m: u64, other: u64) -> f64 {
    let c = (m & other).count_ones() as usize;
    let a = (m & !other).count_ones() as usize;
    let b = (other & !m).count_ones() as usize;
    let denom = (((a + c) * (b + c)) as f64).sqrt();
    if denom == 0.0 {
        return 0.0;
    }
    (a as f64 + b as f64 - c as f64) / denom
}

fn unpack(e: u16) -> (usize, u8) {
    ((e >> 8) as usize, (e & 0xFF) as u8)
}

/// Pack per-state counts (at most [`CELLS`] nonzero) into a [`MuKey`].
fn pack(counts: &[u8; STATES]) -> MuKey {
    let mut key = [EMPTY; CELLS];
    let mut k = 0;
    for (s, &n) in counts.iter().enumerate() {
        if n > 0 {
            key[k] = (s as u16) << 8 | u16::from(n);
            k += 1;
        }
    }
    key
}

fn key_to_mu(key: &MuKey, horizon: usize) -> Mu {
    let h = horizon as f64;
    Mu {
        entries: key
            .iter()
            .take_while(|&&e| e != EMPTY)
            .map(|&e| {
                let (s, n) = unpack(e);
                (s as u32, f64::from(n) / h)
            })
            .collect(),
    }
}

fn mask_of(key: &MuKey) -> u64 {
    key.iter()
        .take_while(|&&e| e != EMPTY)
        .fold(0u64, |m, &e| m | 1u64 << unpack(e).0)
}

/// The search's mutable state along the current branch.
struct Search {
    horizon: usize,
    /// Action assigned to each cell on this branch, if any.
    assigned: [Option<Action>; CELLS],
    /// Cells that have an action assigned.
    assigned_cells: usize,
    counts: [u8; STATES],
    /// p_0..p_h of the branch.
    cells: Vec<Cell>,
    space: BvrSpace,
    trajectories: HashSet<Vec<u8>>,
    partial_policies: usize,
    policies_covered: u64,
}

impl Search {
    fn walk(&mut self, h: usize) {
        let cell = self.cells[h];
        if h == self.horizon {
            self.leaf();
            return;
        }
        match self.assigned[cell.index()] {
            Some(a) => self.take(h, cell, a),
            None => {
                self.assigned_cells += 1;
                for a in Action::ALL {
                    self.assigned[cell.index()] = Some(a);
                    self.take(h, cell, a);
                }
                self.assigned[cell.index()] = None;
                self.assigned_cells -= 1;
            }
        }
    }

    fn take(&mut self, h: usize, cell: Cell, a: Action) {
        let s = grid::state_index(cell, a);
        self.counts[s] += 1;
        self.cells.push(a.apply(cell));
        self.walk(h + 1);
        self.cells.pop();
        self.counts[s] -= 1;
    }

    fn leaf(&mut self) {
        self.partial_policies += 1;
        self.policies_covered += 4u64.pow((CELLS - self.assigned_cells) as u32);
        self.trajectories
            .insert(self.cells.iter().map(|c| c.index() as u8).collect());
        let key = pack(&self.counts);
        let space = &mut self.space;
        if space.index.contains_key(&key) {
            return;
        }
        space.index.insert(key, space.keys.len() as u32);
        let arrival = grid::arrival(&self.cells);
        let optimal_a = arrival == Some(grid::EARLIEST_ARRIVAL);
        space.keys.push(key);
        space.masks.push(mask_of(&key));
        space.arrivals.push(arrival.map(|t| t as u8));
        space
            .min_distances
            .push(grid::min_distance(&self.cells) as u8);
        space.optimal_a.push(optimal_a);
        space.optimal_b.push(
            optimal_a
                && self.cells[grid::EARLIEST_ARRIVAL as usize..]
                    .iter()
                    .all(|&c| c == grid::GOAL),
        );
    }
}

/// Enumerate every distinct BvR of the 2-D RiverSwim with horizon
/// `horizon` (1..=[`MAX_HORIZON`]).
pub fn enumerate(horizon: usize) -> Result<(BvrSpace, EnumerationStats)> {
    if !(1..=MAX_HORIZON).contains(&horizon) {
        return Err(
            Error::input(format!("horizon {horizon} is outside 1..={MAX_HORIZON}"))
                .with_hint("the 2-D RiverSwim's horizon is 16 (DESIGN §7)"),
        );
    }
    let mut search = Search {
        horizon,
        assigned: [None; CELLS],
        assigned_cells: 0,
        counts: [0; STATES],
        cells: vec![START],
        space: BvrSpace {
            horizon,
            keys: Vec::new(),
            masks: Vec::new(),
            arrivals: Vec::new(),
            min_distances: Vec::new(),
            optimal_a: Vec::new(),
            optimal_b: Vec::new(),
            index: HashMap::new(),
        },
        trajectories: HashSet::new(),
        partial_policies: 0,
        policies_covered: 0,
    };
    search.walk(0);
    let space = search.space;
    let stats = EnumerationStats {
        horizon,
        policies_total: 4u64.pow(CELLS as u32),
        distinct_bvr: space.len(),
        distinct_trajectories: search.trajectories.len(),
        partial_policies: search.partial_policies,
        policies_covered: search.policies_covered,
        optimal_a: space.optimal_a.iter().filter(|&&o| o).count(),
        optimal_b: space.optimal_b.iter().filter(|&&o| o).count(),
    };
    Ok((space, stats))
}
