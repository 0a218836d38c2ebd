//! Running `swarm-ppl` with its stdout on a real pseudo-terminal, as a
//! person's shell would have it, to test what commands print at a terminal
//! (stdout.rs's convention). The pty comes from rustix's `pty` module
//! (posix_openpt, grantpt, unlockpt, ptsname), already in the tree; its
//! slave end is the child's stdout only, so stderr and stdin stay pipes.

use rustix::pty::{grantpt, openpt, ptsname, unlockpt, OpenptFlags};
use std::fs::File;
use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};

/// What a command printed and how it ended.
#[derive(Debug)]
pub struct Printed {
    /// Its stdout as the terminal received it (`\r\n` line ends made `\n`).
    pub stdout: String,
    /// Its stderr (a pipe).
    pub stderr: String,
    /// Whether it exited 0.
    pub success: bool,
}

/// Run this build's `swarm-ppl ARGS` in `dir`, its stdout a terminal.
pub fn at_terminal(dir: &Path, args: &[&str]) -> Printed {
    let master = openpt(OpenptFlags::RDWR | OpenptFlags::NOCTTY).unwrap();
    grantpt(&master).unwrap();
    unlockpt(&master).unwrap();
    let name = ptsname(&master, Vec::new()).unwrap();
    let slave = File::options()
        .read(true)
        .write(true)
        .open(name.to_str().unwrap())
        .unwrap();
    let child = command(dir, args)
        .stdout(Stdio::from(slave))
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Our copy of the slave went with the Command: once the child exits,
    // reading the master ends (EIO on Linux) instead of waiting forever.
    let mut master = File::from(master);
    let reader = std::thread::spawn(move || {
        let mut bytes = Vec::new();
        let mut buf = [0u8; 4096];
        loop {
            match master.read(&mut buf) {
                Ok(0) => break,
                Ok(n) => bytes.extend_from_slice(&buf[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(_) => break, // EIO: every slave end is closed
            }
        }
        bytes
    });
    let out = child.wait_with_output().unwrap();
    let stdout = reader.join().unwrap();
    Printed {
        stdout: String::from_utf8(stdout).unwrap().replace("\r\n", "\n"),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        success: out.status.success(),
    }
}

/// Run this build's `swarm-ppl ARGS` in `dir`, its stdout a pipe.
pub fn through_pipe(dir: &Path, args: &[&str]) -> Printed {
    let out = command(dir, args).output().unwrap();
    Printed {
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        success: out.status.success(),
    }
}

fn command(dir: &Path, args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
    cmd.args(args)
        .current_dir(dir)
        .env("RUST_LOG", "warn")
        .stdin(Stdio::null());
    cmd
}
