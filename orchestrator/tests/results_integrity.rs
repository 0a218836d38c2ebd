//! A finished run whose files changed is broken, and said to be: `plot`,
//! `export` and `render --run` refuse it naming the run and the file, a
//! sweep's resume names it, and `sweep --repair` makes it again, keeping
//! the broken copy. A run directory whose summary.json was deleted is
//! handled the same way (it made every resume fail with "Directory not
//! empty" before).

mod common;

use common::{short_scenario, swarm_ppl};
use std::path::Path;
use std::process::Output;

/// A two-run Expert-Only sweep of the short maze into `out`, with `extra`.
fn sweep(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        scenario.to_str().unwrap(),
        "--algorithms",
        "expert-only",
        "--runs",
        "2",
        "--queries",
        "3",
        "--jobs",
        "1",
        "--transport",
        "local",
        "--no-telemetry",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    swarm_ppl(&args)
}

fn ok(what: &str, o: Output) -> Output {
    assert!(
        o.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn refused(what: &str, o: Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(1), "{what} is refused: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// Drop the last line of `path` (a run cut short, or a partial copy).
fn cut_last_line(path: &Path) -> Vec<u8> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.pop();
    let cut = lines.join("\n") + "\n";
    std::fs::write(path, &cut).unwrap();
    cut.into_bytes()
}

#[test]
fn a_truncated_run_is_refused_by_readers_named_by_the_resume_and_repaired() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 200);
    let out = tmp.path().join("s");
    ok("the sweep", sweep(&scenario, &out, &[]));
    let alg = out.join("expert-only");
    let (run_0, run_1) = (alg.join("run-000"), alg.join("run-001"));
    let calls_before = std::fs::read(run_1.join("calls.csv")).unwrap();
    let archive_before = std::fs::read(run_0.join("archive.jsonl")).unwrap();
    let cut_calls = cut_last_line(&run_1.join("calls.csv"));
    let cut_archive = cut_last_line(&run_0.join("archive.jsonl"));
    let named = |err: &str, run: &Path, file: &str| {
        assert!(
            err.contains(&run.join(file).display().to_string()),
            "names {file} of {}: {err}",
            run.display()
        );
    };

    let svg = tmp.path().join("c.svg");
    let err = refused(
        "plot",
        swarm_ppl(&["plot", alg.to_str().unwrap(), "-o", svg.to_str().unwrap()]),
    );
    named(&err, &run_0, "archive.jsonl");
    assert!(err.contains("--repair"), "says what to do: {err}");
    let err = refused(
        "plot of the run",
        swarm_ppl(&["plot", run_1.to_str().unwrap(), "-o", svg.to_str().unwrap()]),
    );
    named(&err, &run_1, "calls.csv");
    let err = refused(
        "export",
        swarm_ppl(&["export", run_1.to_str().unwrap(), "-o", "-"]),
    );
    named(&err, &run_1, "calls.csv");
    let err = refused(
        "render",
        swarm_ppl(&[
            "render",
            "--run",
            run_0.to_str().unwrap(),
            "-o",
            svg.to_str().unwrap(),
        ]),
    );
    named(&err, &run_0, "archive.jsonl");

    // The resume names both and runs nothing.
    let err = refused("the resume", sweep(&scenario, &out, &[]));
    named(&err, &run_0, "archive.jsonl");
    named(&err, &run_1, "calls.csv");
    assert!(err.contains("--repair"), "{err}");
    assert_eq!(std::fs::read(run_1.join("calls.csv")).unwrap(), cut_calls);

    // --repair moves each aside and makes it again: the same bytes.
    ok("the repair", sweep(&scenario, &out, &["--repair"]));
    assert_eq!(
        std::fs::read(alg.join("run-001.broken-1/calls.csv")).unwrap(),
        cut_calls,
        "the broken copy is kept"
    );
    assert_eq!(
        std::fs::read(alg.join("run-000.broken-1/archive.jsonl")).unwrap(),
        cut_archive
    );
    assert_eq!(
        std::fs::read(run_1.join("calls.csv")).unwrap(),
        calls_before
    );
    assert_eq!(
        std::fs::read(run_0.join("archive.jsonl")).unwrap(),
        archive_before
    );
    ok(
        "plot after the repair",
        swarm_ppl(&["plot", alg.to_str().unwrap(), "-o", svg.to_str().unwrap()]),
    );
    // The broken copies are not runs to readers.
    let csv = ok(
        "export",
        swarm_ppl(&["export", out.to_str().unwrap(), "-o", "-"]),
    );
    assert_eq!(
        String::from_utf8_lossy(&csv.stdout).lines().count(),
        1 + 2 * 3
    );
}

#[test]
fn a_run_whose_summary_was_deleted_is_named_and_repaired() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 200);
    let out = tmp.path().join("s");
    ok("the sweep", sweep(&scenario, &out, &[]));
    let run_0 = out.join("expert-only/run-000");
    std::fs::remove_file(run_0.join("summary.json")).unwrap();

    let err = refused("the resume", sweep(&scenario, &out, &[]));
    assert!(!err.contains("Directory not empty"), "{err}");
    assert!(
        err.contains(&format!(
            "{} is missing",
            run_0.join("summary.json").display()
        )) && err.contains("--repair"),
        "{err}"
    );
    ok("the repair", sweep(&scenario, &out, &["--repair"]));
    assert!(run_0.join("summary.json").is_file(), "made again");
    assert!(
        out.join("expert-only/run-000.broken-1/calls.csv").is_file(),
        "the damaged copy is kept"
    );
    let report = ok("a resume", sweep(&scenario, &out, &[]));
    let report: serde_json::Value = serde_json::from_slice(&report.stdout).unwrap();
    assert_eq!(report["runs_skipped"], 2);
}
