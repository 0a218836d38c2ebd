//! The one way a command prints its result on stdout: a write that can
//! fail. A reader that stopped reading (`swarm-ppl … | head -1`) then comes
//! back as an `io::Error` of kind `BrokenPipe`, which `main` ends quietly
//! with status 0, branching on that kind. `println!` would panic instead
//! (Rust ignores SIGPIPE), and a panic carries no kind to branch on.

use std::fmt::Display;
use std::io::{self, Write};

/// Print `text` and a newline on stdout.
pub fn line(text: impl Display) -> io::Result<()> {
    writeln!(io::stdout().lock(), "{text}")
}
