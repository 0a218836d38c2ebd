//! The swarm's logs (issue 26): a run with one process per robot leaves
//! its own `orchestrator.log` and one non-empty log per agent, at the
//! default level; `swarm-ppl logs RUN_DIR` merges them in time order, and
//! for every expert call each agent's line of that call ("shown policy":
//! its BvR's size, J_t, E_t, its weights' version) comes between the
//! orchestrator's line of the call before and its line of that call.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

const SWARM_PPL: &str = env!("CARGO_BIN_EXE_swarm-ppl");
const ROBOTS: usize = 4;
const QUERIES: usize = 4;

fn swarm_ppl(ipc: &Path, args: &[&str]) -> std::process::Output {
    let o = Command::new(SWARM_PPL)
        .args(args)
        .env("SWARM_PPL_IPC_DIR", ipc)
        .env_remove("RUST_LOG")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "swarm-ppl {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn field<'a>(line: &'a Value, name: &str) -> Option<&'a Value> {
    line.get("fields").and_then(|f| f.get(name))
}

#[test]
fn every_call_has_one_line_per_agent_between_the_orchestrators_lines() {
    let dir = tempfile::tempdir().unwrap();
    let ipc = tempfile::Builder::new()
        .prefix("al")
        .tempdir_in("/tmp")
        .unwrap();
    let out = dir.path().join("out");
    let queries = QUERIES.to_string();
    let robots = ROBOTS.to_string();
    swarm_ppl(
        ipc.path(),
        &[
            "run",
            "swarm",
            "--robots",
            &robots,
            "--queries",
            &queries,
            "--seed",
            "5",
            "--transport",
            "processes",
            "--no-telemetry",
            "--set",
            "horizon=40",
            "--set",
            "lanes=2",
            "--set",
            "learning.generations=1",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let run = out.join("ppl-bvr").join("run-000");
    // No empty log files: the run's own and one per agent, each with lines.
    assert!(
        std::fs::metadata(run.join("orchestrator.log"))
            .unwrap()
            .len()
            > 0
    );
    for a in 0..ROBOTS {
        let log = run.join("agent-logs").join(format!("agent-{a}.log"));
        assert!(
            std::fs::metadata(&log).unwrap().len() > 0,
            "{} is empty",
            log.display()
        );
    }

    let merged = swarm_ppl(ipc.path(), &["logs", run.to_str().unwrap(), "--json"]);
    let lines: Vec<Value> = String::from_utf8(merged.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).expect(l))
        .collect();
    let stamps: Vec<&str> = lines
        .iter()
        .map(|l| l["timestamp"].as_str().unwrap())
        .collect();
    assert!(stamps.windows(2).all(|w| w[0] <= w[1]), "not in time order");

    // The orchestrator's line closing each call, by position.
    let closing: Vec<usize> = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| {
            l["source"] == "orchestrator"
                && field(l, "message").and_then(Value::as_str) == Some("expert call")
        })
        .map(|(i, _)| i)
        .collect();
    assert_eq!(closing.len(), QUERIES, "one orchestrator line per call");
    for call in 1..=QUERIES {
        let from = if call == 1 { 0 } else { closing[call - 2] };
        let to = closing[call - 1];
        assert_eq!(
            field(&lines[to], "call").and_then(Value::as_u64),
            Some(call as u64)
        );
        let mut agents: Vec<String> = lines[from..to]
            .iter()
            .filter(|l| field(l, "message").and_then(Value::as_str) == Some("shown policy"))
            .inspect(|l| {
                assert_eq!(
                    field(l, "call").and_then(Value::as_u64),
                    Some(call as u64),
                    "{l}"
                );
                assert!(
                    field(l, "states").and_then(Value::as_u64).unwrap() > 0,
                    "{l}"
                );
                assert!(
                    field(l, "j_t").is_some() && field(l, "e_t").is_some(),
                    "{l}"
                );
                let weights = field(l, "weights").and_then(Value::as_str).unwrap();
                // PPL_BvR refits after every call from the second on.
                let expect = if call <= 2 {
                    "none yet".to_string()
                } else {
                    format!("fit of call {}", call - 1)
                };
                if call != 2 {
                    assert_eq!(weights, expect, "{l}");
                }
            })
            .map(|l| l["source"].as_str().unwrap().to_string())
            .collect();
        agents.sort();
        let want: Vec<String> = (0..ROBOTS).map(|a| format!("agent-{a}")).collect();
        assert_eq!(agents, want, "call {call}: one line from each agent");
    }

    // `--agent N` keeps that agent's lines (and the orchestrator's).
    let one = swarm_ppl(ipc.path(), &["logs", run.to_str().unwrap(), "--agent", "2"]);
    let text = String::from_utf8(one.stdout).unwrap();
    assert_eq!(text.matches("shown policy").count(), QUERIES, "{text}");
    assert!(
        text.contains("agent-2") && !text.contains("agent-1 "),
        "{text}"
    );
}
