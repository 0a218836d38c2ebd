//! Where a world step's time goes in the step loop, measured on request
//! (the bench): waiting for the agents' motors, stepping and sensing the
//! world, and handing the next readings to the agents (for the
//! single-thread loop, whose agents compute inside the hand-over, that is
//! the net and the clustering). Off by default: the production loop reads
//! no clock.

use std::time::{Duration, Instant};

/// Accumulated time per part of the step loop.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepSplit {
    /// World steps measured (each counts once, whatever G).
    pub steps: u64,
    /// In `Agents::receive`: waiting for (or, locally, reading) motors.
    pub wait: Duration,
    /// In `World::step` and `World::sense`.
    pub world: Duration,
    /// In `Agents::send`: handing the readings over (locally: the agents'
    /// whole work).
    pub send: Duration,
}

impl StepSplit {
    /// Microseconds per world step of each part: (wait, world, send).
    pub fn per_step_us(&self) -> (f64, f64, f64) {
        let n = self.steps.max(1) as f64;
        let us = |d: Duration| d.as_secs_f64() * 1e6 / n;
        (us(self.wait), us(self.world), us(self.send))
    }
}

impl std::ops::AddAssign for StepSplit {
    fn add_assign(&mut self, o: StepSplit) {
        self.steps += o.steps;
        self.wait += o.wait;
        self.world += o.world;
        self.send += o.send;
    }
}

/// The clock of one part: reads the time only when splitting is on.
#[derive(Debug, Clone, Copy)]
pub(super) struct Lap(Option<Instant>);

impl Lap {
    pub(super) fn start(on: bool) -> Self {
        Lap(on.then(Instant::now))
    }

    /// Add the time since the last lap to `into` and start the next.
    #[inline]
    pub(super) fn lap(&mut self, into: &mut Duration) {
        if let Some(t) = self.0 {
            let now = Instant::now();
            *into += now - t;
            self.0 = Some(now);
        }
    }
}
