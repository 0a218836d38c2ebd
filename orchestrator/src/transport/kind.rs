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
    /// One `robot-agent` process per robot over iceoryx2 (the default).
    Processes,
}
