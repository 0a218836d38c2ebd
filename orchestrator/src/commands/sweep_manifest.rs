//! `DIR/ALG/sweep.json`: what one algorithm's runs in a sweep directory
//! were made with.
//!
//! A sweep directory may hold algorithms swept by different commands (the
//! maze's Expert-Only needs more calls than PPL, and is cheap), so the
//! record is per algorithm. Resuming with a different seed, call budget or
//! scenario would silently mix two experiments in one curve; it is refused
//! instead, naming the field. The run count may grow: run r's seed depends
//! on r alone, so adding runs extends the same experiment.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The parameters every run of one algorithm in a sweep directory shares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The algorithm's name.
    pub algorithm: String,
    /// Expert calls per run.
    pub queries: usize,
    /// The sweep seed run seeds derive from.
    pub seed: u64,
    /// Runs asked for by the latest command (informational).
    pub runs: usize,
    /// The scenario as parsed (comments and layout of the TOML do not count).
    pub scenario: serde_json::Value,
}

/// File name of the manifest inside `DIR/ALG/`.
pub const MANIFEST: &str = "sweep.json";

/// Check `dir/sweep.json` against `wanted`, or write it when there is none.
pub fn check_or_write(dir: &Path, wanted: &Manifest) -> Result<()> {
    let path = dir.join(MANIFEST);
    if path.is_file() {
        let bytes = std::fs::read(&path).map_err(|e| swarm_ppl_shared::Error::io(&path, e))?;
        let found: Manifest = serde_json::from_slice(&bytes).with_context(|| {
            format!(
                "{}: not a sweep manifest; move it away (and the runs beside it) or pick a new --out",
                path.display()
            )
        })?;
        let mismatch = |field: &str, was: String, now: String| {
            anyhow::anyhow!(
                "{}: {}'s runs here were made with {field} {was}, this command gives {now}; \
                 give the same {field} to resume, or a new --out",
                path.display(),
                wanted.algorithm,
            )
        };
        if found.queries != wanted.queries {
            return Err(mismatch(
                "--queries",
                found.queries.to_string(),
                wanted.queries.to_string(),
            ));
        }
        if found.seed != wanted.seed {
            return Err(mismatch(
                "--seed",
                found.seed.to_string(),
                wanted.seed.to_string(),
            ));
        }
        if found.scenario != wanted.scenario {
            return Err(mismatch(
                "the scenario",
                "another scenario (or --robots)".into(),
                "a different one".into(),
            ));
        }
        if found.runs >= wanted.runs {
            return Ok(());
        }
    }
    crate::results::create_dir(dir)?;
    crate::results::write_atomic(&path, serde_json::to_string_pretty(wanted)?.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn manifest(queries: usize) -> Manifest {
        Manifest {
            algorithm: "ppl-bvr".into(),
            queries,
            seed: 1,
            runs: 2,
            scenario: serde_json::json!({"name": "maze"}),
        }
    }

    #[test]
    fn same_parameters_resume_and_different_ones_are_refused() {
        let dir = std::env::temp_dir().join(format!("swarm-ppl-manifest-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        check_or_write(&dir, &manifest(10)).unwrap();
        check_or_write(&dir, &manifest(10)).unwrap();
        let more_runs = Manifest {
            runs: 5,
            ..manifest(10)
        };
        check_or_write(&dir, &more_runs).unwrap();
        let err = check_or_write(&dir, &manifest(20)).unwrap_err().to_string();
        assert!(
            err.contains("--queries 10") && err.contains("gives 20"),
            "{err}"
        );
        let other = Manifest {
            scenario: serde_json::json!({"name": "two-robot"}),
            ..manifest(10)
        };
        let err = check_or_write(&dir, &other).unwrap_err().to_string();
        assert!(err.contains("the scenario"), "{err}");
        std::fs::write(dir.join(MANIFEST), b"{").unwrap();
        let err = check_or_write(&dir, &manifest(10)).unwrap_err().to_string();
        assert!(err.contains("not a sweep manifest"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
