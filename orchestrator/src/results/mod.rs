//! What a run leaves on disk, written as it goes so nothing computed is
//! lost (DIR is one run's directory):
//!
//! | file | content | deterministic |
//! |---|---|---|
//! | `run.json` | seed, algorithm, mode, the scenario text | yes |
//! | `calls.csv` | one row per expert call (appended, flushed per call) | yes |
//! | `archive.jsonl` | every shown policy: θ, μ per robot, outcome | yes |
//! | `timing.csv` | wall time per call | no |
//! | `telemetry.json` | where the live feed is (docs/TELEMETRY.md); not with `--no-telemetry` | no (a per-process domain) |
//! | `summary.json` | written last, atomically: marks the run finished | no (timing fields) |
//!
//! Timing lives in its own files so that the same seed gives byte-identical
//! `calls.csv` and `archive.jsonl` in every mode.

mod atomic;
mod run_writer;

pub use atomic::{create_dir, write_atomic};
pub use run_writer::{RunFiles, RunSummary};
