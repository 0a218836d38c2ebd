//! A run's own iceoryx2 domain (DESIGN §10 isolation): a unique prefix and a
//! root directory under the runs' directory, removed with the run; and the
//! cleanup of domains left behind by runs that crashed.
//!
//! A domain's name says whose it is: `s<pid>-<start time>-<counter>`, each
//! in base 36 (short: iceoryx2's sockets are `DIR/NAME/NAME_<id>.event`,
//! and a Unix socket path holds at most [`SOCKET_PATH_MAX`] bytes). The
//! start time (from `/proc/<pid>/stat`) tells a live owner from an
//! unrelated process that got the same pid later. Domains of older builds
//! (`sp<pid>t<start time>n<counter>`, decimal) are still recognised and
//! cleaned up.

use iceoryx2::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;
use swarm_ppl_shared::wire::ipc as names;
use swarm_ppl_shared::{Error, Result};

/// Where POSIX shared memory lives on Linux; iceoryx2 names its segments
/// there with the domain's prefix.
const SHM_DIR: &str = "/dev/shm";

static DOMAINS: AtomicU64 = AtomicU64::new(0);

/// A domain of this process that is in use, and its agents' pids: what a
/// forced exit ([`force_teardown`]) must not leave behind.
#[derive(Debug)]
struct LiveDomain {
    prefix: String,
    root: PathBuf,
    pids: Vec<u32>,
}

/// Every live domain of this process (a run's, a telemetry feed's).
static LIVE: Mutex<Vec<LiveDomain>> = Mutex::new(Vec::new());

/// Set by [`force_teardown`]: no agent may be started any more.
static TEARING_DOWN: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Is the process tearing its domains down to exit (a second Ctrl-C)?
pub fn tearing_down() -> bool {
    TEARING_DOWN.load(Ordering::SeqCst)
}

/// Calls of this process's threads into iceoryx2 on a live domain now
/// ([`enter`]): [`force_teardown`] waits for none to be left before it
/// removes the domains' files.
static IN_USE: AtomicUsize = AtomicUsize::new(0);

/// Longest wait of [`force_teardown`] for the run's threads to leave
/// iceoryx2: they see the teardown at their next liveness check (≤ 2 ms
/// into any wait) or their next call; past this the files are removed
/// anyway.
const LEAVE_DEADLINE: std::time::Duration = std::time::Duration::from_secs(2);

/// A call into iceoryx2 on a live domain in progress ([`enter`]).
#[derive(Debug)]
#[must_use = "the call is in progress only while this is held"]
pub struct InUse(());

impl Drop for InUse {
    fn drop(&mut self) {
        IN_USE.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Begin a call into iceoryx2 (creating or using a domain's nodes, ports
/// and services): refused once [`force_teardown`] began, which waits for
/// the calls begun before to end (their [`InUse`] dropped) and only then
/// removes the files, so no thread of the run recreates one afterwards.
pub fn enter() -> Result<InUse> {
    // Counted first, then the flag read; the teardown sets the flag, then
    // reads the count (both SeqCst): a call either sees the flag or is
    // counted by the teardown.
    IN_USE.fetch_add(1, Ordering::SeqCst);
    let guard = InUse(());
    if tearing_down() {
        return Err(Error::interrupted(
            "stopping at once: the run's iceoryx2 domains are being removed",
        ));
    }
    Ok(guard)
}

fn live() -> std::sync::MutexGuard<'static, Vec<LiveDomain>> {
    // A panic elsewhere while holding the lock leaves the list intact.
    LIVE.lock().unwrap_or_else(|p| p.into_inner())
}

/// Kill the agent processes of every live domain and remove the domains'
/// files and shared memory: for a process about to exit without running
/// destructors (a second Ctrl-C). Returns the agents signalled.
pub fn force_teardown() -> usize {
    // First, so that the run's own thread does not respawn what is killed.
    TEARING_DOWN.store(true, Ordering::SeqCst);
    let domains = std::mem::take(&mut *live());
    let mut killed = 0;
    for d in &domains {
        for &pid in d.pids.iter().filter(|&&p| p != 0) {
            // SAFETY: kill has no memory-safety preconditions; the pid is a
            // child of this process (not yet reaped, so not reused).
            if unsafe { libc::kill(pid as libc::pid_t, libc::SIGKILL) } == 0 {
                killed += 1;
            }
        }
    }
    // Reap them before removing their files: a killed agent still running
    // for a moment could otherwise recreate its node's files afterwards.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(2);
    for d in &domains {
        for &pid in d.pids.iter().filter(|&&p| p != 0) {
            // SAFETY: waitpid on our own child with a null status pointer.
            while unsafe { libc::waitpid(pid as libc::pid_t, std::ptr::null_mut(), libc::WNOHANG) }
                == 0
                && std::time::Instant::now() < deadline
            {
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
        }
    }
    // The run's own threads go on until the process exits: wait until
    // none is inside iceoryx2 (one in the middle of a call could recreate
    // a file of its domain after the removal: what CI once saw, a node's
    // `global_mgmt` segment left after a second Ctrl-C). New calls are
    // refused (`enter`); those in progress end at their next liveness
    // check, which sees the teardown.
    let deadline = std::time::Instant::now() + LEAVE_DEADLINE;
    while IN_USE.load(Ordering::SeqCst) > 0 && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    let left = IN_USE.load(Ordering::SeqCst);
    if left > 0 {
        tracing::warn!(
            calls = left,
            "iceoryx2 calls still in progress after {LEAVE_DEADLINE:?}: removing the domains anyway"
        );
    }
    for d in &domains {
        remove_domain_files(&d.prefix, &d.root);
    }
    killed
}

/// Bytes of a Unix socket path at most (`sun_path` is 108 bytes with its
/// terminating NUL).
pub const SOCKET_PATH_MAX: usize = 107;

/// Digits of the longest id iceoryx2 puts in an event socket's name (a
/// `u128`, in decimal).
const SOCKET_ID_DIGITS: usize = 39;

/// The longest socket path of the domain `name` under `dir`:
/// `DIR/NAME/NAME_<id>.event`.
fn longest_socket_path(dir: &Path, name: &str) -> usize {
    dir.as_os_str().len() + 1 + name.len() + 1 + name.len() + 1 + SOCKET_ID_DIGITS + ".event".len()
}

/// `n` in base 36 (digits, then lower-case letters).
fn base36(mut n: u64) -> String {
    const DIGITS: &[u8; 36] = b"0123456789abcdefghijklmnopqrstuvwxyz";
    let mut out = Vec::new();
    loop {
        out.push(DIGITS[(n % 36) as usize]);
        n /= 36;
        if n == 0 {
            break;
        }
    }
    out.reverse();
    String::from_utf8(out).expect("ASCII digits")
}

/// The name of domain `counter` of process `pid` started at `start`.
fn domain_name(pid: u32, start: u64, counter: u64) -> String {
    format!(
        "{}{}-{}",
        process_prefix(pid),
        base36(start),
        base36(counter)
    )
}

/// How the names of every domain of process `pid` begin (for tests that
/// look for what a process left in `/dev/shm`).
pub fn process_prefix(pid: u32) -> String {
    format!("s{}-", base36(u64::from(pid)))
}

/// One run's domain. Dropping it removes every file the domain left.
#[derive(Debug)]
pub struct RunDomain {
    name: String,
    prefix: String,
    root: PathBuf,
    config: Config,
}

impl RunDomain {
    /// A new domain under `dir`, after cleaning up domains of dead runs.
    pub fn create(dir: &Path) -> Result<Self> {
        let _in_use = enter()?;
        let pid = std::process::id();
        let name = domain_name(
            pid,
            start_time(pid).unwrap_or(0),
            DOMAINS.fetch_add(1, Ordering::Relaxed),
        );
        // Before anything is created: iceoryx2 would fail later with
        // "ResourceCreationFailed" on its first event socket.
        let longest = longest_socket_path(dir, &name);
        if longest > SOCKET_PATH_MAX {
            let len = dir.as_os_str().len();
            return Err(Error::input(format!(
                "{} ({} or its default): the iceoryx2 directory's path is too long ({len} \
                 bytes): the run's event sockets under it would take up to {longest} bytes, \
                 and a Unix socket path holds at most {SOCKET_PATH_MAX}: accepted up to {} \
                 bytes",
                dir.display(),
                super::IPC_DIR_ENV,
                len - (longest - SOCKET_PATH_MAX)
            ))
            .with_hint(format!(
                "set {} to a shorter directory of your own, e.g. /tmp/swarm-ppl-$(id -u)",
                super::IPC_DIR_ENV
            )));
        }
        // iceoryx2 reports what it finds of a dead run (a "corrupted
        // service" per half-written one) as warnings of its own: the
        // cleanup says it in one line instead.
        names::quiet_iceoryx_logs();
        private_dir(dir)?;
        let cleaned = clean_stale_domains(dir);
        if cleaned > 0 {
            tracing::info!(cleaned, dir = %dir.display(), "removed iceoryx2 domains of dead runs");
        }
        let root = dir.join(&name);
        std::fs::create_dir(&root).map_err(|e| {
            Error::io(&root, e).with_hint(format!(
                "the iceoryx2 directory must take files and directories: set {} to a \
                 directory of your own on a file system for files (tmpfs, ext4, …)",
                super::IPC_DIR_ENV
            ))
        })?;
        let prefix = format!("{name}_");
        let config = names::config(&prefix, &root)?;
        live().push(LiveDomain {
            prefix: prefix.clone(),
            root: root.clone(),
            pids: Vec::new(),
        });
        Ok(RunDomain {
            name,
            prefix,
            root,
            config,
        })
    }

    /// The iceoryx2 configuration of the domain.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Its prefix (agents get it on their command line).
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    /// Its root directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Record that `agent`'s process is `pid` (for [`force_teardown`]).
    pub fn set_agent_pid(&self, agent: usize, pid: u32) {
        if let Some(d) = live().iter_mut().find(|d| d.prefix == self.prefix) {
            if d.pids.len() <= agent {
                d.pids.resize(agent + 1, 0);
            }
            d.pids[agent] = pid;
        }
    }

    /// Remove the resources of dead nodes of this domain (a killed agent).
    pub fn remove_dead_nodes(&self) -> usize {
        remove_dead_nodes(&self.config)
    }
}

impl Drop for RunDomain {
    fn drop(&mut self) {
        live().retain(|d| d.prefix != self.prefix);
        remove_domain_files(&self.prefix, &self.root);
    }
}

/// Create `dir` (mode 0700) if needed and check that it is ours and that
/// no one else can write to it: the domains under it hold the runs'
/// shared-memory configuration, which another user must not replace.
pub fn private_dir(dir: &Path) -> Result<()> {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    let refuse = |what: String| {
        Error::new(
            swarm_ppl_shared::ErrorKind::Io,
            format!(
                "{}: {what}: refusing to keep iceoryx2 domains there",
                dir.display()
            ),
        )
        .with_hint(format!(
            "remove it, or name a directory of your own with {}",
            super::IPC_DIR_ENV
        ))
    };
    if let Some(fs) = pseudo_file_system(dir) {
        return Err(Error::new(
            swarm_ppl_shared::ErrorKind::Io,
            format!(
                "{}: the iceoryx2 directory is on {fs}, which holds no files: accepted a \
                 directory on a file system for files (tmpfs, ext4, …)",
                dir.display()
            ),
        )
        .with_hint(format!(
            "name a directory of your own with {}",
            super::IPC_DIR_ENV
        )));
    }
    if std::fs::symlink_metadata(dir).is_ok_and(|m| m.is_file()) {
        return Err(refuse("a file, not a directory".into()));
    }
    std::fs::DirBuilder::new()
        .recursive(true)
        .mode(0o700)
        .create(dir)
        .map_err(|e| {
            let e = std::io::Error::new(e.kind(), format!("cannot create it: {e}"));
            Error::io(dir, e).with_hint(format!(
                "name a directory of your own with {}",
                super::IPC_DIR_ENV
            ))
        })?;
    let meta = std::fs::symlink_metadata(dir).map_err(|e| Error::io(dir, e))?;
    // SAFETY: geteuid has no preconditions and cannot fail.
    let me = unsafe { libc::geteuid() };
    if !meta.is_dir() {
        return Err(refuse("not a directory (a symbolic link?)".into()));
    }
    if meta.uid() != me {
        return Err(refuse(format!(
            "owned by uid {}, not by this user (uid {me})",
            meta.uid()
        )));
    }
    let mode = meta.permissions().mode() & 0o7777;
    if mode & 0o022 != 0 {
        return Err(refuse(format!(
            "mode {mode:o} lets others write to it: accepted without group/other write"
        )));
    }
    Ok(())
}

/// The pseudo file system (procfs, sysfs) `dir` or its nearest existing
/// ancestor is on, if any: they hold no files of ours, and fail with
/// unhelpful errors ("No such file or directory") when asked to.
fn pseudo_file_system(dir: &Path) -> Option<&'static str> {
    use std::os::unix::ffi::OsStrExt;
    let existing = dir.ancestors().find(|a| a.exists())?;
    let path = std::ffi::CString::new(existing.as_os_str().as_bytes()).ok()?;
    // SAFETY: statfs writes into the zeroed struct we own; the path is a
    // NUL-terminated string that outlives the call.
    let mut fs: libc::statfs = unsafe { std::mem::zeroed() };
    if unsafe { libc::statfs(path.as_ptr(), &mut fs) } != 0 {
        return None;
    }
    match fs.f_type {
        libc::PROC_SUPER_MAGIC => Some("procfs (/proc)"),
        libc::SYSFS_MAGIC => Some("sysfs (/sys)"),
        _ => None,
    }
}

/// Remove the stale resources of every dead node of `config`'s domain;
/// the number removed. Returns early if a node is alive and `stop_if_alive`.
fn scan_nodes(config: &Config, stop_if_alive: bool) -> (usize, bool) {
    let (mut removed, mut alive) = (0, false);
    let listed = Node::<ipc::Service>::list(config, |state| match state {
        NodeState::Dead(view) => {
            if view.try_remove_stale_resources().is_ok() {
                removed += 1;
            }
            CallbackProgression::Continue
        }
        NodeState::Alive(_) => {
            alive = true;
            if stop_if_alive {
                CallbackProgression::Stop
            } else {
                CallbackProgression::Continue
            }
        }
        _ => CallbackProgression::Continue,
    });
    if let Err(e) = listed {
        tracing::debug!(?e, "cannot list iceoryx2 nodes");
    }
    (removed, alive)
}

fn remove_dead_nodes(config: &Config) -> usize {
    scan_nodes(config, false).0
}

/// Remove the domains under `dir` whose owner process is gone and that no
/// live node uses any more; the number removed. Never fails: what cannot
/// be removed now is tried again by the next run.
pub fn clean_stale_domains(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut cleaned = 0;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some((pid, start)) = parse_name(&name) else {
            continue;
        };
        if owner_alive(pid, start) {
            continue;
        }
        let prefix = format!("{name}_");
        let root = entry.path();
        if let Ok(config) = names::config(&prefix, &root) {
            let (_, alive) = scan_nodes(&config, true);
            if alive {
                continue;
            }
        }
        remove_domain_files(&prefix, &root);
        cleaned += 1;
    }
    cleaned
}

fn remove_domain_files(prefix: &str, root: &Path) {
    if let Ok(entries) = std::fs::read_dir(SHM_DIR) {
        for entry in entries.flatten() {
            if entry.file_name().to_string_lossy().starts_with(prefix) {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
    let _ = std::fs::remove_dir_all(root);
}

/// Shared-memory segments of the domain with `prefix` (for tests and logs).
pub fn shm_segments(prefix: &str) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(SHM_DIR) else {
        return Vec::new();
    };
    entries
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(prefix))
        .map(|e| e.path())
        .collect()
}

fn parse_name(name: &str) -> Option<(u32, u64)> {
    if name.contains('-') {
        let mut parts = name.strip_prefix('s')?.split('-');
        let mut next = || u64::from_str_radix(parts.next()?, 36).ok();
        let (pid, start, _counter) = (next()?, next()?, next()?);
        if parts.next().is_some() {
            return None;
        }
        return Some((u32::try_from(pid).ok()?, start));
    }
    // The decimal names of older builds.
    let rest = name.strip_prefix("sp")?;
    let (pid, rest) = rest.split_once('t')?;
    let (start, counter) = rest.split_once('n')?;
    counter.parse::<u64>().ok()?;
    Some((pid.parse().ok()?, start.parse().ok()?))
}

/// Start time of process `pid` in clock ticks since boot (field 22 of
/// `/proc/<pid>/stat`), if it exists.
fn start_time(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) may hold spaces: fields after its ')'.
    let after = &stat[stat.rfind(')')? + 1..];
    after.split_whitespace().nth(19)?.parse().ok()
}

fn owner_alive(pid: u32, start: u64) -> bool {
    match start_time(pid) {
        Some(t) => start == 0 || t == start,
        // No /proc entry: gone, unless there is no /proc here at all.
        None if Path::new("/proc/self/stat").exists() => false,
        // SAFETY: kill with signal 0 only checks that the process exists.
        None => unsafe { libc::kill(pid as libc::pid_t, 0) == 0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_owners_are_recognised() {
        let me = std::process::id();
        let t = start_time(me).unwrap();
        assert!(owner_alive(me, t));
        assert!(!owner_alive(me, t + 1));
        assert_eq!(parse_name(&domain_name(me, t, 3)), Some((me, t)));
        assert_eq!(
            parse_name(&domain_name(4_194_304, u64::MAX, 9)),
            Some((4_194_304, u64::MAX))
        );
        assert!(domain_name(me, t, 3).starts_with(&process_prefix(me)));
        assert_eq!(base36(0), "0");
        assert_eq!(base36(36 * 36 + 35), "10z");
        // Older builds' names.
        assert_eq!(parse_name(&format!("sp{me}t{t}n3")), Some((me, t)));
        assert_eq!(parse_name("sp12t3"), None);
        assert_eq!(parse_name("other"), None);
        assert_eq!(parse_name("s1-2"), None);
        assert_eq!(parse_name("s1-2-3-4"), None);
    }

    #[test]
    fn the_domains_directory_must_be_private() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let ours = dir.path().join("new");
        private_dir(&ours).unwrap();
        let mode = std::fs::metadata(&ours).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o700);
        // Before: a world-writable directory was used as it was.
        std::fs::set_permissions(&ours, std::fs::Permissions::from_mode(0o777)).unwrap();
        let e = RunDomain::create(&ours).unwrap_err();
        assert!(e.message().contains("lets others write"), "{e}");
        assert!(e.hint().unwrap().contains("SWARM_PPL_IPC_DIR"), "{e}");
        std::fs::set_permissions(&ours, std::fs::Permissions::from_mode(0o755)).unwrap();
        private_dir(&ours).unwrap();
        // A symbolic link is not taken for the directory it points to.
        let link = dir.path().join("link");
        std::os::unix::fs::symlink(&ours, &link).unwrap();
        assert!(private_dir(&link).is_err());
        // Owned by someone else: root's /, when we are not root.
        // SAFETY: geteuid has no preconditions.
        if unsafe { libc::geteuid() } != 0 {
            let e = private_dir(Path::new("/")).unwrap_err();
            assert!(e.message().contains("owned by uid 0"), "{e}");
        }
    }

    #[test]
    fn a_dead_owners_domain_is_removed_and_a_live_one_kept() {
        let dir = tempfile::tempdir().unwrap();
        let live = RunDomain::create(dir.path()).unwrap();
        // A domain of an owner with our pid but another start time: dead.
        let me = std::process::id();
        let dead = dir.path().join(domain_name(me, 1, 0));
        std::fs::create_dir_all(dead.join("nodes")).unwrap();
        // And one of an older build, named in decimal.
        let old = dir.path().join(format!("sp{me}t1n0"));
        std::fs::create_dir_all(old.join("nodes")).unwrap();
        assert_eq!(clean_stale_domains(dir.path()), 2);
        assert!(!dead.exists() && !old.exists());
        assert!(live.root().exists());
        let root = live.root().to_path_buf();
        drop(live);
        assert!(!root.exists());
    }
}
