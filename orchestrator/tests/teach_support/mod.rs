//! What the teach tests share: short scenarios, starting `teach` and
//! reading its URL, a scripted reference run, raw HTTP requests.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// `scenarios/NAME` with horizon `horizon` and `expert.protocol = protocol`.
pub fn scenario(dir: &Path, name: &str, horizon: u32, protocol: &str) -> PathBuf {
    let text = std::fs::read_to_string(repo_root().join("scenarios").join(name)).unwrap();
    assert!(text.contains("horizon = 2000"), "{name} states its horizon");
    assert!(
        !text.contains("[expert]"),
        "{name} has no [expert] table yet"
    );
    let path = dir.join(name);
    let text = text.replace("horizon = 2000", &format!("horizon = {horizon}"));
    std::fs::write(
        &path,
        format!("{text}\n[expert]\nprotocol = \"{protocol}\"\n"),
    )
    .unwrap();
    path
}

/// `swarm-ppl run SCENARIO --seed S --queries Q --transport local`, its one
/// run directory (`OUT/ppl-bvr/run-000/` of the one results layout) moved
/// to `out`, where `teach --out` writes its run.
pub fn scripted_run(scenario: &Path, seed: u64, queries: usize, out: &Path) {
    scripted_run_with(scenario, seed, queries, out, &[]);
}

/// [`scripted_run`] with `extra` flags (`--set KEY=VALUE`, …).
pub fn scripted_run_with(scenario: &Path, seed: u64, queries: usize, out: &Path, extra: &[&str]) {
    let base = out.with_extension("layout");
    let o = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("run")
        .arg(scenario)
        .args([
            "--seed",
            &seed.to_string(),
            "--queries",
            &queries.to_string(),
        ])
        .args(extra)
        .args(["--transport", "local", "--out"])
        .arg(&base)
        .env("RUST_LOG", "warn")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "swarm-ppl run: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    std::fs::rename(base.join("ppl-bvr").join("run-000"), out).unwrap();
}

/// A running `swarm-ppl teach`: the child and the URL it printed.
pub struct Teach {
    pub child: Child,
    pub url: String,
    pub port: u16,
    pub token: String,
}

impl Teach {
    /// `swarm-ppl teach SCENARIO --seed S --queries Q --transport local
    /// --listen 127.0.0.1:0 --out OUT`, waiting for its URL.
    pub fn start(scenario: &Path, seed: u64, queries: usize, out: &Path) -> Teach {
        Self::start_with(scenario, seed, queries, out, &[], Stdio::inherit())
    }

    /// [`Teach::start`] with its stderr sent to `stderr` (a file, to read
    /// what it said).
    pub fn start_with_stderr(
        scenario: &Path,
        seed: u64,
        queries: usize,
        out: &Path,
        stderr: impl Into<Stdio>,
    ) -> Teach {
        Self::start_with(scenario, seed, queries, out, &[], stderr)
    }

    /// [`Teach::start`] with `extra` flags (`--protocol P`, `--selection
    /// S`, …) and its stderr sent to `stderr`.
    pub fn start_with(
        scenario: &Path,
        seed: u64,
        queries: usize,
        out: &Path,
        extra: &[&str],
        stderr: impl Into<Stdio>,
    ) -> Teach {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
        cmd.arg("teach")
            .arg(scenario)
            .args([
                "--seed",
                &seed.to_string(),
                "--queries",
                &queries.to_string(),
            ])
            .args(extra)
            .args(["--transport", "local", "--listen", "127.0.0.1:0", "--out"])
            .arg(out)
            // Its own iceoryx2 directory (the telemetry feed's domain).
            .env("SWARM_PPL_IPC_DIR", out.with_extension("ipc"))
            .stderr(stderr);
        Self::spawn(cmd)
    }

    /// `swarm-ppl teach --review DIR --listen 127.0.0.1:0`, waiting for its URL.
    pub fn review(dir: &Path) -> Teach {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
        cmd.args(["teach", "--listen", "127.0.0.1:0", "--review"])
            .arg(dir)
            .stderr(Stdio::inherit());
        Self::spawn(cmd)
    }

    /// Start `cmd` (a `teach` that prints its URL first) and read its URL.
    fn spawn(mut cmd: Command) -> Teach {
        let mut child = cmd
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        let line = lines
            .next()
            .expect("teach printed its URL")
            .expect("teach's stdout");
        // Keep draining stdout so teach never blocks on a full pipe.
        std::thread::spawn(move || for _ in lines {});
        let url = line[line.find("http://").expect("a URL")..]
            .trim()
            .to_string();
        let rest = url.strip_prefix("http://127.0.0.1:").expect("on loopback");
        let port: u16 = rest[..rest.find('/').unwrap()].parse().unwrap();
        let token = url[url.find("token=").unwrap() + 6..].to_string();
        assert_eq!(token.len(), 32, "128-bit hex token");
        Teach {
            child,
            url,
            port,
            token,
        }
    }

    /// Wait for teach to exit; its success.
    pub fn wait(&mut self, limit: Duration) -> bool {
        let t0 = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.success();
            }
            assert!(
                t0.elapsed() < limit,
                "teach did not finish within {limit:?}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// Has it exited?
    pub fn exited(&mut self) -> bool {
        self.child.try_wait().unwrap().is_some()
    }
}

impl Drop for Teach {
    /// SIGTERM first, so that teach removes its telemetry domain (its
    /// shared memory would stay in `/dev/shm` after a SIGKILL); SIGKILL
    /// only if it has not ended within 10 s.
    fn drop(&mut self) {
        if self.exited() {
            return;
        }
        // SAFETY: kill has no memory-safety preconditions; the pid is our
        // child's, not yet reaped.
        unsafe { libc::kill(self.child.id() as libc::pid_t, libc::SIGTERM) };
        let t0 = Instant::now();
        while !self.exited() && t0.elapsed() < Duration::from_secs(10) {
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One HTTP/1.1 request over a raw socket: (status, body).
pub fn http(
    port: u16,
    method: &str,
    path: &str,
    headers: &[(&str, &str)],
    body: &[u8],
) -> (u16, String) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let mut req = format!("{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\nContent-Length: {}\r\n", body.len());
    for (k, v) in headers {
        req.push_str(&format!("{k}: {v}\r\n"));
    }
    req.push_str("\r\n");
    s.write_all(req.as_bytes()).unwrap();
    s.write_all(body).unwrap();
    let mut raw = Vec::new();
    let _ = s.read_to_end(&mut raw);
    let text = String::from_utf8_lossy(&raw).to_string();
    let status: u16 = text
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or_else(|| panic!("no HTTP status in {text:?}"));
    let body = text
        .split_once("\r\n\r\n")
        .map(|(_, b)| b.to_string())
        .unwrap_or_default();
    (status, body)
}

/// The byte-for-byte comparison of a taught run with the scripted one.
pub fn assert_same_run(taught: &Path, scripted: &Path) {
    for file in ["calls.csv", "archive.jsonl"] {
        let a = std::fs::read(taught.join(file)).unwrap();
        let b = std::fs::read(scripted.join(file)).unwrap();
        assert!(
            a == b,
            "{file} of the taught run differs from the scripted run's ({} vs {} bytes)",
            a.len(),
            b.len()
        );
    }
}
