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
//!
//! Escalation: within one wait, spin → `sched_yield()` → park when a yield
//! hands the core away for a slice (CPU-bound neighbours; [`SLOW_YIELD`]);
//! across waits, [`Observed`] moves a waiter between spinning, yielding and
//! blocking from what its recent waits saw, and probes the faster mode
//! again with a back-off. A waiter whose replies come never parks.

use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

pub mod affinity;
mod observed;
mod slice;
pub mod stats;

pub use observed::Observed;
#[cfg(test)]
use observed::{
    FIRST_PROBE_AFTER, LAST_PROBE_AFTER, LONG_TO_BLOCK, PROBE_MISSES, SLOW_TO_BLOCK, WINDOW_WAITS,
};
pub use slice::{current_slice, request_short_slice, reset_slice_in_child, WAITER_SLICE};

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
    /// Spin [`BLOCK_SPIN`], then block on the wake-up Event (the peer is
    /// told to notify: `always_notify`, a `Parked` note, or the sensor
    /// batch's `WAKE_ME` flag). Reached only by observation, when yielding
    /// waits keep lasting whole scheduler slices (CPU-bound neighbours).
    Block,
}

/// Where in the protocol a waiter is; decides its budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Inside an episode or awaiting a reply: the peer answers within µs.
    Busy,
    /// Awaiting a per-step reply (a motor batch): as [`Phase::Busy`], and
    /// the waits an [`Observed`] learns from.
    Step,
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
    /// Re-decide spin or yield during the run from what the waiter
    /// observes ([`Observed`]); `poll` is only where it starts.
    pub observe: bool,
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
            observe: false,
        }
    }

    /// The default of every run: start as [`WaitPolicy::adaptive`] says
    /// for `busy_processes` on `cores`, then let each waiter re-decide from
    /// its own waits ([`Observed`]): load that comes later (or goes) is
    /// seen in the replies' latency, not in a count taken at spawn.
    pub fn observing(busy_processes: usize, cores: usize) -> Self {
        WaitPolicy {
            observe: true,
            ..WaitPolicy::adaptive(busy_processes, cores)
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
            observe: false,
        }
    }

    /// Block from the start, as an observing waiter does once yielding
    /// waits last whole slices ([`PollMode::Block`]): spin [`BLOCK_SPIN`],
    /// then park; hot replies are notified only when asked (`WAKE_ME`),
    /// parked agents are woken after their `Parked` note. Measured beside
    /// the others by `bench --wait-strategies`; tests use it to drive the
    /// blocking path end to end.
    pub fn blocking() -> Self {
        WaitPolicy {
            poll: PollMode::Block,
            ..WaitPolicy::adaptive(1, 1)
        }
    }

    /// The budget of `phase`.
    pub fn budget(&self, phase: Phase) -> Duration {
        match phase {
            Phase::Busy | Phase::Step => self.busy_budget,
            Phase::Idle => self.idle_budget,
        }
    }
}

/// How long a blocking waiter ([`PollMode::Block`]) spins before it parks:
/// the spin-then-block strategy's budget, the one that held best under
/// `bench --load 2` (docs/TRANSPORT.md).
pub const BLOCK_SPIN: Duration = SPIN_THEN_BLOCK_BUDGET;

/// A wait at least this long counts as *long*: a yield that handed the core
/// to a CPU-bound neighbour for a scheduler slice (under `--load 2` a
/// yield-polled step waited 2.5–11.6 ms), or a peer so slow that a 40–85 µs
/// wake-up (DESIGN §10) is under a tenth of the wait. Either way blocking
/// costs less than polling.
pub const LONG_WAIT: Duration = Duration::from_millis(1);

/// A few `sched_yield()`s (between two clock reads) that took this long
/// handed the core to another task for a whole scheduler slice: an
/// unloaded yield returns within a microsecond, and none of a run's own
/// processes computes this long between two of its waits below 64 robots
/// (a world step of 64 robots × 7 lanes is ≈ 0.8 ms, DESIGN §10). Polling
/// on would lose a slice per yield while the reply may have come long ago;
/// an observing waiter parks at once instead ([`Poller::pause`]).
pub const SLOW_YIELD: Duration = LONG_WAIT;

/// Polls between two clock reads while spinning (a `spin_loop` is a few ns).
const SPIN_POLLS_PER_CLOCK: u32 = 64;

/// How long a spinning waiter spins before it starts yielding: a peer on
/// another free core answers within a few µs (DESIGN §10: the busy-poll
/// round trip is ~1–1.5 µs plus compute). Past that, the core the peer
/// needs is taken — by another process of the machine — and spinning on
/// would only keep it from running ("pure spinning collapses").
pub const SPIN_BEFORE_YIELD: Duration = Duration::from_micros(50);
/// Polls between two clock reads while yielding: every one. A clock read
/// (vDSO, ≈ 20 ns) is cheap next to a yield (≥ 0.3 µs), and under CPU hogs
/// a wait often ends after one or two yields that each lost a slice: with
/// a read every 4 polls such a wait never saw its own clock (issue 27: the
/// waits of the collapsed runs measured 0 µs and never escalated).
const YIELD_POLLS_PER_CLOCK: u32 = 1;

/// One wait: pause between polls until the budget is spent.
#[derive(Debug, Clone)]
pub struct Poller {
    spinning: bool,
    started_spinning: bool,
    spin_for: Duration,
    budget: Duration,
    start: Option<Instant>,
    /// The last clock read.
    clock: Option<Instant>,
    polls: u32,
    per_clock: u32,
    /// Yields between two clock reads took [`SLOW_YIELD`] or longer.
    slow_yield: bool,
    /// Park at a slow yield rather than poll on (observing policies in a
    /// busy phase: the peer notifies a parked waiter), unless gathered on
    /// one core ([`Observed::set_gathered`]).
    park_at_slow_yield: bool,
}

impl Poller {
    /// A wait in `phase` under `policy`.
    pub fn new(policy: &WaitPolicy, phase: Phase) -> Self {
        Self::with_mode(policy, phase, policy.poll)
    }

    /// A wait in `phase` under `policy`, polling in `mode` (an observing
    /// waiter's current one).
    fn with_mode(policy: &WaitPolicy, phase: Phase, mode: PollMode) -> Self {
        // The wait's clock starts now, not at its first poll: a first yield
        // that lost the core for a slice is then seen as slow.
        let now = Instant::now();
        let mut p = Poller {
            spinning: false,
            started_spinning: false,
            spin_for: policy.spin_before_yield,
            budget: policy.budget(phase),
            start: Some(now),
            clock: Some(now),
            polls: 0,
            per_clock: YIELD_POLLS_PER_CLOCK,
            slow_yield: false,
            park_at_slow_yield: policy.observe && phase != Phase::Idle,
        };
        p.set_mode(mode);
        p
    }

    /// Pause once between two polls: spin (for at most the policy's
    /// `spin_before_yield`) or yield. Returns false once the budget is
    /// spent, or — for an observing policy in a busy phase — at a slow
    /// yield ([`SLOW_YIELD`]): time to park. The escalation of one wait:
    /// spin while the peer may be on a core of its own, yield while yields
    /// come straight back (the peer or another waiter of the run got the
    /// core), park once a yield hands the core away for a slice. A reply
    /// arriving meanwhile ends the wait before any of it: a waiter that
    /// makes progress never blocks.
    #[inline]
    pub fn pause(&mut self) -> bool {
        self.polls = self.polls.wrapping_add(1);
        let yielded = !self.spinning;
        if self.spinning {
            std::hint::spin_loop();
        } else {
            std::thread::yield_now();
        }
        if !self.polls.is_multiple_of(self.per_clock) {
            return true;
        }
        let now = Instant::now();
        let start = *self.start.get_or_insert(now);
        if yielded && self.clock.is_some_and(|c| now - c >= SLOW_YIELD) {
            self.slow_yield = true;
        }
        self.clock = Some(now);
        let elapsed = now - start;
        if self.spinning && elapsed >= self.spin_for {
            self.spinning = false;
            self.per_clock = YIELD_POLLS_PER_CLOCK;
        }
        if self.slow_yield && self.park_at_slow_yield && yielded {
            return false;
        }
        elapsed < self.budget
    }

    #[cfg(test)]
    fn mode_for_tests(&self) -> PollMode {
        if self.spinning {
            PollMode::Spin
        } else {
            PollMode::Yield
        }
    }

    /// Did a yield of this wait hand the core away for a slice
    /// ([`SLOW_YIELD`])?
    pub fn slow_yield(&self) -> bool {
        self.slow_yield
    }

    fn set_mode(&mut self, mode: PollMode) {
        self.spinning = mode != PollMode::Yield;
        // A blocking waiter's spin is not a spin budget it can miss.
        self.started_spinning = mode == PollMode::Spin;
        self.per_clock = match mode {
            PollMode::Spin | PollMode::Block => SPIN_POLLS_PER_CLOCK,
            PollMode::Yield => YIELD_POLLS_PER_CLOCK,
        };
        if mode == PollMode::Block {
            self.spin_for = self.spin_for.min(BLOCK_SPIN);
            self.budget = self.budget.min(BLOCK_SPIN);
        }
    }

    /// True if this wait spun its whole spin budget and had to go on
    /// (the reply did not come while the waiter spun).
    pub fn outlasted_spin(&self) -> bool {
        self.started_spinning && !self.spinning
    }

    /// Polls so far (for callers that check something every n polls).
    pub fn polls(&self) -> u32 {
        self.polls
    }

    /// Time since this wait began (its poller was made).
    pub fn elapsed(&self) -> Duration {
        self.start.map_or(Duration::ZERO, |s| s.elapsed())
    }
}

#[cfg(test)]
mod tests;
