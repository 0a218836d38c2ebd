//! Scripted, honest experts (DESIGN §6, §7) and the true returns they judge by.
//!
//! An expert sees only the [`Outcome`] of a demonstration: what a person
//! watching the robot would see (when it reached the goal, how close it came,
//! which tiles the robots explored). It never sees θ, μ or the model.

use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// What the expert observes of one demonstration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Outcome {
    /// Reach a goal: first arrival step, else the minimum distance to it.
    Reach {
        /// Step (1-based, ≤ H) at which the goal was first reached.
        arrival: Option<u32>,
        /// Minimum distance to the goal over the trajectory (cm, or grid
        /// cells for the RiverSwim); 0 when it arrived.
        min_distance: f64,
        /// The horizon H.
        horizon: u32,
        /// The myopic view (DESIGN §6): minus the γ^(T−t)-weighted mean,
        /// over steps t = 1..=T, of the distance to the goal disc's edge.
        /// Computed only when the expert's noise is `myopic`; absent
        /// otherwise (and then not written, so default files are as before).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        myopic: Option<f64>,
    },
    /// Explore together: distinct tiles counted under the proximity rule.
    Tiles {
        /// Number of distinct tiles.
        tiles: u32,
        /// The myopic view (DESIGN §6): each counted tile weighted by
        /// γ^(T−t), t the step it was first counted. Computed only when the
        /// expert's noise is `myopic`.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        myopic: Option<f64>,
    },
}

/// What a task's expert compares (DESIGN §6): the scenario's
/// `expert.comparison`, fixed by the task and stated so a file says what it
/// means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Comparison {
    /// Arrival first (earlier is better), then the closest approach.
    Reach,
    /// More tiles is better.
    Tiles,
}

crate::named_enum! { Comparison: Reach = "reach", Tiles = "tiles" }

impl Outcome {
    /// The true return (DESIGN §6): H − arrival if it arrives, else −min
    /// distance; the tile count for exploration.
    pub fn true_return(&self) -> f64 {
        match *self {
            Outcome::Reach {
                arrival: Some(t),
                horizon,
                ..
            } => f64::from(horizon) - f64::from(t),
            Outcome::Reach {
                arrival: None,
                min_distance,
                ..
            } => -min_distance,
            Outcome::Tiles { tiles, .. } => f64::from(tiles),
        }
    }
}

/// Tie thresholds of an expert.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expert {
    /// Arrival times closer than this are a tie (maze: 50 steps).
    pub tie_steps: f64,
    /// Distances closer than this are a tie (maze: 50 cm).
    pub tie_distance: f64,
}

/// The maze expert's tie thresholds: 50 time steps, 50 cm (paper §4.3);
/// the default of a maze's `expert.tie_steps` and `expert.tie_distance`.
pub const MAZE_TIE: Expert = Expert {
    tie_steps: 50.0,
    tie_distance: 50.0,
};

/// An expert without tie tolerance: equal values tie, nothing else
/// (2-D RiverSwim, tile counts; the default of every task but the maze).
pub const EXACT: Expert = Expert {
    tie_steps: 0.0,
    tie_distance: 0.0,
};

impl Expert {
    /// Compare `a` with `b`: `Greater` when the expert prefers `a`, `Equal`
    /// for a tie.
    ///
    /// Reach: both arrived → earlier wins unless within `tie_steps`; else
    /// the closer wins unless within `tie_distance` (an arrival is at
    /// distance 0).
    ///
    /// ```
    /// use swarm_ppl_shared::expert::{Outcome, MAZE_TIE};
    /// use std::cmp::Ordering;
    /// let reach = |d| Outcome::Reach { arrival: None, min_distance: d, horizon: 2000, myopic: None };
    /// let (near, far) = (reach(10.0), reach(70.0));
    /// assert_eq!(MAZE_TIE.compare(&near, &far), Ordering::Greater);
    /// let fairly_near = reach(40.0);
    /// assert_eq!(MAZE_TIE.compare(&near, &fairly_near), Ordering::Equal);
    /// ```
    pub fn compare(&self, a: &Outcome, b: &Outcome) -> Ordering {
        match (*a, *b) {
            (
                Outcome::Reach {
                    arrival: Some(ta), ..
                },
                Outcome::Reach {
                    arrival: Some(tb), ..
                },
            ) => graded(f64::from(tb) - f64::from(ta), self.tie_steps),
            (
                Outcome::Reach {
                    arrival: aa,
                    min_distance: da,
                    ..
                },
                Outcome::Reach {
                    arrival: ab,
                    min_distance: db,
                    ..
                },
            ) => {
                let da = if aa.is_some() { 0.0 } else { da };
                let db = if ab.is_some() { 0.0 } else { db };
                graded(db - da, self.tie_distance)
            }
            (Outcome::Tiles { tiles: x, .. }, Outcome::Tiles { tiles: y, .. }) => {
                graded(f64::from(x) - f64::from(y), 0.0)
            }
            _ => panic!("the expert compared outcomes of different tasks: {a:?} vs {b:?}"),
        }
    }
}

/// The outcome in words, as a person reads it (the teach page, render's
/// captions).
impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Outcome::Reach {
                arrival: Some(t), ..
            } => write!(f, "reaches the goal at step {t}"),
            Outcome::Reach {
                arrival: None,
                min_distance,
                ..
            } => write!(f, "comes within {min_distance:.1} cm of the goal"),
            Outcome::Tiles { tiles, .. } => write!(f, "explores {tiles} tiles together"),
        }
    }
}

impl Outcome {
    /// The myopic view of the outcome, when the world computed it.
    pub fn myopic(&self) -> Option<f64> {
        match *self {
            Outcome::Reach { myopic, .. } | Outcome::Tiles { myopic, .. } => myopic,
        }
    }
}

impl Expert {
    /// Compare `a` with `b` by their myopic views (DESIGN §6): `Greater`
    /// when the expert prefers `a`; ties within `tie_distance` for reach
    /// (the view is a distance), only equal views for tiles. `None` when
    /// an outcome carries no myopic view.
    pub fn compare_myopic(&self, a: &Outcome, b: &Outcome) -> Option<Ordering> {
        let tie = match a {
            Outcome::Reach { .. } => self.tie_distance,
            Outcome::Tiles { .. } => 0.0,
        };
        Some(graded(a.myopic()? - b.myopic()?, tie))
    }
}

/// `Greater` when `advantage` is positive, `Equal` when it is zero or its
/// size is below `tie`.
fn graded(advantage: f64, tie: f64) -> Ordering {
    if advantage == 0.0 || advantage.abs() < tie {
        Ordering::Equal
    } else if advantage > 0.0 {
        Ordering::Greater
    } else {
        Ordering::Less
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A maze outcome of horizon 2000 (the other tests' shorthand too).
    pub(crate) fn reach(arrival: Option<u32>, d: f64) -> Outcome {
        Outcome::Reach {
            arrival,
            min_distance: d,
            horizon: 2000,
            myopic: None,
        }
    }

    fn tiles(tiles: u32) -> Outcome {
        Outcome::Tiles {
            tiles,
            myopic: None,
        }
    }

    /// Each row: the expert, a, b, and how the expert ranks a against b.
    fn check(rows: &[(Expert, Outcome, Outcome, Ordering)]) {
        for (i, (e, a, b, want)) in rows.iter().enumerate() {
            assert_eq!(e.compare(a, b), *want, "row {i}: {a:?} vs {b:?}");
        }
    }

    #[test]
    fn ties_and_preferences() {
        use Ordering::*;
        let (m, x) = (MAZE_TIE, EXACT);
        check(&[
            (m, reach(Some(900), 0.0), reach(Some(949), 0.0), Equal),
            (m, reach(Some(900), 0.0), reach(Some(950), 0.0), Greater),
            (m, reach(Some(1500), 0.0), reach(None, 60.0), Greater),
            (m, reach(Some(1500), 0.0), reach(None, 49.0), Equal),
            (m, reach(None, 200.0), reach(None, 100.0), Less),
            // The exact expert ties only on equal outcomes.
            (x, reach(Some(6), 0.0), reach(Some(6), 0.0), Equal),
            (x, reach(Some(6), 0.0), reach(Some(7), 0.0), Greater),
            (x, reach(None, 1.0), reach(None, 2.0), Greater),
            (x, reach(None, 1.0), reach(None, 1.0), Equal),
            (x, tiles(3), tiles(2), Greater),
            (x, tiles(3), tiles(3), Equal),
        ]);
    }

    #[test]
    fn true_returns() {
        assert_eq!(reach(Some(1200), 0.0).true_return(), 800.0);
        assert_eq!(reach(None, 33.0).true_return(), -33.0);
        assert_eq!(tiles(12).true_return(), 12.0);
    }
}
