//! Every bound is enforced at one place (`swarm_ppl_shared::limits`):
//! `scenario check` and `run` refuse the same scenario files with the same
//! error, naming the file, the line and the dotted field; and a scenario at
//! the largest accepted lanes runs end to end over the process transport,
//! so what `scenario check` accepts, `run` can carry.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use swarm_ppl_shared::limits;

fn scenario_text(name: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    std::fs::read_to_string(root.join("scenarios").join(name)).unwrap()
}

/// `name` with `old` replaced by `new` (which must be there) and a short
/// horizon, written to `dir`.
fn variant(dir: &Path, name: &str, old: &str, new: &str) -> PathBuf {
    let text = scenario_text(name);
    assert!(text.contains(old), "{name} has `{old}`");
    let text = text
        .replacen(old, new, 1)
        .replace("horizon = 2000", "horizon = 20");
    let path = dir.join(format!("bad-{}", name));
    std::fs::write(&path, text).unwrap();
    path
}

fn swarm_ppl(args: &[&str], file: &Path, out: Option<&Path>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"));
    cmd.args(args).arg(file).env("RUST_LOG", "error");
    if let Some(out) = out {
        cmd.arg("--out").arg(out);
    }
    cmd.output().unwrap()
}

/// Both commands on `file` (plus `extra`): their stderr lines naming `file`.
fn both_refuse(file: &Path, out: &Path, extra: &[&str]) -> [String; 2] {
    let check: Vec<&str> = ["scenario", "check"]
        .into_iter()
        .chain(extra.iter().copied())
        .collect();
    let run: Vec<&str> = [
        "run",
        "--queries",
        "1",
        "--transport",
        "local",
        "--seed",
        "1",
    ]
    .into_iter()
    .chain(extra.iter().copied())
    .collect();
    let outputs = [
        swarm_ppl(&check, file, None),
        swarm_ppl(&run, file, Some(out)),
    ];
    outputs.map(|o| {
        let stderr = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(
            !o.status.success(),
            "{file:?} {extra:?} was accepted: {stderr}"
        );
        stderr
            .lines()
            .find(|l| l.contains(&file.display().to_string()))
            .unwrap_or_else(|| panic!("no line names {}: {stderr}", file.display()))
            .trim()
            .to_string()
    })
}

#[test]
fn check_and_run_refuse_the_same_files_naming_file_and_field() {
    let tmp = tempfile::tempdir().unwrap();
    let lanes = format!("lanes = {}", limits::LANES.max + 1);
    let robots = format!("robots = {}", limits::SWARM_ROBOTS.max + 1);
    let cases: [(&str, &str, &str, &str); 8] = [
        ("two-robot.toml", "lanes = 7", &lanes, "lanes"),
        ("swarm.toml", "robots = 8", &robots, "robots"),
        (
            "swarm.toml",
            "omega_max = 0.2",
            "omega_max = 3.5",
            "robot.omega_max",
        ),
        ("maze.toml", "v_max = 0.55", "v_max = 2.5", "robot.v_max"),
        ("maze.toml", "horizon = 2000", "horizon = 100001", "horizon"),
        ("two-robot.toml", "size = 25.0", "size = 0.1", "tiles.size"),
        (
            "maze.toml",
            "generations = 10",
            "generations = 0",
            "learning.generations",
        ),
        (
            "maze.toml",
            "task = \"maze\"",
            "expert.noise = { model = \"mistake\", epsilon = 2 }\ntask = \"maze\"",
            "expert.noise.epsilon",
        ),
    ];
    for (name, old, new, field) in cases {
        let file = variant(tmp.path(), name, old, new);
        let [check, run] = both_refuse(&file, &tmp.path().join("out"), &[]);
        let line = std::fs::read_to_string(&file)
            .unwrap()
            .lines()
            .position(|l| new.lines().next().is_some_and(|first| l.starts_with(first)))
            .unwrap()
            + 1;
        let place = format!("{}:{line}:", file.display());
        assert!(check.contains(&place), "{field}: {check}");
        assert!(check.contains(&format!(": {field}: ")), "{field}: {check}");
        assert!(check.contains("accepted"), "{field}: {check}");
        // Both say the same thing (the run's line may carry a prefix).
        let said = &check[check.find(&place).unwrap()..];
        assert!(
            run.contains(said),
            "{field}:\n check: {check}\n run:   {run}"
        );
    }
}

#[test]
fn check_and_run_refuse_too_many_robots_on_the_command_line() {
    let tmp = tempfile::tempdir().unwrap();
    let file = variant(tmp.path(), "swarm.toml", "robots = 8", "robots = 2");
    let n = (limits::SWARM_ROBOTS.max + 1).to_string();
    let [check, run] = both_refuse(&file, &tmp.path().join("out"), &["--robots", &n]);
    let expected = format!(
        ": --robots: {n} robots in a swarm: accepted {}",
        limits::SWARM_ROBOTS
    );
    assert!(check.contains(&expected), "{check}");
    assert!(run.contains(&expected), "{run}");
}

#[test]
fn the_most_lanes_check_accepts_run_over_agent_processes() {
    let tmp = tempfile::tempdir().unwrap();
    let most = format!("lanes = {}", limits::LANES.max);
    let file = variant(tmp.path(), "two-robot.toml", "lanes = 7", &most);
    let check = swarm_ppl(&["scenario", "check"], &file, None);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    let out = tmp.path().join("run");
    let run = swarm_ppl(
        &[
            "run",
            "--queries",
            "1",
            "--transport",
            "processes",
            "--seed",
            "1",
        ],
        &file,
        Some(&out),
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(out.join("ppl-bvr/run-000/calls.csv").exists());
}
