//! Scenario files: errors name the file, the field and what is accepted;
//! `scenario check` describes a scenario in one JSON object.

use orchestrator::commands::scenario::summary;
use orchestrator::runner::load_scenario;
use std::path::PathBuf;
use swarm_ppl_shared::scenario::{load, parse, SWARM_TOML, TWO_ROBOT_TOML};
use swarm_ppl_shared::ErrorKind;

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn load_err(text: &str) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "my-scenario.toml", text);
    let e = load(&path).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Input);
    (e.message().to_string(), path.display().to_string())
}

#[test]
fn unknown_field_names_file_line_field_and_accepted_fields() {
    let text = TWO_ROBOT_TOML.replace("omega_max = 0.2", "omega_maximum = 0.2");
    let (m, file) = load_err(&text);
    let line = text
        .lines()
        .position(|l| l.starts_with("omega_maximum"))
        .unwrap()
        + 1;
    assert!(
        m.starts_with(&format!(
            "{file}:{line}:1: robot.omega_maximum: unknown field"
        )),
        "{m}"
    );
    assert!(m.contains("`omega_max`"), "{m}");
}

#[test]
fn unknown_top_level_table() {
    let (m, file) = load_err(&format!("{TWO_ROBOT_TOML}\n[robots_extra]\nx = 1\n"));
    assert!(m.starts_with(&format!("{file}:")), "{m}");
    assert!(
        m.contains("robots_extra: unknown field `robots_extra`"),
        "{m}"
    );
    assert!(m.contains("`horizon`"), "lists the accepted fields: {m}");
}

#[test]
fn out_of_range_values_name_the_range() {
    let cases = [
        (
            "v_max = 0.55",
            "v_max = 5.0",
            "robot.v_max: 5 is out of range: accepted (0, 2] cm/step",
        ),
        (
            "omega_max = 0.2",
            "omega_max = 0.0",
            "robot.omega_max: 0 is out of range: accepted (0, 3.14",
        ),
        (
            "horizon = 2000",
            "horizon = 0",
            "horizon: 0 is out of range: accepted 1..=100000",
        ),
        (
            "lanes = 7",
            "lanes = 40",
            "lanes: 40 is out of range: accepted 1..=16",
        ),
        (
            "robots = 2",
            "robots = 3",
            "robots: 3 robots in a two-robot task: accepted exactly 2",
        ),
        (
            "size = 25.0",
            "size = 0.0",
            "tiles.size: 0 is out of range: accepted [0.253, 253] cm",
        ),
        (
            "range = 6.0",
            "range = -6.0",
            "robot.ir.range: -6 is out of range",
        ),
        (
            "clearance = 1.0",
            "clearance = 100.0",
            "starts.clearance: 100 is out of range: accepted [0, 50] cm",
        ),
    ];
    for (from, to, want) in cases {
        assert!(TWO_ROBOT_TOML.contains(from), "{from}");
        let text = TWO_ROBOT_TOML.replacen(from, to, 1);
        let (m, file) = load_err(&text);
        assert!(m.starts_with(&format!("{file}:")), "{m}");
        assert!(m.contains(want), "{to}: {m}");
        let line = text.lines().position(|l| l.starts_with(to)).unwrap() + 1;
        assert!(m.starts_with(&format!("{file}:{line}:")), "{to}: {m}");
    }
}

#[test]
fn wrong_types_and_shapes_name_the_field() {
    let text = TWO_ROBOT_TOML.replace("headings_deg = [", "headings_deg = [0.0, ");
    let (m, _) = load_err(&text);
    assert!(
        m.contains("robot.ir.headings_deg: has 9 headings: accepted exactly 8"),
        "{m}"
    );
    let text = TWO_ROBOT_TOML.replace("horizon = 2000", "horizon = \"long\"");
    let (m, _) = load_err(&text);
    assert!(
        m.contains(": horizon: invalid type: string \"long\""),
        "{m}"
    );
    let text = TWO_ROBOT_TOML.replace("mode = \"random\"", "mode = \"scattered\"");
    let (m, _) = load_err(&text);
    assert!(
        m.contains("starts.mode: unknown variant `scattered`, expected one of `fixed`, `random`, `random-per-run`"),
        "{m}"
    );
    let text = TWO_ROBOT_TOML.replace("[learning]", "[learning]\nsigma = 3");
    let (m, _) = load_err(&text);
    assert!(m.contains("learning.sigma: unknown field `sigma`"), "{m}");
    let text = TWO_ROBOT_TOML.replace("[learning]", "[learning.es]\nlambda = 0\n[learning]");
    let (m, _) = load_err(&text);
    assert!(m.contains("learning.es.lambda: 0 is out of range"), "{m}");
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let e = load("/nonexistent/scenario.toml").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Io);
    assert!(e.message().contains("/nonexistent/scenario.toml"));
}

#[test]
fn robots_override() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "swarm.toml", SWARM_TOML);
    let loaded = load_scenario(Some(&path), Some(64), &[]).unwrap();
    assert_eq!(loaded.scenario.robots, 64);
    let e = load_scenario(Some(&path), Some(100), &[]).unwrap_err();
    assert!(
        e.message()
            .contains("swarm.toml: --robots: 100 robots in a swarm: accepted 2..=64"),
        "{}",
        e.message()
    );
}

#[test]
fn check_summarises_each_shipped_scenario() {
    for (text, task, robots) in [(TWO_ROBOT_TOML, "two-robot", 2), (SWARM_TOML, "swarm", 8)] {
        let s = parse(text, "t.toml").unwrap();
        let j = summary(&s).unwrap();
        assert_eq!(j["task"], task);
        assert_eq!(j["robots"], robots);
        assert_eq!(j["horizon"], 2000);
        assert_eq!(j["lanes"], 7);
        assert_eq!(j["v_max"], 0.55);
        assert_eq!(j["omega_max"], 0.2);
        assert_eq!(j["generations"], 5);
        assert_eq!(j["walls"], 2);
        assert_eq!(j["boxes"], 3);
        assert!(j.get("oracle_steps").is_none());
    }
}
