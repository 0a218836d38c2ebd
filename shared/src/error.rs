//! One error type for the library: a [`ErrorKind`] to match on, a message
//! naming what was wrong (file, line, field, agent), and a hint saying what
//! to do about it.

use std::fmt;

/// What sort of failure an [`Error`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Input from a user (file, flag, scenario) is malformed.
    Input,
    /// Reading or writing a file failed.
    Io,
    /// A message on the wire was malformed, out of sequence or of another
    /// protocol version.
    Protocol,
    /// A robot agent died, hung or could not be started.
    Agent,
    /// A numerical routine did not converge or was given a degenerate problem.
    Numeric,
    /// A shutdown was requested (Ctrl-C, SIGTERM) and the work stopped on
    /// purpose: not a failure of an agent or an input, so nothing is
    /// retried and what was finished is kept.
    Interrupted,
    /// Another command holds the output directory (its lock names it):
    /// wait or pick another directory, nothing was written.
    Busy,
    /// A finished run's files do not match what its `summary.json`
    /// recorded (a file truncated, edited, missing): the run is broken.
    Corrupt,
}

/// The library's error: kind, message and an optional hint.
#[derive(Debug)]
pub struct Error {
    kind: ErrorKind,
    message: String,
    hint: Option<String>,
    source: Option<Box<dyn std::error::Error + Send + Sync + 'static>>,
    /// The kind of the I/O error an [`Error::io`] was made from.
    io_kind: Option<std::io::ErrorKind>,
}

/// `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// A new error of `kind` with `message`.
    pub fn new(kind: ErrorKind, message: impl Into<String>) -> Self {
        Error {
            kind,
            message: message.into(),
            hint: None,
            source: None,
            io_kind: None,
        }
    }

    /// Shorthand for an [`ErrorKind::Input`] error.
    pub fn input(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Input, message)
    }

    /// Shorthand for an [`ErrorKind::Protocol`] error.
    pub fn protocol(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Protocol, message)
    }

    /// Shorthand for an [`ErrorKind::Agent`] error.
    pub fn agent(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Agent, message)
    }

    /// Shorthand for an [`ErrorKind::Interrupted`] error.
    pub fn interrupted(message: impl Into<String>) -> Self {
        Self::new(ErrorKind::Interrupted, message)
    }

    /// An [`ErrorKind::Io`] error about `path`.
    pub fn io(path: impl AsRef<std::path::Path>, err: std::io::Error) -> Self {
        let hint = match err.kind() {
            std::io::ErrorKind::NotFound => Some("check the path".to_string()),
            std::io::ErrorKind::PermissionDenied => {
                Some("choose a directory you can write to".to_string())
            }
            std::io::ErrorKind::StorageFull => {
                Some("the disk is full: free space and run the same command again".to_string())
            }
            _ => None,
        };
        // The cause is in the message, so it is not also kept as the
        // source: a chain printer (`{:#}` of anyhow) would say it twice
        // ("Is a directory (os error 21): Is a directory (os error 21)").
        // Its kind stays readable through `io_kind`.
        Error {
            kind: ErrorKind::Io,
            message: format!("{}: {err}", path.as_ref().display()),
            hint,
            source: None,
            io_kind: Some(err.kind()),
        }
    }

    /// The kind of the I/O error this was made from ([`Error::io`]).
    pub fn io_kind(&self) -> Option<std::io::ErrorKind> {
        self.io_kind
    }

    /// Attach a hint saying what the user can do.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    /// Keep `source` as the cause of this error (shown by `{:#}` in anyhow
    /// and by [`std::error::Error::source`]).
    pub fn with_source(
        mut self,
        source: impl Into<Box<dyn std::error::Error + Send + Sync + 'static>>,
    ) -> Self {
        self.source = Some(source.into());
        self
    }

    /// The kind of failure.
    pub fn kind(&self) -> ErrorKind {
        self.kind
    }

    /// The message, without the hint.
    pub fn message(&self) -> &str {
        &self.message
    }

    /// The hint, if any.
    pub fn hint(&self) -> Option<&str> {
        self.hint.as_deref()
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.message)?;
        if let Some(hint) = &self.hint {
            write!(f, " (hint: {hint})")?;
        }
        Ok(())
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source
            .as_deref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    #[test]
    fn interrupted_is_its_own_kind() {
        let e = Error::interrupted("stopped after call 3");
        assert_eq!(e.kind(), ErrorKind::Interrupted);
        assert_ne!(e.kind(), ErrorKind::Agent);
    }

    #[test]
    fn an_io_error_says_its_cause_once() {
        // Before: the cause was in the message and was the source too.
        let io = std::io::Error::from_raw_os_error(21);
        let cause = io.to_string();
        let e = Error::io("/tmp/x", io);
        let mut chain = e.to_string();
        let mut next = e.source();
        while let Some(s) = next {
            chain.push_str(&format!(": {s}"));
            next = s.source();
        }
        assert_eq!(chain.matches(&cause).count(), 1, "{chain}");
        assert!(chain.starts_with("/tmp/x: "), "{chain}");
        assert_eq!(e.io_kind(), Some(std::io::ErrorKind::IsADirectory));
    }

    #[test]
    fn a_full_disk_is_told_by_its_kind() {
        let e = Error::io("/tmp/x", std::io::ErrorKind::StorageFull.into());
        assert_eq!(e.io_kind(), Some(std::io::ErrorKind::StorageFull));
        assert!(e.hint().unwrap().starts_with("the disk is full"), "{e}");
    }

    #[test]
    fn a_source_is_kept() {
        let io = std::io::Error::other("disk on fire");
        let e = Error::new(ErrorKind::Io, "writing calls.csv").with_source(io);
        assert_eq!(e.source().unwrap().to_string(), "disk on fire");
    }
}
