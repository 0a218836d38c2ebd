//! `swarm-ppl bench [--robots 1,2,8,64] [--lanes L] [--steps H] [--load K]`:
//! robot-steps per second of the same workload through every transport —
//! the single-thread loop, agent threads, agent processes with 1 and 2 lane
//! groups — measured side by side, printed as one JSON object per robot
//! count (a line each, as soon as it is measured). `--load K` keeps K
//! CPU-bound busy loops running for the duration, in the bench's session as
//! loops started beside it from one shell are (`--load-elsewhere`: each in
//! a session of its own, as another program's load is).

use crate::bench::transports::{bench_process_options, bench_robots, BenchSpec};
use crate::shutdown::Shutdown;
use anyhow::{ensure, Context, Result};
use std::io::Write;
use std::process::{Child, Command, Stdio};
use swarm_ppl_shared::limits::{LANES, ROBOTS};

/// Arguments of `bench`.
#[derive(Debug, Clone, clap::Args)]
pub struct BenchArgs {
    /// Robot counts to measure (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "1,2,8,64")]
    pub robots: Vec<usize>,
    /// Lanes (episodes side by side) per world step.
    #[arg(long, default_value_t = 7)]
    pub lanes: usize,
    /// World steps per timed episode.
    #[arg(long, default_value_t = 2000)]
    pub steps: u32,
    /// Start K CPU-bound busy-loop processes for the duration (the
    /// measurement under load of docs/TRANSPORT.md).
    #[arg(long, default_value_t = 0)]
    pub load: usize,
    /// Start each busy loop in a session of its own, as another program's
    /// load is (a build in another terminal): with the kernel's autogroup
    /// (on in most distributions) each is then a scheduler group of its
    /// own, which the run shares the cores with fairly. By default the
    /// loops share the bench's session and group, as loops started beside
    /// the run from one shell do: the harder case (docs/TRANSPORT.md).
    #[arg(long)]
    pub load_elsewhere: bool,
    /// Also measure agent processes under each wait strategy (spin, yield,
    /// spin-then-yield, observing, spin-then-block).
    #[arg(long)]
    pub wait_strategies: bool,
}

/// Most busy loops `--load` starts.
pub const MAX_LOAD: usize = 16;

/// Execute `bench`.
pub fn execute(args: &BenchArgs, shutdown: &Shutdown) -> Result<()> {
    ensure!(!args.robots.is_empty(), "--robots needs at least one count");
    ensure!(
        args.robots.iter().all(|&n| ROBOTS.contains(n)),
        "--robots: each count must be in {ROBOTS}"
    );
    ensure!(LANES.contains(args.lanes), "--lanes must be in {LANES}");
    ensure!(args.steps >= 1, "--steps must be at least 1");
    ensure!(
        args.load <= MAX_LOAD,
        "--load: at most {MAX_LOAD} busy loops"
    );
    let spec = BenchSpec {
        lanes: args.lanes,
        steps: args.steps,
        wait_strategies: args.wait_strategies,
        process: bench_process_options(crate::runner::AS_AGENT_ENV),
    };
    let load = BusyLoad::start(args.load, args.load_elsewhere)?;
    let stop = || shutdown.is_requested();
    let mut out = std::io::stdout().lock();
    for &n in &args.robots {
        if stop() {
            break;
        }
        let mut report = bench_robots(&spec, n, &stop);
        report["load"] = serde_json::json!(load.len());
        report["load_elsewhere"] = serde_json::json!(args.load_elsewhere);
        match writeln!(out, "{report}").and_then(|()| out.flush()) {
            Ok(()) => {}
            // `swarm-ppl bench | head -1`: the reader is gone; so are we.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => break,
            Err(e) => return Err(e).context("cannot write the report"),
        }
    }
    if !stop() {
        // The step loop's cost of live telemetry, on vs off (docs/TELEMETRY.md).
        let cost = crate::telemetry::bench::step_loop_cost(args.lanes)?;
        if let Err(e) = writeln!(out, "{cost}").and_then(|()| out.flush()) {
            if e.kind() != std::io::ErrorKind::BrokenPipe {
                return Err(e).context("cannot write the report");
            }
        }
    }
    drop(load);
    Ok(())
}

/// K busy-loop processes, stopped when dropped (also on an error or an
/// interrupt: `bench` returns through the drop) and killed by the kernel
/// should this process die first (parent-death signal).
#[derive(Debug)]
pub struct BusyLoad {
    children: Vec<Child>,
}

impl BusyLoad {
    /// Start `k` busy loops, each in a session of its own if
    /// `own_sessions` (so an autogroup of its own), else in ours.
    pub fn start(k: usize, own_sessions: bool) -> Result<Self> {
        let mut load = BusyLoad {
            children: Vec::with_capacity(k),
        };
        for _ in 0..k {
            let mut cmd = Command::new("/bin/sh");
            cmd.args(["-c", "while :; do :; done"])
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::null());
            // SAFETY: setsid and prctl are async-signal-safe; nothing
            // else runs between fork and exec.
            unsafe {
                std::os::unix::process::CommandExt::pre_exec(&mut cmd, move || {
                    if own_sessions && libc::setsid() < 0 {
                        return Err(std::io::Error::last_os_error());
                    }
                    libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                    Ok(())
                });
            }
            let child = cmd
                .spawn()
                .context("--load: cannot start a busy loop with /bin/sh")?;
            load.children.push(child);
        }
        Ok(load)
    }

    /// Busy loops running.
    pub fn len(&self) -> usize {
        self.children.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.children.is_empty()
    }

    /// Their process ids.
    pub fn pids(&self) -> Vec<u32> {
        self.children.iter().map(Child::id).collect()
    }
}

impl Drop for BusyLoad {
    fn drop(&mut self) {
        for c in &mut self.children {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn busy_loops_run_until_dropped() {
        let load = BusyLoad::start(2, true).unwrap();
        assert_eq!(load.len(), 2);
        let pids = load.pids();
        // SAFETY: getsid has no preconditions.
        let ours = unsafe { libc::getsid(0) };
        for &pid in &pids {
            assert!(std::path::Path::new(&format!("/proc/{pid}")).exists());
            // Each loop leads a session of its own: another program.
            assert_eq!(unsafe { libc::getsid(pid as i32) }, pid as i32);
            assert_ne!(pid as i32, ours);
        }
        drop(load);
        for pid in pids {
            // Reaped by the drop: the pid is gone (or reused by something
            // that is not our shell).
            let stat = std::fs::read_to_string(format!("/proc/{pid}/cmdline")).unwrap_or_default();
            assert!(!stat.contains("while :"), "busy loop {pid} still runs");
        }
        // Without `--load-elsewhere`: in the bench's session.
        let load = BusyLoad::start(1, false).unwrap();
        // SAFETY: getsid has no preconditions.
        assert_eq!(unsafe { libc::getsid(load.pids()[0] as i32) }, ours);
    }
}
