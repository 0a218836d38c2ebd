//! The publishing side: a run's telemetry domain, node and publishers.
//!
//! Never blocks the run: every publisher discards a sample for a
//! subscriber whose buffer is full (`BackpressureStrategy::DiscardData`)
//! and the services overwrite a subscriber's oldest sample (safe
//! overflow), so a slow or stalled reader loses samples and the step loop
//! goes on. Publishing errors are counted and logged once, never returned.

use crate::transport::process::domain::RunDomain;
use crate::world::groups::LaneGroups;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::update_connections::UpdateConnections;
use iceoryx2::prelude::*;
use std::cell::Cell;
use std::path::Path;
use std::time::Instant;
use swarm_ppl_shared::scenario::ArenaSize;
use swarm_ppl_shared::telemetry::{
    record_layouts, CallSample, EventKind, PoseSample, RunEvent, TelemetryInfo, CALLS_HISTORY,
    CALLS_SERVICE, EVENTS_HISTORY, EVENTS_SERVICE, MAX_POSES, MAX_SUBSCRIBERS, POSES_BUFFER,
    POSES_SERVICE, TELEMETRY_FILE,
};
use swarm_ppl_shared::wire::ipc as names;
use swarm_ppl_shared::{Error, Result};

type Ipc = ipc::Service;

/// What the run's [`RunEvent`]s all carry.
#[derive(Debug, Clone, Copy)]
pub struct RunFrame {
    /// Robots per lane.
    pub robots: usize,
    /// Lanes of the world.
    pub lanes: usize,
    /// Expert calls the run is to make.
    pub queries: usize,
    /// Width and height of the arena, cm.
    pub arena: ArenaSize,
}

/// A run's telemetry publishers. Fields drop in order: ports, node, then
/// the domain (which removes the domain's files).
pub struct Feed {
    calls: Publisher<Ipc, CallSample, ()>,
    events: Publisher<Ipc, RunEvent, ()>,
    poses: Publisher<Ipc, PoseSample, ()>,
    _node: Node<Ipc>,
    _domain: RunDomain,
    info: TelemetryInfo,
    frame: RunFrame,
    started: Instant,
    calls_made: Cell<u64>,
    best: Cell<f64>,
    pose_seq: Cell<u64>,
    failures: Cell<u64>,
}

/// The feed's iceoryx2 errors are agent-kind, said as the telemetry's.
macro_rules! iox {
    ($e:expr, $what:expr) => {
        crate::iox::iox!(agent, "telemetry", $e, $what)
    };
}

impl Feed {
    /// A new telemetry domain under `ipc_dir` with the three services of
    /// the run in `run_dir`; writes [`TELEMETRY_FILE`] into the domain's
    /// root and into `run_dir`.
    pub fn create(
        ipc_dir: &Path,
        run_dir: &Path,
        frame: RunFrame,
        pose_every: u32,
        min_interval_ms: u32,
    ) -> Result<Self> {
        let _in_use = crate::transport::process::domain::enter()?;
        let domain = RunDomain::create(ipc_dir)?;
        let node = iox!(
            NodeBuilder::new()
                .name(&iox!(
                    NodeName::new("swarm-ppl-telemetry"),
                    "name the node"
                )?)
                .config(domain.config())
                .signal_handling_mode(SignalHandlingMode::Disabled)
                .create::<Ipc>(),
            "create the telemetry node"
        )?;
        let calls = publisher::<CallSample>(&node, CALLS_SERVICE, CALLS_HISTORY, CALLS_HISTORY)?;
        let events = publisher::<RunEvent>(&node, EVENTS_SERVICE, EVENTS_HISTORY, EVENTS_HISTORY)?;
        let poses = publisher::<PoseSample>(&node, POSES_SERVICE, 1, POSES_BUFFER)?;
        let run_dir = std::path::absolute(run_dir).map_err(|e| Error::io(run_dir, e))?;
        let info = TelemetryInfo {
            domain: domain.name().to_string(),
            prefix: domain.prefix().to_string(),
            root: domain.root().to_path_buf(),
            calls_service: CALLS_SERVICE.into(),
            poses_service: POSES_SERVICE.into(),
            events_service: EVENTS_SERVICE.into(),
            pose_every,
            min_interval_ms,
            run_dir,
            layouts: record_layouts().to_vec(),
        };
        let json = serde_json::to_vec_pretty(&info).map_err(|e| Error::input(e.to_string()))?;
        for dir in [domain.root(), &info.run_dir] {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
            crate::results::write_atomic(&dir.join(TELEMETRY_FILE), &json)
                .map_err(|e| Error::input(format!("{e:#}")))?;
        }
        Ok(Feed {
            calls,
            events,
            poses,
            _node: node,
            _domain: domain,
            info,
            frame,
            started: Instant::now(),
            calls_made: Cell::new(0),
            best: Cell::new(f64::NAN),
            pose_seq: Cell::new(0),
            failures: Cell::new(0),
        })
    }

    /// Where the services are.
    pub fn info(&self) -> &TelemetryInfo {
        &self.info
    }

    /// Expert calls the run is to make.
    pub fn queries(&self) -> usize {
        self.frame.queries
    }

    /// Samples that could not be published (not those a reader lost).
    pub fn failures(&self) -> u64 {
        self.failures.get()
    }

    /// Publish the record of an expert call.
    pub fn call(&self, sample: CallSample) {
        self.calls_made.set(sample.call);
        self.best.set(sample.best_so_far);
        let sent = self.calls.send_copy(sample);
        self.check(sent, "call sample");
    }

    /// Publish an event.
    pub fn event(&self, kind: EventKind) {
        let f = self.frame;
        let event = RunEvent {
            kind: kind as u32,
            robots: f.robots as u32,
            calls: self.calls_made.get(),
            queries: f.queries as u64,
            wall_seconds: self.started.elapsed().as_secs_f64(),
            best_so_far: self.best.get(),
            arena_width: f.arena.width,
            lanes: f.lanes as u32,
            reserved: 0,
            arena_height: f.arena.height,
        };
        let sent = self.events.send_copy(event);
        self.check(sent, "event");
    }

    /// Publish the poses of every robot of the world's active lanes at
    /// `step`, and connect subscribers that arrived since (they get the
    /// call and event history then).
    pub fn poses(&self, step: u32, world: &LaneGroups) {
        let sent = self.poses.loan_uninit().map(|mut sample| {
            // SAFETY: all-zero bytes are a valid PoseSample (integers and
            // floats only), so the payload is initialised after this.
            let mut sample = unsafe {
                std::ptr::write_bytes(sample.payload_mut().as_mut_ptr(), 0, 1);
                sample.assume_init()
            };
            let s = sample.payload_mut();
            let robots = world.robots();
            let lanes: usize = (0..world.count()).map(|g| world.range(g).1).sum();
            s.seq = self.pose_seq.get();
            s.call = (self.calls_made.get() + 1) as u32;
            s.step = step;
            s.robots = robots as u32;
            s.lanes = lanes as u32;
            let mut count = 0;
            // Lanes in batch order: group after group, each group's lanes
            // local to its own world.
            let batch_lanes =
                (0..world.count()).flat_map(|g| (0..world.range(g).1).map(move |lane| (g, lane)));
            'fill: for (g, lane) in batch_lanes {
                for robot in 0..robots {
                    if count == MAX_POSES {
                        break 'fill;
                    }
                    let (x, y, heading) = world.world(g).pose(lane, robot);
                    s.poses[count] = swarm_ppl_shared::telemetry::Pose {
                        x: x as f32,
                        y: y as f32,
                        heading: heading as f32,
                    };
                    count += 1;
                }
            }
            s.count = count as u32;
            sample.send()
        });
        self.pose_seq.set(self.pose_seq.get() + 1);
        match sent {
            Ok(sent) => self.check(sent, "pose sample"),
            Err(e) => self.check::<usize, _>(Err(e), "pose sample"),
        }
        let _ = self.calls.update_connections();
        let _ = self.events.update_connections();
    }

    fn check<T, E: std::fmt::Debug>(&self, sent: std::result::Result<T, E>, what: &str) {
        if let Err(e) = sent {
            let n = self.failures.get() + 1;
            self.failures.set(n);
            if n == 1 {
                tracing::warn!(error = ?e, "telemetry: cannot publish a {what}; the run goes on (counting further failures silently)");
            }
        }
    }
}

/// A publisher of `T` on a new service `name`: history `history`, every
/// subscriber's buffer `buffer`, overflow and discard so it never blocks.
fn publisher<T: std::fmt::Debug + ZeroCopySend + 'static>(
    node: &Node<Ipc>,
    name: &str,
    history: usize,
    buffer: usize,
) -> Result<Publisher<Ipc, T, ()>> {
    let service = iox!(
        node.service_builder(&names::service_name(name)?)
            .publish_subscribe::<T>()
            .max_publishers(1)
            .max_subscribers(MAX_SUBSCRIBERS)
            .max_nodes(MAX_SUBSCRIBERS + 1)
            .history_size(history)
            .subscriber_max_buffer_size(buffer)
            .enable_safe_overflow(true)
            .create(),
        format!("create the service {name}")
    )?;
    iox!(
        service
            .publisher_builder()
            .backpressure_strategy(BackpressureStrategy::DiscardData)
            .create(),
        format!("publish on {name}")
    )
}
