//! The telemetry payloads: fixed-layout records, every field 4- or 8-byte
//! aligned with explicit padding, so their C layout is the same in Rust,
//! ctypes and any other reader (docs/TELEMETRY.md lists every offset; the
//! tests in `records/tests.rs` check them against `layouts.json`).
//!
//! Numbers that do not exist for a call (α of a baseline, the fit objective
//! of Expert-Only) are NaN rather than an extra flag.

use crate::limits::{ROBOTS, WORLD_LANES};
use crate::ppl::CallRecord;
use iceoryx2::prelude::ZeroCopySend;

/// Poses one [`PoseSample`] holds: every robot of every lane of the
/// largest batch a scenario allows.
pub const MAX_POSES: usize = ROBOTS.max * WORLD_LANES;

/// One expert call, as [`CallRecord`] reports it.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("swarm_ppl::telemetry::CallSample/v1")]
pub struct CallSample {
    /// Expert call number (1-based).
    pub call: u64,
    /// True return of the policy shown.
    pub true_return: f64,
    /// Best true return shown so far.
    pub best_so_far: f64,
    /// α_t after this call; NaN for algorithms without α.
    pub alpha: f64,
    /// σ of the ES after this call.
    pub sigma: f64,
    /// States in the robots' tables (summed over robots).
    pub bvr_states: u64,
    /// Pairs in (P) after the refit.
    pub pairs: u64,
    /// Objective of (P) after the refit; NaN when there is no refit.
    pub fit_objective: f64,
    /// Robot-steps simulated since the run began.
    pub robot_steps: u64,
    /// Seconds since the run began.
    pub wall_seconds: f64,
    /// Expert calls the run is to make.
    pub queries: u32,
    /// 1 when the refit stopped at its pass limit, else 0.
    pub fit_at_pass_limit: u32,
}

impl CallSample {
    /// The sample of `record` in a run of `queries` expert calls.
    pub fn new(record: &CallRecord, queries: usize) -> Self {
        CallSample {
            call: record.call as u64,
            true_return: record.true_return,
            best_so_far: record.best_so_far,
            alpha: record.alpha.unwrap_or(f64::NAN),
            sigma: record.sigma,
            bvr_states: record.bvr_states,
            pairs: record.pairs as u64,
            fit_objective: record.fit_objective.unwrap_or(f64::NAN),
            robot_steps: record.robot_steps,
            wall_seconds: record.wall_seconds,
            queries: u32::try_from(queries).unwrap_or(u32::MAX),
            fit_at_pass_limit: u32::from(record.fit_at_pass_limit),
        }
    }
}

/// One robot's pose: position in cm, heading in radians.
#[derive(Debug, Clone, Copy, PartialEq, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("swarm_ppl::telemetry::Pose/v1")]
pub struct Pose {
    /// x, cm.
    pub x: f32,
    /// y, cm.
    pub y: f32,
    /// Heading, rad.
    pub heading: f32,
}

/// The poses of every robot of the lanes of the current batch at one world
/// step: `poses[lane * robots + robot]` for the first `count` entries.
#[derive(Debug, Clone, Copy, ZeroCopySend)]
#[repr(C)]
#[type_name("swarm_ppl::telemetry::PoseSample/v1")]
pub struct PoseSample {
    /// Samples published before this one in the run (gaps = samples lost).
    pub seq: u64,
    /// The expert call being prepared (calls made so far + 1).
    pub call: u32,
    /// World step within the episode.
    pub step: u32,
    /// Robots per lane.
    pub robots: u32,
    /// Lanes of the batch.
    pub lanes: u32,
    /// Poses filled: `robots * lanes`, at most [`MAX_POSES`].
    pub count: u32,
    /// Keeps `poses` at offset 32; always 0.
    pub reserved: u32,
    /// The poses, lane-major.
    pub poses: [Pose; MAX_POSES],
}

impl PoseSample {
    /// An empty sample (all zeros).
    pub const fn zeroed() -> Self {
        PoseSample {
            seq: 0,
            call: 0,
            step: 0,
            robots: 0,
            lanes: 0,
            count: 0,
            reserved: 0,
            poses: [Pose {
                x: 0.0,
                y: 0.0,
                heading: 0.0,
            }; MAX_POSES],
        }
    }

    /// The poses filled, after bounding `count` by the capacity.
    pub fn filled(&self) -> &[Pose] {
        &self.poses[..(self.count as usize).min(MAX_POSES)]
    }
}

/// What a [`RunEvent`] reports; numbered from 1 in declaration order on
/// the wire (add kinds at the end only).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum EventKind {
    /// The run began (its services exist).
    Started = 1,
    /// The two initial policies were shown (PPL variants).
    InitDone,
    /// An expert call was made (its [`CallSample`] is published).
    CallShown,
    /// The run finished normally (`summary.json` is written).
    Finished,
    /// The run ended with an error (see its log).
    Failed,
}

impl EventKind {
    /// The kind of a [`RunEvent::kind`] value, if it is one.
    pub fn from_u32(v: u32) -> Option<Self> {
        Self::ALL.into_iter().find(|k| *k as u32 == v)
    }

    /// Every kind (the numbers are the enum's discriminants, written once).
    pub const ALL: [EventKind; 5] = [
        EventKind::Started,
        EventKind::InitDone,
        EventKind::CallShown,
        EventKind::Finished,
        EventKind::Failed,
    ];

    /// Whether the run is over after this event.
    pub fn is_final(self) -> bool {
        matches!(self, EventKind::Finished | EventKind::Failed)
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Started => "started",
            EventKind::InitDone => "init done",
            EventKind::CallShown => "call shown",
            EventKind::Finished => "finished",
            EventKind::Failed => "failed",
        }
    }
}

/// A run event, with what a viewer needs to frame the run.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("swarm_ppl::telemetry::RunEvent/v2")]
pub struct RunEvent {
    /// An [`EventKind`] as u32.
    pub kind: u32,
    /// Robots per lane.
    pub robots: u32,
    /// Expert calls made so far.
    pub calls: u64,
    /// Expert calls the run is to make.
    pub queries: u64,
    /// Seconds since the run began.
    pub wall_seconds: f64,
    /// Best true return shown so far (NaN before the first call).
    pub best_so_far: f64,
    /// Width of the arena, cm (robots move in [0, width] × [0, height]).
    pub arena_width: f64,
    /// Lanes of the world (candidates demonstrated side by side).
    pub lanes: u32,
    /// Keeps `arena_height` aligned; always 0.
    pub reserved: u32,
    /// Height of the arena, cm (v2: arenas became rectangles; v1 had one
    /// side, `arena_size`, where `arena_width` is).
    pub arena_height: f64,
}

#[cfg(test)]
mod tests;
