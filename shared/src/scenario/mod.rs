//! The TOML scenario of the robot tasks (DESIGN §1, §6, §9).
//!
//! A scenario file says what world the robots live in (arena, walls, goal),
//! what the robots are (radius, speeds, IR rays), how episodes start and end,
//! what the expert counts, and the learning parameters. Units: cm, control
//! steps ("moves"), radians — except IR ray headings, which are in degrees.
//! Coordinates: x to the right, **y up**, the arena is `[0, width] ×
//! [0, height]` (`[0, size]²` when `arena.size` is one number), a
//! heading of 0 points along +x and angles grow counter-clockwise.
//!
//! [`parse`] and [`load`] check the file strictly: unknown fields are
//! rejected, and every error names the file, the line and column, the field
//! as a dotted path (`robot.v_max`, `arena.walls[2].from`) and the values it
//! accepts ([`crate::limits`]).
//!
//! Inputs are bounded before they are allocated (`input`): a file larger
//! than [`crate::limits::SCENARIO_BYTES`] is refused before it is read
//! whole, a text larger or of more than [`crate::limits::SCENARIO_TOKENS`]
//! before it is parsed; and the lists (walls, boxes, start poses, IR
//! headings) while they are deserialised (`bounded`).
//!
//! - [`schema`]: the types and their defaults (re-exported here);
//! - `input`: reading a file, the text's size bounds;
//! - `bounded`: the lists' bounds while deserialising;
//! - `validate`: the range and consistency checks;
//! - `spans`: from a dotted field path to its place in the text, and back.
//!
//! ```
//! use swarm_ppl_shared::scenario::{parse, Task, MAZE_TOML};
//! let maze = parse(MAZE_TOML, "maze.toml").unwrap();
//! assert_eq!(maze.task, Task::Maze);
//! assert_eq!(maze.horizon, 2000);
//! let err = parse("name = 1", "bad.toml").unwrap_err();
//! assert!(err.message().starts_with("bad.toml:1:8: name:"));
//! ```

mod arena_size;
mod bounded;
mod expert;
mod input;
pub mod schema;
mod spans;
#[cfg(test)]
mod tests;
mod validate;

pub use schema::*;

pub use input::{read, tokens};

use crate::{Error, Result};
use spans::{join, line_col, locate, lookup, path_at};
use std::path::Path;
use toml::de::DeTable;
use validate::{field_err, FieldError};

/// Read and check the scenario file at `path`.
pub fn load(path: impl AsRef<Path>) -> Result<RobotScenario> {
    let path = path.as_ref();
    let text = read(path)?;
    parse(&text, &path.display().to_string())
}

/// Parse and check scenario `text`; `origin` names it in errors (a file
/// name). Fills `learning.generations` with the task's n_g when unset.
/// A text larger than [`crate::limits::SCENARIO_BYTES`] or of more than
/// [`crate::limits::SCENARIO_TOKENS`] is refused before it is parsed.
pub fn parse(text: &str, origin: &str) -> Result<RobotScenario> {
    input::check(text, origin)?;
    // One document tree at a time: the deserialiser parses its own and
    // drops it before the spans' tree is parsed (for errors and lookups).
    let mut scenario: RobotScenario =
        toml::from_str(text).map_err(|e| deserialize_error(text, origin, e))?;
    let doc = DeTable::parse(text).map_err(|e| syntax_error(text, origin, e))?;
    if lookup(doc.get_ref(), &["learning", "generations"]).is_none() {
        scenario.learning.generations = scenario.task.default_generations();
    }
    scenario.resolve_defaults();
    scenario.check().map_err(|e| {
        let at = locate(doc.get_ref(), &e.path).map(|s| (text, s.start));
        to_error(origin, at, e)
    })?;
    Ok(scenario)
}

/// A syntax error of `text`, at its place.
fn syntax_error(text: &str, origin: &str, e: toml::de::Error) -> Error {
    to_error(
        origin,
        e.span().map(|s| (text, s.start)),
        field_err("(syntax)", e.message().trim().to_string()),
    )
}

/// The deserialiser's error `e`: a syntax error, or the field at its span
/// by its dotted path.
fn deserialize_error(text: &str, origin: &str, e: toml::de::Error) -> Error {
    let doc = match DeTable::parse(text) {
        Ok(doc) => doc,
        Err(e) => return syntax_error(text, origin, e),
    };
    if let Some((path, message)) = bounded::split(e.message()) {
        let at = locate(doc.get_ref(), path).map(|s| (text, s.start));
        return to_error(origin, at, field_err(path, message.trim()));
    }
    let span = e.span().unwrap_or(0..0);
    let mut path = path_at(doc.get_ref(), span.start);
    // serde names a missing field but points at its table: add the name.
    if let Some(missing) = e
        .message()
        .strip_prefix("missing field `")
        .and_then(|m| m.split('`').next())
    {
        path = join(&path, missing);
    }
    if path.is_empty() {
        path = "(document)".to_string();
    }
    to_error(
        origin,
        Some((text, span.start)),
        field_err(path, e.message().trim().to_string()),
    )
}

fn to_error(origin: &str, at: Option<(&str, usize)>, e: FieldError) -> Error {
    let place = match at {
        Some((text, offset)) => {
            let (line, col) = line_col(text, offset);
            format!("{origin}:{line}:{col}")
        }
        None => origin.to_string(),
    };
    Error::input(format!("{place}: {}: {}", e.path, e.message))
        .with_hint("see docs/SCENARIOS.md for every field and its accepted values")
}
