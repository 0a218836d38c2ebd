//! The exploration outcome (DESIGN §6): distinct 25×25 cm tiles entered by a
//! robot while it is near another robot.

use super::arena::P2;
use super::myopic::Discounted;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::scenario::{ArenaSize, RobotScenario, Tiles};

/// The grid of tiles over the arena `[0, width] × [0, height]`, aligned on
/// (0, 0); the last row and column are cut by the arena's edge (253 cm →
/// 11 × 11 tiles, the last ones 3 cm wide). Tiles are numbered row by row:
/// `row · cols + col`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tiling {
    /// Side of a tile, cm.
    pub size: f64,
    /// Tiles per row (along x).
    pub cols: usize,
    /// Tiles per column (along y).
    pub rows: usize,
}

impl Tiling {
    /// The tiling of `arena` with tiles of side `size`.
    pub fn new(arena: ArenaSize, size: f64) -> Tiling {
        let across = |side: f64| ((side / size).ceil() as usize).max(1);
        Tiling {
            size,
            cols: across(arena.width),
            rows: across(arena.height),
        }
    }

    /// Number of tiles.
    pub fn count(&self) -> usize {
        self.cols * self.rows
    }

    /// Index of the tile holding `p` (clamped to the grid: a robot pressed
    /// into an outer wall is still in the edge tile).
    pub fn index(&self, p: P2) -> usize {
        let col = (p.0 / self.size).floor().clamp(0.0, (self.cols - 1) as f64) as usize;
        let row = (p.1 / self.size).floor().clamp(0.0, (self.rows - 1) as f64) as usize;
        row * self.cols + col
    }
}

/// Counts the tiles of one episode of N ≥ 2 robots.
///
/// A robot **enters** a tile at step h ∈ 1..=H when the tile holding its
/// centre after step h differs from the one after step h − 1. Start tiles are
/// not entered at step 0 (a robot standing still explores nothing); a robot
/// that leaves its start tile and comes back does enter it. The tile
/// **counts** when, at that step, the entering robot's centre is closer than
/// `proximity` to the centre of at least one other robot. For two robots this
/// is the paper's rule ("while the two are < 100 cm apart"). The outcome is
/// the number of distinct counted tiles.
#[derive(Debug, Clone, PartialEq)]
pub struct TileTracker {
    tiling: Tiling,
    proximity: f64,
    horizon: u32,
    step: u32,
    current: Vec<usize>,
    counted: Vec<u64>,
    /// Newly counted tiles, discounted (only when asked for).
    myopic: Option<Discounted>,
}

impl TileTracker {
    /// A tracker for `robots` robots in `arena`.
    pub fn new(tiles: &Tiles, arena: ArenaSize, robots: usize, horizon: u32) -> TileTracker {
        let tiling = Tiling::new(arena, tiles.size);
        TileTracker {
            tiling,
            proximity: tiles.proximity,
            horizon,
            step: 0,
            current: vec![0; robots],
            counted: vec![0; tiling.count().div_ceil(64)],
            myopic: None,
        }
    }

    /// Also keep the myopic view with discount `gamma` (DESIGN §6).
    pub fn with_myopic(mut self, gamma: Option<f64>) -> Self {
        self.myopic = gamma.map(Discounted::new);
        self
    }

    /// The tiling.
    pub fn tiling(&self) -> &Tiling {
        &self.tiling
    }

    /// Start an episode with the robots at `starts` (step 0).
    pub fn start(&mut self, starts: &[P2]) {
        debug_assert_eq!(starts.len(), self.current.len());
        self.step = 0;
        self.counted.iter_mut().for_each(|w| *w = 0);
        if let Some(m) = &mut self.myopic {
            m.reset();
        }
        for (c, &p) in self.current.iter_mut().zip(starts) {
            *c = self.tiling.index(p);
        }
    }

    /// The robots are at `positions` after the next step. Steps past H are
    /// ignored.
    pub fn observe(&mut self, positions: &[P2]) {
        debug_assert_eq!(positions.len(), self.current.len());
        if self.step >= self.horizon {
            return;
        }
        self.step += 1;
        if let Some(m) = &mut self.myopic {
            m.step(0.0);
        }
        let limit2 = self.proximity * self.proximity;
        for (i, &p) in positions.iter().enumerate() {
            let tile = self.tiling.index(p);
            if tile == self.current[i] {
                continue;
            }
            self.current[i] = tile;
            let near = positions.iter().enumerate().any(|(j, &q)| {
                j != i && {
                    let (dx, dy) = (p.0 - q.0, p.1 - q.1);
                    dx * dx + dy * dy < limit2
                }
            });
            if near {
                let bit = 1 << (tile % 64);
                if self.counted[tile / 64] & bit == 0 {
                    if let Some(m) = &mut self.myopic {
                        m.add(1.0);
                    }
                }
                self.counted[tile / 64] |= bit;
            }
        }
    }

    /// Steps observed so far.
    pub fn steps(&self) -> u32 {
        self.step
    }

    /// True when tile `index` has been counted.
    pub fn is_counted(&self, index: usize) -> bool {
        self.counted[index / 64] >> (index % 64) & 1 == 1
    }

    /// The outcome so far.
    pub fn outcome(&self) -> Outcome {
        Outcome::Tiles {
            tiles: self.counted.iter().map(|w| w.count_ones()).sum(),
            myopic: self.myopic.map(|m| m.sum()),
        }
    }
}

/// The tiles the proximity rule counted along `paths`.
pub fn counted_tiles(scenario: &RobotScenario, paths: &[Vec<P2>]) -> Vec<bool> {
    let mut tracker = TileTracker::new(
        &scenario.tiles,
        scenario.arena.size,
        paths.len(),
        scenario.horizon,
    );
    let steps = paths.iter().map(Vec::len).min().unwrap_or(0);
    let mut at: Vec<P2> = paths.iter().map(|p| p[0]).collect();
    tracker.start(&at);
    for h in 1..steps {
        for (a, p) in at.iter_mut().zip(paths) {
            *a = p[h];
        }
        tracker.observe(&at);
    }
    (0..tracker.tiling().count())
        .map(|i| tracker.is_counted(i))
        .collect()
}
