//! The scenario parser's errors and the shipped scenarios.

use super::*;
use crate::limits;

mod bounds;

fn err(text: &str) -> String {
    parse(text, "t.toml").unwrap_err().message().to_string()
}

#[test]
fn shipped_scenarios_parse() {
    let maze = parse(MAZE_TOML, "maze.toml").unwrap();
    assert_eq!(maze.task, Task::Maze);
    assert_eq!(maze.learning.generations, MAZE_GENERATIONS);
    let two = parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap();
    assert_eq!(two.task, Task::TwoRobot);
    assert_eq!(two.robots, 2);
    assert_eq!(two.learning.generations, EXPLORE_GENERATIONS);
    let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
    assert_eq!(swarm.task, Task::Swarm);
    assert_eq!(swarm.learning.generations, EXPLORE_GENERATIONS);
}

#[test]
fn unknown_field_names_file_line_and_dotted_path() {
    let text = MAZE_TOML.replace("v_max =", "v_maxx =");
    let m = err(&text);
    assert!(m.starts_with("t.toml:"), "{m}");
    assert!(m.contains(": robot.v_maxx: unknown field `v_maxx`"), "{m}");
    assert!(m.contains("`v_max`"), "lists accepted fields: {m}");
}

#[test]
fn out_of_range_names_field_and_range() {
    let text = MAZE_TOML.replace("v_max = ", "v_max = -");
    let m = err(&text);
    assert!(m.contains("robot.v_max: -"), "{m}");
    assert!(m.contains("accepted (0, 2] cm/step"), "{m}");
    let line = text.lines().position(|l| l.starts_with("v_max")).unwrap() + 1;
    assert!(m.starts_with(&format!("t.toml:{line}:")), "{m}");
}

#[test]
fn nested_array_errors_have_indices() {
    let text = MAZE_TOML.replacen("from = [", "from = [\"x\", ", 3);
    let m = err(&text);
    assert!(m.contains("arena.walls[0].from"), "{m}");
    // Only the second box's `max`.
    let second = TWO_ROBOT_TOML.match_indices("max = [").nth(1).unwrap().0;
    let text = format!(
        "{}max = [-{}",
        &TWO_ROBOT_TOML[..second],
        &TWO_ROBOT_TOML[second + "max = [".len()..]
    );
    let m = err(&text);
    assert!(m.contains("arena.boxes[1].max"), "{m}");
}

#[test]
fn missing_field_is_named() {
    let text: String = MAZE_TOML
        .lines()
        .filter(|l| !l.starts_with("v_max"))
        .map(|l| format!("{l}\n"))
        .collect();
    let m = err(&text);
    assert!(m.contains("robot.v_max: missing field `v_max`"), "{m}");
}

#[test]
fn bad_task_lists_accepted_values() {
    let text = MAZE_TOML.replace("task = \"maze\"", "task = \"mace\"");
    let m = err(&text);
    assert!(m.contains(": task: unknown variant `mace`"), "{m}");
    assert!(m.contains("`two-robot`"), "{m}");
}

#[test]
fn syntax_error_has_position() {
    let m = err("name = \"x\"\n[robot\n");
    assert!(m.starts_with("t.toml:2:"), "{m}");
}

#[test]
fn robots_override_is_checked() {
    let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
    assert_eq!(swarm.with_robots(64, "swarm.toml").unwrap().robots, 64);
    let m = swarm.with_robots(65, "swarm.toml").unwrap_err();
    assert!(m.message().contains("--robots"), "{}", m.message());
    assert!(m.message().contains("2..=64"), "{}", m.message());
    let maze = parse(MAZE_TOML, "maze.toml").unwrap();
    assert!(maze.with_robots(2, "maze.toml").is_err());
}

#[test]
fn expert_counting_is_read_and_a_bad_one_is_refused_by_name() {
    use crate::teacher::Counting;
    assert_eq!(
        parse(MAZE_TOML, "maze").unwrap().expert.counting,
        Counting::PerCandidate
    );
    let text = format!("{MAZE_TOML}\n[expert]\ncounting = \"per-iteration\"\n");
    assert_eq!(
        parse(&text, "t").unwrap().expert.counting,
        Counting::PerIteration
    );
    let text = format!("{MAZE_TOML}\n[expert]\ncounting = \"per-call\"\n");
    let m = err(&text);
    assert!(
        m.contains(": expert.counting: unknown variant `per-call`")
            && m.contains("`per-candidate`")
            && m.contains("`per-iteration`"),
        "{m}"
    );
}

#[test]
fn expert_protocol_is_read_and_a_bad_one_is_refused_by_name() {
    use crate::teacher::Protocol;
    assert_eq!(
        parse(MAZE_TOML, "maze").unwrap().expert.protocol,
        Protocol::AllPairs
    );
    let text = format!("{MAZE_TOML}\n[expert]\nprotocol = \"insertion\"\n");
    assert_eq!(
        parse(&text, "t").unwrap().expert.protocol,
        Protocol::Insertion
    );
    let text = format!("{MAZE_TOML}\n[expert]\nprotocol = \"pairwise\"\n");
    let m = err(&text);
    assert!(
        m.contains(": expert.protocol: unknown variant `pairwise`"),
        "{m}"
    );
    assert!(
        m.contains("`all-pairs`") && m.contains("`insertion`"),
        "{m}"
    );
    let line = text
        .lines()
        .position(|l| l.starts_with("protocol"))
        .unwrap()
        + 1;
    assert!(m.starts_with(&format!("t.toml:{line}:")), "{m}");
}

#[test]
fn learning_generations_can_be_overridden() {
    let text = format!("{TWO_ROBOT_TOML}\n");
    let text = text.replace("generations = 5", "generations = 7");
    assert_eq!(parse(&text, "t").unwrap().learning.generations, 7);
}

#[test]
fn learning_generations_default_to_the_task() {
    let cut = TWO_ROBOT_TOML.find("[learning]").unwrap();
    let two = parse(&TWO_ROBOT_TOML[..cut], "t").unwrap();
    assert_eq!(two.learning.generations, EXPLORE_GENERATIONS);
    let cut = MAZE_TOML.find("[learning]").unwrap();
    let maze = parse(&MAZE_TOML[..cut], "t").unwrap();
    assert_eq!(maze.learning.generations, MAZE_GENERATIONS);
}

#[test]
fn goal_only_in_maze() {
    let text = format!("{TWO_ROBOT_TOML}\n[goal]\ncenter = [10.0, 10.0]\n");
    let m = err(&text);
    assert!(m.contains(": goal: is set in a two-robot task"), "{m}");
}

/// `text` without its boxes and line walls (a small empty arena).
fn strip_obstacles(text: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with("[[arena.") {
            skipping = true;
            continue;
        }
        if skipping && line.starts_with('[') {
            skipping = false;
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

#[test]
fn a_square_reads_the_same_as_a_number_or_a_pair() {
    let number = parse(MAZE_TOML, "maze.toml").unwrap();
    let pair = MAZE_TOML.replace("size = 253.0", "size = [253.0, 253.0]");
    let pair = parse(&pair, "maze.toml").unwrap();
    assert_eq!(number, pair);
    assert_eq!(number.arena.size, ArenaSize::square(253.0));
    // Written as the number both ways, as before rectangles existed: run.json
    // and sweep.json of a square arena do not change.
    let json = |s: &RobotScenario| serde_json::to_value(s).unwrap()["arena"]["size"].clone();
    assert_eq!(json(&number), serde_json::json!(253.0));
    assert_eq!(json(&pair), serde_json::json!(253.0));
}

#[test]
fn the_medium_maze_is_a_rectangle() {
    let m = parse(MEDIUM_MAZE_TOML, "medium-maze.toml").unwrap();
    assert_eq!(m.task, Task::Maze);
    assert_eq!(m.arena.size, ArenaSize::new(380.0, 172.0));
    let json = serde_json::to_value(&m).unwrap();
    assert_eq!(json["arena"]["size"], serde_json::json!([380.0, 172.0]));
    // Round trip through the resolved form (run.json's `parameters`).
    let back: RobotScenario = serde_json::from_value(json).unwrap();
    assert_eq!(back, m);
}

/// `MEDIUM_MAZE_TOML` with `from` replaced in its text, and the error.
fn medium_with(from: &str, to: &str) -> (String, String) {
    assert!(MEDIUM_MAZE_TOML.contains(from), "{from}");
    let text = MEDIUM_MAZE_TOML.replacen(from, to, 1);
    let m = err(&text);
    (text, m)
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn a_wall_outside_a_rectangular_arena_is_refused_naming_the_field() {
    let accepted = "accepted x in [0, 380] and y in [0, 172] cm";
    // Past the width.
    let (text, m) = medium_with("from = [311.2889, 7.5739]", "from = [390.0, 7.5739]");
    assert!(
        m.starts_with(&format!("t.toml:{}:", line_of(&text, "[390.0, 7.5739]"))),
        "{m}"
    );
    assert!(
        m.contains(&format!(
            ": arena.walls[4].from: [390, 7.5739] is outside the arena: {accepted}"
        )),
        "{m}"
    );
    // Past the height, though inside the square of the longer side.
    let (_, m) = medium_with("to = [70.6835, 93.0348]", "to = [70.6835, 200.0]");
    assert!(
        m.contains(&format!(
            ": arena.walls[4].to: [70.6835, 200] is outside the arena: {accepted}"
        )),
        "{m}"
    );
    // The goal and a start pose (by the robot's radius) likewise.
    let (_, m) = medium_with("center = [349.4176, 47.0174]", "center = [349.4176, 180.0]");
    assert!(
        m.contains(&format!(
            ": goal.center: [349.4176, 180] is outside the arena: {accepted}"
        )),
        "{m}"
    );
    let (_, m) = medium_with("[[33.8696, 149.5705, 0.0]]", "[[33.8696, 170.0, 0.0]]");
    assert!(
        m.contains(": starts.poses[0]: [33.8696, 170] is outside the arena: accepted x in [3.5, 376.5] and y in [3.5, 168.5] cm"),
        "{m}"
    );
}

#[test]
fn each_side_of_a_rectangle_is_bounded_by_name() {
    let (text, m) = medium_with("size = [380.0, 172.0]", "size = [380.0, 5.0]");
    assert!(
        m.starts_with(&format!(
            "t.toml:{}:",
            line_of(&text, "size = [380.0, 5.0]")
        )),
        "{m}"
    );
    assert!(
        m.contains(": arena.size[1]: 5 is out of range: accepted [10, 10000] cm"),
        "{m}"
    );
    let (_, m) = medium_with("size = [380.0, 172.0]", "size = [1e9, 172.0]");
    assert!(
        m.contains(": arena.size[0]: 1000000000 is out of range"),
        "{m}"
    );
    let (_, m) = medium_with("size = [380.0, 172.0]", "size = [380.0, 172.0, 1.0]");
    assert!(
        m.contains(": arena.size: ") && m.contains("[width, height]"),
        "{m}"
    );
}

#[test]
fn expert_defaults_are_the_tasks_and_are_filled_in() {
    use crate::expert::{Comparison, EXACT, MAZE_TIE};
    use crate::teacher::Noise;
    let maze = parse(MAZE_TOML, "maze.toml").unwrap();
    assert_eq!(maze.scripted_expert(), MAZE_TIE);
    assert_eq!(maze.expert.comparison, Some(Comparison::Reach));
    assert_eq!(maze.expert.tie_distance, Some(50.0));
    assert_eq!(maze.expert.noise, Noise::None);
    let two = parse(TWO_ROBOT_TOML, "two-robot.toml").unwrap();
    assert_eq!(two.scripted_expert(), EXACT);
    assert_eq!(two.expert.comparison, Some(Comparison::Tiles));
    // Stated explicitly, the defaults are the same scenario.
    let text = format!(
        "{MAZE_TOML}\n[expert]\ncomparison = \"reach\"\ntie_steps = 50\ntie_distance = 50.0\n\
         noise = {{ model = \"none\" }}\n"
    );
    assert_eq!(parse(&text, "t").unwrap(), maze);
    let text = format!(
        "{MAZE_TOML}\n[expert]\ntie_distance = 15\n[expert.noise]\nmodel = \"mistake\"\nepsilon = 0.1\n"
    );
    let noisy = parse(&text, "t").unwrap();
    assert_eq!(noisy.scripted_expert().tie_distance, 15.0);
    assert_eq!(noisy.scripted_expert().tie_steps, 50.0);
    assert_eq!(noisy.expert.noise, Noise::Mistake { epsilon: 0.1 });
}

#[test]
fn a_malformed_expert_table_is_refused_naming_the_field() {
    let with = |base: &str, table: &str| err(&format!("{base}\n[expert]\n{table}\n"));
    let m = with(MAZE_TOML, "tie_distence = 5");
    assert!(m.contains("expert.tie_distence: unknown field"), "{m}");
    let m = with(MAZE_TOML, "noise = { model = \"flaky\" }");
    assert!(
        m.contains("expert.noise") && m.contains("unknown variant `flaky`"),
        "{m}"
    );
    assert!(m.contains("`mistake`"), "lists the models: {m}");
    let m = with(MAZE_TOML, "noise = { model = \"mistake\", epsilon = 1.5 }");
    assert!(
        m.contains("expert.noise.epsilon: 1.5 is out of range: accepted [0, 1]"),
        "{m}"
    );
    let m = with(MAZE_TOML, "noise = { model = \"skip\", epsilon = -0.1 }");
    assert!(
        m.contains("expert.noise.epsilon: -0.1 is out of range"),
        "{m}"
    );
    let m = with(MAZE_TOML, "noise = { model = \"stochastic\", beta = 0 }");
    assert!(m.contains("expert.noise.beta: 0 is out of range"), "{m}");
    let m = with(MAZE_TOML, "noise = { model = \"mistake\", beta = 1 }");
    assert!(
        m.contains("expert.noise") && m.contains("unknown field `beta`"),
        "{m}"
    );
    let m = with(MAZE_TOML, "noise = { model = \"mistake\" }");
    assert!(
        m.contains("expert.noise") && m.contains("missing field `epsilon`"),
        "{m}"
    );
    let m = with(MAZE_TOML, "comparison = \"tiles\"");
    assert!(
        m.contains("expert.comparison: \"tiles\" in a maze task: accepted \"reach\""),
        "{m}"
    );
    let m = with(TWO_ROBOT_TOML, "comparison = \"reach\"");
    assert!(
        m.contains("expert.comparison: \"reach\" in a two-robot task"),
        "{m}"
    );
    let m = with(TWO_ROBOT_TOML, "tie_distance = 5");
    assert!(
        m.contains("expert.tie_distance: 5 in a two-robot task: accepted 0"),
        "{m}"
    );
    let m = with(MAZE_TOML, "tie_steps = -1");
    assert!(m.contains("expert.tie_steps: -1 is out of range"), "{m}");
}

#[test]
fn myopic_gamma_is_checked() {
    let with = |table: &str| format!("{MAZE_TOML}\n[expert]\n{table}\n");
    let ok = parse(&with("noise = { model = \"myopic\", gamma = 1 }"), "t").unwrap();
    assert_eq!(
        ok.expert.noise,
        crate::teacher::Noise::Myopic { gamma: 1.0 }
    );
    let m = err(&with("noise = { model = \"myopic\", gamma = 0 }"));
    assert!(
        m.contains("expert.noise.gamma: 0 is out of range: accepted (0, 1]"),
        "{m}"
    );
    let m = err(&with("noise = { model = \"myopic\", gamma = 1.5 }"));
    assert!(m.contains("expert.noise.gamma: 1.5 is out of range"), "{m}");
}

#[test]
fn per_run_starts_are_random_starts_checked_alike() {
    let s = parse(
        &TWO_ROBOT_TOML.replace("mode = \"random\"", "mode = \"random-per-run\""),
        "t.toml",
    )
    .unwrap();
    assert_eq!(s.starts.mode, StartMode::RandomPerRun);
    let m = err(&MAZE_TOML.replace("mode = \"fixed\"", "mode = \"random-per-run\""));
    assert!(
        m.contains("starts.mode: \"random-per-run\" in a maze: accepted \"fixed\""),
        "{m}"
    );
    let m = err(&TWO_ROBOT_TOML.replace(
        "mode = \"random\"",
        "mode = \"random-per-run\"\nposes = [[60.0, 126.5, 0.0], [193.0, 126.5, 0.0]]",
    ));
    assert!(
        m.contains("starts.poses: is set with mode = \"random-per-run\""),
        "{m}"
    );
}
