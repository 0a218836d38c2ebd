//! Loading a scenario: the one place every command reads a scenario file.
//! A target that is no file but the bare name of a shipped scenario
//! (`maze`, `two-robot`, `swarm`) is that scenario, embedded in the binary.

use super::overrides::{self, Override};
use std::path::Path;
use swarm_ppl_shared::scenario::RobotScenario;

include!(concat!(env!("OUT_DIR"), "/embedded_scenarios.rs"));

/// A scenario to run: what it says, and its text as given.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The scenario (with `--set` and `--robots` applied).
    pub scenario: RobotScenario,
    /// Its TOML text after `--set` (recorded in run.json so a run can be
    /// replayed).
    pub text: String,
    /// The `--set` overrides applied, as given.
    pub overrides: Vec<String>,
}

/// The embedded scenario a bare `name` (no directory, `.toml` optional)
/// names, when no file of that name exists.
fn embedded(path: &Path) -> Option<(&'static str, &'static str)> {
    if path.exists() || path.components().count() != 1 {
        return None;
    }
    let name = path.to_str()?;
    let name = name.strip_suffix(".toml").unwrap_or(name);
    EMBEDDED.iter().copied().find(|(n, _)| *n == name)
}

/// The text of the embedded scenario `name`, if there is one.
pub fn embedded_text(name: &str) -> Option<&'static str> {
    EMBEDDED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The names `run NAME` accepts for the embedded scenarios.
pub fn embedded_names() -> Vec<&'static str> {
    EMBEDDED.iter().map(|(n, _)| *n).collect()
}

/// Load a scenario file (or an embedded one by name, or the embedded
/// two-robot task when `path` is None), apply `--set` then `--robots`;
/// errors name the file and field.
pub fn load_scenario(
    path: Option<&Path>,
    robots: Option<usize>,
    sets: &[Override],
) -> swarm_ppl_shared::Result<LoadedScenario> {
    let (text, origin) = match path {
        Some(p) => match embedded(p) {
            Some((name, text)) => (text.to_string(), format!("<embedded {name}.toml>")),
            None => (
                swarm_ppl_shared::scenario::read(p).map_err(|e| {
                    let missing = e.io_kind() == Some(std::io::ErrorKind::NotFound);
                    if missing && p.components().count() == 1 {
                        e.with_hint(format!(
                            "a bare name is one of the embedded scenarios: {}",
                            embedded_names().join(", ")
                        ))
                    } else {
                        e
                    }
                })?,
                p.display().to_string(),
            ),
        },
        None => (
            swarm_ppl_shared::scenario::TWO_ROBOT_TOML.to_string(),
            "<embedded two-robot.toml>".to_string(),
        ),
    };
    let (text, origin) = if sets.is_empty() {
        (text, origin)
    } else {
        let listed: Vec<&str> = sets.iter().map(|o| o.text.as_str()).collect();
        (
            overrides::apply(&text, &origin, sets)?,
            format!("{origin} with --set {}", listed.join(" --set ")),
        )
    };
    let scenario = parse_with_robots(&text, &origin, robots)?;
    Ok(LoadedScenario {
        scenario,
        text,
        overrides: sets.iter().map(|o| o.text.clone()).collect(),
    })
}

/// Parse scenario `text` (from `origin`, for errors) and apply `robots`.
pub(crate) fn parse_with_robots(
    text: &str,
    origin: &str,
    robots: Option<usize>,
) -> swarm_ppl_shared::Result<RobotScenario> {
    let scenario = swarm_ppl_shared::scenario::parse(text, origin)?;
    match robots {
        Some(n) => scenario.with_robots(n, origin),
        None => Ok(scenario),
    }
}
