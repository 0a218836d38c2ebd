//! Live telemetry of a run (docs/TELEMETRY.md): what the orchestrator
//! publishes while a run goes on, for `swarm-ppl watch`, test subscribers
//! and Python scripts.
//!
//! Three iceoryx2 publish-subscribe services in the run's own domain (the
//! same isolation and cleanup as the agent services, DESIGN §10):
//!
//! | service | payload | when |
//! |---|---|---|
//! | [`CALLS_SERVICE`] | [`CallSample`] | after every expert call |
//! | [`POSES_SERVICE`] | [`PoseSample`] | every K world steps (decimated) |
//! | [`EVENTS_SERVICE`] | [`RunEvent`] | run started, init done, call shown, finished, failed |
//!
//! The payloads are fixed-layout `#[repr(C)]` records with explicit type
//! names: a reader in another language declares the same layout and
//! iceoryx2 refuses to connect a reader whose name, size or alignment
//! differ. The layouts are also data ([`record_layouts`], from
//! `layouts.json`), carried by every run's [`TelemetryInfo`], so a reader
//! can build its structures from the run itself; the layout tests check
//! the Rust types against that file, so a change breaks the build rather
//! than the readers.
//!
//! [`TelemetryInfo`] is how a subscriber finds a run's services: it is
//! written as [`TELEMETRY_FILE`] into the run's directory and the domain's
//! root; `run.json` records the service names (key `telemetry`).

mod info;
mod layout;
mod records;

pub use info::{TelemetryInfo, TELEMETRY_FILE};
pub use layout::{record_layouts, FieldLayout, RecordLayout};
pub use records::{CallSample, EventKind, Pose, PoseSample, RunEvent, MAX_POSES};

/// Per expert call: one [`CallSample`].
pub const CALLS_SERVICE: &str = "swarm-ppl/telemetry/calls";

/// Robot poses of the current batch, decimated: one [`PoseSample`].
pub const POSES_SERVICE: &str = "swarm-ppl/telemetry/poses";

/// Run events: one [`RunEvent`].
pub const EVENTS_SERVICE: &str = "swarm-ppl/telemetry/events";

/// Call samples a subscriber that connects late still gets (the whole curve
/// of most runs) and the buffer of every subscriber.
pub const CALLS_HISTORY: usize = 256;

/// Pose samples a subscriber holds before the oldest is overwritten: a
/// slow reader sees the latest poses, never a backlog.
pub const POSES_BUFFER: usize = 4;

/// Events a late subscriber still gets, and the buffer of every subscriber.
pub const EVENTS_HISTORY: usize = 16;

/// Subscribers a run accepts per service (watchers, scripts, tests).
pub const MAX_SUBSCRIBERS: usize = 8;
