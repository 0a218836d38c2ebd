//! Signals reach every long-running command (issue 16, item 4): `rank fit`
//! stops its solver on SIGINT/SIGTERM and exits 130; commands with nothing
//! to keep (`scenario check`, `plot`, `render`, `enumerate`) exit 130 at
//! once; a second Ctrl-C ends a `run` at once, its agent processes and
//! shared memory gone. "At once" is asserted only as "it ended within a
//! generous 10 s" — never a speed.

use orchestrator::transport::process::domain::process_prefix;
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// Generous bound for "the process ended": the machine may be busy.
const ENDED_WITHIN: Duration = Duration::from_secs(10);

fn swarm_ppl() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
    cmd.env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd
}

fn signal(child: &Child, sig: i32) {
    // SAFETY: kill has no memory-safety preconditions.
    let r = unsafe { libc::kill(child.id() as libc::pid_t, sig) };
    assert_eq!(r, 0, "kill({}, {sig})", child.id());
}

/// Poll `cond` every 20 ms for at most `limit`.
fn wait_for(limit: Duration, mut cond: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    cond()
}

/// The child's exit status once it ended, or a failure (after killing it)
/// if it is still running after [`ENDED_WITHIN`].
fn ended(child: &mut Child, what: &str) -> ExitStatus {
    let mut status = None;
    wait_for(ENDED_WITHIN, || {
        status = child.try_wait().unwrap();
        status.is_some()
    });
    match status {
        Some(s) => s,
        None => {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{what}: still running {ENDED_WITHIN:?} after the signal");
        }
    }
}

fn stderr_of(child: &mut Child) -> String {
    use std::io::Read as _;
    let mut s = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut s);
    }
    s
}

/// An SVM^rank file of one ranking of `items` items with distinct targets
/// (items·(items − 1)/2 pairs) and a few pseudo-random features: a fit to a
/// tight tolerance runs for minutes.
fn big_ranking(path: &Path, items: usize) {
    let mut text = String::with_capacity(items * 40);
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    for i in 0..items {
        text.push_str(&format!("{} qid:1", i));
        for f in 1..=4 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            text.push_str(&format!(
                " {f}:{:.4}",
                (x % 10_000) as f64 / 10_000.0 + 0.01
            ));
        }
        text.push('\n');
    }
    std::fs::write(path, text).unwrap();
}

fn rank_fit_stops_on(sig: i32) {
    let dir = tempfile::tempdir().unwrap();
    let train = dir.path().join("big.dat");
    big_ranking(&train, 2500);
    let mut child = swarm_ppl()
        .args(["rank", "fit", "--tolerance", "1e-12"])
        .arg(&train)
        .spawn()
        .unwrap();
    // Let it read the file and start the solver (not needed for
    // correctness: a signal during the read stops it at the first pass).
    std::thread::sleep(Duration::from_millis(1500));
    assert!(child.try_wait().unwrap().is_none(), "the fit ended early");
    signal(&child, sig);
    let status = ended(&mut child, "rank fit");
    let stderr = stderr_of(&mut child);
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("stopped on request"), "{stderr}");
}

#[test]
fn rank_fit_stops_on_sigint_with_exit_130() {
    // Before: "finishing the current expert call" was logged and the
    // solver ran on to its end (85 s on 12.5 M pairs), exit 0.
    rank_fit_stops_on(libc::SIGINT);
}

#[test]
fn rank_fit_stops_on_sigterm_with_exit_130() {
    rank_fit_stops_on(libc::SIGTERM);
}

#[test]
fn scenario_check_ends_at_once_with_exit_130() {
    // A maze with 110 extra short walls: its oracle takes seconds (about
    // cubic in the walls), and the check has nothing to keep.
    let dir = tempfile::tempdir().unwrap();
    let mut text = swarm_ppl_shared::scenario::MAZE_TOML.to_string();
    for i in 0..110 {
        let (x, y) = (150.0 + (i % 10) as f64 * 8.0, 150.0 + (i / 10) as f64 * 8.0);
        text.push_str(&format!(
            "\n[[arena.walls]]\nfrom = [{x:?}, {y:?}]\nto = [{:?}, {y:?}]\n",
            x + 2.0
        ));
    }
    let file = dir.path().join("walled-maze.toml");
    std::fs::write(&file, text).unwrap();
    let mut child = swarm_ppl()
        .args(["scenario", "check"])
        .arg(&file)
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    if child.try_wait().unwrap().is_some() {
        // Finished before the signal (a fast machine): nothing to test.
        return;
    }
    signal(&child, libc::SIGINT);
    let status = ended(&mut child, "scenario check");
    assert_eq!(status.code(), Some(130), "{}", stderr_of(&mut child));
}

/// Processes whose parent is `pid` (from `/proc/<pid>/task/*/children`).
fn children(pid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return out;
    };
    for t in tasks.flatten() {
        if let Ok(s) = std::fs::read_to_string(t.path().join("children")) {
            out.extend(s.split_whitespace().filter_map(|p| p.parse::<u32>().ok()));
        }
    }
    out
}

/// Running (not a zombie) process `pid`?
fn running(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Ok(stat) => stat
            .rfind(')')
            .and_then(|i| stat[i + 1..].split_whitespace().next())
            .is_some_and(|state| state != "Z" && state != "X"),
        Err(_) => false,
    }
}

/// Expert calls recorded in any `calls.csv` below `out` (its rows but the
/// header).
fn recorded_calls(out: &Path) -> usize {
    fn walk(dir: &Path, found: &mut usize) {
        for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, found);
            } else if p.file_name().is_some_and(|n| n == "calls.csv") {
                let text = std::fs::read_to_string(&p).unwrap_or_default();
                *found = (*found).max(text.lines().count().saturating_sub(1));
            }
        }
    }
    let mut found = 0;
    walk(out, &mut found);
    found
}

#[test]
fn a_second_ctrl_c_ends_a_run_at_once_leaving_no_agent_or_shared_memory() {
    // Before: the second Ctrl-C was ignored; the run waited for its
    // current expert call (~50 s at 64 robots) and exited 1.
    let dir = tempfile::tempdir().unwrap();
    let ipc = dir.path().join("ipc");
    // 1000 ES generations a call (n_g = 5 by default): the step of work
    // the first Ctrl-C lets finish lasts far longer than any delay
    // between the two signals on a loaded machine.
    let mut child = swarm_ppl()
        .args(["run", "two-robot", "--queries", "50"])
        .args(["--set", "learning.generations=1000", "--out"])
        .arg(dir.path().join("out"))
        .env("SWARM_PPL_IPC_DIR", &ipc)
        .spawn()
        .unwrap();
    let pid = child.id();
    let started = wait_for(Duration::from_secs(60), || children(pid).len() >= 2);
    let agents = children(pid);
    if !started {
        let _ = child.kill();
        panic!("the agents did not start: {}", stderr_of(&mut child));
    }
    // Once call 1 is recorded, the run self-trains for call 2 (1000 ES
    // generations): the step of work the first Ctrl-C lets finish. A first
    // Ctrl-C sent at a fixed time could land at the end of call 1, and the
    // run ended on it before the second came.
    let out = dir.path().join("out");
    let call_one = wait_for(Duration::from_secs(60), || recorded_calls(&out) >= 1);
    if !call_one {
        let _ = child.kill();
        panic!("call 1 never came: {}", stderr_of(&mut child));
    }
    assert!(child.try_wait().unwrap().is_none(), "the run ended early");
    signal(&child, libc::SIGINT);
    // Two signals this far apart are two deliveries, not one coalesced.
    std::thread::sleep(Duration::from_millis(200));
    signal(&child, libc::SIGINT);
    let status = ended(&mut child, "run after a second Ctrl-C");
    let stderr = stderr_of(&mut child);
    assert_eq!(status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("stopping at once"), "{stderr}");
    // Issue 27: the agents the shutdown killed are not reported as deaths
    // (was: "agent died: respawning it"), and the output lock is released
    // with its file (was: left behind, `process::exit` runs no destructor).
    assert!(!stderr.contains("respawning"), "{stderr}");
    let lock = dir.path().join("out").join(".swarm-ppl.lock");
    assert!(!lock.exists(), "{} left: {stderr}", lock.display());
    let gone = wait_for(ENDED_WITHIN, || agents.iter().all(|&a| !running(a)));
    assert!(gone, "agents {agents:?} still running");
    let left: Vec<_> = std::fs::read_dir(&ipc)
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "domains left: {left:?}");
    let shm: Vec<_> = std::fs::read_dir("/dev/shm")
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with(&process_prefix(pid)))
                .collect()
        })
        .unwrap_or_default();
    assert!(shm.is_empty(), "shared memory left: {shm:?}");
}
