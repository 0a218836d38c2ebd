//! The maze's outcome (DESIGN §6, §9): when the robot first reached the goal
//! disc, and how close it came.

use super::arena::P2;
use super::myopic::Discounted;
use swarm_ppl_shared::expert::Outcome;

/// Follows one robot's centre over an episode and reports [`Outcome::Reach`].
///
/// - **arrival**: the first step h ∈ 1..=H after which the centre is strictly
///   inside the goal disc (distance to its centre < its radius).
/// - **min_distance**: the minimum over steps 0..=h_end of the distance from
///   the centre to the disc's edge, `max(0, |c − g| − r)`; 0 on arrival.
///   Step 0 is the start pose.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachTracker {
    goal: P2,
    radius: f64,
    horizon: u32,
    step: u32,
    arrival: Option<u32>,
    min_distance: f64,
    /// The distance to the disc's edge, discounted (only when asked for).
    myopic: Option<Discounted>,
}

impl ReachTracker {
    /// A tracker for the goal disc (`goal`, `radius`) over `horizon` steps.
    pub fn new(goal: P2, radius: f64, horizon: u32) -> ReachTracker {
        ReachTracker {
            goal,
            radius,
            horizon,
            step: 0,
            arrival: None,
            min_distance: f64::INFINITY,
            myopic: None,
        }
    }

    /// Also keep the myopic view with discount `gamma` (DESIGN §6).
    pub fn with_myopic(mut self, gamma: Option<f64>) -> Self {
        self.myopic = gamma.map(Discounted::new);
        self
    }

    /// Start an episode with the robot at `start` (step 0).
    pub fn start(&mut self, start: P2) {
        self.step = 0;
        self.arrival = None;
        self.min_distance = self.edge_distance(start);
        if let Some(m) = &mut self.myopic {
            m.reset();
        }
    }

    fn edge_distance(&self, p: P2) -> f64 {
        ((p.0 - self.goal.0).hypot(p.1 - self.goal.1) - self.radius).max(0.0)
    }

    /// The robot is at `p` after the next step. Steps past H are ignored.
    pub fn observe(&mut self, p: P2) {
        if self.step >= self.horizon {
            return;
        }
        self.step += 1;
        let d = (p.0 - self.goal.0).hypot(p.1 - self.goal.1);
        if self.arrival.is_none() && d < self.radius {
            self.arrival = Some(self.step);
        }
        let edge = (d - self.radius).max(0.0);
        self.min_distance = self.min_distance.min(edge);
        if let Some(m) = &mut self.myopic {
            m.step(edge);
        }
    }

    /// Steps observed so far.
    pub fn steps(&self) -> u32 {
        self.step
    }

    /// The outcome so far.
    pub fn outcome(&self) -> Outcome {
        Outcome::Reach {
            arrival: self.arrival,
            min_distance: if self.arrival.is_some() {
                0.0
            } else {
                self.min_distance
            },
            horizon: self.horizon,
            myopic: self.myopic.map(|m| -m.mean()),
        }
    }
}
