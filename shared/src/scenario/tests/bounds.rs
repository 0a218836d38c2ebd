//! Every bound on a scenario: the fields' ranges by name, the counts
//! checked while deserialised, and the text's size and tokens checked
//! before it is parsed (issue 27). Split from `tests.rs`, which keeps the
//! parser's other errors and the shipped scenarios.

use super::*;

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
