//! What commands print (README "What commands print"): at a terminal a
//! short summary for a person — the goal or the best return in its task's
//! unit, where the files are, the next command; with `--json`, or when
//! stdout is not a terminal, the JSON lines scripts parse, as before. Each
//! command is run with its stdout on a real pty and on a pipe.

mod common;
#[path = "common/pty.rs"]
mod pty;

use pty::{at_terminal, through_pipe, Printed};
use serde_json::Value;
use std::path::Path;

fn ok(p: Printed, what: &str) -> String {
    assert!(p.success, "{what}: {}", p.stderr);
    p.stdout
}

/// Every line of a pipe's stdout is one JSON object.
fn json_lines(stdout: &str) -> Vec<Value> {
    assert!(!stdout.trim().is_empty(), "nothing printed");
    stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// A person's summary: no JSON line, the next command.
fn for_a_person(stdout: &str, next: &str) {
    assert!(
        stdout
            .lines()
            .all(|l| serde_json::from_str::<Value>(l).is_err()),
        "JSON at a terminal: {stdout}"
    );
    assert!(stdout.contains(&format!("next: {next}")), "{stdout}");
}

fn args(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn each_command_prints_a_summary_at_a_terminal_and_json_through_a_pipe() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let scenario = common::short_scenario(dir, "two-robot.toml", 60);
    let scenario = scenario.to_str().unwrap();
    let run = |out: &str| {
        vec![
            "run",
            scenario,
            "--queries",
            "2",
            "--transport",
            "local",
            "--no-telemetry",
            "--out",
        ]
        .into_iter()
        .chain([out])
        .map(str::to_string)
        .collect::<Vec<_>>()
    };

    // run
    let piped = json_lines(&ok(through_pipe(dir, &args(&run("pipe"))), "run | cat"));
    assert_eq!(piped.len(), 1);
    assert_eq!(piped[0]["dir"], "pipe/ppl-bvr/run-000");
    assert_eq!(piped[0]["summary"]["expert_calls"], 2);
    let shown = ok(at_terminal(dir, &args(&run("tty"))), "run at a terminal");
    for_a_person(&shown, "swarm-ppl plot tty -o tty/curves.svg");
    assert!(shown.contains("tiles explored together"), "{shown}");
    assert!(shown.contains("files: tty/ppl-bvr/run-000/"), "{shown}");
    // --json at a terminal is the pipe's JSON.
    let mut forced = run("forced");
    forced.push("--json".into());
    let forced = json_lines(&ok(at_terminal(dir, &args(&forced)), "run --json"));
    assert_eq!(
        forced[0]["summary"]["final_best_return"],
        piped[0]["summary"]["final_best_return"]
    );

    // sweep, on the default transport
    let sweep = |out: &str| {
        let base = [
            "sweep",
            scenario,
            "--algorithms",
            "ppl-bvr",
            "--runs",
            "1",
            "--queries",
            "1",
            "--jobs",
            "1",
            "--no-telemetry",
            "--out",
        ];
        base.iter()
            .map(|s| s.to_string())
            .chain([out.to_string()])
            .collect::<Vec<_>>()
    };
    let piped = json_lines(&ok(
        through_pipe(dir, &args(&sweep("swept"))),
        "sweep | cat",
    ));
    assert_eq!(piped[0]["runs_done"], 1);
    let transport = piped[0]["transport"].as_str().unwrap().to_string();
    assert!(
        ["local", "processes"].contains(&transport.as_str()),
        "{transport}"
    );
    let shown = ok(
        at_terminal(dir, &args(&sweep("swept-tty"))),
        "sweep at a terminal",
    );
    for_a_person(&shown, "swarm-ppl plot swept-tty -o swept-tty/curves.svg");
    assert!(
        shown.contains(&format!("on transport {transport}")),
        "{shown}"
    );

    // plot
    let plot = |out: &str| ["plot", "pipe", "-o", out].map(str::to_string).to_vec();
    let piped = json_lines(&ok(through_pipe(dir, &args(&plot("a.svg"))), "plot | cat"));
    assert_eq!(piped[0]["plot"], "a.svg");
    let shown = ok(
        at_terminal(dir, &args(&plot("b.svg"))),
        "plot at a terminal",
    );
    for_a_person(&shown, "open b.svg");
    assert!(Path::new(dir).join("b.svg").is_file());

    // render
    let render = |out: &str| {
        ["render", "--run", "pipe/ppl-bvr/run-000", "-o", out]
            .map(str::to_string)
            .to_vec()
    };
    let piped = json_lines(&ok(
        through_pipe(dir, &args(&render("a-arena.svg"))),
        "render | cat",
    ));
    assert_eq!(piped[0]["picture"], "a-arena.svg");
    assert!(
        piped[0]["tracks"].as_array().is_some_and(|t| !t.is_empty()),
        "{piped:?}"
    );
    let shown = ok(
        at_terminal(dir, &args(&render("b-arena.svg"))),
        "render at a terminal",
    );
    for_a_person(&shown, "open b-arena.svg");

    // export
    let export = |out: &str| ["export", "pipe", "-o", out].map(str::to_string).to_vec();
    let piped = json_lines(&ok(
        through_pipe(dir, &args(&export("a.csv"))),
        "export | cat",
    ));
    assert_eq!(piped[0]["runs"], 1);
    assert_eq!(piped[0]["rows"], 2);
    let shown = ok(
        at_terminal(dir, &args(&export("b.csv"))),
        "export at a terminal",
    );
    for_a_person(&shown, "load it");
    assert!(shown.contains("b.csv: 1 runs, 2 rows"), "{shown}");
    // `-o -` is the CSV itself, at a terminal too.
    let csv = ok(
        at_terminal(dir, &["export", "pipe", "-o", "-"]),
        "export -o -",
    );
    assert_eq!(
        csv,
        std::fs::read_to_string(dir.join("a.csv"))
            .unwrap()
            .replace("\r\n", "\n")
    );
}
