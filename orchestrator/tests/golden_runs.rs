//! Behaviour pinned byte for byte: every algorithm on the maze and the two
//! robots, and the 2-D RiverSwim, against files committed under
//! `tests/golden/`. A restructuring must leave them unchanged; a change that
//! is *meant* to change the numbers (a new tanh, say) regenerates them with
//! `SWARM_PPL_BLESS=1 cargo test --release -p orchestrator --test golden_runs`
//! and says so in its commit message.

mod common;

use common::short_scenario;
use std::path::{Path, PathBuf};

const ALGORITHMS: [&str; 5] = [
    "ppl-bvr",
    "ppl-param",
    "expert-only",
    "novelty",
    "ppl-noinit",
];

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// `swarm-ppl args --out out`, which must succeed.
fn swarm_ppl(args: &[&str], out: &Path) {
    let mut args = args.to_vec();
    args.extend(["--out", out.to_str().expect("a UTF-8 temporary path")]);
    common::ok(&args);
}

/// Compare `produced` with the golden file `name`, or write it when blessing.
fn check(produced: &Path, name: &str, mismatches: &mut Vec<String>) {
    let golden = golden_dir().join(name);
    let bytes = std::fs::read(produced).unwrap_or_else(|e| panic!("{}: {e}", produced.display()));
    if std::env::var_os("SWARM_PPL_BLESS").is_some() {
        std::fs::create_dir_all(golden.parent().unwrap()).unwrap();
        std::fs::write(&golden, &bytes).unwrap();
        return;
    }
    let want = std::fs::read(&golden).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (generate it with SWARM_PPL_BLESS=1)",
            golden.display()
        )
    });
    if want != bytes {
        mismatches.push(name.to_string());
    }
}

/// The file of a robot run: `dir` is what `--out` was given.
fn robot_run_file(dir: &Path, file: &str) -> PathBuf {
    let direct = dir.join(file);
    if direct.exists() {
        return direct;
    }
    // One layout everywhere (OUT/ALG/run-000/) once it lands.
    let mut found: Vec<PathBuf> = walk(dir)
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n == file))
        .collect();
    assert_eq!(found.len(), 1, "one {file} under {}", dir.display());
    found.pop().unwrap()
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out.sort();
    out
}

fn robot_scenario(name: &str, horizon: u32) {
    robot_runs(name, horizon, &ALGORITHMS, &[]);
}

/// `algorithms` on scenario `name` cut to `horizon`, with `--set` `sets`,
/// against the golden files.
fn robot_runs(name: &str, horizon: u32, algorithms: &[&str], sets: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), &format!("{name}.toml"), horizon);
    let scenario = scenario.to_str().unwrap();
    let mut mismatches = Vec::new();
    for &alg in algorithms {
        let out = tmp.path().join(alg);
        let mut args = vec![
            "run",
            scenario,
            "--algorithm",
            alg,
            "--seed",
            "5",
            "--queries",
            "4",
            "--transport",
            "local",
        ];
        for set in sets {
            args.extend(["--set", set]);
        }
        swarm_ppl(&args, &out);
        for file in ["calls.csv", "archive.jsonl"] {
            check(
                &robot_run_file(&out, file),
                &format!("{name}/{alg}/{file}"),
                &mut mismatches,
            );
        }
    }
    assert!(
        mismatches.is_empty(),
        "differ from tests/golden: {mismatches:?}"
    );
}

#[test]
fn maze_runs_are_unchanged() {
    robot_scenario("maze", 300);
}

#[test]
fn two_robot_runs_are_unchanged() {
    robot_scenario("two-robot", 200);
}

/// The `[expert]` table stated with its defaults (DESIGN §6) is the
/// scenario without it: the same bytes.
#[test]
fn explicit_expert_defaults_are_unchanged() {
    let common = ["expert.protocol=all-pairs", "expert.noise.model=none"];
    let maze = [
        "expert.comparison=reach",
        "expert.tie_steps=50",
        "expert.tie_distance=50.0",
    ];
    let maze: Vec<&str> = common.iter().chain(&maze).copied().collect();
    robot_runs("maze", 300, &["ppl-bvr", "expert-only"], &maze);
    let two = [
        "expert.comparison=tiles",
        "expert.tie_steps=0",
        "expert.tie_distance=0",
    ];
    let two: Vec<&str> = common.iter().chain(&two).copied().collect();
    robot_runs("two-robot", 200, &["ppl-bvr"], &two);
}

#[test]
fn riverswim_runs_are_unchanged() {
    let tmp = tempfile::tempdir().unwrap();
    let mut mismatches = Vec::new();
    for alg in ["ppl-bvr", "novelty", "ppl-noinit"] {
        let out = tmp.path().join(alg);
        swarm_ppl(
            &[
                "run",
                "riverswim2d",
                "--algorithm",
                alg,
                "--seed",
                "5",
                "--runs",
                "2",
                "--queries",
                "15",
            ],
            &out,
        );
        // Every deterministic file the experiment writes, by its path
        // relative to --out with the layout flattened to run index + file.
        let files: Vec<PathBuf> = walk(&out)
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "csv") && !p.ends_with("timing.csv"))
            .collect();
        assert_eq!(files.len(), 2, "two runs of {alg}: {files:?}");
        for (i, f) in files.iter().enumerate() {
            check(
                f,
                &format!("riverswim2d/{alg}/run-{i}.csv"),
                &mut mismatches,
            );
        }
    }
    assert!(
        mismatches.is_empty(),
        "differ from tests/golden: {mismatches:?}"
    );
}
