//! A short scheduler slice for the run's waiters (EEVDF's custom slice,
//! Linux ≥ 6.12), so that a waiter woken from a park runs at once instead
//! of after a CPU-bound neighbour's slice.
//!
//! Why (docs/TRANSPORT.md, "Issue 27's escalation"): with CPU hogs on
//! every core, a waiter that parks on its Event and is woken gets the core
//! only when the hog's slice ends (≈ 1.4 ms on this 2-core machine's
//! default slice), and every step of a run pays two such hand-overs. The
//! kernel lets a task ask for a shorter slice (`sched_setattr`,
//! `sched_runtime` of a `SCHED_OTHER` task, 0.1–100 ms): a woken task with a
//! shorter slice than the running one preempts it. Fairness is unchanged
//! (the waiter's share of the CPU is still decided by its weight); only
//! when it runs. Unprivileged; inherited by children, so the orchestrator
//! resets it in the children that are not waiters ([`reset_slice_in_child`]).

use std::time::Duration;

/// The slice a waiter asks for: the kernel's shortest custom slice. A step
/// of our processes computes ≈ 10 µs between two waits (DESIGN §10: 1.8 µs
/// per robot-step), so it is never cut by it.
pub const WAITER_SLICE: Duration = Duration::from_micros(100);

/// `struct sched_attr` of `sched_setattr(2)` (its first version, 56 bytes).
#[repr(C)]
#[derive(Default)]
struct SchedAttr {
    size: u32,
    sched_policy: u32,
    sched_flags: u64,
    sched_nice: i32,
    sched_priority: u32,
    sched_runtime: u64,
    sched_deadline: u64,
    sched_period: u64,
    sched_util_min: u32,
    sched_util_max: u32,
}

/// Set the calling thread's slice to `slice` (`Duration::ZERO`: the
/// kernel's default), keeping its nice value. A kernel without
/// custom slices accepts and ignores it.
fn set_slice(slice: Duration) -> std::io::Result<()> {
    // The call sets the nice value too: pass the thread's own (the sweep
    // runs at nice 19 and must stay there). getpriority returns -1 both
    // for nice -1 and for an error; errno tells them apart.
    // SAFETY: plain system calls on the calling thread; errno is ours.
    let nice = unsafe {
        *libc::__errno_location() = 0;
        libc::getpriority(libc::PRIO_PROCESS, 0)
    };
    if nice == -1 && std::io::Error::last_os_error().raw_os_error() != Some(0) {
        return Err(std::io::Error::last_os_error());
    }
    let attr = SchedAttr {
        size: std::mem::size_of::<SchedAttr>() as u32,
        sched_policy: libc::SCHED_OTHER as u32,
        sched_nice: nice,
        sched_runtime: slice.as_nanos() as u64,
        ..SchedAttr::default()
    };
    // SAFETY: `attr` is a valid, initialised `sched_attr` of the size it
    // names; pid 0 is the calling thread; flags 0 as the call requires.
    let r = unsafe { libc::syscall(libc::SYS_sched_setattr, 0, &attr as *const SchedAttr, 0u32) };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// Ask for [`WAITER_SLICE`] on the calling thread (the one that waits for
/// the peer). A failure (a kernel or sandbox that refuses the call) leaves
/// the default slice: waiting still works, only slower under CPU hogs.
pub fn request_short_slice() -> std::io::Result<()> {
    set_slice(WAITER_SLICE)
}

/// Back to the kernel's default slice, for a child started by a waiter
/// that is not one itself (it inherited the short slice through `fork`).
/// Async-signal-safe (one system call): fit for `pre_exec`.
pub fn reset_slice_in_child() -> std::io::Result<()> {
    set_slice(Duration::ZERO)
}

/// The calling thread's slice as `/proc/thread-self/sched` shows it
/// (`se.slice`, in ns), for tests and diagnostics; `None` where the file
/// or the field is missing.
pub fn current_slice() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/sched").ok()?;
    let line = text.lines().find(|l| l.starts_with("se.slice"))?;
    let ns: u64 = line.split(':').nth(1)?.trim().parse().ok()?;
    Some(Duration::from_nanos(ns))
}
