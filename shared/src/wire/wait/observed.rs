//! Across waits: what one waiter learned from its recent ones, and the
//! poll mode it uses next (spin, yield, block), with the probes back to a
//! faster mode; and, for a run gathered on one core ([`Observed::set_gathered`]),
//! why it never blocks there.

use super::stats;
use super::{Phase, PollMode, Poller, WaitPolicy, LONG_WAIT};
use std::time::Duration;

/// Long waits in a window that move a yielding waiter to blocking, as soon
/// as they are reached (a quarter: a few stray descheduled waits are not
/// load).
pub(super) const LONG_TO_BLOCK: u32 = 16;

/// Waits of a window with a slow yield ([`SLOW_YIELD`](super::SLOW_YIELD)) that move a
/// yielding waiter to blocking: each cost at least a slice, so four are
/// proof enough (against [`LONG_TO_BLOCK`] long waits, which may be a
/// slow peer).
pub(super) const SLOW_TO_BLOCK: u32 = 4;

/// Waits in one observation window.
pub(super) const WINDOW_WAITS: u32 = 64;

/// Waits of a window (of [`WINDOW_WAITS`]) that may outlast the spin before
/// a spinning waiter switches to yielding: replies that keep missing the
/// spin budget mean the peer is not running on a core of its own.
pub(super) const MISSES_TO_YIELD: u32 = 8;

/// Misses that end a probe at once: a probe is a yielding waiter trying
/// whether spinning pays again, and every miss costs a whole spin budget
/// (50 µs, several world steps), so it gives up on the fourth one (not the
/// first: a stray descheduling of the peer is not load).
pub(super) const PROBE_MISSES: u32 = 4;

/// Windows a yielding waiter first stays so before it probes spinning again
/// (the load may have gone).
pub(super) const FIRST_PROBE_AFTER: u32 = 4;

/// Longest wait between two probes, in windows: each failed probe doubles
/// the wait up to this, so a machine that stays loaded pays for a probe
/// about once every 256 × 64 waits (a few tenths of a second of stepping),
/// and one whose load went is back to spinning within that.
pub(super) const LAST_PROBE_AFTER: u32 = 256;

/// What one waiter learned from its recent waits, for a policy with
/// [`WaitPolicy::observe`]: whether replies arrive within the spin budget.
/// Spinning waiters whose replies keep missing it switch to `sched_yield()`;
/// yielding ones probe spinning again, less often after each failed probe.
///
/// Measured (docs/TRANSPORT.md): a probe that spun a whole window whatever
/// its misses, every 4 windows, cost half the throughput of pure yielding
/// with 2 agents + the orchestrator on 2 cores; hence the early end and the
/// back-off.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Observed {
    mode: PollMode,
    waits: u32,
    misses: u32,
    yield_windows: u32,
    /// Windows to yield before the next probe.
    probe_after: u32,
    /// The current spin is a probe (ends at [`PROBE_MISSES`]).
    probing: bool,
    /// Long waits ([`LONG_WAIT`]) in this window.
    long: u32,
    /// Waits with a slow yield ([`SLOW_YIELD`](super::SLOW_YIELD)) in this window.
    slow: u32,
    /// Windows spent blocking since the last switch.
    block_windows: u32,
    /// Windows to block before the next yield probe.
    yield_after: u32,
    /// The current yielding is a probe out of blocking (ends at
    /// [`PROBE_MISSES`] long waits).
    probing_yield: bool,
    /// The run's waiters are held on one core ([`Observed::set_gathered`]):
    /// yield, never block or spin.
    gathered: bool,
    switches: u32,
}

impl Observed {
    /// Start where `policy` says.
    pub fn new(policy: &WaitPolicy) -> Self {
        Observed {
            mode: policy.poll,
            waits: 0,
            misses: 0,
            yield_windows: 0,
            probe_after: FIRST_PROBE_AFTER,
            probing: false,
            long: 0,
            slow: 0,
            block_windows: 0,
            yield_after: FIRST_PROBE_AFTER,
            probing_yield: false,
            gathered: false,
            switches: 0,
        }
    }

    /// The run's waiters are now held on one core (`true`), or free to
    /// run on their cores again (`false`). Held on one core a waiter
    /// yields and never blocks or spins: a yield there hands the core to
    /// another waiter of the run within a microsecond; a park could leave
    /// the core idle, and an idle core pulls a CPU-bound neighbour onto it
    /// (docs/TRANSPORT.md, "Issue 27: gathering on one core"). Nor does a
    /// wait park at a slow yield ([`Poller::pause`]), though such a
    /// neighbour then shares the core: parked, the run's processes would
    /// show the kernel's load balancer a core as loaded as the others, and
    /// the neighbour stayed (measured: a hog kept the core for whole bench
    /// columns); runnable, they make it the busiest core, and the balancer
    /// moves the neighbour, the one task there it may move. A blocking
    /// waiter gathered yields at once. Only the long budget's fallback
    /// park is left, as for any wait.
    pub fn set_gathered(&mut self, gathered: bool) {
        self.gathered = gathered;
        if gathered && self.mode != PollMode::Yield {
            self.switch(PollMode::Yield);
        }
    }

    /// After a wait of a waiter that may be held on one core without
    /// having gathered itself (an agent, gathered by its orchestrator; any
    /// waiter started under `taskset -c N`): once it has moved to
    /// blocking, look whether it is on one CPU, and yield instead if it
    /// is ([`Observed::set_gathered`]). One system call, and only in
    /// blocking mode: never on the polling path of an unloaded run.
    pub fn yield_if_on_one_cpu(&mut self, policy: &WaitPolicy) {
        if policy.observe && self.mode == PollMode::Block && super::affinity::on_one_cpu() {
            self.set_gathered(true);
        }
    }

    /// Is this waiter held on one core with its run ([`Observed::set_gathered`])?
    pub fn gathered(&self) -> bool {
        self.gathered
    }

    /// The poll mode the next wait uses.
    pub fn mode(&self) -> PollMode {
        self.mode
    }

    /// Times the mode changed so far.
    pub fn switches(&self) -> u32 {
        self.switches
    }

    /// May this waiter park during its next wait? When it blocks, and
    /// when a wait of this window had a slow yield (it then parks as soon
    /// as a yield is slow again). A peer is asked to notify its replies
    /// only then (the orchestrator's `WAKE_ME`): a notification costs a
    /// system call that a polling waiter does not need.
    /// Never while gathered: a gathered waiter does not park at a slow
    /// yield ([`Observed::set_gathered`]).
    pub fn may_park(&self) -> bool {
        !self.gathered && (self.mode == PollMode::Block || self.slow > 0)
    }

    /// A wait in `phase` under `policy`, in the observed mode.
    pub fn poller(&self, policy: &WaitPolicy, phase: Phase) -> Poller {
        let mode = if policy.observe {
            self.mode
        } else {
            policy.poll
        };
        let mut p = Poller::with_mode(policy, phase, mode);
        if self.gathered {
            p.park_at_slow_yield = false;
        }
        p
    }

    /// The same wait resumed after it parked (`before` its poller until
    /// then): a new poller that keeps what the wait saw (a slow yield: it
    /// parks again after a few polls rather than polling a budget).
    pub fn resumed(&self, policy: &WaitPolicy, phase: Phase, before: &Poller) -> Poller {
        let mut p = self.poller(policy, phase);
        p.slow_yield = before.slow_yield;
        p
    }

    /// Learn from a finished wait of [`Phase::Step`] that did not park
    /// (others are ignored: a control reply may take long for reasons of
    /// its own).
    pub fn record(&mut self, policy: &WaitPolicy, phase: Phase, wait: &Poller) {
        self.learn(
            policy,
            phase,
            wait.outlasted_spin(),
            wait.elapsed(),
            wait.slow_yield(),
            false,
        );
    }

    /// Learn from a finished wait of [`Phase::Step`] that parked on the
    /// Event: it outlasted any spin, and took `elapsed` in all; `wait` is
    /// its poller (what it saw before it parked).
    pub fn record_parked(
        &mut self,
        policy: &WaitPolicy,
        phase: Phase,
        elapsed: Duration,
        wait: &Poller,
    ) {
        self.learn(policy, phase, true, elapsed, wait.slow_yield(), true);
    }

    /// Learn from a finished wait whose last poller is `wait`: `parked` is
    /// the time spent before and in parking when it parked (its pollers
    /// were replaced after each park), `None` when it did not.
    pub fn record_wait(
        &mut self,
        policy: &WaitPolicy,
        phase: Phase,
        wait: &Poller,
        parked: Option<Duration>,
    ) {
        match parked {
            None => self.record(policy, phase, wait),
            Some(p) => self.record_parked(policy, phase, p + wait.elapsed(), wait),
        }
    }

    fn learn(
        &mut self,
        policy: &WaitPolicy,
        phase: Phase,
        outlasted_spin: bool,
        elapsed: Duration,
        slow_yield: bool,
        parked: bool,
    ) {
        if phase != Phase::Step {
            return;
        }
        let mode = if policy.observe {
            self.mode
        } else {
            policy.poll
        };
        stats::count(mode, elapsed, parked, slow_yield);
        if !policy.observe {
            return;
        }
        self.waits += 1;
        if elapsed >= LONG_WAIT {
            self.long += 1;
        }
        if slow_yield {
            self.slow += 1;
        }
        match self.mode {
            PollMode::Spin if outlasted_spin => {
                self.misses += 1;
                if self.probing && self.misses >= PROBE_MISSES {
                    // The probe failed: back to yielding, probe later.
                    self.probe_after = (self.probe_after * 2).min(LAST_PROBE_AFTER);
                    self.switch(PollMode::Yield);
                    return;
                }
            }
            // Gathered on one core, a waiter never blocks (set_gathered).
            PollMode::Yield if self.gathered => {}
            PollMode::Yield if self.probing_yield && self.long >= PROBE_MISSES => {
                // Yielding still loses whole slices: block again, probe later.
                self.yield_after = (self.yield_after * 2).min(LAST_PROBE_AFTER);
                self.switch(PollMode::Block);
                return;
            }
            PollMode::Yield if self.slow >= SLOW_TO_BLOCK && !self.probing_yield => {
                // Yields hand the core away for whole slices: block now.
                self.switch(PollMode::Block);
                return;
            }
            PollMode::Yield if self.long >= LONG_TO_BLOCK => {
                // Enough long waits for the window's verdict: each one more
                // costs a scheduler slice, so block now, not at its end.
                self.switch(PollMode::Block);
                return;
            }
            _ => {}
        }
        if self.waits < WINDOW_WAITS {
            return;
        }
        let next = match self.mode {
            PollMode::Spin if self.misses >= MISSES_TO_YIELD => PollMode::Yield,
            PollMode::Spin => {
                // A probe that held a whole window: spinning pays again.
                self.probing = false;
                self.probe_after = FIRST_PROBE_AFTER;
                PollMode::Spin
            }
            PollMode::Yield => {
                if self.probing_yield {
                    // A yield probe that held a window: yielding pays again.
                    self.probing_yield = false;
                    self.yield_after = FIRST_PROBE_AFTER;
                }
                if self.gathered {
                    // One core for the run: a spinning waiter would only
                    // keep its peer from running.
                    PollMode::Yield
                } else if time_to_probe(&mut self.yield_windows, self.probe_after) {
                    self.probing = true;
                    PollMode::Spin
                } else {
                    PollMode::Yield
                }
            }
            PollMode::Block => {
                if time_to_probe(&mut self.block_windows, self.yield_after) {
                    self.probing_yield = true;
                    PollMode::Yield
                } else {
                    PollMode::Block
                }
            }
        };
        if next != self.mode {
            self.switch(next);
        }
        self.waits = 0;
        self.misses = 0;
        self.long = 0;
        self.slow = 0;
    }

    fn switch(&mut self, mode: PollMode) {
        if mode != PollMode::Spin {
            self.probing = false;
        }
        if mode != PollMode::Yield {
            self.probing_yield = false;
        }
        self.mode = mode;
        self.switches += 1;
        self.yield_windows = 0;
        self.block_windows = 0;
        self.waits = 0;
        self.misses = 0;
        self.long = 0;
        self.slow = 0;
    }
}

/// One more window held in a slower mode (yield, block): whether it is
/// time to probe the next faster one, `after` windows in.
fn time_to_probe(windows: &mut u32, after: u32) -> bool {
    *windows += 1;
    *windows >= after
}
