//! How each side waits for the other (DESIGN §10).
//!
//! Measured on the 2-core target machine: blocking on an iceoryx2 Event
//! costs 40–85 µs per hop, so the per-step path never sleeps. Pure spinning
//! collapses when more processes are busy than there are cores, so then
//! every poll gives the core away with `sched_yield()`. Parking on an Event
//! happens only in idle phases and as a fallback after a long budget.
//!
//! The policy decided by the orchestrator travels to the agents in
//! `Configure`, so both sides of a run wait the same way.

use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// Shortest budget before a busy waiter may park (DESIGN §10: "as a fallback
/// after a long budget (≥ 100 µs)").
pub const MIN_PARK_BUDGET: Duration = Duration::from_micros(100);

/// Default budget in a busy phase (inside an episode, awaiting a reply).
/// Far above any per-step gap of the peer (one world step of 64 robots × 7
/// lanes is ~0.8 ms at DESIGN §10's 1.8 µs per robot-step), so a busy waiter
/// parks only when the peer stalls: "a spin budget below the peer's
/// longest gap turns into a blocking convoy" (DESIGN §10).
pub const DEFAULT_BUSY_BUDGET: Duration = Duration::from_millis(20);

/// Default budget in an idle phase (an agent between episode batches):
/// the next request may be seconds away (an expert call, a RankSVM fit).
pub const DEFAULT_IDLE_BUDGET: Duration = Duration::from_millis(1);

/// Longest single block on an Event; liveness of the peer is checked
/// between two blocks, so a waiter never sleeps forever on a dead peer.
pub const DEFAULT_PARK_SLICE: Duration = Duration::from_millis(50);

/// Budget of the spin-then-block strategy measured against the default
/// (the prototype of DESIGN §10 spun ~10–20 µs before blocking).
pub const SPIN_THEN_BLOCK_BUDGET: Duration = Duration::from_micros(20);

/// What a waiter does between two polls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PollMode {
    /// Busy-spin (`spin_loop` hint): only while busy processes ≤ cores.
    Spin,
    /// `sched_yield()`: give the core to another busy process.
    Yield,
}

/// Where in the protocol a waiter is; decides its budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Inside an episode or awaiting a reply: the peer answers within µs.
    Busy,
    /// Between episode batches: the next request may be far away.
    Idle,
}

/// A wait policy, the same for every waiter of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaitPolicy {
    /// Spin or yield between polls.
    pub poll: PollMode,
    /// Poll this long in a busy phase before parking.
    pub busy_budget: Duration,
    /// Poll this long in an idle phase before parking.
    pub idle_budget: Duration,
    /// Longest single block on the wake-up Event.
    pub park_slice: Duration,
    /// In [`PollMode::Spin`]: how long to spin before yielding.
    pub spin_before_yield: Duration,
    /// Follow every message with a notification, because the peer blocks
    /// after a short spin (spin-then-block); otherwise only control
    /// messages and messages to a peer that said it parked are notified.
    pub always_notify: bool,
}

impl WaitPolicy {
    /// DESIGN §10's policy: spin while `busy_processes ≤ cores`, yield-poll
    /// otherwise; park only after the long default budgets.
    ///
    /// ```
    /// use swarm_ppl_shared::wire::wait::{PollMode, WaitPolicy};
    /// assert_eq!(WaitPolicy::adaptive(2, 2).poll, PollMode::Spin);
    /// assert_eq!(WaitPolicy::adaptive(3, 2).poll, PollMode::Yield);
    /// ```
    pub fn adaptive(busy_processes: usize, cores: usize) -> Self {
        let poll = if busy_processes <= cores.max(1) {
            PollMode::Spin
        } else {
            PollMode::Yield
        };
        WaitPolicy {
            poll,
            busy_budget: DEFAULT_BUSY_BUDGET,
            idle_budget: DEFAULT_IDLE_BUDGET,
            park_slice: DEFAULT_PARK_SLICE,
            spin_before_yield: SPIN_BEFORE_YIELD,
            always_notify: false,
        }
    }

    /// The strategy DESIGN §10 measured as 5–20× slower: spin for `spin`,
    /// then block on the Event; every message is notified.
    pub fn spin_then_block(spin: Duration) -> Self {
        WaitPolicy {
            poll: PollMode::Spin,
            busy_budget: spin,
            idle_budget: spin,
            park_slice: DEFAULT_PARK_SLICE,
            spin_before_yield: spin,
            always_notify: true,
        }
    }

    /// The budget of `phase`.
    pub fn budget(&self, phase: Phase) -> Duration {
        match phase {
            Phase::Busy => self.busy_budget,
            Phase::Idle => self.idle_budget,
        }
    }
}

/// Polls between two clock reads while spinning (a `spin_loop` is a few ns).
const SPIN_POLLS_PER_CLOCK: u32 = 64;

/// How long a spinning waiter spins before it starts yielding: a peer on
/// another free core answers within a few µs (DESIGN §10: the busy-poll
/// round trip is ~1–1.5 µs plus compute). Past that, the core the peer
/// needs is taken — by another process of the machine — and spinning on
/// would only keep it from running ("pure spinning collapses").
pub const SPIN_BEFORE_YIELD: Duration = Duration::from_micros(50);
/// Polls between two clock reads while yielding (a yield is ≥ 0.3 µs).
const YIELD_POLLS_PER_CLOCK: u32 = 4;

/// One wait: pause between polls until the budget is spent.
#[derive(Debug, Clone)]
pub struct Poller {
    spinning: bool,
    spin_for: Duration,
    budget: Duration,
    start: Option<Instant>,
    polls: u32,
    per_clock: u32,
}

impl Poller {
    /// A wait in `phase` under `policy`.
    pub fn new(policy: &WaitPolicy, phase: Phase) -> Self {
        let per_clock = match policy.poll {
            PollMode::Spin => SPIN_POLLS_PER_CLOCK,
            PollMode::Yield => YIELD_POLLS_PER_CLOCK,
        };
        Poller {
            spinning: policy.poll == PollMode::Spin,
            spin_for: policy.spin_before_yield,
            budget: policy.budget(phase),
            start: None,
            polls: 0,
            per_clock,
        }
    }

    /// Pause once between two polls: spin (for at most the policy's
    /// `spin_before_yield`) or yield. Returns false once the budget is
    /// spent: time to park.
    #[inline]
    pub fn pause(&mut self) -> bool {
        self.polls = self.polls.wrapping_add(1);
        if self.spinning {
            std::hint::spin_loop();
        } else {
            std::thread::yield_now();
        }
        if !self.polls.is_multiple_of(self.per_clock) {
            return true;
        }
        let start = *self.start.get_or_insert_with(Instant::now);
        let elapsed = start.elapsed();
        if self.spinning && elapsed >= self.spin_for {
            self.spinning = false;
            self.per_clock = YIELD_POLLS_PER_CLOCK;
        }
        elapsed < self.budget
    }

    /// Polls so far (for callers that check something every n polls).
    pub fn polls(&self) -> u32 {
        self.polls
    }

    /// Time since the first clock read of this wait (zero before it).
    pub fn elapsed(&self) -> Duration {
        self.start.map_or(Duration::ZERO, |s| s.elapsed())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budgets_respect_the_spec_minimum() {
        let p = WaitPolicy::adaptive(3, 2);
        assert!(p.busy_budget >= MIN_PARK_BUDGET);
        assert!(p.idle_budget >= MIN_PARK_BUDGET);
        assert!(!p.always_notify);
        assert!(WaitPolicy::spin_then_block(SPIN_THEN_BLOCK_BUDGET).always_notify);
    }

    #[test]
    fn a_poller_runs_out_of_budget() {
        let mut policy = WaitPolicy::adaptive(1, 2);
        policy.busy_budget = Duration::from_micros(200);
        let mut p = Poller::new(&policy, Phase::Busy);
        let mut n = 0u64;
        while p.pause() {
            n += 1;
            assert!(n < 1 << 40);
        }
        assert!(p.elapsed() >= Duration::from_micros(200));
    }
}
