//! Gathering the run on one core when CPU-bound neighbours take every
//! core (issue 27; docs/TRANSPORT.md, "Issue 27: gathering on one core").
//!
//! The orchestrator's per-step waits tell it when hogs hold the cores: its
//! observer moves it to blocking after a few yields that each lost a
//! scheduler slice ([`Observed`](swarm_ppl_shared::wire::wait::Observed)).
//! Blocking there is DESIGN §10's floor (a wake-up per hand-over, 0.06–0.09×
//! the single-thread loop for two robots). Instead, the orchestrator holds
//! its driving thread and every thread of every agent on the core it runs
//! on, and all of them yield there: a yield hands the core to another
//! process of the run within a microsecond, and the load balancer moves the
//! hogs, which it may move, to the other cores (when it does; docs/TRANSPORT.md
//! measures how often on this machine). The agents notice it in
//! their own waits and yield too (`robot-agent/src/serve.rs`).
//!
//! The run stays held between its episode batches: the driving thread
//! goes on computing there (the ES, a RankSVM fit), so the core does not go
//! idle and pull a hog back onto it (measured: gathering anew at each
//! batch left a hog on the core for ≈ 150 ms of each). The cores are given
//! back at the start of a batch once another core sat idle for a quarter
//! of the time since the last look (`IdleWatch`: the hogs are gone, or
//! other runs were held on the same core), and when the agents are dropped.
//!
//! What is held is the driving thread (a thread's affinity is its own, so
//! the process's other threads — telemetry, the control plane — are not),
//! and with it every `ProcessAgents` it drives: the bench's columns share
//! one thread, and it is given its cores back when the last of them lets go.
//!
//! Waits move time, never values or their order: what a run computes is
//! the same gathered or not (`transport_equivalence`, `golden_runs`).

use super::ProcessAgents;
use crate::transport::gather::Gathered;
use swarm_ppl_shared::wire::wait::affinity::{set_thread_cpus, threads_of, CpuSet};

impl ProcessAgents {
    /// After a per-step wait: gather the run when the orchestrator's waits
    /// moved it to blocking, moving every thread of every agent to the
    /// driving thread's core.
    pub(super) fn gather_if_blocking(&mut self) {
        if self.gathered.is_some() {
            return;
        }
        let Some(g) = Gathered::if_blocking(&self.policy, &mut self.observed) else {
            return;
        };
        let one = CpuSet::one(g.cpu());
        for pid in self.pids() {
            hold(pid, &one);
        }
        self.gathered = Some(g);
    }

    /// At the start of an episode batch: give the run its cores back if
    /// another core sat idle while it was held.
    pub(super) fn scatter_if_a_core_idles(&mut self) {
        if self
            .gathered
            .as_mut()
            .is_some_and(Gathered::core_idle_beside)
        {
            tracing::debug!("a core is free again: the run scattered");
            self.scatter();
        }
    }

    /// Give the run its cores back (the load went; teardown).
    pub(super) fn scatter(&mut self) {
        let Some(g) = self.gathered.take() else {
            return;
        };
        // Every agent gets the CPUs it was spawned with (the driving
        // thread's before), also one respawned while the run was held.
        for pid in self.pids() {
            hold(pid, g.before());
        }
        g.release(&mut self.observed);
    }

    /// The core the run is held on now, if it is (for tests and the bench).
    pub fn gathered_on(&self) -> Option<usize> {
        self.gathered.as_ref().map(Gathered::cpu)
    }
}

/// Let every thread of process `pid` run on `cpus` only. An agent that is
/// gone is the supervisor's business, not this one's: skipped.
fn hold(pid: u32, cpus: &CpuSet) {
    for tid in threads_of(pid) {
        if let Err(e) = set_thread_cpus(tid, cpus) {
            tracing::debug!(pid, tid, %e, "cannot set an agent thread's cores");
        }
    }
}
