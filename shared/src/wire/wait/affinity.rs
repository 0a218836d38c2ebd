//! CPU affinity of a run's waiters: gathering them on one core when
//! CPU-bound neighbours take every core, and giving the cores back.
//!
//! Why (docs/TRANSPORT.md, "Issue 27: gathering on one core"): beside
//! CPU hogs on every core, each hand-over between the orchestrator and an
//! agent costs a scheduler slice when polled and a wake-up (≈ 70 µs per
//! step here) when blocked, so two robots ran at 0.06–0.09× the
//! single-thread loop. With the run's waiters on one core, a yield hands
//! that core to another waiter of the run within a microsecond, and the
//! kernel's load balancer moves the hogs (which it may move; the waiters it
//! may not) to the other cores. The core is never left idle while the run
//! steps (its waiters yield, they do not block there), so no idle balance
//! pulls a hog back onto it.
//!
//! A thread's affinity is per thread (`sched_setaffinity(tid)`); an
//! agent's every thread is moved (`/proc/PID/task`).

use std::io;

/// A set of CPUs (`cpu_set_t`).
#[derive(Clone, Copy)]
pub struct CpuSet(libc::cpu_set_t);

impl std::fmt::Debug for CpuSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.cpus()).finish()
    }
}

impl PartialEq for CpuSet {
    fn eq(&self, other: &Self) -> bool {
        self.cpus().eq(other.cpus())
    }
}

impl CpuSet {
    /// The set of one CPU.
    pub fn one(cpu: usize) -> Self {
        // SAFETY: cpu_set_t is a plain bit array; all zeroes is the empty set.
        let mut set: libc::cpu_set_t = unsafe { std::mem::zeroed() };
        // SAFETY: CPU_SET bounds-checks `cpu` against the set's size.
        unsafe { libc::CPU_SET(cpu, &mut set) };
        CpuSet(set)
    }

    /// How many CPUs the set holds.
    pub fn count(&self) -> usize {
        // SAFETY: reads the set it is given.
        unsafe { libc::CPU_COUNT(&self.0) as usize }
    }

    /// The CPUs of the set, lowest first.
    pub fn cpus(&self) -> impl Iterator<Item = usize> + '_ {
        let size = 8 * std::mem::size_of::<libc::cpu_set_t>();
        // SAFETY: CPU_ISSET bounds-checks its index.
        (0..size).filter(move |&c| unsafe { libc::CPU_ISSET(c, &self.0) })
    }
}

/// The CPUs thread `tid` may run on (0: the calling thread).
pub fn thread_cpus(tid: i32) -> io::Result<CpuSet> {
    // SAFETY: as in `CpuSet::one`.
    let mut set: libc::cpu_set_t = unsafe { std::mem::zeroed() };
    // SAFETY: the kernel writes at most the size it is given into `set`.
    let r = unsafe { libc::sched_getaffinity(tid, std::mem::size_of_val(&set), &mut set) };
    if r == 0 {
        Ok(CpuSet(set))
    } else {
        Err(io::Error::last_os_error())
    }
}

/// Let thread `tid` (0: the calling thread) run on `cpus` only.
pub fn set_thread_cpus(tid: i32, cpus: &CpuSet) -> io::Result<()> {
    // SAFETY: the kernel reads the set of the size it is given.
    let r = unsafe { libc::sched_setaffinity(tid, std::mem::size_of_val(&cpus.0), &cpus.0) };
    if r == 0 {
        Ok(())
    } else {
        Err(io::Error::last_os_error())
    }
}

/// The CPU the calling thread runs on now.
pub fn current_cpu() -> Option<usize> {
    // SAFETY: no arguments; -1 on error.
    let c = unsafe { libc::sched_getcpu() };
    usize::try_from(c).ok()
}

/// Is the calling thread held to a single CPU (gathered by its
/// orchestrator, or started so with `taskset`)? Then it never blocks in
/// its waits ([`super::Observed::set_gathered`]).
pub fn on_one_cpu() -> bool {
    thread_cpus(0).is_ok_and(|s| s.count() == 1)
}

/// The threads of process `pid` (`/proc/PID/task`); empty if it is gone.
pub fn threads_of(pid: u32) -> Vec<i32> {
    let Ok(dir) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return Vec::new();
    };
    dir.filter_map(|e| e.ok()?.file_name().to_str()?.parse().ok())
        .collect()
}
