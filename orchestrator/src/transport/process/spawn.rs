//! Starting one `robot-agent` process and keeping hold of it.
//!
//! Every agent runs in a process group of its own, so a Ctrl-C at the
//! terminal reaches only the orchestrator, which then stops the agents in
//! order. If the orchestrator dies instead, the kernel sends the agent
//! SIGTERM (`PR_SET_PDEATHSIG`), and the agent also watches its parent pid
//! whenever it parks: no agent outlives its orchestrator.

use super::options::LogFormat;
use std::ffi::OsString;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};
use swarm_ppl_shared::{Error, Result};

/// How long a stopped agent has to exit before it is killed.
pub const STOP_GRACE: Duration = Duration::from_secs(2);

/// What an agent process needs to know to join the run.
#[derive(Debug, Clone)]
pub struct Launch<'a> {
    /// The binary.
    pub bin: &'a Path,
    /// Its agent index.
    pub agent: usize,
    /// Its incarnation (0, then +1 per respawn).
    pub incarnation: u32,
    /// The run's iceoryx2 prefix.
    pub prefix: &'a str,
    /// The run's iceoryx2 root directory.
    pub root: &'a Path,
    /// Where it logs (a file), or stderr.
    pub log_file: Option<PathBuf>,
    /// In which format.
    pub log_format: LogFormat,
    /// The orchestrator's `-v` count: the agent's level when `RUST_LOG`
    /// is not set (the agent inherits the environment, `RUST_LOG` too).
    pub log_verbosity: u8,
    /// Extra environment.
    pub env: &'a [(OsString, OsString)],
}

/// A running agent process.
#[derive(Debug)]
pub struct AgentChild {
    child: Child,
    status: Option<ExitStatus>,
}

impl AgentChild {
    /// Start the agent of `launch`.
    pub fn spawn(launch: &Launch<'_>) -> Result<Self> {
        let mut cmd = Command::new(launch.bin);
        cmd.arg("--agent")
            .arg(launch.agent.to_string())
            .arg("--incarnation")
            .arg(launch.incarnation.to_string())
            .arg("--prefix")
            .arg(launch.prefix)
            .arg("--root")
            .arg(launch.root)
            .arg("--parent-pid")
            .arg(std::process::id().to_string())
            .arg("--log-format")
            .arg(launch.log_format.name())
            .arg("--verbose")
            .arg(launch.log_verbosity.to_string());
        if let Some(f) = &launch.log_file {
            cmd.arg("--log-file").arg(f);
        }
        cmd.envs(launch.env.iter().map(|(k, v)| (k, v)))
            .stdin(Stdio::null())
            .stdout(Stdio::null());
        // SAFETY: between fork and exec only async-signal-safe calls
        // (setpgid, prctl) are made.
        unsafe {
            cmd.pre_exec(|| {
                libc::setpgid(0, 0);
                libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM);
                Ok(())
            });
        }
        let child = cmd.spawn().map_err(|e| {
            Error::agent(format!(
                "cannot start agent {} ({}): {e}",
                launch.agent,
                launch.bin.display()
            ))
        })?;
        Ok(AgentChild {
            child,
            status: None,
        })
    }

    /// Its process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// How it ended, if it did (reaps it).
    pub fn exited(&mut self) -> Option<String> {
        if self.status.is_none() {
            self.status = self.child.try_wait().ok().flatten();
        }
        self.status.map(describe)
    }

    /// Kill it (SIGKILL) and reap it.
    pub fn kill(&mut self) {
        if self.exited().is_none() {
            let _ = self.child.kill();
            self.status = self.child.wait().ok();
        }
    }

    /// Wait up to `grace` for it to exit; true if it did.
    pub fn wait_for_exit(&mut self, grace: Duration) -> bool {
        let deadline = Instant::now() + grace;
        while self.exited().is_none() {
            if Instant::now() >= deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        true
    }
}

impl Drop for AgentChild {
    fn drop(&mut self) {
        self.kill();
    }
}

/// "exited with status 3", "killed by signal 9 (SIGKILL)".
pub fn describe(status: ExitStatus) -> String {
    if let Some(code) = status.code() {
        return format!("exited with status {code}");
    }
    match status.signal() {
        Some(sig) => format!("killed by signal {sig}{}", signal_name(sig)),
        None => format!("ended ({status})"),
    }
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        libc::SIGKILL => " (SIGKILL)",
        libc::SIGTERM => " (SIGTERM)",
        libc::SIGINT => " (SIGINT)",
        libc::SIGSEGV => " (SIGSEGV)",
        libc::SIGABRT => " (SIGABRT)",
        _ => "",
    }
}
