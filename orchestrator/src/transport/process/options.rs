//! Settings of the agent processes and where their binary is.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;
use swarm_ppl_shared::wire::wait::WaitPolicy;
use swarm_ppl_shared::{Error, Result};

/// Environment variable naming the `robot-agent` binary.
pub const AGENT_BIN_ENV: &str = "SWARM_PPL_AGENT_BIN";

/// Environment variable naming the directory under which every run keeps
/// its iceoryx2 root (default: [`default_ipc_dir`]).
pub const IPC_DIR_ENV: &str = "SWARM_PPL_IPC_DIR";

/// The per-user runtime directory (XDG Base Directory spec): private to
/// the user, removed at logout, on a tmpfs.
pub const RUNTIME_DIR_ENV: &str = "XDG_RUNTIME_DIR";

/// Where run domains live by default: `$XDG_RUNTIME_DIR/swarm-ppl-iox2`
/// when that variable names an absolute path, else
/// `<temp dir>/swarm-ppl-iox2-<uid>` — per user either way, so two users'
/// runs never share (or can tamper with) one directory.
pub fn default_ipc_dir() -> PathBuf {
    default_ipc_dir_from(std::env::var_os(RUNTIME_DIR_ENV).map(PathBuf::from))
}

fn default_ipc_dir_from(runtime: Option<PathBuf>) -> PathBuf {
    match runtime {
        Some(dir) if dir.is_absolute() => dir.join("swarm-ppl-iox2"),
        _ => {
            // SAFETY: geteuid has no preconditions and cannot fail.
            let uid = unsafe { libc::geteuid() };
            std::env::temp_dir().join(format!("swarm-ppl-iox2-{uid}"))
        }
    }
}

/// Environment variable setting the replay journal's limit in MiB
/// (default [`DEFAULT_JOURNAL_LIMIT_BYTES`]); the error of an episode too
/// large to replay names it.
pub const JOURNAL_LIMIT_ENV: &str = "SWARM_PPL_JOURNAL_LIMIT_MIB";

/// File name of the agent binary.
pub const AGENT_BIN_NAME: &str = "robot-agent";

/// How often an agent may fail to come back before the run gives up
/// (the issue: "an agent that cannot be restarted three times → error").
pub const MAX_RESTART_ATTEMPTS: u32 = 3;

/// Default time an agent has to start, register and open its ports.
/// Generous: 64 processes starting at once on a loaded 2-core machine.
pub const DEFAULT_START_TIMEOUT: Duration = Duration::from_secs(30);

/// Default time an agent has to answer one request before it is deemed
/// hung, killed and respawned.
pub const DEFAULT_REQUEST_TIMEOUT: Duration = Duration::from_secs(60);

/// Default bound of the replay journal (inputs since the last checkpoint).
pub const DEFAULT_JOURNAL_LIMIT_BYTES: usize = 1 << 30;

/// Output format of the agents' logs (one definition, in `shared`).
pub use swarm_ppl_shared::log_format::LogFormat;

/// Options of [`ProcessAgents::spawn`](super::ProcessAgents::spawn).
#[derive(Debug, Clone, Default)]
pub struct ProcessOptions {
    /// The agent binary; default: [`AGENT_BIN_ENV`], else next to the
    /// current executable, else in its parent directory.
    pub agent_bin: Option<PathBuf>,
    /// Directory holding the runs' iceoryx2 roots; default:
    /// [`IPC_DIR_ENV`], else [`default_ipc_dir`].
    pub ipc_dir: Option<PathBuf>,
    /// Agents log to `<dir>/agent-<index>.log` (appending across
    /// respawns); default: stderr.
    pub log_dir: Option<PathBuf>,
    /// Format of the agents' logs.
    pub log_format: LogFormat,
    /// The `-v` count the agents log at when `RUST_LOG` is not set (0:
    /// `info` to a log file, one line per expert call; `warn` to stderr).
    pub log_verbosity: u8,
    /// Wait policy; default: DESIGN §10's adaptive policy for N + 1 busy
    /// processes on this machine's cores.
    pub wait: Option<WaitPolicy>,
    /// Time to start and register; default [`DEFAULT_START_TIMEOUT`].
    pub start_timeout: Option<Duration>,
    /// Time to answer one request; default [`DEFAULT_REQUEST_TIMEOUT`].
    pub request_timeout: Option<Duration>,
    /// Bound of the replay journal in bytes; default: [`JOURNAL_LIMIT_ENV`]
    /// (MiB), else [`DEFAULT_JOURNAL_LIMIT_BYTES`]. The agents are
    /// checkpointed between episodes before the journal passes it; only an
    /// episode larger than the limit on its own cannot be replayed.
    pub journal_limit_bytes: Option<usize>,
    /// Extra environment of the agent processes (e.g. `RUST_LOG`).
    pub env: Vec<(OsString, OsString)>,
    /// A shutdown request (e.g. set by [`crate::shutdown::Shutdown`] on Ctrl-C):
    /// every wait returns an error once it is true, and dropping the
    /// agents then tears them down. `None`: waits ignore signals, and the
    /// caller stops between operations.
    pub shutdown: Option<Arc<AtomicBool>>,
}

impl ProcessOptions {
    pub(super) fn start_timeout(&self) -> Duration {
        self.start_timeout.unwrap_or(DEFAULT_START_TIMEOUT)
    }

    pub(super) fn request_timeout(&self) -> Duration {
        self.request_timeout.unwrap_or(DEFAULT_REQUEST_TIMEOUT)
    }

    /// The journal's bound in bytes: `journal_limit_bytes`, else
    /// [`JOURNAL_LIMIT_ENV`] in MiB, else the default. A value of the
    /// variable that is not a whole number of MiB, 1 or more, is refused
    /// (was: ignored with a warning, so a typo ran with the default).
    pub fn journal_limit(&self) -> Result<usize> {
        if let Some(bytes) = self.journal_limit_bytes {
            return Ok(bytes);
        }
        match std::env::var_os(JOURNAL_LIMIT_ENV) {
            None => Ok(DEFAULT_JOURNAL_LIMIT_BYTES),
            Some(value) => journal_limit_from(&value.to_string_lossy()),
        }
    }

    /// Where run domains live: `ipc_dir`, else [`IPC_DIR_ENV`], else
    /// [`default_ipc_dir`] (telemetry domains live there too).
    pub fn ipc_dir(&self) -> PathBuf {
        self.ipc_dir
            .clone()
            .or_else(|| std::env::var_os(IPC_DIR_ENV).map(PathBuf::from))
            .unwrap_or_else(default_ipc_dir)
    }
}

/// The journal's bound of [`JOURNAL_LIMIT_ENV`]` = value`, in bytes.
fn journal_limit_from(value: &str) -> Result<usize> {
    match value.trim().parse::<usize>() {
        Ok(mib) if mib >= 1 => Ok(mib.saturating_mul(1 << 20)),
        _ => Err(Error::input(format!(
            "{JOURNAL_LIMIT_ENV}={value:?}: accepted a whole number of MiB, 1 or more \
             (default {})",
            DEFAULT_JOURNAL_LIMIT_BYTES >> 20
        ))
        .with_hint(format!("unset {JOURNAL_LIMIT_ENV} for the default"))),
    }
}

/// Find the agent binary: `explicit`, else [`AGENT_BIN_ENV`], else next to
/// the current executable, else in its parent directory (tests run from
/// `target/release/deps/`).
pub fn find_agent_binary(explicit: Option<&Path>) -> Result<PathBuf> {
    let from_env = std::env::var_os(AGENT_BIN_ENV).map(PathBuf::from);
    let exe = std::env::current_exe().ok();
    locate(explicit, from_env.as_deref(), exe.as_deref())
}

fn locate(explicit: Option<&Path>, from_env: Option<&Path>, exe: Option<&Path>) -> Result<PathBuf> {
    let named = |p: &Path, by: &str| {
        if p.is_file() {
            Ok(p.to_path_buf())
        } else if p.is_dir() {
            Err(Error::input(format!(
                "the agent binary {} (from {by}) is a directory, not a program",
                p.display()
            ))
            .with_hint(format!(
                "name the `{AGENT_BIN_NAME}` binary in it, e.g. {}",
                p.join(AGENT_BIN_NAME).display()
            )))
        } else {
            Err(Error::input(format!(
                "the agent binary {} (from {by}) does not exist",
                p.display()
            ))
            .with_hint("build it with `cargo build --release -p robot-agent`"))
        }
    };
    if let Some(p) = explicit {
        return named(p, "the options");
    }
    if let Some(p) = from_env {
        return named(p, AGENT_BIN_ENV);
    }
    let dir = exe.and_then(Path::parent);
    let candidates = [dir, dir.and_then(Path::parent)];
    for d in candidates.into_iter().flatten() {
        let p = d.join(AGENT_BIN_NAME);
        if p.is_file() {
            return Ok(p);
        }
    }
    Err(Error::input(format!(
        "cannot find the agent binary `{AGENT_BIN_NAME}` next to {}",
        exe.map_or("the current executable".into(), |e| e.display().to_string())
    ))
    .with_hint(format!(
        "build it with `cargo build --release -p robot-agent`, or set {AGENT_BIN_ENV}"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_ipc_dir_is_per_user() {
        let run = PathBuf::from("/run/user/1000");
        assert_eq!(
            default_ipc_dir_from(Some(run.clone())),
            run.join("swarm-ppl-iox2")
        );
        // SAFETY: geteuid has no preconditions.
        let uid = unsafe { libc::geteuid() };
        let fallback = std::env::temp_dir().join(format!("swarm-ppl-iox2-{uid}"));
        assert_eq!(default_ipc_dir_from(None), fallback);
        // A relative XDG_RUNTIME_DIR is invalid by the spec: ignored.
        assert_eq!(default_ipc_dir_from(Some("rel".into())), fallback);
    }

    #[test]
    fn the_binary_is_found_in_order() {
        let dir = tempfile::tempdir().unwrap();
        let deps = dir.path().join("deps");
        std::fs::create_dir(&deps).unwrap();
        let exe = deps.join("some-test");
        let agent = dir.path().join(AGENT_BIN_NAME);
        // Nothing there yet.
        assert!(locate(None, None, Some(&exe)).is_err());
        // In the parent directory of the executable (target/release/deps).
        std::fs::write(&agent, b"").unwrap();
        assert_eq!(locate(None, None, Some(&exe)).unwrap(), agent);
        // Next to the executable wins over the parent directory.
        let beside = deps.join(AGENT_BIN_NAME);
        std::fs::write(&beside, b"").unwrap();
        assert_eq!(locate(None, None, Some(&exe)).unwrap(), beside);
        // The environment wins over both, the options over the environment.
        assert_eq!(locate(None, Some(&agent), Some(&exe)).unwrap(), agent);
        let missing = dir.path().join("missing");
        assert!(locate(Some(&missing), Some(&agent), Some(&exe)).is_err());
        assert!(locate(None, Some(&missing), Some(&exe)).is_err());
        // A directory is said to be one (was: "does not exist").
        let e = locate(None, Some(dir.path()), Some(&exe)).unwrap_err();
        assert!(
            e.message().ends_with("is a directory, not a program"),
            "{e}"
        );
    }

    #[test]
    fn a_journal_limit_that_is_no_number_of_mib_is_refused() {
        assert_eq!(journal_limit_from("64").unwrap(), 64 << 20);
        assert_eq!(journal_limit_from(" 2 ").unwrap(), 2 << 20);
        for bad in ["abc", "-1", "0", "1.5", ""] {
            let e = journal_limit_from(bad).unwrap_err();
            assert_eq!(
                e.message(),
                format!(
                    "SWARM_PPL_JOURNAL_LIMIT_MIB={bad:?}: accepted a whole number of MiB, 1 or \
                     more (default 1024)"
                )
            );
        }
    }
}
