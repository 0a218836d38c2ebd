//! A noisy scripted expert end to end (DESIGN §6, §11): its stream depends
//! on the run seed alone, so a noisy run gives the same bytes through agent
//! processes as in the single-thread loop, and a sweep the same runs with
//! one job or two; summary.json says what the noise did, and says nothing
//! for the honest expert.

mod common;

use common::short_scenario;
use std::path::{Path, PathBuf};

/// Flip a strict preference 4 times in 10: enough to change a short run.
const MISTAKE: [&str; 4] = [
    "--set",
    "expert.noise.model=mistake",
    "--set",
    "expert.noise.epsilon=0.4",
];

/// `swarm-ppl run SCENARIO --algorithm expert-only --seed 4 --queries Q
/// --transport T EXTRA --out OUT`, which must succeed; its run directory.
fn expert_only(
    scenario: &str,
    queries: &str,
    transport: &str,
    extra: &[&str],
    out: &Path,
) -> PathBuf {
    let args = [
        "run",
        scenario,
        "--algorithm",
        "expert-only",
        "--seed",
        "4",
        "--queries",
        queries,
        "--transport",
        transport,
    ];
    swarm_ppl(&args, extra, out);
    out.join("expert-only/run-000")
}

/// `swarm-ppl args extra --out out`, which must succeed.
fn swarm_ppl(args: &[&str], extra: &[&str], out: &Path) {
    let mut args = [args, extra].concat();
    args.extend(["--out", out.to_str().expect("a UTF-8 temporary path")]);
    common::ok(&args);
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn summary(run: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(&run.join("summary.json"))).unwrap()
}

#[test]
fn a_noisy_run_is_the_same_through_agent_processes_and_differs_from_the_honest_one() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "two-robot.toml", 300);
    let scenario = scenario.to_str().unwrap();
    let run = |transport: &str, extra: &[&str]| {
        let out = tmp.path().join(format!("{transport}-{}", extra.len()));
        let dir = expert_only(scenario, "15", transport, extra, &out);
        let files = (
            read(&dir.join("calls.csv")),
            read(&dir.join("archive.jsonl")),
        );
        (files, summary(&dir))
    };
    let (honest, honest_summary) = run("local", &[]);
    assert!(
        honest_summary.get("noise").is_none(),
        "no noise entry for the honest expert: {honest_summary}"
    );
    let (local, noise) = run("local", &MISTAKE);
    let (processes, noise_processes) = run("processes", &MISTAKE);
    assert!(
        local == processes,
        "a noisy run gives the same bytes through two agent processes"
    );
    let noise = &noise["noise"];
    assert_eq!(noise, &noise_processes["noise"]);
    // 15 calls of Expert-Only ask 0 + 1 + … + 14 questions.
    assert_eq!(noise["questions"], 105, "{noise}");
    assert!(noise["flipped"].as_u64().unwrap() > 0, "{noise}");
    assert!(local != honest, "the noise changed the run");
}

#[test]
fn a_noisy_sweep_is_the_same_with_one_job_or_two() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 200);
    let scenario = scenario.to_str().unwrap();
    let sweep = |jobs: &str| {
        let out = tmp.path().join(format!("jobs-{jobs}"));
        let args = [
            "sweep",
            scenario,
            "--algorithms",
            "expert-only,ppl-bvr",
            "--runs",
            "2",
            "--queries",
            "6",
            "--seed",
            "2",
            "--transport",
            "local",
            "--jobs",
            jobs,
        ];
        swarm_ppl(&args, &MISTAKE, &out);
        let mut files = Vec::new();
        for alg in ["expert-only", "ppl-bvr"] {
            for run in 0..2 {
                let dir = out.join(format!("{alg}/run-{run:03}"));
                files.push((
                    read(&dir.join("calls.csv")),
                    read(&dir.join("archive.jsonl")),
                    summary(&dir)["noise"].clone(),
                ));
            }
        }
        files
    };
    let one = sweep("1");
    assert!(one.iter().all(|(_, _, noise)| noise.is_object()));
    assert!(one == sweep("2"), "one job or two: the same runs");
    assert!(one[0] != one[1], "each run has its own noise");
}

#[test]
fn a_myopic_expert_gets_the_view_in_the_archive_and_the_honest_one_does_not() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 200);
    let scenario = scenario.to_str().unwrap();
    let run = |extra: &[&str]| {
        let out = tmp.path().join(format!("run-{}", extra.len()));
        let dir = expert_only(scenario, "8", "local", extra, &out);
        let archive = String::from_utf8(read(&dir.join("archive.jsonl"))).unwrap();
        (archive, summary(&dir))
    };
    let (honest, _) = run(&[]);
    assert!(!honest.contains("myopic"), "no view unless asked for");
    let myopic = [
        "--set",
        "expert.noise.model=myopic",
        "--set",
        "expert.noise.gamma=0.99",
    ];
    let (archive, summary) = run(&myopic);
    for line in archive.lines() {
        let a: serde_json::Value = serde_json::from_str(line).unwrap();
        let view = a["outcome"]["myopic"]
            .as_f64()
            .expect("every outcome has its view");
        assert!(view <= 0.0, "minus a distance: {view}");
    }
    assert_eq!(summary["noise"]["questions"], 28, "{summary}");
}
