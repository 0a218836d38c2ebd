//! The one way a command prints its result on stdout, and the one
//! convention for what it prints (README "What commands print"):
//!
//! - at a terminal, a few lines for a person: what was made, whether the
//!   goal was reached, the best return in its task's unit, where the files
//!   are, and the next command;
//! - with `--json`, or when stdout is not a terminal (a pipe, a file, a
//!   script's `$(…)`), one JSON object per line, as scripts parse it.
//!
//! The write can fail: a reader that stopped reading (`swarm-ppl … | head
//! -1`) then comes back as an `io::Error` of kind `BrokenPipe`, which
//! `main` ends quietly with status 0, branching on that kind. `println!`
//! would panic instead (Rust ignores SIGPIPE), and a panic carries no kind
//! to branch on.

use std::fmt::Display;
use std::io::{self, IsTerminal, Write};
use std::sync::OnceLock;

/// Who reads a command's result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reader {
    /// A person at a terminal: a short summary.
    Person,
    /// A script: one JSON object per line.
    Script,
}

static READER: OnceLock<Reader> = OnceLock::new();

/// Decide once, at start-up, who reads stdout: a script when `json` is
/// asked for or stdout is no terminal, else a person.
pub fn decide(json: bool) {
    let reader = if json || !io::stdout().is_terminal() {
        Reader::Script
    } else {
        Reader::Person
    };
    // A second call (tests running commands in one process) keeps the first.
    let _ = READER.set(reader);
}

/// Who reads stdout ([`decide`]; a script when nothing decided).
pub fn reader() -> Reader {
    READER.get().copied().unwrap_or(Reader::Script)
}

/// A command's result as its reader wants it: `json` on one line for a
/// script, `person()`'s lines for a person.
pub fn result(json: &serde_json::Value, person: impl FnOnce() -> String) -> String {
    match reader() {
        Reader::Script => json.to_string(),
        Reader::Person => person(),
    }
}

/// Print `text` and a newline on stdout.
pub fn line(text: impl Display) -> io::Result<()> {
    writeln!(io::stdout().lock(), "{text}")
}
