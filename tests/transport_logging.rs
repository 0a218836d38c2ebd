//! Agents log through tracing with their id in every line, to the file and
//! in the format the orchestrator asks for, filtered by `RUST_LOG`.

use orchestrator::test_support::workload::{run_batch, Workload};
use orchestrator::transport::process::LogFormat;
use orchestrator::transport::ProcessAgents;
use swarm_ppl_tests::process_options;

const AGENT: &str = env!("CARGO_BIN_EXE_swarm-ppl-test-agent");

fn run_and_read_logs(format: LogFormat) -> Vec<String> {
    let w = Workload {
        robots: 2,
        lanes: 2,
        steps: 10,
        batches: 1,
        seed: 9,
    };
    let dir = tempfile::tempdir().unwrap();
    let logs = dir.path().join("logs");
    std::fs::create_dir(&logs).unwrap();
    let mut options = process_options(AGENT, &dir.path().join("ipc"));
    options.log_dir = Some(logs.clone());
    options.log_format = format;
    options.env.push(("RUST_LOG".into(), "debug".into()));
    let mut procs = ProcessAgents::spawn(w.robots, w.agent_config(), w.lanes, options).unwrap();
    run_batch(&mut procs, w.world(), 1).unwrap();
    drop(procs);
    (0..w.robots)
        .map(|a| std::fs::read_to_string(logs.join(format!("agent-{a}.log"))).unwrap())
        .collect()
}

#[test]
fn pretty_logs_carry_the_agent_span() {
    let logs = run_and_read_logs(LogFormat::Pretty);
    for (a, log) in logs.iter().enumerate() {
        let lines: Vec<&str> = log.lines().collect();
        // RUST_LOG=debug reached the agent: its debug events are there.
        assert!(lines.iter().any(|l| l.contains("configured")), "{log}");
        for line in &lines {
            assert!(line.contains(&format!("agent{{id={a}}}")), "{line}");
        }
    }
}

#[test]
fn json_logs_are_json_with_the_agent_id() {
    let logs = run_and_read_logs(LogFormat::Json);
    for (a, log) in logs.iter().enumerate() {
        assert!(!log.is_empty());
        for line in log.lines() {
            let v: serde_json::Value = serde_json::from_str(line).expect(line);
            assert_eq!(v["span"]["name"], "agent", "{line}");
            assert_eq!(v["span"]["id"], a, "{line}");
        }
    }
}
