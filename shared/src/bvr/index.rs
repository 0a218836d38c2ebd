//! A conservative index for the box query of the ε-clustering: which states
//! can lie within ε of x in *every* coordinate (the L∞ ball is a box)?
//!
//! Each axis is cut into cells of width ε/[`CELLS_PER_EPSILON`]. For every
//! block of 64 states and every cell c an axis keeps a *prefix bitset*: the
//! states of the block whose cell is below c. The states whose cell lies in
//! [lo, hi] are then `prefix[hi + 1] & !prefix[lo]`, two loads per axis,
//! and ANDing the axes leaves the candidates; a block is dropped as soon as
//! its word is zero. Candidates get the exact distance test, so the index
//! only ever decides what *not* to look at.
//!
//! It never drops a state the exact test would accept: the cell map is
//! monotone (floor of v·(1/width), clamped), and the query box is ε widened
//! by a relative [`MARGIN`] far above the rounding of x ± ε. States with a
//! non-finite coordinate stay out of the bitsets and are always tested.
//! Everything is a function of the states in creation order, so results
//! depend on the input sequence only.

use std::fmt;

/// Cells per ε along each axis. Finer cells make the candidates closer to
/// the exact box at the cost of memory and insertion time; a query costs
/// the same. Chosen by the `bvr` bench.
const CELLS_PER_EPSILON: f64 = 4.0;
/// Most cells one axis may span; past it the axis doubles its cell width
/// (a wide-ranging coordinate prunes less but costs bounded memory).
const MAX_CELLS: i64 = 1024;
/// Cells added beyond the extremes when an axis is rebuilt, so that a range
/// creeping outwards does not rebuild at every new state.
const GROWTH_SLACK: i64 = 4;
/// Cell numbers are clamped to ±this: still monotone, and no overflow.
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
    inv_width: f64,
    first: i64,
    cells: usize,
    offset: usize,
}

impl Axis {
    #[inline]
    fn cell(&self, v: f64) -> i64 {
        (v * self.inv_width).floor().clamp(-CELL_LIMIT, CELL_LIMIT) as i64
    }

    /// Cells of `values`, with [`GROWTH_SLACK`] either side, widening the
    /// cells while they would span more than [`MAX_CELLS`].
    fn fit(&mut self, values: impl Iterator<Item = f64> + Clone) {
        loop {
            let (lo, hi) = values
                .clone()
                .map(|v| self.cell(v))
                .fold((i64::MAX, i64::MIN), |(lo, hi), c| (lo.min(c), hi.max(c)));
            if lo > hi {
                // No values yet: an empty axis.
                self.first = 0;
                self.cells = 0;
                return;
            }
            let (lo, hi) = (lo - GROWTH_SLACK, hi + GROWTH_SLACK);
            if hi - lo < MAX_CELLS {
                self.first = lo;
                self.cells = (hi - lo + 1) as usize;
                return;
            }
            self.inv_width *= 0.5;
        }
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
    /// Words per block of 64 states: Σ (cells + 1) over the axes.
    stride: usize,
    /// Block-major prefix bitsets: `prefix[block * stride + column]`.
    prefix: Vec<u64>,
    /// Blocks of 64 states.
    blocks: usize,
    /// States with a non-finite coordinate: outside the bitsets, always
    /// tested.
    irregular: Vec<u32>,
    /// Scratch of `query`: the (lo, hi) columns of the axes that prune.
    ranges: Vec<(usize, usize)>,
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
            inv_width: CELLS_PER_EPSILON / epsilon,
            first: 0,
            cells: 0,
            offset: 0,
        };
        let mut index = BoxIndex {
            axes: vec![axis; dim],
            order: (0..dim).rev().collect(),
            stride: 0,
            prefix: Vec::new(),
            blocks: 0,
            irregular: Vec::new(),
            ranges: Vec::with_capacity(dim),
        };
        index.layout();
        Some(index)
    }

    /// Place the axes in a block after their cells changed.
    fn layout(&mut self) {
        let mut offset = 0;
        for a in &mut self.axes {
            a.offset = offset;
            offset += a.cells + 1;
        }
        self.stride = offset;
    }

    /// Index state `i`, the last of `states` (row-major, `dim` per state).
    pub(super) fn insert(&mut self, states: &[f64], dim: usize, i: usize) {
        let row = &states[i * dim..(i + 1) * dim];
        if i / 64 >= self.blocks {
            self.blocks = i / 64 + 1;
            self.prefix.resize(self.blocks * self.stride, 0);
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
            self.rebuild(states, dim);
            return;
        }
        let base = (i / 64) * self.stride;
        let bit = 1u64 << (i % 64);
        for (a, &v) in self.axes.iter().zip(row) {
            let first = a.column(v).expect("checked above");
            let end = a.offset + a.cells + 1;
            for w in &mut self.prefix[base + first..base + end] {
                *w |= bit;
            }
        }
    }

    /// Refit every axis to all regular states and refill the bitsets.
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
        self.prefix.clear();
        self.prefix.resize(self.blocks * self.stride, 0);
        for (i, s) in regular() {
            let base = (i / 64) * self.stride;
            for (a, &v) in self.axes.iter().zip(s) {
                let c = a.column(v).expect("axes fitted to these states");
                self.prefix[base + c] |= 1u64 << (i % 64);
            }
        }
        for block in self.prefix.chunks_exact_mut(self.stride.max(1)) {
            for a in &self.axes {
                for c in a.offset + 1..=a.offset + a.cells {
                    block[c] |= block[c - 1];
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
        let ranges = &mut self.ranges;
        ranges.clear();
        let mut empty = false;
        for &k in &self.order {
            let a = &self.axes[k];
            match a.range(x[k], eps) {
                None => {
                    empty = true;
                    break;
                }
                // A range over all of an axis's cells prunes nothing.
                Some((lo, hi)) if lo == a.offset && hi == a.offset + a.cells => {}
                Some(r) => ranges.push(r),
            }
        }
        if !empty {
            if ranges.is_empty() {
                // Nothing prunes: every indexed state is a candidate.
                let a = &self.axes[self.order[0]];
                ranges.push((a.offset, a.offset + a.cells));
            }
            for (b, block) in self.prefix.chunks_exact(self.stride).enumerate() {
                let mut m = u64::MAX;
                for &(lo, hi) in ranges.iter() {
                    m &= block[hi] & !block[lo];
                    if m == 0 {
                        break;
                    }
                }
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
