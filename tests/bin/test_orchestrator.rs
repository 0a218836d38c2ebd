//! A minimal orchestrator for the transport tests:
//! `swarm-ppl-test-orchestrator <agent-bin> <ipc-dir> <agents> crash|wait`.
//! It spawns the agents, runs one short episode batch, prints
//! `ready <prefix> <root> <pid>...` and then either aborts (leaving its
//! iceoryx2 domain behind, as a crashed run would) or waits for SIGINT /
//! SIGTERM and tears everything down.

use orchestrator::test_support::signals;
use orchestrator::test_support::synthetic::FakeWorld;
use orchestrator::test_support::workload::run_batch;
use orchestrator::transport::process::ProcessOptions;
use orchestrator::transport::ProcessAgents;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use swarm_ppl_shared::wire::to_agent::AgentConfig;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 5 {
        eprintln!(
            "usage: {} <agent-bin> <ipc-dir> <agents> crash|wait",
            args[0]
        );
        return ExitCode::from(2);
    }
    let agents: usize = args[3].parse().expect("agents");
    let shutdown = signals::install_shutdown_flag();
    let options = ProcessOptions {
        agent_bin: Some(PathBuf::from(&args[1])),
        ipc_dir: Some(PathBuf::from(&args[2])),
        shutdown: Some(shutdown),
        ..ProcessOptions::default()
    };
    let config = AgentConfig {
        epsilon: 0.45,
        horizon: 20,
        knn: 1,
    };
    let mut run = match ProcessAgents::spawn(agents, config, 2, options) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("spawn failed: {e}");
            return ExitCode::from(1);
        }
    };
    if let Err(e) = run_batch(&mut run, FakeWorld::new(agents, 2, 20), 5) {
        eprintln!("episode failed: {e}");
        return ExitCode::from(1);
    }
    let pids: Vec<String> = run.pids().iter().map(u32::to_string).collect();
    println!(
        "ready {} {} {}",
        run.prefix(),
        run.root().display(),
        pids.join(" ")
    );
    std::io::stdout().flush().ok();
    if args[4] == "crash" {
        std::process::abort();
    }
    while !signals::shutdown_requested() {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    drop(run);
    println!("clean");
    ExitCode::SUCCESS
}
