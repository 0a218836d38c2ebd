//! Fault injection for the transport's tests: the environment variable
//! [`FAULT_ENV`] makes an agent misbehave in one of a few ways, so the
//! orchestrator's handling of each can be tested against the real binary.

/// Environment variable selecting a fault.
pub const FAULT_ENV: &str = "SWARM_PPL_AGENT_FAULT";

/// A way to misbehave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fault {
    /// Exit with an error before registering.
    FailAtStart,
    /// Register claiming another protocol version.
    WrongVersion,
    /// Send bytes that are no frame instead of registering.
    Garbage,
    /// Register, then never answer.
    Hang,
}

impl Fault {
    /// The fault named by [`FAULT_ENV`], if any.
    pub fn from_env() -> anyhow::Result<Option<Fault>> {
        match std::env::var(FAULT_ENV) {
            Err(_) => Ok(None),
            Ok(v) => Ok(Some(match v.as_str() {
                "fail-at-start" => Fault::FailAtStart,
                "wrong-version" => Fault::WrongVersion,
                "garbage" => Fault::Garbage,
                "hang" => Fault::Hang,
                other => anyhow::bail!(
                    "{FAULT_ENV}={other:?}: expected fail-at-start, wrong-version, garbage or hang"
                ),
            })),
        }
    }
}
