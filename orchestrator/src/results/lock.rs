//! Output ownership: one writer per results directory.
//!
//! Every command that writes a results directory (`run`, `sweep`, `run
//! riverswim2d`, `merge`'s output, `teach --out`) holds `DIR/.swarm-ppl.lock`
//! locked with `flock` for its whole life ([`OutputLock`]). A second writer
//! is refused at once, naming the holder (pid, host, command line — the
//! lock file holds them, one JSON line per holder). Two commands writing
//! one directory would interleave `calls.csv` and `archive.jsonl`.
//!
//! Shards of one sweep (`sweep --shard I/N`) may share a directory: they
//! hold its lock *shared* (so a `run`, a whole sweep or a merge into it is
//! refused) and each run they write exclusively, `ALG/.run-XXX.lock`
//! ([`OutputLock::run`]), so two shards that overlap (the same shard twice,
//! or `1/2` beside `1/3`) are refused at the first run they share.
//!
//! The lock is advisory: only swarm-ppl commands honour it. It is std's
//! `File::try_lock` (Rust 1.89, `flock(2)` on Linux; on NFS the kernel maps
//! it to byte-range locks, so hosts sharing a directory see each other's).
//! A lock file is removed by the last holder, so a finished directory holds
//! only results; whoever locks a file checks that its path still names the
//! file it locked (its last holder may have just removed it) and else
//! starts again on the new one. A killed holder leaves its file behind,
//! unlocked: the next command takes it over.

use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::{Error, ErrorKind};

/// The lock file of a results directory.
pub const LOCK_FILE: &str = ".swarm-ppl.lock";

/// Who holds a lock: what the lock file records, and a refusal names.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Holder {
    /// Its process id.
    pub pid: u32,
    /// Its machine.
    pub host: String,
    /// Its command line, program first.
    pub command: Vec<String>,
}

impl Holder {
    /// This process.
    pub fn here() -> Self {
        Holder {
            pid: std::process::id(),
            host: super::provenance::host_name(),
            command: std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect(),
        }
    }

    /// Is it still running? Only known on this host; another host's holder
    /// is taken to be alive.
    fn alive(&self) -> bool {
        if self.host != super::provenance::host_name() {
            return true;
        }
        let Ok(pid) = libc::pid_t::try_from(self.pid) else {
            return true;
        };
        // SAFETY: signal 0 sends nothing; it only asks whether `pid` exists.
        let rc = unsafe { libc::kill(pid, 0) };
        rc == 0 || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
    }
}

impl std::fmt::Display for Holder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "pid {} on {}: `{}`",
            self.pid,
            if self.host.is_empty() {
                "this host"
            } else {
                &self.host
            },
            self.command.join(" ")
        )
    }
}

/// How a lock is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The only writer.
    Exclusive,
    /// One of several cooperating writers (the shards of one sweep).
    Shared,
}

/// A held lock; dropping it releases it (and removes the file when no one
/// else holds it).
#[derive(Debug)]
pub struct OutputLock {
    file: File,
    path: PathBuf,
    mode: Mode,
    /// Its entry in [`HELD`].
    id: u64,
}

/// Every lock this process holds (a second handle on each lock file, which
/// shares its `flock`), so that a process ending at once without running
/// destructors (a second Ctrl-C, `shutdown.rs`) still releases them and
/// removes their files: [`release_all`].
static HELD: std::sync::Mutex<Vec<(u64, PathBuf, File, Mode)>> = std::sync::Mutex::new(Vec::new());

/// Ids of [`HELD`]'s entries.
static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

fn held() -> std::sync::MutexGuard<'static, Vec<(u64, PathBuf, File, Mode)>> {
    HELD.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Release every lock this process holds, removing each file no one else
/// holds, as dropping them would: for a process about to end without
/// dropping them (`std::process::exit` on a second Ctrl-C). Returns how
/// many were held.
pub fn release_all() -> usize {
    let all = std::mem::take(&mut *held());
    for (_, path, file, mode) in &all {
        release(path, file, *mode);
    }
    all.len()
}

/// Unlock `file`, the lock file at `path`, removing it when no one else
/// holds it (shared: last one out).
fn release(path: &Path, file: &File, mode: Mode) {
    if mode == Mode::Shared {
        let _ = file.unlock();
        if file.try_lock().is_err() {
            return;
        }
    }
    if names(path, file) {
        let _ = std::fs::remove_file(path);
    }
    let _ = file.unlock();
}

impl OutputLock {
    /// `dir`'s lock, held alone (`dir` is created if missing).
    pub fn exclusive(dir: &Path) -> Result<Self, Error> {
        Self::acquire(dir, &dir.join(LOCK_FILE), Mode::Exclusive)
    }

    /// `dir`'s lock, held beside the other shards of one sweep.
    pub fn shared(dir: &Path) -> Result<Self, Error> {
        Self::acquire(dir, &dir.join(LOCK_FILE), Mode::Shared)
    }

    /// The lock of one run directory `run` (`ALG/run-XXX`) while a sweep
    /// writes it: `ALG/.run-XXX.lock`, beside it, since the run directory
    /// itself is renamed into place and moved aside.
    pub fn run(run: &Path) -> Result<Self, Error> {
        let name = run
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let alg_dir = run.parent().unwrap_or(Path::new("."));
        Self::acquire(run, &alg_dir.join(format!(".{name}.lock")), Mode::Exclusive)
    }

    /// The directory holding the lock file was renamed to `dir`.
    pub fn moved_to(&mut self, dir: &Path) {
        if let Some(name) = self.path.file_name() {
            self.path = dir.join(name);
        }
        if let Some(entry) = held().iter_mut().find(|e| e.0 == self.id) {
            entry.1 = self.path.clone();
        }
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Lock `path`, the lock of `what` (named in messages).
    fn acquire(what: &Path, path: &Path, mode: Mode) -> Result<Self, Error> {
        if let Some(dir) = path.parent() {
            super::atomic::make_dir(dir)?;
        }
        loop {
            // Append: shared holders each add their line; an exclusive
            // holder truncates first.
            let file = OpenOptions::new()
                .read(true)
                .append(true)
                .create(true)
                .open(path)
                .map_err(|e| Error::io(path, e))?;
            let locked = match mode {
                Mode::Exclusive => file.try_lock(),
                Mode::Shared => file.try_lock_shared(),
            };
            match locked {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => return Err(busy(what, path)),
                Err(TryLockError::Error(e)) => return Err(Error::io(path, e)),
            }
            if !names(path, &file) {
                continue; // its last holder removed it meanwhile: lock the new one
            }
            let second = file.try_clone().map_err(|e| Error::io(path, e))?;
            let id = NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let mut lock = OutputLock {
                file,
                path: path.to_path_buf(),
                mode,
                id,
            };
            lock.record().map_err(|e| Error::io(path, e))?;
            held().push((id, path.to_path_buf(), second, mode));
            return Ok(lock);
        }
    }

    /// Write this process into the lock file.
    fn record(&mut self) -> std::io::Result<()> {
        if self.mode == Mode::Exclusive {
            self.file.set_len(0)?;
        }
        let mut line = serde_json::to_vec(&Holder::here()).map_err(std::io::Error::other)?;
        line.push(b'\n');
        self.file.write_all(&line)
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        held().retain(|e| e.0 != self.id);
        release(&self.path, &self.file, self.mode);
    }
}

/// Does `path` still name `file` (and not a newer file, or nothing)?
fn names(path: &Path, file: &File) -> bool {
    match (std::fs::metadata(path), file.metadata()) {
        (Ok(at_path), Ok(ours)) => at_path.dev() == ours.dev() && at_path.ino() == ours.ino(),
        _ => false,
    }
}

/// The holders a lock file records that still run.
fn holders(path: &Path) -> Vec<Holder> {
    let mut text = String::new();
    if File::open(path)
        .and_then(|mut f| f.read_to_string(&mut text))
        .is_err()
    {
        return Vec::new();
    }
    let mut found: Vec<Holder> = text
        .lines()
        .filter_map(|l| serde_json::from_str::<Holder>(l).ok())
        .filter(Holder::alive)
        .collect();
    found.dedup();
    found
}

/// The refusal of a second writer of `what`.
fn busy(what: &Path, path: &Path) -> Error {
    let found = holders(path);
    let by = match found.as_slice() {
        [] => "another swarm-ppl command (it recorded no holder)".to_string(),
        [one] => one.to_string(),
        many => {
            let all: Vec<String> = many.iter().map(Holder::to_string).collect();
            all.join("; ")
        }
    };
    Error::new(
        ErrorKind::Busy,
        format!(
            "{}: in use by {by} (lock {})",
            what.display(),
            path.display()
        ),
    )
    .with_hint(
        "two commands writing one results directory would interleave its files: wait for that \
         one to end (or stop it), or give another --out",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kind(e: Error) -> ErrorKind {
        e.kind()
    }

    #[test]
    fn a_second_writer_is_refused_naming_the_first() {
        let tmp = tempfile::tempdir().unwrap();
        let first = OutputLock::exclusive(tmp.path()).unwrap();
        let e = OutputLock::exclusive(tmp.path()).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains(&format!("pid {}", std::process::id())),
            "{text}"
        );
        assert_eq!(kind(e), ErrorKind::Busy);
        assert_eq!(
            OutputLock::shared(tmp.path()).unwrap_err().kind(),
            ErrorKind::Busy
        );
        drop(first);
        assert!(
            !tmp.path().join(LOCK_FILE).exists(),
            "the last holder removes it"
        );
        OutputLock::exclusive(tmp.path()).unwrap();
    }

    #[test]
    fn shards_share_and_the_last_one_removes_the_file() {
        let tmp = tempfile::tempdir().unwrap();
        let a = OutputLock::shared(tmp.path()).unwrap();
        let b = OutputLock::shared(tmp.path()).unwrap();
        assert_eq!(
            OutputLock::exclusive(tmp.path()).unwrap_err().kind(),
            ErrorKind::Busy
        );
        drop(a);
        assert!(tmp.path().join(LOCK_FILE).exists(), "b still holds it");
        assert_eq!(
            OutputLock::exclusive(tmp.path()).unwrap_err().kind(),
            ErrorKind::Busy
        );
        drop(b);
        assert!(!tmp.path().join(LOCK_FILE).exists());
    }

    #[test]
    fn a_run_lock_sits_beside_the_run() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("ppl-bvr/run-003");
        let held = OutputLock::run(&run).unwrap();
        assert_eq!(held.path(), tmp.path().join("ppl-bvr/.run-003.lock"));
        let e = OutputLock::run(&run).unwrap_err().to_string();
        assert!(e.contains("run-003: in use by"), "{e}");
    }

    #[test]
    fn a_holder_that_died_is_not_named() {
        let tmp = tempfile::tempdir().unwrap();
        let dead = Holder {
            pid: i32::MAX as u32,
            host: super::super::provenance::host_name(),
            command: vec!["gone".into()],
        };
        let path = tmp.path().join(LOCK_FILE);
        std::fs::write(&path, serde_json::to_string(&dead).unwrap() + "\n").unwrap();
        assert!(holders(&path).is_empty());
    }
}
