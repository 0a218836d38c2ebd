//! A researcher's daily use through the real binary: `run NAME` with
//! `--set`, the one layout read back by `plot`, `render` and `export` at
//! every level, refusals that name the field, and a closed pipe.

mod common;

use common::{ok, refused};
use std::path::Path;
use std::process::{Command, Stdio};

/// Two short maze runs by name, local transport, with overrides.
fn maze_runs(out: &Path) {
    ok(&[
        "run",
        "maze",
        "--transport",
        "local",
        "--queries",
        "3",
        "--runs",
        "2",
        "--set",
        "horizon=60",
        "--set",
        "learning.epsilon=0.3",
        "--out",
        out.to_str().unwrap(),
    ]);
}

#[test]
fn run_by_name_records_overrides_and_provenance_in_the_one_layout() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("exp");
    maze_runs(&out);
    for k in 0..2 {
        let run = out.join(format!("ppl-bvr/run-00{k}"));
        for f in [
            "run.json",
            "calls.csv",
            "archive.jsonl",
            "timing.csv",
            "summary.json",
        ] {
            assert!(run.join(f).is_file(), "{}", run.join(f).display());
        }
    }
    let info = orchestrator::results::RunInfo::read(&out.join("ppl-bvr/run-000")).unwrap();
    assert_eq!(info.schema_version, orchestrator::results::SCHEMA_VERSION);
    let p = info.provenance.expect("provenance");
    assert_eq!(p.overrides, ["horizon=60", "learning.epsilon=0.3"]);
    assert_eq!(p.transport, "local");
    assert!(
        p.command_line.iter().any(|a| a == "maze"),
        "{:?}",
        p.command_line
    );
    assert!(p.versions.contains_key("rapier2d"));
    let params = info.parameters.expect("parameters");
    assert_eq!(params["horizon"], 60);
    assert_eq!(params["learning"]["epsilon"], 0.3);
    let summary = orchestrator::results::RunSummary::read(&out.join("ppl-bvr/run-001")).unwrap();
    assert_eq!(summary.scenario_name.as_deref(), Some("maze"));
    assert_eq!(summary.expert_calls, 3);
}

#[test]
fn plot_render_and_export_read_every_level() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("exp");
    maze_runs(&out);
    let alg = out.join("ppl-bvr");
    let run = alg.join("run-001");
    for (i, dir) in [&out, &alg, &run].iter().enumerate() {
        let svg = tmp.path().join(format!("p{i}.svg"));
        ok(&["plot", dir.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("<svg"), "{}", svg.display());
        // Beside the picture, not into the input (issue 27).
        assert!(svg.with_extension("summary.csv").is_file());
        assert!(!dir.join("summary.csv").exists());
    }
    // A run-level summary: one run, budget 3, no empty check-point columns.
    let summary = std::fs::read_to_string(tmp.path().join("p2.summary.csv")).unwrap();
    let header = summary.lines().next().unwrap();
    assert!(
        header.contains("budget_calls,return_at_budget_mean"),
        "{header}"
    );
    assert!(!header.contains("return_after_10"), "{header}");
    assert!(
        summary.lines().nth(1).unwrap().starts_with("ppl-bvr,1,"),
        "{summary}"
    );
    // Two directories overlaid, labelled by directory.
    let both = tmp.path().join("both.svg");
    ok(&[
        "plot",
        alg.to_str().unwrap(),
        run.to_str().unwrap(),
        "-o",
        both.to_str().unwrap(),
    ]);
    let overlaid = std::fs::read_to_string(tmp.path().join("both.summary.csv")).unwrap();
    assert_eq!(overlaid.lines().count(), 3, "{overlaid}");
    // render: an experiment directory stands for its first run.
    for extra in [&[][..], &["--final"][..], &["--call", "2"][..]] {
        let svg = tmp.path().join("r.svg");
        let mut args = vec!["render", "--run", out.to_str().unwrap(), "-o"];
        args.push(svg.to_str().unwrap());
        args.extend_from_slice(extra);
        ok(&args);
        assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    }
    let e = refused(&[
        "render",
        "--run",
        run.to_str().unwrap(),
        "--call",
        "9",
        "-o",
        tmp.path().join("x.svg").to_str().unwrap(),
    ]);
    assert!(e.contains("no policy shown at call 9"), "{e}");
    // export: one long CSV, key columns first, a row per (run, call).
    let csv = ok(&["export", out.to_str().unwrap(), "-o", "-"]);
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("experiment,scenario,algorithm,run,seed,call,true_return,"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 6, "{csv}");
    assert!(rows[3].contains(",maze,ppl-bvr,1,"), "{}", rows[3]);
    let one = ok(&["export", run.to_str().unwrap(), "-o", "-"]);
    assert_eq!(one.lines().count(), 4);
}

#[test]
fn riverswim_layout_is_read_by_plot_and_export() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("rs");
    ok(&[
        "run",
        "riverswim2d",
        "--runs",
        "2",
        "--queries",
        "4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(out.join("ppl-bvr/run-001/calls.csv").is_file());
    let svg = tmp.path().join("rs.svg");
    ok(&["plot", out.to_str().unwrap(), "-o", svg.to_str().unwrap()]);
    let csv = ok(&["export", out.join("ppl-bvr").to_str().unwrap(), "-o", "-"]);
    assert_eq!(csv.lines().count(), 9, "{csv}");
    assert!(csv
        .lines()
        .nth(1)
        .unwrap()
        .contains(",riverswim2d,ppl-bvr,0,"));
    let e = refused(&[
        "render",
        "--run",
        out.to_str().unwrap(),
        "-o",
        tmp.path().join("x.svg").to_str().unwrap(),
    ]);
    assert!(e.contains("no robot run to render"), "{e}");
}

#[test]
fn overrides_and_options_are_refused_with_the_field_named() {
    let e = refused(&[
        "scenario",
        "check",
        "maze",
        "--set",
        "learning.epsilonn=0.3",
    ]);
    assert!(e.contains("learning") && e.contains("epsilonn"), "{e}");
    let e = refused(&[
        "scenario",
        "check",
        "maze",
        "--set",
        "learning.epsilon=\"big\"",
    ]);
    assert!(e.contains("learning.epsilon"), "{e}");
    let e = refused(&["scenario", "check", "maze", "--set", "horizon"]);
    assert!(e.contains("KEY=VALUE"), "{e}");
    let checked = ok(&["scenario", "check", "maze", "--set", "horizon=100"]);
    assert!(checked.contains("\"horizon\":100"), "{checked}");
    let e = refused(&["run", "maze", "--c", "5", "--out", "/nonexistent/x"]);
    assert!(e.contains("--c does not apply to maze"), "{e}");
    let e = refused(&["run", "riverswim2d", "--robots", "3"]);
    assert!(e.contains("--robots does not apply to riverswim2d"), "{e}");
    let e = refused(&["run", "maze", "--queries", "0"]);
    assert!(
        e.contains("'--queries <QUERIES>': 0 is not a count of expert calls"),
        "{e}"
    );
    let e = refused(&["run", "maze", "--runs", "0"]);
    assert!(
        e.contains("'--runs <RUNS>': 0 is not a count of runs"),
        "{e}"
    );
    let e = refused(&["run", "mazee", "--transport", "local"]);
    assert!(e.contains("embedded scenarios: maze"), "{e}");
}

#[test]
fn a_closed_pipe_ends_quietly() {
    // `swarm-ppl bench … | head -1`, with head gone before bench prints.
    let mut child = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .args(["bench", "--robots", "1", "--lanes", "1", "--steps", "20"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{:?}: {stderr}", o.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn a_closed_pipe_ends_a_printing_command_quietly() {
    // `swarm-ppl scenario check maze | head -0`: its one JSON line goes
    // through the same fallible print as every command's result.
    let mut child = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .args(["scenario", "check", "maze"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{:?}: {stderr}", o.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
}
