//! `swarm-ppl scenario list`: the embedded scenarios and the files of a
//! directory, each with its task, robots and the `description` of its own
//! file (the one home of that text).

mod common;
#[path = "common/pty.rs"]
mod pty;

use serde_json::Value;

#[test]
fn the_list_names_every_scenario_with_its_task_robots_and_description() {
    let root = common::repo_root();
    let piped = pty::through_pipe(&root, &["scenario", "list"]);
    assert!(piped.success, "{}", piped.stderr);
    let rows: Vec<Value> = piped
        .stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for (name, task, robots) in [
        ("maze", "maze", 1),
        ("medium-maze", "maze", 1),
        ("two-robot", "two-robot", 2),
        ("swarm", "swarm", 8),
    ] {
        let file = root.join("scenarios").join(format!("{name}.toml"));
        let text = std::fs::read_to_string(&file).unwrap();
        let described: toml::Value = toml::from_str(&text).unwrap();
        let description = described["description"].as_str().unwrap();
        let sources = ["embedded".to_string(), format!("scenarios/{name}.toml")];
        for source in &sources {
            let row = rows
                .iter()
                .find(|r| r["name"] == name && r["source"] == source.as_str())
                .unwrap_or_else(|| panic!("{name} from {source} not in {rows:?}"));
            assert_eq!(row["task"], task, "{row}");
            assert_eq!(row["robots"], robots, "{row}");
            assert_eq!(row["description"], description, "{row}");
        }
    }
    let shown = pty::at_terminal(&root, &["scenario", "list"]);
    assert!(shown.success, "{}", shown.stderr);
    assert!(
        shown
            .stdout
            .lines()
            .any(|l| l.starts_with("medium-maze") && l.contains("embedded")),
        "{}",
        shown.stdout
    );
    assert!(
        shown.stdout.contains("next: swarm-ppl run NAME"),
        "{}",
        shown.stdout
    );
}

#[test]
fn a_file_that_does_not_parse_is_listed_with_why() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("broken.toml"), "name = 3\n").unwrap();
    let dir = tmp.path().to_str().unwrap();
    let piped = pty::through_pipe(tmp.path(), &["scenario", "list", "--dir", dir]);
    assert!(piped.success, "{}", piped.stderr);
    let broken: Value = serde_json::from_str(piped.stdout.lines().last().unwrap()).unwrap();
    assert_eq!(broken["name"], "broken");
    assert!(
        broken["error"].as_str().unwrap().contains("broken.toml"),
        "{broken}"
    );
}

#[test]
fn a_scenario_named_by_its_embedded_name_is_not_taken_for_the_log_file() {
    // Before: the global `--log-file` flag's clap id was `file`, the same
    // as `scenario check FILE`'s, so `scenario check maze` opened `maze`
    // in the working directory as its log file (an empty file), and every
    // later `maze` in that directory read the empty file as the scenario.
    let dir = tempfile::tempdir().unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .args(["scenario", "check", "maze"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(
        left.is_empty(),
        "files left in the working directory: {left:?}"
    );
}
