//! `DIR/ALG/sweep.json`: what one algorithm's runs in a sweep directory
//! were made with.
//!
//! A sweep directory may hold algorithms swept by different commands (the
//! maze's Expert-Only needs more calls than PPL, and is cheap), so the
//! record is per algorithm. Resuming with a different seed, call budget or
//! scenario would silently mix two experiments in one curve; it is refused
//! instead, naming the field. Scenarios are compared as this build's schema
//! reads them, so a field added later with a default (the `[expert]`
//! table's ties and noise) does not make an older sweep refuse to resume. The run count may grow: run r's seed depends
//! on r alone, so adding runs extends the same experiment. Shards of one
//! sweep (`--shard`) starting at once on one directory race to create the
//! file; one wins, the others compare (`check_or_write`).

use super::AlgorithmName;
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;
use swarm_ppl_shared::scenario::RobotScenario;

/// The parameters every run of one algorithm in a sweep directory shares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The algorithm.
    pub algorithm: AlgorithmName,
    /// Expert calls per run.
    pub queries: usize,
    /// The sweep seed run seeds derive from.
    pub seed: u64,
    /// The most runs any command asked for here: runs `0..runs` are the
    /// sweep's, each with the seed [`Manifest::run_seed`] gives it.
    pub runs: usize,
    /// The scenario as parsed (comments and layout of the TOML do not count).
    pub scenario: serde_json::Value,
}

impl Manifest {
    /// The seed of run `index` of this sweep: the one function a sweep
    /// makes its runs with and every reader checks them against
    /// ([`swarm_ppl_shared::rng::run_seed`] of the recorded seed and run
    /// count).
    pub fn run_seed(&self, index: usize) -> u64 {
        swarm_ppl_shared::rng::run_seed(self.seed, index, self.runs)
    }
}

/// File name of the manifest inside `DIR/ALG/`.
pub const MANIFEST: &str = "sweep.json";

/// A field in which two manifests are two different experiments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Difference {
    /// Another algorithm (a manifest moved to another directory).
    Algorithm,
    /// Another budget of expert calls.
    Queries,
    /// Another sweep seed.
    Seed,
    /// Another scenario (or `--robots`).
    Scenario,
}

impl Difference {
    /// The first field in which `found` and `wanted` differ, or `None` when
    /// they are one experiment (the run count does not count: adding runs
    /// extends an experiment).
    pub fn between(found: &Manifest, wanted: &Manifest) -> Option<Difference> {
        if found.algorithm != wanted.algorithm {
            Some(Difference::Algorithm)
        } else if found.queries != wanted.queries {
            Some(Difference::Queries)
        } else if found.seed != wanted.seed {
            Some(Difference::Seed)
        } else if normalized(&found.scenario) != normalized(&wanted.scenario) {
            Some(Difference::Scenario)
        } else {
            None
        }
    }

    /// The field as the command line names it.
    pub fn flag(self) -> &'static str {
        match self {
            Difference::Algorithm => "--algorithms",
            Difference::Queries => "--queries",
            Difference::Seed => "--seed",
            Difference::Scenario => "the scenario",
        }
    }

    /// The field's value in `manifest`, for messages.
    pub fn value(self, manifest: &Manifest) -> String {
        match self {
            Difference::Algorithm => manifest.algorithm.to_string(),
            Difference::Queries => manifest.queries.to_string(),
            Difference::Seed => manifest.seed.to_string(),
            Difference::Scenario => "another scenario (or --robots)".into(),
        }
    }
}

/// A recorded scenario as this build reads it: parsed with today's schema
/// (fields added since it was recorded take their defaults, the task's
/// ones filled in as a scenario file's are) and serialized again, so a
/// manifest written before a defaulted field existed is the same
/// experiment as one that states the default. A value today's schema does
/// not read is compared as it stands.
fn normalized(scenario: &serde_json::Value) -> serde_json::Value {
    serde_json::from_value::<RobotScenario>(scenario.clone())
        .ok()
        .and_then(|mut s| {
            s.resolve_defaults();
            serde_json::to_value(&s).ok()
        })
        .unwrap_or_else(|| scenario.clone())
}

/// Read `path`, or `None` when there is no such file.
pub fn read(path: &Path) -> Result<Option<Manifest>> {
    let bytes = match std::fs::read(path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(swarm_ppl_shared::Error::io(path, e).into()),
    };
    let found = serde_json::from_slice(&bytes).with_context(|| {
        format!(
            "{}: not a sweep manifest; move it away (and the runs beside it) or pick a new --out",
            path.display()
        )
    })?;
    Ok(Some(found))
}

/// Check `dir/sweep.json` against `wanted`, or write it when there is none.
///
/// Several shards may start at once on one directory (on a network file
/// system, from several hosts): the file is created exclusively, whole
/// (written aside, then hard-linked into place, which fails if it exists),
/// and whoever loses the race compares against the winner's. It is never
/// replaced except to raise the run count, by a rename of a file whose
/// compared fields are the same. Returns the manifest in effect (the run
/// count the larger of the two).
pub fn check_or_write(dir: &Path, wanted: &Manifest) -> Result<Manifest> {
    let path = dir.join(MANIFEST);
    super::create_dir(dir)?;
    let bytes = serde_json::to_string_pretty(wanted)?;
    loop {
        let Some(found) = read(&path)? else {
            if super::create_atomic(&path, bytes.as_bytes())? {
                return Ok(wanted.clone());
            }
            continue; // another shard created it first: compare with theirs
        };
        if let Some(difference) = Difference::between(&found, wanted) {
            if difference == Difference::Scenario {
                let (key, there, here) = scenario_difference(&found.scenario, &wanted.scenario);
                anyhow::bail!(
                    "{}: {}'s runs here were made with another scenario: {key} is {there} \
                     there, {here} in this command's (after --set and --robots); give the \
                     same scenario and --set to resume, or a new --out",
                    path.display(),
                    wanted.algorithm,
                );
            }
            let field = difference.flag();
            let now = match difference {
                Difference::Scenario => "a different one".to_string(),
                _ => difference.value(wanted),
            };
            anyhow::bail!(
                "{}: {}'s runs here were made with {field} {}, this command gives {now}; \
                 give the same {field} to resume, or a new --out",
                path.display(),
                wanted.algorithm,
                difference.value(&found),
            );
        }
        if found.runs < wanted.runs {
            super::write_atomic(&path, bytes.as_bytes())?;
            return Ok(wanted.clone());
        }
        return Ok(found);
    }
}

/// The first key (dotted, e.g. `expert.counting`) in which two parsed
/// scenarios differ, with its value in each (`absent`: the default, which
/// parsed scenarios leave out for some keys).
fn scenario_difference(
    found: &serde_json::Value,
    wanted: &serde_json::Value,
) -> (String, String, String) {
    use serde_json::Value;
    fn walk(a: Option<&Value>, b: Option<&Value>, at: &str) -> Option<(String, String, String)> {
        if a == b {
            return None;
        }
        if let (Some(Value::Object(x)), Some(Value::Object(y))) = (a, b) {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            return keys.into_iter().find_map(|k| {
                let path = if at.is_empty() {
                    k.clone()
                } else {
                    format!("{at}.{k}")
                };
                walk(x.get(k), y.get(k), &path)
            });
        }
        let show =
            |v: Option<&Value>| v.map_or("absent (the default)".to_string(), Value::to_string);
        Some((at.to_string(), show(a), show(b)))
    }
    walk(Some(found), Some(wanted), "").unwrap_or_else(|| {
        let other = "another value".to_string();
        ("the scenario".to_string(), other.clone(), other)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_ppl_shared::ppl::Algorithm;

    fn manifest(queries: usize) -> Manifest {
        Manifest {
            algorithm: Algorithm::PplBvr.into(),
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
        assert!(
            err.contains(r#"name is "maze" there, "two-robot" in this command's"#),
            "{err}"
        );
        let counted = Manifest {
            scenario: serde_json::json!({"name": "maze", "expert": {"counting": "per-iteration"}}),
            ..manifest(10)
        };
        let err = check_or_write(&dir, &counted).unwrap_err().to_string();
        assert!(
            err.contains(r#"expert is absent (the default) there, {"counting":"per-iteration"}"#),
            "{err}"
        );
        std::fs::write(dir.join(MANIFEST), b"{").unwrap();
        let err = check_or_write(&dir, &manifest(10)).unwrap_err().to_string();
        assert!(err.contains("not a sweep manifest"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A manifest recorded by the build before `[expert]` had ties and noise.
    fn recorded(name: &str) -> Manifest {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures/sweep-manifest-before-expert")
            .join(name);
        read(&path).unwrap().unwrap()
    }

    /// The manifest this build writes for `scenario` (horizon 20, as recorded).
    fn today(toml: &str, sets: &str) -> Manifest {
        let text = toml.replace("horizon = 2000", "horizon = 20") + sets;
        let s = swarm_ppl_shared::scenario::parse(&text, "t.toml").unwrap();
        Manifest {
            algorithm: Algorithm::ExpertOnly.into(),
            queries: 2,
            seed: 1,
            runs: 1,
            scenario: serde_json::to_value(&s).unwrap(),
        }
    }

    #[test]
    fn a_manifest_recorded_before_the_expert_fields_resumes_with_their_defaults() {
        use swarm_ppl_shared::scenario::{MAZE_TOML, TWO_ROBOT_TOML};
        for (file, toml) in [
            ("maze-h20.json", MAZE_TOML),
            ("two-robot-h20.json", TWO_ROBOT_TOML),
        ] {
            let found = recorded(file);
            assert!(found.scenario["expert"].get("noise").is_none(), "{file}");
            let wanted = today(toml, "");
            assert_ne!(
                found.scenario, wanted.scenario,
                "{file}: the raw values differ"
            );
            assert_eq!(Difference::between(&found, &wanted), None, "{file}");
            // The defaults stated explicitly are the same experiment too…
            let explicit = today(toml, "\n[expert]\nnoise = { model = \"none\" }\n");
            assert_eq!(Difference::between(&found, &explicit), None, "{file}");
            // …and a noisy expert is another one.
            let noisy = today(
                toml,
                "\n[expert]\nnoise = { model = \"mistake\", epsilon = 0.1 }\n",
            );
            assert_eq!(
                Difference::between(&found, &noisy),
                Some(Difference::Scenario),
                "{file}"
            );
        }
        // Through the file, as a resume does.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(MANIFEST);
        std::fs::copy(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/fixtures/sweep-manifest-before-expert/maze-h20.json"),
            &path,
        )
        .unwrap();
        check_or_write(
            dir.path(),
            &today(swarm_ppl_shared::scenario::MAZE_TOML, ""),
        )
        .unwrap();
    }

    #[test]
    fn shards_starting_at_once_agree_on_one_manifest() {
        let tmp = tempfile::tempdir().unwrap();
        for round in 0..20 {
            let dir = tmp.path().join(format!("round-{round}"));
            // Half the writers are of one sweep, half of another (seed 2).
            let results: Vec<(u64, bool)> = std::thread::scope(|scope| {
                let writers: Vec<_> = (0..8u64)
                    .map(|k| {
                        let dir = &dir;
                        scope.spawn(move || {
                            let wanted = Manifest {
                                seed: 1 + k % 2,
                                ..manifest(10)
                            };
                            (wanted.seed, check_or_write(dir, &wanted).is_ok())
                        })
                    })
                    .collect();
                writers.into_iter().map(|w| w.join().unwrap()).collect()
            });
            let kept = read(&dir.join(MANIFEST)).unwrap().unwrap();
            for (seed, ok) in results {
                assert_eq!(ok, seed == kept.seed, "round {round}: seed {seed}");
            }
            let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
            assert_eq!(leftovers.len(), 1, "only {MANIFEST} is left");
        }
    }
}
