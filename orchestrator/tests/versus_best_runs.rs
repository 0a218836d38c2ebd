//! The cells of issue 28's study end to end, short (4 calls, a short
//! horizon, the single-thread loop): each finishes, writes its files whole
//! (checked as every reader checks them), records the settings it ran with
//! in run.json, and records the questions asked per call in summary.json —
//! one per call after the first under versus-best, t − 1 at call t under
//! the default all-pairs.

mod common;

use common::{ok, run_info, short_scenario};
use orchestrator::results::{verify, Need, RunSummary};

/// Expert calls of each run.
const CALLS: usize = 4;

/// One cell: `algorithm` on scenario `name` with `--set` `sets`, which
/// must ask `questions` per call.
fn cell(name: &str, algorithm: &str, sets: &[&str], questions: &[usize]) {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), &format!("{name}.toml"), 100);
    let out = tmp.path().join("out");
    let calls = CALLS.to_string();
    let mut args = vec![
        "run",
        scenario.to_str().unwrap(),
        "--algorithm",
        algorithm,
        "--seed",
        "28",
        "--queries",
        &calls,
        "--transport",
        "local",
        "--out",
        out.to_str().unwrap(),
    ];
    for set in sets {
        args.extend(["--set", set]);
    }
    ok(&args);
    let run = out.join(algorithm).join("run-000");
    for file in [
        "run.json",
        "calls.csv",
        "archive.jsonl",
        "timing.csv",
        "summary.json",
    ] {
        assert!(run.join(file).is_file(), "{}: no {file}", run.display());
    }
    let summary = verify(&run, Need::Whole).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(summary.expert_calls, CALLS, "{sets:?}");
    assert_eq!(
        RunSummary::read(&run)
            .unwrap()
            .questions_per_call
            .as_deref(),
        Some(questions),
        "{name} {algorithm} {sets:?}"
    );
    let parameters = &run_info(&run)["parameters"];
    for set in sets {
        let (key, value) = set.split_once('=').unwrap();
        let recorded = key
            .split('.')
            .fold(parameters, |v, k| &v[k])
            .to_string()
            .trim_matches('"')
            .to_string();
        assert_eq!(recorded, value, "run.json's parameters record {set}");
    }
}

const VERSUS_BEST: &str = "expert.protocol=versus-best";

/// One question per call after the first.
const ONE_PER_CALL: [usize; CALLS] = [0, 1, 1, 1];

#[test]
fn two_robots_versus_best_with_aeus() {
    let sets = [VERSUS_BEST, "learning.selection=aeus"];
    cell("two-robot", "ppl-bvr", &sets, &ONE_PER_CALL);
}

#[test]
fn two_robots_versus_best_with_ensemble() {
    let sets = [VERSUS_BEST, "learning.selection=ensemble"];
    cell("two-robot", "ppl-bvr", &sets, &ONE_PER_CALL);
}

#[test]
fn expert_only_versus_best() {
    cell("maze", "expert-only", &[VERSUS_BEST], &ONE_PER_CALL);
}

#[test]
fn maze_versus_best_under_a_mistaken_teacher() {
    let sets = [
        VERSUS_BEST,
        "expert.noise.model=mistake",
        "expert.noise.epsilon=0.1",
    ];
    cell("maze", "ppl-bvr", &sets, &ONE_PER_CALL);
}

/// The reference the others are compared with: every archived
/// demonstration asked about, t − 1 questions at call t.
#[test]
fn maze_all_pairs_asks_about_every_archived_demonstration() {
    cell("maze", "ppl-bvr", &[], &[0, 1, 2, 3]);
}
