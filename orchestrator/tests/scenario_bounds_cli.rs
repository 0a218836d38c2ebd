//! Inputs bounded before they are allocated (issue 27), through the
//! binary: `scenario check` of a 50 MB scenario (the maze and 780 000
//! walls; before: 3.77 GB and 15 s before "accepted 0..=10000 walls") is
//! refused at once naming the file and the size bound, within 200 MB; and
//! random bytes are named by the offset of the first byte not in UTF-8.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};

/// `swarm-ppl scenario check FILE`: its exit code, stderr and peak memory
/// (max RSS in KiB, from `wait4`).
// The child is waited for by `wait4` (for its rusage), not `Child::wait`.
#[allow(clippy::zombie_processes)]
fn check(file: &Path) -> (Option<i32>, String, i64) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .args(["scenario", "check"])
        .arg(file)
        .env("RUST_LOG", "error")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let mut status = 0;
    // SAFETY: rusage is plain data; the pid is our child's, waited for once.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    let got = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(got, pid, "wait4: {}", std::io::Error::last_os_error());
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    (code, stderr, usage.ru_maxrss)
}

#[test]
fn a_50_mb_scenario_is_refused_naming_the_size_bound_within_200_mb() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("huge.toml");
    let wall = "\n[[arena.walls]]\nfrom = [110.25, 120.5]\nto = [130.75, 140.125]\n";
    let maze = swarm_ppl_shared::scenario::MAZE_TOML;
    std::fs::write(&file, format!("{maze}{}", wall.repeat(780_000))).unwrap();
    let size = std::fs::metadata(&file).unwrap().len();
    assert!(size > 45_000_000, "{size} bytes");
    let (code, stderr, max_rss_kib) = check(&file);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{}: {size} bytes is too large for a scenario: accepted at most 4194304 bytes \
             (4 MiB, limits::SCENARIO_BYTES)",
            file.display()
        )),
        "{stderr}"
    );
    assert!(max_rss_kib <= 200 * 1024, "max RSS {max_rss_kib} KiB");
}

#[test]
fn random_bytes_as_a_scenario_name_the_first_invalid_byte() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("noise.toml");
    let mut bytes = b"name = \"noise\"\ntask = \"maze\"\n".to_vec();
    bytes.extend((0..4096u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8 | 0x80));
    std::fs::write(&file, &bytes).unwrap();
    let (code, stderr, _) = check(&file);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{}:3:1: not UTF-8 text: the byte at offset 29 (0x",
            file.display()
        )),
        "{stderr}"
    );
    // Not the embedded scenarios' hint: the file exists.
    assert!(!stderr.contains("embedded"), "{stderr}");
}
