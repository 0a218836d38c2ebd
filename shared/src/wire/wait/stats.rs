//! What the per-step waits of this process did, for `swarm-ppl bench`
//! (issue 27: what do the waiters do when a run collapses under load?).
//!
//! Off by default: [`enable`] turns it on for the process (the bench does,
//! before its process columns). When off, a wait pays one relaxed load of
//! a flag; when on, a few relaxed atomic adds per wait (not per poll).

use super::PollMode;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Duration;

static ENABLED: AtomicBool = AtomicBool::new(false);

/// Per mode (spin, yield, block): waits, ns spent in them.
static WAITS: [AtomicU64; 3] = [const { AtomicU64::new(0) }; 3];
static NANOS: [AtomicU64; 3] = [const { AtomicU64::new(0) }; 3];
/// Waits that parked on the Event, and the ns they took.
static PARKED: AtomicU64 = AtomicU64::new(0);
static PARKED_NANOS: AtomicU64 = AtomicU64::new(0);
/// Waits in which a `sched_yield()` lost the core for a slice.
static SLOW_YIELDS: AtomicU64 = AtomicU64::new(0);
/// Waits of at least [`super::LONG_WAIT`].
static LONG: AtomicU64 = AtomicU64::new(0);

/// Count this process's per-step waits from now on.
pub fn enable() {
    ENABLED.store(true, Ordering::Relaxed);
}

fn index(mode: PollMode) -> usize {
    match mode {
        PollMode::Spin => 0,
        PollMode::Yield => 1,
        PollMode::Block => 2,
    }
}

/// Count one finished per-step wait (called by [`super::Observed`]).
#[inline]
pub(super) fn count(mode: PollMode, elapsed: Duration, parked: bool, slow_yield: bool) {
    if !ENABLED.load(Ordering::Relaxed) {
        return;
    }
    let ns = elapsed.as_nanos() as u64;
    WAITS[index(mode)].fetch_add(1, Ordering::Relaxed);
    NANOS[index(mode)].fetch_add(ns, Ordering::Relaxed);
    if parked {
        PARKED.fetch_add(1, Ordering::Relaxed);
        PARKED_NANOS.fetch_add(ns, Ordering::Relaxed);
    }
    if slow_yield {
        SLOW_YIELDS.fetch_add(1, Ordering::Relaxed);
    }
    if elapsed >= super::LONG_WAIT {
        LONG.fetch_add(1, Ordering::Relaxed);
    }
}

/// The counts since the last [`take`] (or [`enable`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WaitStats {
    /// Per-step waits begun spinning, yielding, blocking.
    pub waits: [u64; 3],
    /// Time in them, per mode.
    pub time: [Duration; 3],
    /// Waits that parked on the Event (any mode), and their time.
    pub parked: u64,
    /// Time of the parked waits.
    pub parked_time: Duration,
    /// Waits in which a yield lost the core for a slice.
    pub slow_yields: u64,
    /// Waits of at least [`super::LONG_WAIT`].
    pub long: u64,
}

/// The counts so far, reset to zero.
pub fn take() -> WaitStats {
    let t = |a: &AtomicU64| a.swap(0, Ordering::Relaxed);
    let mut s = WaitStats {
        parked: t(&PARKED),
        parked_time: Duration::from_nanos(t(&PARKED_NANOS)),
        slow_yields: t(&SLOW_YIELDS),
        long: t(&LONG),
        ..WaitStats::default()
    };
    for i in 0..3 {
        s.waits[i] = t(&WAITS[i]);
        s.time[i] = Duration::from_nanos(t(&NANOS[i]));
    }
    s
}

impl std::ops::AddAssign for WaitStats {
    fn add_assign(&mut self, o: WaitStats) {
        for i in 0..3 {
            self.waits[i] += o.waits[i];
            self.time[i] += o.time[i];
        }
        self.parked += o.parked;
        self.parked_time += o.parked_time;
        self.slow_yields += o.slow_yields;
        self.long += o.long;
    }
}
