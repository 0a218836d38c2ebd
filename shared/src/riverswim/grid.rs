//! The 2-D RiverSwim grid world (DESIGN §7, paper §4.2): cells, actions,
//! policies, trajectories, what the expert sees of them, and their BvR.
//!
//! The robot observes cell p_h, takes a_h = π(p_h), moves to p_{h+1}; a
//! move into a wall stays put. The sensori-motor vector is
//! x_h = (column, row, a_h) for h = 0..H−1, and the BvR is DESIGN §3's
//! ε-clustering of those vectors. With integer coordinates and ε < 1 two
//! different triples are at L∞ distance ≥ 1 > ε, so every distinct
//! (column, row, action) triple is its own state and only an identical
//! triple counts for it: μ is the histogram of the triples, up to the order
//! in which a [`StateTable`] discovers them. [`canonical_table`] fixes that
//! order once (state index = [`state_index`]), which [`Trajectory::canonical_mu`]
//! computes without scanning a table; the tests check both agree with a
//! fresh table for any discovery order.

use crate::bvr::{EpisodeCounts, Mu, StateTable, DEFAULT_EPSILON};
use crate::expert::Outcome;

/// Cells per side of the grid (DESIGN §7: 4×4).
pub const SIDE: u8 = 4;

/// Number of cells, SIDE² (DESIGN §7: 16).
pub const CELLS: usize = (SIDE as usize) * (SIDE as usize);

/// Number of actions: up, down, left, right (DESIGN §7).
pub const ACTIONS: usize = 4;

/// Number of sensori-motor states: one per (cell, action) triple.
pub const STATES: usize = CELLS * ACTIONS;

/// The horizon H (DESIGN §7: 16).
pub const HORIZON: usize = 16;

/// The largest horizon accepted: visit counts are stored in a byte.
pub const MAX_HORIZON: usize = u8::MAX as usize;

/// Start cell, lower left (DESIGN §7: (0, 0)).
pub const START: Cell = Cell { col: 0, row: 0 };

/// Goal cell, upper right (DESIGN §7: (3, 3)).
pub const GOAL: Cell = Cell {
    col: SIDE - 1,
    row: SIDE - 1,
};

/// ε of the clustering (DESIGN §3 and §7: 0.45).
pub const EPSILON: f64 = DEFAULT_EPSILON;

/// The earliest possible arrival, the Manhattan distance from start to goal
/// (6): optimality definition A of DESIGN §7 is t_arr = this.
pub const EARLIEST_ARRIVAL: u32 = START.manhattan(GOAL);

// Every distinct (column, row, action) triple is its own state only when two
// integer vectors at L∞ distance 1 are farther apart than ε.
const _: () = assert!(EPSILON < 1.0);

/// A cell of the grid, (column, row), row 0 at the bottom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Cell {
    /// Column, 0 = left.
    pub col: u8,
    /// Row, 0 = bottom.
    pub row: u8,
}

impl Cell {
    /// Index row·SIDE + column, in 0..CELLS.
    pub const fn index(self) -> usize {
        self.row as usize * SIDE as usize + self.col as usize
    }

    /// The cell of index `i` (row·SIDE + column); `i` must be < CELLS.
    pub const fn from_index(i: usize) -> Cell {
        Cell {
            col: (i % SIDE as usize) as u8,
            row: (i / SIDE as usize) as u8,
        }
    }

    /// Manhattan distance to `other`.
    pub const fn manhattan(self, other: Cell) -> u32 {
        (self.col.abs_diff(other.col) + self.row.abs_diff(other.row)) as u32
    }
}

/// The four moves, numbered as in DESIGN §7 (the motor value of x_h) by
/// their order here: Up 0, Down 1, Left 2, Right 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Action {
    /// Row + 1.
    Up,
    /// Row − 1.
    Down,
    /// Column − 1.
    Left,
    /// Column + 1.
    Right,
}

impl Action {
    /// All actions, by index.
    pub const ALL: [Action; ACTIONS] = [Action::Up, Action::Down, Action::Left, Action::Right];

    /// The action of index `i` (0..4).
    pub fn from_index(i: usize) -> Option<Action> {
        Self::ALL.get(i).copied()
    }

    /// The index 0..4, the motor value.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Where this move leads from `cell`; into a wall it stays put.
    pub const fn apply(self, cell: Cell) -> Cell {
        let Cell { col, row } = cell;
        match self {
            Action::Up if row + 1 < SIDE => Cell { col, row: row + 1 },
            Action::Down if row > 0 => Cell { col, row: row - 1 },
            Action::Left if col > 0 => Cell { col: col - 1, row },
            Action::Right if col + 1 < SIDE => Cell { col: col + 1, row },
            _ => cell,
        }
    }
}

/// Index of the sensori-motor state (cell, action) in the canonical order
/// of [`canonical_table`]: cell index · ACTIONS + action.
pub const fn state_index(cell: Cell, action: Action) -> usize {
    cell.index() * ACTIONS + action.index()
}

/// The sensori-motor vector x = (column, row, action) (DESIGN §7).
pub fn sensorimotor(cell: Cell, action: Action) -> [f64; 3] {
    [
        f64::from(cell.col),
        f64::from(cell.row),
        action.index() as f64,
    ]
}

/// A deterministic policy: one action per cell (4¹⁶ of them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Policy {
    /// The action taken in each cell, by [`Cell::index`].
    pub actions: [Action; CELLS],
}

impl Policy {
    /// A uniformly random policy: each cell's action uniform over the four.
    pub fn random(rng: &mut impl rand::Rng) -> Policy {
        let mut actions = [Action::Up; CELLS];
        for a in &mut actions {
            *a = Action::ALL[rng.random_range(0..ACTIONS)];
        }
        Policy { actions }
    }

    /// The action in `cell`.
    pub fn action(&self, cell: Cell) -> Action {
        self.actions[cell.index()]
    }
}

/// One episode: cells p_0..p_H and actions a_0..a_{H−1}.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Trajectory {
    /// p_0..p_H (H + 1 cells, p_0 = [`START`]).
    pub cells: Vec<Cell>,
    /// a_0..a_{H−1}, a_h taken in p_h.
    pub actions: Vec<Action>,
}

impl Trajectory {
    /// Run `policy` from [`START`] for `horizon` steps.
    pub fn of_policy(policy: &Policy, horizon: usize) -> Trajectory {
        let mut cells = Vec::with_capacity(horizon + 1);
        let mut actions = Vec::with_capacity(horizon);
        let mut cell = START;
        cells.push(cell);
        for _ in 0..horizon {
            let a = policy.action(cell);
            cell = a.apply(cell);
            actions.push(a);
            cells.push(cell);
        }
        Trajectory { cells, actions }
    }

    /// The horizon H: number of actions taken.
    pub fn horizon(&self) -> usize {
        self.actions.len()
    }

    /// t_arr: the first h ∈ 1..=H with p_h = goal (DESIGN §7).
    pub fn arrival(&self) -> Option<u32> {
        arrival(&self.cells)
    }

    /// d_min: the minimum Manhattan distance to the goal over p_0..p_H.
    pub fn min_distance(&self) -> u32 {
        min_distance(&self.cells)
    }

    /// What the expert sees (DESIGN §7): arrival, else the closest approach.
    pub fn outcome(&self) -> Outcome {
        outcome(self.arrival(), self.min_distance(), self.horizon())
    }

    /// Optimal under definition A: earliest possible arrival (t_arr = 6).
    pub fn optimal_a(&self) -> bool {
        self.arrival() == Some(EARLIEST_ARRIVAL)
    }

    /// Optimal under definition B: earliest arrival and at the goal at
    /// every step after, up to p_H.
    pub fn optimal_b(&self) -> bool {
        self.optimal_a()
            && self.cells[EARLIEST_ARRIVAL as usize..]
                .iter()
                .all(|&c| c == GOAL)
    }

    /// The BvR under [`canonical_table`]'s state indices, without a table
    /// scan (see the module doc for why this is exact).
    pub fn canonical_mu(&self) -> Mu {
        let mut counts = [0u32; STATES];
        for (&cell, &a) in self.cells.iter().zip(&self.actions) {
            counts[state_index(cell, a)] += 1;
        }
        let h = self.horizon() as f64;
        Mu::from_entries(
            counts
                .iter()
                .enumerate()
                .map(|(i, &n)| (i as u32, f64::from(n) / h))
                .collect(),
        )
    }

    /// The BvR by DESIGN §3's ε-clustering: every x_h is observed in `table`
    /// (which grows as needed), μ\[i\] = #{h : ‖x_h − s_i‖∞ < ε} / H.
    pub fn mu_by_clustering(&self, table: &mut StateTable) -> Mu {
        let mut counts = EpisodeCounts::new();
        for (&cell, &a) in self.cells.iter().zip(&self.actions) {
            table.observe(&sensorimotor(cell, a), &mut counts);
        }
        counts.to_mu(self.horizon())
    }
}

/// First h ∈ 1.. with `cells[h]` = goal.
pub(crate) fn arrival(cells: &[Cell]) -> Option<u32> {
    cells
        .iter()
        .skip(1)
        .position(|&c| c == GOAL)
        .map(|i| i as u32 + 1)
}

/// Minimum Manhattan distance to the goal over `cells`.
pub(crate) fn min_distance(cells: &[Cell]) -> u32 {
    cells
        .iter()
        .map(|c| c.manhattan(GOAL))
        .min()
        .unwrap_or(u32::MAX)
}

/// The expert's view of an episode of `horizon` steps.
pub(crate) fn outcome(arrival: Option<u32>, min_distance: u32, horizon: usize) -> Outcome {
    Outcome::Reach {
        arrival,
        min_distance: if arrival.is_some() {
            0.0
        } else {
            f64::from(min_distance)
        },
        horizon: horizon as u32,
        myopic: None,
    }
}

/// A [`StateTable`] (ε = [`EPSILON`]) holding all [`STATES`] triples in the
/// order of [`state_index`]: μ's computed against it by
/// [`Trajectory::mu_by_clustering`] have canonical indices, and it never
/// grows, because every possible x is already a state.
pub fn canonical_table() -> StateTable {
    let mut table = StateTable::new(3, EPSILON);
    let mut counts = EpisodeCounts::new();
    for i in 0..CELLS {
        for a in Action::ALL {
            table.observe(&sensorimotor(Cell::from_index(i), a), &mut counts);
        }
    }
    debug_assert_eq!(table.len(), STATES);
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actions_are_numbered_as_in_the_design() {
        let numbered = [
            (Action::Up, 0),
            (Action::Down, 1),
            (Action::Left, 2),
            (Action::Right, 3),
        ];
        for (a, i) in numbered {
            assert_eq!(
                (a.index(), Action::ALL[i], Action::from_index(i)),
                (i, a, Some(a))
            );
        }
    }

    #[test]
    fn moves_and_walls() {
        assert_eq!(Action::Up.apply(START), Cell { col: 0, row: 1 });
        assert_eq!(Action::Down.apply(START), START);
        assert_eq!(Action::Left.apply(START), START);
        assert_eq!(Action::Right.apply(START), Cell { col: 1, row: 0 });
        assert_eq!(Action::Up.apply(GOAL), GOAL);
        assert_eq!(Action::Right.apply(GOAL), GOAL);
        assert_eq!(Action::Down.apply(GOAL), Cell { col: 3, row: 2 });
        assert_eq!(EARLIEST_ARRIVAL, 6);
    }

    #[test]
    fn staircase_is_optimal_under_both_definitions() {
        let mut actions = [Action::Up; CELLS];
        for row in 0..SIDE {
            for col in 0..SIDE {
                // Right on even diagonals, up on odd: a staircase to the goal.
                actions[Cell { col, row }.index()] = if (col + row) % 2 == 0 {
                    Action::Right
                } else {
                    Action::Up
                };
            }
        }
        actions[GOAL.index()] = Action::Right;
        let t = Trajectory::of_policy(&Policy { actions }, HORIZON);
        assert_eq!(t.arrival(), Some(6));
        assert!(t.optimal_a() && t.optimal_b());
        assert_eq!(t.outcome().true_return(), 10.0);
        actions[GOAL.index()] = Action::Down;
        let t = Trajectory::of_policy(&Policy { actions }, HORIZON);
        assert!(t.optimal_a() && !t.optimal_b());
    }

    #[test]
    fn never_arriving_returns_minus_closest_distance() {
        let p = Policy {
            actions: [Action::Left; CELLS],
        };
        let t = Trajectory::of_policy(&p, HORIZON);
        assert_eq!(t.arrival(), None);
        assert_eq!(t.min_distance(), 6);
        assert_eq!(t.outcome().true_return(), -6.0);
        assert_eq!(t.canonical_mu().entries, vec![(2, 1.0)]);
    }
}
