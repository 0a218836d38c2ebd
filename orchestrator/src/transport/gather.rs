//! The driving thread held on one core, for both agent transports
//! (`process/gather.rs`, `threads.rs`): issue 27's gathering. A thread's
//! affinity is its own, so what is held is the thread that drives the
//! agents; the bench drives several transports from one thread, which is
//! given its cores back when the last of them lets go.

use super::process::{online_cores, other_running_tasks};
use std::cell::RefCell;
use swarm_ppl_shared::wire::wait::affinity::{current_cpu, set_thread_cpus, thread_cpus, CpuSet};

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
pub(crate) fn hold_driving_thread() -> Option<(usize, CpuSet)> {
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
pub(crate) fn release_driving_thread() {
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

/// Do the machine's other running tasks leave a core free beside the
/// driving thread's? Then a gathered run may spread out again.
pub(crate) fn unloaded() -> bool {
    other_running_tasks() + 1 < online_cores()
}
