//! The version of the JSON result files and the one reader they share.

use anyhow::{bail, Context, Result};
use serde::de::DeserializeOwned;
use std::path::Path;

/// Version of `run.json` and `summary.json`. Raise it when a field changes
/// meaning or goes away (adding an optional field does not need it).
/// Files written before the field existed read as version 0: same fields.
/// 2: run.json gained `parameters` and `provenance`, summary.json
/// `scenario_name` (older files read with those absent).
/// 3: timing.csv's wall time column is `wall_seconds_cumulative` (was
/// `wall_seconds`, the same values; both are read). The CSV files carry no
/// version of their own: their run's JSON files date them.
/// Also 3: summary.json gained `files`, the checksums of the deterministic
/// files, which readers check (older files are checked for one row per call
/// only).
pub const SCHEMA_VERSION: u32 = 3;

/// The `schema_version` of a file written before it had one.
pub(super) fn unversioned() -> u32 {
    0
}

/// Read a JSON result file of type `T` whose `schema_version` is `version`
/// of the parsed value; refuse one newer than this build understands.
pub(super) fn read_json<T: DeserializeOwned>(
    path: &Path,
    version: impl Fn(&T) -> u32,
) -> Result<T> {
    let bytes = std::fs::read(path).map_err(|e| swarm_ppl_shared::Error::io(path, e))?;
    let value: T = serde_json::from_slice(&bytes)
        .with_context(|| format!("{}: not a swarm-ppl result file", path.display()))?;
    let found = version(&value);
    if found > SCHEMA_VERSION {
        bail!(
            "{}: schema_version {found} is newer than this swarm-ppl reads ({SCHEMA_VERSION}); \
             read it with the version that wrote it",
            path.display()
        );
    }
    Ok(value)
}

/// Pretty JSON with a final newline.
pub(super) fn to_json_bytes<T: serde::Serialize>(value: &T) -> Result<Vec<u8>> {
    let mut bytes = serde_json::to_vec_pretty(value)?;
    bytes.push(b'\n');
    Ok(bytes)
}
