//! What a run leaves on disk, as typed records that are written *and* read
//! back through the same types (DIR is one run's directory):
//!
//! | file | type | content | deterministic |
//! |---|---|---|---|
//! | `run.json` | [`RunInfo`] | seed, algorithm, queries, the scenario text, parameters; provenance | yes, but for `provenance` (command line, host) |
//! | `calls.csv` | [`CallRecord`] | one row per expert call (appended, flushed per call) | yes |
//! | `archive.jsonl` | [`Archived`] | every shown policy: θ, μ per robot, outcome | yes |
//! | `timing.csv` | [`TimingRecord`] | wall time per call | no |
//! | `telemetry.json` | — | where the live feed is (docs/TELEMETRY.md); not with `--no-telemetry` | no (a per-process domain) |
//! | `summary.json` | [`RunSummary`] | written last, atomically: marks the run finished; records the checksums of `calls.csv` and `archive.jsonl` ([`integrity`]) | no (timing fields) |
//!
//! A sweep's `OUT/ALG/sweep.json` ([`sweep_manifest`]) records what each
//! algorithm's runs there were made with. Every file is put in place whole
//! ([`write_atomic`], [`create_atomic`]); algorithms are named on disk as
//! [`AlgorithmName`]s, typed with an explicit fallback for names a newer
//! build wrote.
//!
//! Every run lives in `OUT/ALG/run-XXX/` ([`layout`]), whoever wrote it;
//! a 2-D RiverSwim run's directory holds its `calls.csv` of
//! [`RiverSwimCallRecord`] rows (and `ALG/summary.json` the experiment's
//! summary). Units of every column: docs/RESULTS-FORMAT.md.
//!
//! Timing lives in its own files so that the same seed gives byte-identical
//! `calls.csv` and `archive.jsonl` in every mode. The JSON files carry a
//! `schema_version` ([`SCHEMA_VERSION`]); a reader refuses a newer one.
//! One command writes a results directory at a time ([`lock`]).

mod algorithm_name;
mod archive;
mod atomic;
mod calls;
mod csv_fields;
pub mod export;
mod file_check;
pub mod integrity;
pub mod layout;
pub mod lock;
mod provenance;
mod riverswim;
mod run_info;
mod run_summary;
mod run_writer;
mod schema;
pub mod select;
pub mod sweep_manifest;

pub use algorithm_name::AlgorithmName;
pub use archive::read_archive;
pub use atomic::{create_atomic, create_dir, write_atomic};
pub use calls::{read_calls, read_timing, CallRecord, TimingRecord};
pub use file_check::FileCheck;
pub use integrity::{verify, BrokenRun, Need};
pub use layout::{find_runs, run_dir, FoundRun, RunKind, Selection};
pub use lock::OutputLock;
pub use provenance::Provenance;
pub use riverswim::{
    read_riverswim_calls, riverswim_csv, RiverSwimCallRecord, RiverSwimExperimentHead,
};
pub use run_info::{RunInfo, TelemetryEntry};
pub use run_summary::RunSummary;
pub use run_writer::RunFiles;
pub use schema::SCHEMA_VERSION;
pub use select::Unfinished;
pub use swarm_ppl_shared::ppl::Archived;
