//! A conservative index for the box query of the ε-clustering: which states
//! can lie within ε of x in *every* coordinate (the L∞ ball is a box)?
//!
//! Each axis is cut into cells of width ε/[`CELLS_PER_EPSILON`]. For every
//! cell c an axis keeps a *prefix bitset* over the states: those whose cell
//! is below c. The states whose cell lies in [lo, hi] are then
//! `prefix[hi + 1] & !prefix[lo]`, two words per axis per 64 states, and
//! ANDing the axes leaves the candidates; the query stops early when no
//! candidate is left. Candidates get the exact distance test, so the index
//! only ever decides what *not* to look at.
//!
//! It never drops a state the exact test would accept: the cell map is
//! monotone (v·(1/width), clamped, truncated), and the query box is ε
//! widened by a relative [`MARGIN`] far above the rounding of x ± ε. States with a
//! non-finite coordinate stay out of the bitsets and are always tested.
//! Everything is a function of the states in creation order, so results
//! depend on the input sequence only.

use std::fmt;

/// Cells per ε along each axis. Finer cells make the candidates closer to
/// the exact box at the cost of memory and insertion time; a query costs
/// the same. Chosen by the `bvr` bench.
const CELLS_PER_EPSILON: f64 = 8.0;
/// Most cells one axis may span: a wider-ranging coordinate gets wider
/// cells (it prunes less but costs bounded memory).
const MAX_CELLS: i64 = 1024;
/// Cells added beyond the extremes when an axis is refitted (at least; a
/// quarter of the span when that is more), so that a range creeping
/// outwards does not refit at every new state.
const GROWTH_SLACK: i64 = 4;
/// Cell positions v/width are clamped to ±this (still monotone, and no
/// overflow), then shifted by it to be non-negative.
const CELL_LIMIT: f64 = (1u64 << 40) as f64;
/// Relative widening of the query box, ≫ the rounding error of x ± ε.
const MARGIN: f64 = 1e-9;
/// ε outside this range (relative to which the grid's arithmetic would
/// under- or overflow) disables the index: the table scans linearly.
const EPSILON_RANGE: (f64, f64) = (1e-150, 1e150);

/// The exact test of one state: `Some(true)` closer than ε (counted),
/// `Some(false)` at exactly ε (blocks creation), `None` farther.
///
/// The distance is max |x_k − s_k| with NaN differences ignored (as
/// `f64::max` does); the motors (last components) are compared first as
/// they reject most states.
#[inline]
pub(super) fn test_state(x: &[f64], s: &[f64], eps: f64) -> Option<bool> {
    let mut dist = 0.0f64;
    for (a, b) in x.iter().zip(s).rev() {
        let d = (a - b).abs();
        if d > eps {
            return None;
        }
        dist = dist.max(d);
    }
    Some(dist < eps)
}

/// One coordinate's cells: cell numbers `first ..= first + cells − 1`,
/// stored at `offset ..= offset + cells` of every block (column 0 of an
/// axis is always empty: the states below its first cell).
#[derive(Clone, Debug)]
struct Axis {
    /// Cells are counted from here (the middle of the values at the last
    /// fit), so that coordinates far from 0 keep their resolution.
    origin: f64,
    inv_width: f64,
    first: i64,
    cells: usize,
    offset: usize,
}

impl Axis {
    /// The cell of `v`: ⌊(v − origin)/width⌋ up to rounding, shifted to be
    /// ≥ 0. Only monotonicity in `v` matters, so the shift by [`CELL_LIMIT`]
    /// lets a plain truncating conversion stand in for `floor` (a libm call
    /// on baseline x86-64).
    #[inline]
    fn cell(&self, v: f64) -> i64 {
        (((v - self.origin) * self.inv_width).clamp(-CELL_LIMIT, CELL_LIMIT) + CELL_LIMIT) as i64
    }

    /// Cells for `values` (finite), with slack either side so that a range
    /// creeping outwards does not refit at every new state, and at most
    /// [`MAX_CELLS`] of them: a wider range gets wider cells.
    fn fit(&mut self, values: impl Iterator<Item = f64>) {
        let (min, max) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if min > max {
            // No values yet: an empty axis.
            self.first = 0;
            self.cells = 0;
            return;
        }
        // Halved, the extent cannot overflow.
        let half_extent = max / 2.0 - min / 2.0;
        self.origin = min / 2.0 + max / 2.0;
        let most = (MAX_CELLS / 2) as f64;
        if half_extent * self.inv_width > most / 2.0 {
            self.inv_width = most / 2.0 / half_extent;
        }
        // The cell map is monotone, so the extremes' cells bound all cells.
        let (lo, hi) = (self.cell(min), self.cell(max));
        let slack = GROWTH_SLACK.max((hi - lo) / 4);
        self.first = lo - slack;
        self.cells = (hi - lo + 2 * slack + 1) as usize;
    }

    /// Column of `v` within a block, if the axis has a cell for it.
    #[inline]
    fn column(&self, v: f64) -> Option<usize> {
        let c = self.cell(v) - self.first;
        (0..self.cells as i64)
            .contains(&c)
            .then(|| self.offset + c as usize + 1)
    }

    /// Columns (lo, hi) such that `prefix[hi] & !prefix[lo]` holds the states
    /// whose cell may hold a coordinate within ε of `v`; `None` when no cell
    /// of the axis can.
    #[inline]
    fn range(&self, v: f64, eps: f64) -> Option<(usize, usize)> {
        let m = MARGIN * (v.abs() + eps);
        let lo = (self.cell(v - eps - m) - self.first).max(0);
        let hi = (self.cell(v + eps + m) - self.first).min(self.cells as i64 - 1);
        (lo <= hi).then(|| (self.offset + lo as usize, self.offset + hi as usize + 1))
    }
}

/// The box index over a table's states.
#[derive(Clone)]
pub(super) struct BoxIndex {
    axes: Vec<Axis>,
    /// Axes in the order a query intersects them: the last components
    /// (the motors for robots, which vary most between policies) first.
    order: Vec<usize>,
    /// Columns: Σ (cells + 1) over the axes.
    columns: usize,
    /// Blocks of 64 states in use, and room for this many per column.
    blocks: usize,
    capacity: usize,
    /// Column-major prefix bitsets: `prefix[column * capacity + block]`, so
    /// a query ANDs contiguous runs of words (which vectorises).
    prefix: Vec<u64>,
    /// States with a non-finite coordinate: outside the bitsets, always
    /// tested.
    irregular: Vec<u32>,
    /// Scratch of `query`: the candidate words.
    candidates: Vec<u64>,
}

impl fmt::Debug for BoxIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("BoxIndex")
            .field("blocks", &self.blocks)
            .field(
                "cells",
                &self.axes.iter().map(|a| a.cells).collect::<Vec<_>>(),
            )
            .field("irregular", &self.irregular.len())
            .finish()
    }
}

fn is_regular(s: &[f64]) -> bool {
    s.iter().all(|v| v.is_finite())
}

impl BoxIndex {
    /// An empty index for `dim` components, or `None` when ε is outside the
    /// range the grid handles.
    pub(super) fn new(dim: usize, epsilon: f64) -> Option<Self> {
        if !(EPSILON_RANGE.0..=EPSILON_RANGE.1).contains(&epsilon) {
            return None;
        }
        let axis = Axis {
            origin: 0.0,
            inv_width: CELLS_PER_EPSILON / epsilon,
            first: 0,
            cells: 0,
            offset: 0,
        };
        let mut index = BoxIndex {
            axes: vec![axis; dim],
            order: (0..dim).rev().collect(),
            columns: 0,
            blocks: 0,
            capacity: 0,
            prefix: Vec::new(),
            irregular: Vec::new(),
            candidates: Vec::new(),
        };
        index.layout();
        Some(index)
    }

    /// Place the axes' columns after their cells changed.
    fn layout(&mut self) {
        let mut offset = 0;
        for a in &mut self.axes {
            a.offset = offset;
            offset += a.cells + 1;
        }
        self.columns = offset;
    }

    /// Index state `i`, the last of `states` (row-major, `dim` per state).
    pub(super) fn insert(&mut self, states: &[f64], dim: usize, i: usize) {
        let row = &states[i * dim..(i + 1) * dim];
        self.blocks = self.blocks.max(i / 64 + 1);
        if self.blocks > self.capacity {
            // Room doubles, so re-laying the columns out is amortised.
            self.capacity = (2 * self.capacity).max(self.blocks);
            self.rebuild(&states[..i * dim], dim);
        }
        if !is_regular(row) {
            self.irregular.push(i as u32);
            return;
        }
        if self
            .axes
            .iter()
            .zip(row)
            .any(|(a, &v)| a.column(v).is_none())
        {
            self.rebuild(&states[..(i + 1) * dim], dim);
            return;
        }
        let (block, bit) = (i / 64, 1u64 << (i % 64));
        for (a, &v) in self.axes.iter().zip(row) {
            let first = a.column(v).expect("checked above");
            for c in first..=a.offset + a.cells {
                self.prefix[c * self.capacity + block] |= bit;
            }
        }
    }

    /// Refit every axis to the regular ones of `states` and refill the
    /// bitsets.
    fn rebuild(&mut self, states: &[f64], dim: usize) {
        let regular = || {
            states
                .chunks_exact(dim)
                .enumerate()
                .filter(|(_, s)| is_regular(s))
        };
        for (k, a) in self.axes.iter_mut().enumerate() {
            a.fit(regular().map(|(_, s)| s[k]));
        }
        self.layout();
        let cap = self.capacity;
        self.prefix.clear();
        self.prefix.resize(self.columns * cap, 0);
        for (i, s) in regular() {
            for (a, &v) in self.axes.iter().zip(s) {
                let c = a.column(v).expect("axes fitted to these states");
                self.prefix[c * cap + i / 64] |= 1u64 << (i % 64);
            }
        }
        for a in &self.axes {
            for c in a.offset + 1..=a.offset + a.cells {
                let (below, from) = self.prefix.split_at_mut(c * cap);
                for (w, &b) in from[..cap].iter_mut().zip(&below[(c - 1) * cap..]) {
                    *w |= b;
                }
            }
        }
    }

    /// Push to `hits` every state closer than ε to x (ascending, then the
    /// irregular ones) and say whether one lies at exactly ε. `None` when x
    /// has a non-finite component: the caller scans instead.
    pub(super) fn query(
        &mut self,
        x: &[f64],
        states: &[f64],
        dim: usize,
        eps: f64,
        hits: &mut Vec<u32>,
    ) -> Option<bool> {
        if !is_regular(x) {
            return None;
        }
        let mut blocked = false;
        let mut check = |i: usize, hits: &mut Vec<u32>| match test_state(
            x,
            &states[i * dim..(i + 1) * dim],
            eps,
        ) {
            Some(true) => hits.push(i as u32),
            Some(false) => blocked = true,
            None => {}
        };
        let (cap, blocks) = (self.capacity, self.blocks);
        let cand = &mut self.candidates;
        cand.clear();
        // Start from every indexed state (the last column of any axis), then
        // AND in one axis at a time, computing each range only when needed:
        // most lookups that create a state end after the motors.
        let a0 = &self.axes[self.order[0]];
        let all = (a0.offset + a0.cells) * cap;
        cand.extend_from_slice(&self.prefix[all..all + blocks]);
        let mut live = true;
        for &k in &self.order {
            let a = &self.axes[k];
            let Some((lo, hi)) = a.range(x[k], eps) else {
                live = false;
                break;
            };
            if lo == a.offset && hi == a.offset + a.cells {
                // A range over all of an axis's cells prunes nothing.
                continue;
            }
            let below = &self.prefix[lo * cap..lo * cap + blocks];
            let upto = &self.prefix[hi * cap..hi * cap + blocks];
            let mut any = 0;
            for ((m, &u), &b) in cand.iter_mut().zip(upto).zip(below) {
                *m &= u & !b;
                any |= *m;
            }
            if any == 0 {
                live = false;
                break;
            }
        }
        if live {
            for (b, &word) in cand.iter().enumerate() {
                let mut m = word;
                while m != 0 {
                    check(b * 64 + m.trailing_zeros() as usize, hits);
                    m &= m - 1;
                }
            }
        }
        for &i in &self.irregular {
            check(i as usize, hits);
        }
        Some(blocked)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{stream, Role};
    use rand::Rng;

    /// The farthest s on one side of v that the exact test still accepts:
    /// |v − s| ≤ ε in floating point, while the next float beyond is not.
    fn extreme(v: f64, eps: f64, up: bool) -> f64 {
        let step = |s: f64| if up { s.next_up() } else { s.next_down() };
        let back = |s: f64| if up { s.next_down() } else { s.next_up() };
        let mut s = if up { v + eps } else { v - eps };
        while (v - s).abs() <= eps {
            s = step(s);
        }
        while (v - s).abs() > eps {
            s = back(s);
        }
        s
    }

    #[test]
    fn range_covers_every_coordinate_the_exact_test_accepts() {
        let mut rng = stream(11, Role::Sweep, 0);
        for _ in 0..20_000 {
            let eps = [DEFAULT_EPS, 0.25, 1.0, 1e-6, 3.7e3][rng.random_range(0..5)];
            let scale = 10f64.powi(rng.random_range(-3..12));
            let v = rng.random_range(-1.0..1.0) * scale;
            let mut axis = Axis {
                origin: 0.0,
                inv_width: CELLS_PER_EPSILON / eps,
                first: 0,
                cells: 0,
                offset: 3,
            };
            // Fit the axis around some values near v, so that origin, width
            // and window vary like in use.
            let spread = rng.random_range(0.0..4.0) * eps * rng.random_range(1.0..1e3);
            axis.fit([v - spread, v + spread, v - eps, v + eps].into_iter());
            let (lo, hi) = axis.range(v, eps).expect("v is inside the window");
            for up in [false, true] {
                let s = extreme(v, eps, up);
                let c = axis.column(s).expect("s is inside the window");
                // Column c holds s; the range's columns are (lo, hi].
                assert!(lo < c && c <= hi, "v {v} s {s} ε {eps}: {c} ∉ ({lo}, {hi}]");
            }
        }
    }

    const DEFAULT_EPS: f64 = crate::bvr::DEFAULT_EPSILON;
}
