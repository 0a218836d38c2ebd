//! Loading a scenario: the one place every command reads a scenario file.

use std::path::Path;
use swarm_ppl_shared::scenario::RobotScenario;

/// A scenario to run: what it says, and its text as given.
#[derive(Debug, Clone)]
pub struct LoadedScenario {
    /// The scenario (with `--robots` applied).
    pub scenario: RobotScenario,
    /// Its TOML text (recorded in run.json so a run can be replayed).
    pub text: String,
}

/// Load a scenario file, or the embedded two-robot task when `path` is
/// None, and apply `--robots`; errors name the file and field.
pub fn load_scenario(
    path: Option<&Path>,
    robots: Option<usize>,
) -> swarm_ppl_shared::Result<LoadedScenario> {
    let (text, origin) = match path {
        Some(p) => (
            std::fs::read_to_string(p).map_err(|e| swarm_ppl_shared::Error::io(p, e))?,
            p.display().to_string(),
        ),
        None => (
            swarm_ppl_shared::scenario::TWO_ROBOT_TOML.to_string(),
            "<embedded two-robot.toml>".to_string(),
        ),
    };
    let scenario = parse_with_robots(&text, &origin, robots)?;
    Ok(LoadedScenario { scenario, text })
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
