//! Which transport a run uses: the choice the command line and run.json
//! name, here beside the transports so that the runner, which picks one,
//! depends on the transports and not on the command line.

swarm_ppl_shared::named_enum! { TransportKind:
    Local = "local", Threads = "threads", Processes = "processes",
}

/// How the orchestrator reaches the agents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TransportKind {
    /// Agents called in order from the step loop (one thread).
    Local,
    /// One thread per agent.
    Threads,
    /// One `robot-agent` process per robot over iceoryx2 (`run`'s default).
    Processes,
}

swarm_ppl_shared::named_enum! { TransportChoice:
    Auto = "auto", Local = "local", Threads = "threads", Processes = "processes",
}

/// The transport as the command line asks for it: one of the transports,
/// or `auto` (`sweep`'s default), which the runner resolves once it knows
/// how many runs it keeps busy at once ([`TransportChoice::resolve`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TransportChoice {
    /// Agent processes when the machine has a core for every process the
    /// runs at once keep busy (jobs × (robots + 1)), otherwise `local`.
    Auto,
    /// Agents called in order from the step loop (one thread).
    Local,
    /// One thread per agent.
    Threads,
    /// One `robot-agent` process per robot over iceoryx2.
    Processes,
}

impl From<TransportKind> for TransportChoice {
    fn from(kind: TransportKind) -> Self {
        match kind {
            TransportKind::Local => TransportChoice::Local,
            TransportKind::Threads => TransportChoice::Threads,
            TransportKind::Processes => TransportChoice::Processes,
        }
    }
}

impl TransportChoice {
    /// The transport for `jobs` runs at once of `robots` robots each on a
    /// machine of `cores` online cores. A run on agent processes keeps
    /// robots + 1 processes busy (each agent, and the orchestrator stepping
    /// the world); with fewer cores than that they wait for each other at
    /// every step's lockstep exchange, which made a 2-job two-robot sweep
    /// 3.25× slower than `local` on 2 cores (docs/PERFORMANCE.md). The
    /// numbers do not depend on the choice: every transport gives the same
    /// bytes.
    pub fn resolve(self, jobs: usize, robots: usize, cores: usize) -> TransportKind {
        match self {
            TransportChoice::Auto if cores >= busy_cores(jobs, robots) => TransportKind::Processes,
            TransportChoice::Auto => TransportKind::Local,
            TransportChoice::Local => TransportKind::Local,
            TransportChoice::Threads => TransportKind::Threads,
            TransportChoice::Processes => TransportKind::Processes,
        }
    }
}

/// Cores `jobs` runs on agent processes keep busy: jobs × (robots + 1).
pub fn busy_cores(jobs: usize, robots: usize) -> usize {
    jobs.saturating_mul(robots.saturating_add(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_takes_processes_only_with_a_core_for_each() {
        let auto = TransportChoice::Auto;
        // 2 jobs × (2 robots + 1) = 6 processes.
        assert_eq!(auto.resolve(2, 2, 2), TransportKind::Local);
        assert_eq!(auto.resolve(2, 2, 5), TransportKind::Local);
        assert_eq!(auto.resolve(2, 2, 6), TransportKind::Processes);
        assert_eq!(auto.resolve(1, 1, 2), TransportKind::Processes);
        for kind in TransportKind::ALL {
            assert_eq!(TransportChoice::from(kind).resolve(64, 64, 1), kind);
        }
    }
}
