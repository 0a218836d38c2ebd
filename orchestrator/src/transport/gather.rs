//! The driving thread held on one core, for both agent transports
//! (`process/gather.rs`, `threads.rs`): issue 27's gathering. A thread's
//! affinity is its own, so what is held is the thread that drives the
//! agents; the bench drives several transports from one thread, which is
//! given its cores back when the last of them lets go.

use std::cell::RefCell;
use std::time::{Duration, Instant};
use swarm_ppl_shared::wire::wait::affinity::{current_cpu, set_thread_cpus, thread_cpus, CpuSet};
use swarm_ppl_shared::wire::wait::{Observed, PollMode, WaitPolicy};

/// One transport's run held on one core: where, the driving thread's CPUs
/// before, and whether another core sits idle meanwhile. Both transports
/// keep one while held and move their agents themselves (processes by
/// pid, threads by following [`Gathered::cpu`]).
#[derive(Debug)]
pub(crate) struct Gathered {
    cpu: usize,
    before: CpuSet,
    watch: IdleWatch,
}

impl Gathered {
    /// After a per-step wait: hold the driving thread on its core once
    /// `observed` moved to blocking under an observing `policy`, and tell
    /// `observed` it is gathered. `None` when it did not move, or when the
    /// kernel refuses affinity calls (the run then blocks, as before).
    pub(crate) fn if_blocking(policy: &WaitPolicy, observed: &mut Observed) -> Option<Gathered> {
        if !policy.observe || observed.mode() != PollMode::Block {
            return None;
        }
        let (cpu, before) = hold_driving_thread()?;
        tracing::debug!(cpu, "CPU hogs on every core: the run gathered on one");
        observed.set_gathered(true);
        Some(Gathered {
            cpu,
            before,
            watch: IdleWatch::start(),
        })
    }

    /// The core the run is held on.
    pub(crate) fn cpu(&self) -> usize {
        self.cpu
    }

    /// The CPUs the driving thread had before, which its agents get back.
    pub(crate) fn before(&self) -> &CpuSet {
        &self.before
    }

    /// At the start of an episode batch: did another core sit idle while
    /// the run was held ([`IdleWatch`])? Then it should scatter.
    pub(crate) fn core_idle_beside(&mut self) -> bool {
        self.watch.core_idle_beside(self.cpu)
    }

    /// Let go of the driving thread (the last user gives it its CPUs
    /// back), and tell `observed` it is no longer gathered. The agents are
    /// the caller's to move first.
    pub(crate) fn release(self, observed: &mut Observed) {
        release_driving_thread();
        observed.set_gathered(false);
    }
}

/// The driving thread, while held on one core.
#[derive(Debug)]
struct HeldThread {
    cpu: usize,
    /// Its CPUs before (what the user's `taskset` left it, or all).
    before: CpuSet,
    /// The agent sets (process or thread transports) gathered on it.
    users: usize,
}

thread_local! {
    static HELD: RefCell<Option<HeldThread>> = const { RefCell::new(None) };
}

/// Hold the calling (driving) thread on the core it runs on, or count one
/// more user if it is held already; the core and the CPUs it had before.
fn hold_driving_thread() -> Option<(usize, CpuSet)> {
    HELD.with_borrow_mut(|held| {
        if let Some(h) = held {
            h.users += 1;
            return Some((h.cpu, h.before));
        }
        let (Ok(before), Some(cpu)) = (thread_cpus(0), current_cpu()) else {
            return None;
        };
        if let Err(e) = set_thread_cpus(0, &CpuSet::one(cpu)) {
            tracing::debug!(%e, "cannot hold the driving thread on one core");
            return None;
        }
        *held = Some(HeldThread {
            cpu,
            before,
            users: 1,
        });
        Some((cpu, before))
    })
}

/// One user of the held driving thread lets go; the last gives the thread
/// its CPUs back.
fn release_driving_thread() {
    HELD.with_borrow_mut(|held| {
        let Some(h) = held else {
            return;
        };
        h.users -= 1;
        if h.users == 0 {
            if let Err(e) = set_thread_cpus(0, &h.before) {
                tracing::debug!(%e, "cannot give the driving thread its cores back");
            }
            *held = None;
        }
    });
}

/// Shortest time a held run watches the other cores before it may judge
/// them idle: `/proc/stat` counts in clock ticks (10 ms), and a bench batch
/// lasts ≈ 20 ms.
const IDLE_WATCH_SPAN: Duration = Duration::from_millis(200);

/// A core idle this share of the watched time is wasted by holding the run
/// on one: give the run its cores back.
const IDLE_SHARE: f64 = 0.25;

/// What tells a held run that a core sits idle beside it: the hogs that
/// made it gather are gone (or never were on that core), or other runs
/// are held on the same core (a sweep's jobs). Read at the start of each
/// episode batch; `/proc/stat`, where the idle time of each CPU is.
#[derive(Debug)]
struct IdleWatch {
    at: Instant,
    idle: Vec<(usize, u64)>,
}

impl IdleWatch {
    /// Start watching now.
    fn start() -> Self {
        IdleWatch {
            at: Instant::now(),
            idle: idle_ticks(),
        }
    }

    /// Did a CPU other than `held` sit idle for [`IDLE_SHARE`] of the time
    /// since the watch (re)started, [`IDLE_WATCH_SPAN`] at least? The watch
    /// restarts each time it can judge.
    fn core_idle_beside(&mut self, held: usize) -> bool {
        let span = self.at.elapsed();
        if span < IDLE_WATCH_SPAN {
            return false;
        }
        let now = idle_ticks();
        // SAFETY: sysconf has no preconditions.
        let hz = unsafe { libc::sysconf(libc::_SC_CLK_TCK) }.max(1) as f64;
        let idle = idle_beside(&self.idle, &now, span, hz, held);
        *self = IdleWatch {
            at: Instant::now(),
            idle: now,
        };
        idle
    }
}

/// Was a CPU other than `held` idle for [`IDLE_SHARE`] of `span`, from
/// its idle ticks `before` and `now` at `hz` ticks a second?
fn idle_beside(
    before: &[(usize, u64)],
    now: &[(usize, u64)],
    span: Duration,
    hz: f64,
    held: usize,
) -> bool {
    now.iter().any(|&(cpu, ticks)| {
        let was = before.iter().find(|&&(c, _)| c == cpu).map(|&(_, t)| t);
        cpu != held
            && was.is_some_and(|b| {
                ticks.saturating_sub(b) as f64 / hz >= IDLE_SHARE * span.as_secs_f64()
            })
    })
}

/// Idle time of each CPU so far (idle + iowait, in clock ticks), from
/// `/proc/stat`; empty where it cannot be read (the run then stays held
/// until its agents are dropped).
fn idle_ticks() -> Vec<(usize, u64)> {
    let Ok(text) = std::fs::read_to_string("/proc/stat") else {
        return Vec::new();
    };
    text.lines()
        .filter_map(|line| {
            let mut f = line.split_whitespace();
            let cpu = f.next()?.strip_prefix("cpu")?.parse().ok()?;
            let v: Vec<u64> = f.take(5).filter_map(|x| x.parse().ok()).collect();
            Some((cpu, *v.get(3)? + *v.get(4)?))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_another_core_idle_for_a_quarter_of_the_span_counts() {
        let span = Duration::from_millis(400);
        let before = [(0, 1000), (1, 2000)];
        // 100 ticks a second: a quarter of 400 ms is 10 ticks.
        assert!(idle_beside(
            &before,
            &[(0, 1000), (1, 2010)],
            span,
            100.0,
            0
        ));
        assert!(!idle_beside(
            &before,
            &[(0, 1000), (1, 2009)],
            span,
            100.0,
            0
        ));
        // The held core's own idleness is not a free core.
        assert!(!idle_beside(
            &before,
            &[(0, 1040), (1, 2000)],
            span,
            100.0,
            0
        ));
        // A CPU missing from the first reading (hot-plugged) says nothing.
        assert!(!idle_beside(
            &before,
            &[(0, 1000), (1, 2000), (2, 99)],
            span,
            100.0,
            0
        ));
    }

    #[test]
    fn proc_stat_gives_every_cpu_this_thread_may_run_on() {
        let ticks = idle_ticks();
        for cpu in thread_cpus(0).unwrap().cpus() {
            assert!(ticks.iter().any(|&(c, _)| c == cpu), "cpu {cpu}: {ticks:?}");
        }
        // And one line per online CPU (`process::online_cores` counts them
        // so; called directly here, since `process` imports this module).
        // SAFETY: sysconf has no preconditions.
        let online = unsafe { libc::sysconf(libc::_SC_NPROCESSORS_ONLN) };
        assert_eq!(ticks.len() as i64, online as i64, "{ticks:?}");
    }
}
