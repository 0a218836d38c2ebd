//! Live telemetry of a run (docs/TELEMETRY.md): the orchestrator's side.
//!
//! [`RunTelemetry`] owns the run's [`feed::Feed`]: `run` publishes every
//! expert call and the run's events through it, and [`PoseHook`] — set on
//! the demonstrator's step loop — publishes the robots' poses every K
//! steps. [`reader`] is the subscribing side (`watch`, tests), [`discover`]
//! finds running runs, [`bench`](mod@bench) measures what publishing costs the step
//! loop.

pub mod bench;
pub mod discover;
pub mod feed;
pub mod reader;

use crate::world::groups::LaneGroups;
use feed::{Feed, RunFrame};
use std::path::Path;
use std::rc::Rc;
use std::time::{Duration, Instant};
use swarm_ppl_shared::ppl::CallRecord;
use swarm_ppl_shared::telemetry::{CallSample, EventKind, TelemetryInfo, TELEMETRY_FILE};
use swarm_ppl_shared::Result;

/// Least time between two pose samples when `--telemetry-every` is not
/// given: at most 100 samples per second leave.
pub const MIN_POSE_INTERVAL: Duration = Duration::from_millis(10);

/// The telemetry flags of `run` and `sweep`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct TelemetryFlags {
    /// Publish no live telemetry (nothing for `watch` or scripts to read).
    #[arg(long)]
    pub no_telemetry: bool,
    /// A pose sample every K world steps (default: at most 100 per second).
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..))]
    pub telemetry_every: Option<u32>,
}

/// A run's live feed, or nothing when telemetry is off.
pub struct RunTelemetry {
    feed: Rc<Feed>,
    every: u32,
    init_calls: Option<u64>,
}

impl RunTelemetry {
    /// Start the feed of the run in `run_dir` (None with
    /// `--no-telemetry`), publish [`EventKind::Started`] and print where it
    /// is. `init_calls`: the call that ends the initial phase, if any.
    pub fn start(
        flags: &TelemetryFlags,
        run_dir: &Path,
        world: &LaneGroups,
        queries: usize,
        init_calls: Option<u64>,
    ) -> Result<Option<Self>> {
        if flags.no_telemetry {
            return Ok(None);
        }
        let every = flags.telemetry_every.unwrap_or(0);
        let frame = RunFrame {
            robots: world.robots(),
            lanes: world.lanes(),
            queries,
            arena: world.world(0).arena().size,
        };
        let ipc_dir = crate::transport::ProcessOptions::default().ipc_dir();
        // The cap applies only without `--telemetry-every` (the hook below):
        // telemetry.json and run.json state 0 then, so what they say is
        // what the run does.
        let min_interval_ms = if every > 0 {
            0
        } else {
            MIN_POSE_INTERVAL.as_millis() as u32
        };
        let created = Feed::create(&ipc_dir, run_dir, frame, every, min_interval_ms);
        // The feed is for watching: a run is not lost because it cannot
        // start (e.g. the ipc directory is not writable).
        let feed = match created {
            Ok(feed) => feed,
            Err(e) => {
                tracing::warn!(error = %e, ipc_dir = %ipc_dir.display(), "telemetry off: cannot start it; the run goes on");
                return Ok(None);
            }
        };
        let info = feed.info();
        tracing::info!(
            domain = %info.domain,
            root = %info.root.display(),
            services = %format!("{}, {}, {}", info.calls_service, info.poses_service, info.events_service),
            "telemetry on; watch it with: swarm-ppl watch {}",
            run_dir.display()
        );
        feed.event(EventKind::Started);
        Ok(Some(RunTelemetry {
            feed: Rc::new(feed),
            every,
            init_calls,
        }))
    }

    /// Where the services are.
    pub fn info(&self) -> &TelemetryInfo {
        self.feed.info()
    }

    /// The `telemetry` entry of `run.json`: the service names and the
    /// decimation, the same for identical runs; the per-process domain is
    /// in the run directory's [`TELEMETRY_FILE`].
    pub fn run_json(&self) -> crate::results::TelemetryEntry {
        let i = self.info();
        crate::results::TelemetryEntry {
            calls_service: i.calls_service.clone(),
            poses_service: i.poses_service.clone(),
            events_service: i.events_service.clone(),
            pose_every: i.pose_every,
            min_interval_ms: i.min_interval_ms,
            domain_in: TELEMETRY_FILE.to_string(),
        }
    }

    /// The hook that publishes poses from the step loop.
    pub fn pose_hook(&self) -> PoseHook {
        PoseHook {
            feed: self.feed.clone(),
            every: self.every,
            countdown: 1,
            last: None,
        }
    }

    /// Publish an expert call (and init done after the initial phase).
    pub fn on_call(&self, record: &CallRecord) {
        let queries = self.feed_queries();
        self.feed.call(CallSample::new(record, queries));
        self.feed.event(EventKind::CallShown);
        if self.init_calls == Some(record.call as u64) {
            self.feed.event(EventKind::InitDone);
        }
    }

    /// The run ended: finished (`ok`) or failed.
    pub fn ended(&self, ok: bool) {
        self.feed.event(if ok {
            EventKind::Finished
        } else {
            EventKind::Failed
        });
        if self.feed.failures() > 0 {
            tracing::warn!(
                failures = self.feed.failures(),
                "telemetry samples could not be published"
            );
        }
    }

    fn feed_queries(&self) -> usize {
        self.feed.queries()
    }
}

/// Publishes the poses every K steps (or at most every
/// [`MIN_POSE_INTERVAL`]); set on the demonstrator's step loop.
pub struct PoseHook {
    feed: Rc<Feed>,
    every: u32,
    countdown: u32,
    last: Option<Instant>,
}

impl PoseHook {
    /// After world step `step`: publish the poses if it is time.
    pub fn after_step(&mut self, step: u32, world: &LaneGroups) {
        if self.every > 0 {
            self.countdown -= 1;
            if self.countdown > 0 {
                return;
            }
            self.countdown = self.every;
        } else {
            let now = Instant::now();
            if self.last.is_some_and(|t| now - t < MIN_POSE_INTERVAL) {
                return;
            }
            self.last = Some(now);
        }
        self.feed.poses(step, world);
    }
}
