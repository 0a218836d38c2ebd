//! Writes that never leave a half-written file behind, the one way every
//! results file is put in place: write a temp file beside the target
//! under a name no other process, thread or host uses, flush it to disk,
//! then rename it over the target — or hard-link it there, which fails
//! if the target exists (atomic and exclusive, on NFS too).

use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

/// Write `bytes` to `path` atomically, over whatever is there.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    place(path, bytes, Place::Replace).map(|_| ())
}

/// Write `bytes` to `path` atomically only if there is no file there:
/// `false` when one exists (another writer created it first; it is left
/// as it is).
pub fn create_atomic(path: &Path, bytes: &[u8]) -> Result<bool> {
    place(path, bytes, Place::CreateNew)
}

/// How [`place`] puts the whole file at its path.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Place {
    /// Only if there is none (hard link).
    CreateNew,
    /// Over whatever is there (rename).
    Replace,
}

fn place(path: &Path, bytes: &[u8], how: Place) -> Result<bool> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .context("a file path needs a file name")?
        .to_string_lossy();
    let tmp = dir.join(format!(
        ".{name}.tmp-{}-{:016x}",
        std::process::id(),
        rand::random::<u64>()
    ));
    let written = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create_new(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    let placed = written.and_then(|()| match how {
        Place::CreateNew => match std::fs::hard_link(&tmp, path) {
            Ok(()) => Ok(true),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(false),
            Err(e) => Err(e),
        },
        Place::Replace => std::fs::rename(&tmp, path).map(|()| true),
    });
    // Gone already after a rename; the link's source otherwise.
    let _ = std::fs::remove_file(&tmp);
    placed.map_err(|e| swarm_ppl_shared::Error::io(path, e).into())
}

/// Create `dir` (and parents), with an error naming it and saying what to do.
pub fn create_dir(dir: &Path) -> Result<()> {
    make_dir(dir)?;
    Ok(())
}

/// [`create_dir`] with the error typed: a file in the way is named (where
/// `create_dir_all` says only "File exists (os error 17)").
pub(super) fn make_dir(dir: &Path) -> Result<(), swarm_ppl_shared::Error> {
    if let Some(file) = dir.ancestors().find(|p| p.is_file()) {
        let what = if file == dir {
            format!("{}: a file, not a directory", dir.display())
        } else {
            format!(
                "{}: {} is a file, not a directory",
                dir.display(),
                file.display()
            )
        };
        return Err(swarm_ppl_shared::Error::input(what).with_hint(
            "give --out a directory (a new one, or a results directory), or move the file away",
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| swarm_ppl_shared::Error::io(dir, e))
}
