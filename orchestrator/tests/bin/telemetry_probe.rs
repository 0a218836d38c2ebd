//! A telemetry subscriber for the tests: attach to the run in RUN_DIR as
//! soon as its telemetry.json names the services, then either read everything
//! until the run's final event and print what arrived as one JSON object,
//! or (`--stall`) hold its subscriptions without ever reading until the
//! run is gone.

use orchestrator::telemetry::reader::Reader;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};
use swarm_ppl_shared::telemetry::{EventKind, TelemetryInfo};

/// Longest wait for the run to start publishing, and for it to end.
const LIMIT: Duration = Duration::from_secs(300);

fn main() -> ExitCode {
    swarm_ppl_shared::wire::ipc::quiet_iceoryx_logs();
    let mut args = std::env::args().skip(1);
    let Some(dir) = args.next().map(PathBuf::from) else {
        eprintln!("usage: telemetry_probe RUN_DIR [--stall]");
        return ExitCode::from(2);
    };
    let stall = args.next().as_deref() == Some("--stall");
    let deadline = Instant::now() + LIMIT;
    let (info, reader) = loop {
        if let Ok(info) = TelemetryInfo::from_run_dir(&dir) {
            if let Ok(r) = Reader::open(&info) {
                break (info, r);
            }
        }
        if Instant::now() > deadline {
            eprintln!("telemetry_probe: no telemetry in {} in time", dir.display());
            return ExitCode::FAILURE;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    eprintln!("telemetry_probe: attached to {}", info.domain);
    if stall {
        while info.root.exists() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(20));
        }
        println!("{}", serde_json::json!({ "stalled": true }));
        return ExitCode::SUCCESS;
    }
    let (mut calls, mut poses, mut events) = (Vec::new(), Vec::new(), Vec::new());
    let mut last = None;
    while Instant::now() < deadline {
        let d = match reader.drain() {
            Ok(d) => d,
            Err(e) => {
                eprintln!("telemetry_probe: {e}");
                break;
            }
        };
        calls.extend(d.calls.iter().map(|c| (c.call, c.best_so_far)));
        poses.extend(d.pose_calls.iter().copied());
        for e in &d.events {
            let kind = EventKind::from_u32(e.kind);
            events.push(kind.map_or("?", |k| k.name()));
            last = kind;
        }
        if last.is_some_and(|k| k.is_final()) || !info.root.exists() {
            break;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    println!(
        "{}",
        serde_json::json!({
            "calls": calls.iter().map(|c| c.0).collect::<Vec<_>>(),
            "best": calls.iter().map(|c| c.1).collect::<Vec<_>>(),
            "pose_samples": poses,
            "events": events,
        })
    );
    ExitCode::SUCCESS
}
