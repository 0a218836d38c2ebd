//! Every bound on a run's inputs, defined once.
//!
//! The scenario validator ([`crate::scenario`]), the wire's fixed-capacity
//! messages ([`crate::wire`]) and the command line all read their bounds
//! here, so `scenario check` rejects exactly what `run` rejects. A bound is
//! either a [`Count`] (an inclusive integer range) or a [`Real`] (a real
//! interval, closed or open at its low end); both check a value and say
//! what they accept.
//!
//! Bounds relative to another field (a point inside the arena, a tile no
//! larger than the arena) are checked by the validator from the fields
//! these bounds accept. The bounds of a scenario table are in a module
//! named after it (`learning.es.lambda`: [`learning::es::LAMBDA`]); the
//! bounds that span tables (lanes, robots, horizon, the world's capacities)
//! are at the top.
//!
//! ```
//! use swarm_ppl_shared::limits::{robot, LANES};
//! assert!(LANES.contains(16) && !LANES.contains(17));
//! assert_eq!(LANES.check(20).unwrap_err(), "20 is out of range: accepted 1..=16");
//! assert!(robot::OMEGA_MAX.check(4.0).unwrap_err().contains("accepted (0, 3.14"));
//! ```

use std::f64::consts::PI;
use std::fmt;

/// An inclusive range of accepted integers, `min..=max`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Count {
    /// Smallest accepted value.
    pub min: usize,
    /// Largest accepted value.
    pub max: usize,
    /// Unit named after the range in messages ("" for none).
    pub unit: &'static str,
}

impl Count {
    /// `min..=max` without a unit.
    pub const fn new(min: usize, max: usize) -> Count {
        Count { min, max, unit: "" }
    }

    /// The same range with `unit` named in messages.
    pub const fn with_unit(self, unit: &'static str) -> Count {
        Count { unit, ..self }
    }

    /// True when `n` is accepted.
    pub const fn contains(&self, n: usize) -> bool {
        self.min <= n && n <= self.max
    }

    /// `Ok` when `n` is accepted, else what is wrong and what is accepted.
    pub fn check(&self, n: usize) -> Result<(), String> {
        verdict(self.contains(n), n, self)
    }
}

impl fmt::Display for Count {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..={}", self.min, self.max)?;
        unit(f, self.unit)
    }
}

/// An interval of accepted finite reals: `[lo, hi]`, or `(lo, hi]` when
/// `open_low`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Real {
    /// Low end.
    pub lo: f64,
    /// High end (always included).
    pub hi: f64,
    /// The low end itself is excluded.
    pub open_low: bool,
    /// Unit named after the interval in messages ("" for none).
    pub unit: &'static str,
}

impl Real {
    /// `[lo, hi]` in `unit`.
    pub const fn closed(lo: f64, hi: f64, unit: &'static str) -> Real {
        Real {
            lo,
            hi,
            open_low: false,
            unit,
        }
    }

    /// `(lo, hi]` in `unit`.
    pub const fn open_low(lo: f64, hi: f64, unit: &'static str) -> Real {
        Real {
            lo,
            hi,
            open_low: true,
            unit,
        }
    }

    /// True when `x` is finite and accepted.
    pub fn contains(&self, x: f64) -> bool {
        let low_ok = if self.open_low {
            x > self.lo
        } else {
            x >= self.lo
        };
        x.is_finite() && low_ok && x <= self.hi
    }

    /// `Ok` when `x` is accepted, else what is wrong and what is accepted.
    pub fn check(&self, x: f64) -> Result<(), String> {
        verdict(self.contains(x), x, self)
    }
}

impl fmt::Display for Real {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.open_low { "(" } else { "[" };
        write!(f, "{open}{}, {}]", self.lo, self.hi)?;
        unit(f, self.unit)
    }
}

/// The message of a check: what is wrong and what `accepted` is.
fn verdict(ok: bool, value: impl fmt::Display, accepted: &impl fmt::Display) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("{value} is out of range: accepted {accepted}"))
    }
}

/// " unit" after a range, nothing without a unit.
fn unit(f: &mut fmt::Formatter<'_>, unit: &str) -> fmt::Result {
    if unit.is_empty() {
        Ok(())
    } else {
        write!(f, " {unit}")
    }
}

// ---- inputs ------------------------------------------------------------

/// Bytes a scenario file (or text) may have at most; a larger one is
/// refused before it is read whole or parsed, naming the file and this
/// bound. A scenario with the most walls and boxes the bounds accept
/// ([`arena::WALLS`], [`arena::BOXES`]), one table each, every wall with
/// its own thickness and coordinates of 17 digits, is about 2.4 MB; the
/// shipped ones are a few KB.
pub const SCENARIO_BYTES: usize = 4 << 20;

/// TOML tokens a scenario may have at most, counted before it is parsed
/// (`scenario::tokens`: a token that may open a table counts 8, a
/// header's `[` 4, an array's 2). The TOML parser holds every token, its
/// event and the document tree at once — up to ≈ 133 bytes per token so
/// counted (measured on the worst shapes tried: arrays of escaped strings,
/// one-key tables, dotted keys; 160 MB of heap at this bound) — so this
/// bound keeps `scenario check`'s peak memory within 200 MB on any input
/// (`shared/tests/scenario_memory.rs`).
/// The scenario of [`SCENARIO_BYTES`]'s example counts about 1.1 million.
pub const SCENARIO_TOKENS: usize = 1_200_000;

// ---- lanes and robots --------------------------------------------------

/// Lanes one world can hold: lane l owns rapier collision-group bit l.
pub const WORLD_LANES: usize = 32;

/// Lanes one hot-path message carries: its `#[repr(C)]` payload is
/// fixed-size, and one message carries all of an agent's lanes.
pub const WIRE_LANES: usize = 16;

/// Lanes (episodes side by side) a scenario may ask for: every transport
/// must carry them, so the smaller of [`WORLD_LANES`] and [`WIRE_LANES`].
pub const LANES: Count = Count::new(
    1,
    if WIRE_LANES < WORLD_LANES {
        WIRE_LANES
    } else {
        WORLD_LANES
    },
);

/// Robots in one world (one agent each).
pub const ROBOTS: Count = Count::new(1, 64);

/// Robots of a swarm scenario (a swarm has at least two).
pub const SWARM_ROBOTS: Count = Count::new(2, ROBOTS.max);

// A scenario's lanes fit both the world and the wire; a swarm fits a world.
const _: () = assert!(LANES.max <= WORLD_LANES && LANES.max <= WIRE_LANES);
const _: () = assert!(ROBOTS.contains(SWARM_ROBOTS.min) && ROBOTS.contains(SWARM_ROBOTS.max));

/// Episode length H, in steps (`horizon`).
pub const HORIZON: Count = Count::new(1, 100_000).with_unit("steps");

/// Entries (wall, cell) of the IR rays' wall index at most: each 8 cm cell
/// lists the walls a ray from it can reach, so huge overlapping walls in a
/// large arena would otherwise ask for gigabytes. 2²⁵ entries are 64 MiB;
/// the shipped scenarios need a few thousand.
pub const WALL_INDEX_ENTRIES: usize = 1 << 25;

/// Walls and boxes (outer walls included) up to which `scenario check`
/// computes a maze's oracle. Its visibility graph has 96 vertices per wall
/// and tests each edge against every wall: measured 2 s at 50 extra walls,
/// 7 s at 100, 22 s at 200 — about cubic. Above the bound the check
/// reports the oracle as skipped and `render --oracle` refuses.
pub const ORACLE_OBSTACLES: usize = 128;

/// The walls and boxes of a scenario, plus the four outer walls, numbered
/// in the 16 bits of the IR wall index.
pub const OBSTACLES_MAX: usize = 4 + arena::WALLS.max + arena::BOXES.max;
const _: () = assert!(OBSTACLES_MAX <= u16::MAX as usize + 1);

// The bounds of each scenario table, in a module named after it: the bound
// of field `learning.es.lambda` is `learning::es::LAMBDA`.

/// `[arena]`.
pub mod arena {
    use super::{Count, Real};

    /// Each side of the arena (`arena.size`: one number for a square, or
    /// `[width, height]`).
    pub const SIZE: Real = Real::closed(10.0, 10_000.0, "cm");

    /// Thickness of a line wall (`arena.wall_thickness`, and a wall's own
    /// `thickness`).
    pub const WALL_THICKNESS: Real = Real::open_low(0.0, 50.0, "cm");

    /// Line walls of a scenario (`arena.walls`). The bound keeps building
    /// the world (its IR wall index, the start sampler, `scenario check`'s
    /// narrowest gap) within seconds and lets the index number a wall in 16
    /// bits; the shipped scenarios have a handful.
    pub const WALLS: Count = Count::new(0, 10_000).with_unit("walls");

    /// Boxes of a scenario (`arena.boxes`), bounded for the reasons of
    /// [`WALLS`].
    pub const BOXES: Count = Count::new(0, 10_000).with_unit("boxes");
}

/// `[robot]`.
pub mod robot {
    use super::{Real, PI};

    /// Translational speed v_max: a robot must not move farther in one step
    /// than the physics' contact prediction distance (2 cm), or it could
    /// tunnel into a 2 cm wall.
    pub const V_MAX: Real = Real::open_low(0.0, 2.0, "cm/step");

    /// Rotational speed ω_max: at most half a turn per step.
    pub const OMEGA_MAX: Real = Real::open_low(0.0, PI, "rad/step");

    /// Robot radius.
    pub const RADIUS: Real = Real::open_low(0.0, 50.0, "cm");

    /// `[robot.ir]`.
    pub mod ir {
        use super::super::Real;

        /// IR range from the body edge.
        pub const RANGE: Real = Real::open_low(0.0, 100.0, "cm");

        /// An IR ray's heading relative to the robot's (`headings_deg[k]`).
        pub const HEADING_DEG: Real = Real::closed(-180.0, 180.0, "degrees");
    }
}

/// `[goal]`.
pub mod goal {
    use super::Real;

    /// Radius of the maze's goal disc, in an arena whose shorter side is
    /// `arena`.
    pub fn radius(arena: f64) -> Real {
        Real::open_low(0.0, arena, "cm")
    }
}

/// `[starts]`.
pub mod starts {
    use super::{Real, PI};

    /// Heading of a fixed start pose (`poses[i][2]`).
    pub const HEADING: Real = Real::closed(-2.0 * PI, 2.0 * PI, "rad");

    /// Gap kept between random start positions and any obstacle.
    pub const CLEARANCE: Real = Real::closed(0.0, 50.0, "cm");
}

/// `[tiles]`.
pub mod tiles {
    use super::Real;

    /// Tiles per side of the arena at most: the tile tracker keeps one bit
    /// per tile, so a tiny tile must not ask for 10¹⁴ of them.
    pub const MAX_PER_SIDE: usize = 1000;

    /// Side of an exploration tile in an arena whose longer side is
    /// `arena`: at most that side, at least 1/[`MAX_PER_SIDE`] of it (so
    /// neither a row nor a column has more than [`MAX_PER_SIDE`] tiles).
    pub fn size(arena: f64) -> Real {
        Real::closed(arena / MAX_PER_SIDE as f64, arena, "cm")
    }

    /// The proximity radius of the exploration tasks.
    pub const PROXIMITY: Real = Real::open_low(0.0, 1e6, "cm");
}

/// `[learning]`.
pub mod learning {
    use super::{Count, Real};

    /// ES iterations per self-training phase, n_g.
    pub const GENERATIONS: Count = Count::new(1, 100_000);
    /// ES iterations of each initial policy.
    pub const INIT_GENERATIONS: Count = Count::new(0, 100_000);
    /// k of Novelty-Search.
    pub const KNN: Count = Count::new(1, 10_000);
    /// RankSVM passes before the interior-point method
    /// (`learning.rank_interior_after`): up to the pass limit.
    pub const RANK_INTERIOR_AFTER: Count = Count::new(1, crate::rank::MAX_EPOCHS);
    /// ε of the BvR clustering.
    pub const EPSILON: Real = Real::open_low(0.0, 1e3, "");
    /// C of problem (P).
    pub const C: Real = Real::open_low(0.0, 1e9, "");
    /// α₀.
    pub const ALPHA0: Real = Real::closed(0.0, 1e9, "");
    /// α's factor c.
    pub const ALPHA_FACTOR: Real = Real::closed(1.0, 1e3, "");
    /// α's p.
    pub const ALPHA_P: Real = Real::open_low(0.0, 1e3, "");
    /// K, the ensemble selection's rankers (DESIGN §13): at least two for
    /// a standard deviation; each is one warm refit per call.
    pub const ENSEMBLE_K: Count = Count::new(2, 64);
    /// κ, the weight of the ensemble's standard deviation.
    pub const ENSEMBLE_KAPPA: Real = Real::closed(0.0, 1e3, "");

    /// `[learning.es]`.
    pub mod es {
        use super::super::{Count, Real};

        /// Offspring per ES iteration, λ.
        pub const LAMBDA: Count = Count::new(1, 10_000);
        /// σ₀ of the ES.
        pub const SIGMA0: Real = Real::open_low(0.0, 1e6, "");
        /// σ's factor.
        pub const SIGMA_FACTOR: Real = Real::closed(1.0, 1e3, "");
        /// σ's p.
        pub const FAILURE_ROOT: Real = Real::open_low(0.0, 1e3, "");
        /// B of the ES's box θ ∈ [−B, B]^d (when set).
        pub const THETA_BOX: Real = Real::open_low(0.0, 1e6, "");
    }
}

/// `[expert]`: the scripted expert (DESIGN §6).
pub mod expert {
    use super::Real;

    /// The maze expert's tie on arrival steps.
    pub const TIE_STEPS: Real = Real::closed(0.0, 100_000.0, "steps");
    /// The maze expert's tie on distances.
    pub const TIE_DISTANCE: Real = Real::closed(0.0, 1e6, "cm");

    /// `[expert.noise]`: each model's parameter.
    pub mod noise {
        use super::super::Real;

        /// A probability ε (`mistake`, `skip`).
        pub const EPSILON: Real = Real::closed(0.0, 1.0, "");
        /// The Bradley–Terry rationality β (`stochastic`): finite, since
        /// β = ∞ is the noiseless expert (`model = "none"`) and JSON has no
        /// infinity.
        pub const BETA: Real = Real::open_low(0.0, 1e9, "");
        /// The `equal` model's threshold on true returns.
        pub const THRESHOLD: Real = Real::closed(0.0, 1e9, "");
        /// The `myopic` model's discount γ.
        pub const GAMMA: Real = Real::open_low(0.0, 1.0, "");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_fit_the_world_and_the_wire() {
        assert_eq!(LANES.max, WIRE_LANES.min(WORLD_LANES));
        assert_eq!(LANES.to_string(), "1..=16");
        assert!(LANES.check(0).is_err() && LANES.check(1).is_ok());
    }

    #[test]
    fn swarms_fit_one_world() {
        assert_eq!(
            SWARM_ROBOTS.check(65).unwrap_err(),
            "65 is out of range: accepted 2..=64"
        );
    }

    #[test]
    fn reals_say_their_interval_and_unit() {
        assert_eq!(
            robot::V_MAX.check(-1.0).unwrap_err(),
            "-1 is out of range: accepted (0, 2] cm/step"
        );
        assert!(robot::V_MAX.check(0.0).is_err() && robot::V_MAX.check(2.0).is_ok());
        assert!(starts::CLEARANCE.check(0.0).is_ok());
        let omega = robot::OMEGA_MAX;
        assert!(!omega.contains(f64::NAN) && !omega.contains(f64::INFINITY));
        assert_eq!(learning::EPSILON.to_string(), "(0, 1000]");
        assert_eq!(HORIZON.to_string(), "1..=100000 steps");
        assert_eq!(tiles::size(1000.0).to_string(), "[1, 1000] cm");
    }
}
