//! One writer per results directory: a second `run` or an identical
//! `sweep` into a directory in use is refused at once, naming the holder,
//! and the first one's files stay whole; `--algorithms` naming one twice
//! is refused; `run` does not overwrite a finished run without `--force`.

mod common;

use common::short_scenario;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn swarm_ppl() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
    cmd.env("RUST_LOG", "warn");
    cmd
}

/// `run SCENARIO` of Expert-Only (fast) for `queries` calls into `out`.
fn run(scenario: &Path, out: &Path, queries: &str, extra: &[&str]) -> Command {
    let mut cmd = swarm_ppl();
    cmd.arg("run")
        .arg(scenario)
        .args(["--algorithm", "expert-only", "--queries", queries])
        .args(["--transport", "local", "--no-telemetry", "--out"])
        .arg(out)
        .args(extra);
    cmd
}

/// A one-run sweep of Expert-Only for `queries` calls into `out`.
fn sweep(scenario: &Path, out: &Path, algorithms: &str, queries: &str) -> Command {
    let mut cmd = swarm_ppl();
    cmd.arg("sweep")
        .arg(scenario)
        .args([
            "--algorithms",
            algorithms,
            "--runs",
            "1",
            "--queries",
            queries,
        ])
        .args([
            "--jobs",
            "1",
            "--transport",
            "local",
            "--no-telemetry",
            "--out",
        ])
        .arg(out);
    cmd
}

/// Rows of a calls.csv so far (0 while it does not exist).
fn rows(calls: &Path) -> usize {
    std::fs::read_to_string(calls)
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

/// Start `cmd` (a long run) and wait until `calls` has a row: it is
/// writing its directory.
fn start_writing(mut cmd: Command, calls: &Path) -> Child {
    let mut child = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    while rows(calls) == 0 && Instant::now() < deadline {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the first command ended before it wrote a call"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        rows(calls) > 0,
        "the first command writes {}",
        calls.display()
    );
    child
}

/// Run `cmd` to its end; one that is not refused but runs on (as two
/// writers did before directories had owners) is killed and reported.
fn second(mut cmd: Command) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("the second command was not refused: it ran on");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// SIGINT the first command and check it kept whole files.
fn interrupt(child: Child, run: &Path) {
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    let calls = orchestrator::results::read_calls(&run.join("calls.csv")).unwrap();
    assert!(calls.iter().enumerate().all(|(k, c)| c.call == k + 1));
    let archive = orchestrator::results::read_archive(&run.join("archive.jsonl")).unwrap();
    assert_eq!(archive.len(), calls.len(), "one shown policy per call");
}

fn refusal(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "refused as a failure: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn scenario(tmp: &Path) -> PathBuf {
    short_scenario(tmp, "maze.toml", 200)
}

#[test]
fn a_second_run_into_a_directory_in_use_is_refused_naming_the_first() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = scenario(tmp.path());
    let out = tmp.path().join("d");
    let run_000 = out.join("expert-only/run-000");
    let first = start_writing(
        run(&scenario, &out, "100000", &[]),
        &run_000.join("calls.csv"),
    );
    let o = second(run(&scenario, &out, "2", &[]));
    let err = refusal(&o);
    assert!(
        err.contains(&format!("{}: in use by pid {}", out.display(), first.id())),
        "{err}"
    );
    assert!(err.contains("swarm-ppl run"), "names the command: {err}");
    assert!(err.contains("another --out"), "{err}");
    interrupt(first, &run_000);
    assert!(!out.join(".swarm-ppl.lock").exists(), "released at exit");
}

#[test]
fn a_second_identical_sweep_is_refused_naming_the_first() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = scenario(tmp.path());
    let out = tmp.path().join("s");
    let partial = out.join("expert-only/run-000.partial");
    let first = start_writing(
        sweep(&scenario, &out, "expert-only", "100000"),
        &partial.join("calls.csv"),
    );
    let o = second(sweep(&scenario, &out, "expert-only", "100000"));
    let err = refusal(&o);
    assert!(
        err.contains(&format!("in use by pid {}", first.id())) && err.contains("swarm-ppl sweep"),
        "{err}"
    );
    assert!(partial.is_dir(), "the first sweep's run is left alone");
    interrupt(first, &partial);
}

#[test]
fn an_algorithm_named_twice_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = scenario(tmp.path());
    let out = tmp.path().join("s");
    let o = second(sweep(
        &scenario,
        &out,
        "expert-only,novelty,expert-only",
        "1",
    ));
    let err = refusal(&o);
    assert!(err.contains("expert-only is given twice"), "{err}");
    assert!(!out.exists(), "nothing was started");
}

#[test]
fn run_replaces_a_finished_run_only_with_force() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = scenario(tmp.path());
    let out = tmp.path().join("d");
    let run_000 = out.join("expert-only/run-000");
    let done = run(&scenario, &out, "2", &[]).output().unwrap();
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    assert!(!out.join(".swarm-ppl.lock").exists(), "released at exit");
    let before = std::fs::read(run_000.join("summary.json")).unwrap();

    let o = run(&scenario, &out, "2", &["--seed", "2"])
        .output()
        .unwrap();
    let err = refusal(&o);
    assert!(
        err.contains(&format!("{}: holds a finished run", run_000.display())),
        "{err}"
    );
    assert!(err.contains("--force"), "{err}");
    assert_eq!(std::fs::read(run_000.join("summary.json")).unwrap(), before);

    let o = run(&scenario, &out, "2", &["--seed", "2", "--force"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = orchestrator::results::RunSummary::read(&run_000).unwrap();
    assert_eq!(summary.seed, 2, "replaced by the --force run");
}
