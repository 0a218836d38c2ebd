//! The scenario parser's errors and the shipped scenarios.

use super::*;
use crate::limits;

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

/// The swarm scenario with `key = value` set: replaced where the file sets
/// it (the first line starting with `key =`), appended to `[learning]`
/// (the file's last table) otherwise.
fn swarm_with(key: &str, value: &str) -> String {
    let (table, field) = key.rsplit_once('.').unwrap_or(("", key));
    let prefix = format!("{field} =");
    let mut in_table = table.is_empty();
    let mut done = false;
    let mut out = String::new();
    for line in SWARM_TOML.lines() {
        if line.starts_with('[') {
            in_table = line.trim_matches(['[', ']']) == table;
        }
        if !done && in_table && line.starts_with(&prefix) {
            out.push_str(&format!("{field} = {value}\n"));
            done = true;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    if !done {
        let t = table.strip_prefix("learning").unwrap_or(table);
        if !t.is_empty() {
            out.push_str(&format!("[learning{t}]\n"));
        }
        out.push_str(&format!("{field} = {value}\n"));
    }
    out
}

#[test]
fn every_bound_is_enforced_naming_its_field_and_range() {
    use crate::limits::{self, Count, Real};
    let count = |key: &str, c: Count| {
        let lo = (c.min > 0).then(|| (c.min - 1).to_string());
        (
            (c.max).to_string(),
            vec![Some((c.max + 1).to_string()), lo],
            c.to_string(),
            key.to_string(),
        )
    };
    let real = |key: &str, r: Real| {
        let lo = if r.open_low { r.lo } else { r.lo - 1e-3 };
        (
            r.hi.to_string(),
            vec![Some(format!("{}", r.hi * 1.5 + 1.0)), Some(format!("{lo}"))],
            r.to_string(),
            key.to_string(),
        )
    };
    // The table the validator checks, read from it (a bound added there
    // is tested here at once), less the list lengths (`arena.walls`: not
    // a `key = value` line; their own tests), plus the two counts checked
    // before it (they depend on the task and the wire).
    use super::validate::Scalar;
    let swarm = parse(SWARM_TOML, "swarm.toml").unwrap();
    let text = toml::Value::Table(toml::from_str(SWARM_TOML).unwrap());
    let is_list = |key: &str| {
        key.split('.')
            .try_fold(&text, |v, k| v.get(k))
            .is_some_and(toml::Value::is_array)
    };
    let mut cases = vec![
        count("lanes", limits::LANES),
        count("robots", limits::SWARM_ROBOTS),
    ];
    for scalar in swarm.scalars() {
        match scalar {
            Scalar::Real(key, bound, _) => cases.push(real(key, bound)),
            Scalar::Count(key, _, _) if is_list(key) => {}
            Scalar::Count(key, bound, _) => cases.push(count(key, bound)),
        }
    }
    for (top, bad, accepted, key) in cases {
        // The largest accepted value passes (the arena's size is
        // checked below: the tiles are relative to it)...
        let ok = swarm_with(&key, &top);
        if let Err(e) = parse(&ok, "t.toml") {
            panic!("{key} = {top} refused: {}", e.message());
        }
        // ...one past either end is refused, naming the file, line, field
        // and accepted range.
        for value in bad.into_iter().flatten() {
            let text = swarm_with(&key, &value);
            let m = parse(&text, "t.toml").unwrap_err().message().to_string();
            let field = key.rsplit('.').next().unwrap();
            let line = text
                .lines()
                .position(|l| l.starts_with(&format!("{field} = {value}")))
                .unwrap()
                + 1;
            assert!(m.starts_with(&format!("t.toml:{line}:")), "{key}: {m}");
            assert!(m.contains(&format!(": {key}: ")), "{key}: {m}");
            assert!(m.contains(&format!("accepted {accepted}")), "{key}: {m}");
        }
    }
}

#[test]
fn arena_size_is_bounded() {
    let text = SWARM_TOML.replace("size = 253.0", "size = 5.0");
    let m = err(&text);
    assert!(
        m.contains(": arena.size: 5 is out of range: accepted [10, 10000] cm"),
        "{m}"
    );
}

#[test]
fn task_robot_counts() {
    let m = err(&MAZE_TOML.replace("robots = 1", "robots = 2"));
    assert!(
        m.contains(": robots: 2 robots in a maze: accepted exactly 1"),
        "{m}"
    );
    let m = err(&TWO_ROBOT_TOML.replace("robots = 2", "robots = 3"));
    assert!(
        m.contains("robots in a two-robot task: accepted exactly 2"),
        "{m}"
    );
}

#[test]
fn lanes_name_the_wire() {
    let m = err(&swarm_with("lanes", "20"));
    assert!(
        m.contains(": lanes: 20 is out of range: accepted 1..=16 (an agent's lanes"),
        "{m}"
    );
}

#[test]
fn random_starts_without_room_are_refused_naming_the_clearance() {
    // Before: accepted, then `scenario check` panicked in the start
    // sampler ("cannot sample empty range").
    let text = TWO_ROBOT_TOML
        .replace("size = 253.0", "size = 100.0")
        .replace("clearance = 1.0", "clearance = 50.0")
        .replace("size = 25.0", "size = 10.0");
    let text = strip_obstacles(&text);
    let m = err(&text);
    assert!(m.contains("starts.clearance: 50 leaves no room"), "{m}");
    assert!(m.contains("accepted below 46.5 cm"), "{m}");
    // Just inside: accepted.
    let ok = text.replace("clearance = 50.0", "clearance = 46.0");
    parse(&ok, "t.toml").unwrap();
}

#[test]
fn wall_and_box_counts_are_bounded() {
    let wall = "\n[[arena.walls]]\nfrom = [1.0, 1.0]\nto = [2.0, 2.0]\n";
    // two-robot.toml has two walls of its own.
    let many = format!(
        "{TWO_ROBOT_TOML}{}",
        wall.repeat(limits::arena::WALLS.max - 2)
    );
    let n = parse(&many, "t.toml").unwrap().arena.walls.len();
    assert_eq!(n, limits::arena::WALLS.max);
    let too_many = format!("{many}{wall}");
    let m = err(&too_many);
    assert!(
        m.contains("arena.walls: 10001 is out of range: accepted 0..=10000 walls"),
        "{m}"
    );
    let boxed = "\n[[arena.boxes]]\nmin = [1.0, 1.0]\nmax = [2.0, 2.0]\n";
    let m = err(&format!(
        "{TWO_ROBOT_TOML}{}",
        boxed.repeat(limits::arena::BOXES.max)
    ));
    assert!(m.contains("arena.boxes: 10003 is out of range"), "{m}");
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

#[test]
fn a_text_past_the_size_bounds_is_refused_before_it_is_parsed() {
    // Issue 27: before, a 50 MB file took 3.77 GB in the parser before
    // its walls were counted.
    let padded = format!("{MAZE_TOML}\n#{}\n", "x".repeat(limits::SCENARIO_BYTES));
    let m = err(&padded);
    assert!(m.starts_with("t.toml: "), "{m}");
    assert!(
        m.contains("is too large for a scenario: accepted at most 4194304 bytes (4 MiB, limits::SCENARIO_BYTES)"),
        "{m}"
    );
    let many = format!(
        "{MAZE_TOML}\nx = [{}]\n",
        "1,".repeat(limits::SCENARIO_TOKENS / 2)
    );
    assert!(many.len() < limits::SCENARIO_BYTES);
    let m = err(&many);
    assert!(
        m.starts_with("t.toml: more than 1200000 TOML tokens are too many for a scenario")
            && m.contains("limits::SCENARIO_TOKENS"),
        "{m}"
    );
}

#[test]
fn lists_past_their_bound_are_refused_while_deserialised_naming_the_list() {
    let wall = "\n[[arena.walls]]\nfrom = [1.0, 1.0]\nto = [2.0, 2.0]\n";
    // The maze's 7 walls and 15 000 more: counted past the bound, not kept.
    let text = format!("{MAZE_TOML}{}", wall.repeat(15_000));
    let m = err(&text);
    let first = MAZE_TOML
        .lines()
        .position(|l| l == "[[arena.walls]]")
        .unwrap()
        + 1;
    assert!(
        m.starts_with(&format!(
            "t.toml:{first}:1: arena.walls: 15007 is out of range: accepted 0..=10000 walls"
        )),
        "{m}"
    );
    let headings = MAZE_TOML.replace("headings_deg = [", "headings_deg = [0.0, ");
    assert_ne!(headings, MAZE_TOML, "the maze sets its headings");
    let m = err(&headings);
    assert!(
        m.contains(
            "robot.ir.headings_deg: has 9 headings: accepted exactly 8 (the policy has 8 inputs)"
        ),
        "{m}"
    );
    let pose = "[10.0, 10.0, 0.0], ";
    let poses = MAZE_TOML.replacen("poses = [", &format!("poses = [{}", pose.repeat(64)), 1);
    assert_ne!(poses, MAZE_TOML, "the maze sets its poses");
    let m = err(&poses);
    assert!(
        m.contains(
            "starts.poses: has 65 poses: accepted at most 64 (one (x, y, heading) per robot)"
        ),
        "{m}"
    );
}

#[test]
fn a_file_not_in_utf8_is_named_with_the_offset_of_its_first_bad_byte() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("noise.toml");
    std::fs::write(&path, b"name = \"x\"\n\xff\xfe garbage").unwrap();
    let e = load(&path).unwrap_err();
    assert_eq!(
        e.message(),
        format!(
            "{}:2:1: not UTF-8 text: the byte at offset 11 (0xff) is not valid UTF-8",
            path.display()
        )
    );
    let big = dir.path().join("big.toml");
    let file = std::fs::File::create(&big).unwrap();
    file.set_len(50 << 20).unwrap();
    let e = load(&big).unwrap_err();
    assert_eq!(
        e.message(),
        format!(
            "{}: 52428800 bytes is too large for a scenario: accepted at most 4194304 bytes \
             (4 MiB, limits::SCENARIO_BYTES)",
            big.display()
        )
    );
}
