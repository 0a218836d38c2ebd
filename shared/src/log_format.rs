//! How a process writes its log lines: the one definition the orchestrator,
//! its `--log-format` flag, the agents' `--log-format` flag and the
//! transport that passes it on all share. With the `clap` feature it is a
//! `clap::ValueEnum`, so neither binary declares its own copy.

use serde::{Deserialize, Serialize};

/// Output format of a log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum LogFormat {
    /// Human-readable lines.
    #[default]
    Pretty,
    /// One JSON object per line (for machines).
    Json,
}

crate::named_enum! { LogFormat: Pretty = "pretty", Json = "json" }

/// Open the `--log-file` `path` for appending (created if missing): both
/// binaries' `--log-file` open it the same way, so a run's orchestrator
/// and agents can share one file without truncating each other.
pub fn open_log_file(path: &std::path::Path) -> crate::Result<std::fs::File> {
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|e| crate::Error::io(path, e))
}

/// The log filter when `RUST_LOG` is not set, after `verbose` `-v` flags:
/// `warn` for a `quiet` destination (a person's terminal, where a
/// progress bar shows the progress), else `info` (a file, a pipe: the
/// per-call lines), `debug` at `-vv`, `trace` beyond. The orchestrator and
/// the agents it starts (which get its `-v` count) share it, so `-v`
/// reaches the agents.
pub fn default_filter(verbose: u8, quiet: bool) -> &'static str {
    match verbose {
        0 if quiet => "warn",
        0 | 1 => "info",
        2 => "debug",
        _ => "trace",
    }
}

/// A log file opened on its first line, appending (created if missing):
/// a process that logs nothing leaves no empty file behind.
#[derive(Debug)]
pub struct LazyLogFile {
    path: std::path::PathBuf,
    file: Option<std::fs::File>,
}

impl LazyLogFile {
    /// The file at `path`, not opened yet. Its directory must exist (so a
    /// wrong path is an error now, not a silently lost log later).
    pub fn new(path: &std::path::Path) -> crate::Result<Self> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => std::path::Path::new("."),
        };
        if !dir.is_dir() {
            return Err(crate::Error::input(format!(
                "the log file {}: its directory {} does not exist",
                path.display(),
                dir.display()
            )));
        }
        Ok(LazyLogFile {
            path: path.to_path_buf(),
            file: None,
        })
    }
}

impl std::io::Write for LazyLogFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.file.is_none() {
            self.file = Some(open_log_file(&self.path).map_err(std::io::Error::other)?);
        }
        self.file.as_mut().expect("just opened").write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.file {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn a_lazy_log_file_exists_only_once_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.log");
        let mut f = LazyLogFile::new(&path).unwrap();
        f.flush().unwrap();
        assert!(!path.exists(), "nothing written, no file");
        f.write_all(b"one\n").unwrap();
        f.write_all(b"two\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "one\ntwo\n");
        assert!(LazyLogFile::new(&dir.path().join("no/such/dir.log")).is_err());
    }

    #[test]
    fn verbosity_maps_to_one_filter_for_every_process() {
        assert_eq!(default_filter(0, true), "warn");
        assert_eq!(default_filter(0, false), "info");
        assert_eq!(default_filter(1, true), "info");
        assert_eq!(default_filter(2, false), "debug");
        assert_eq!(default_filter(3, true), "trace");
    }
}
