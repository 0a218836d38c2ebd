//! A message layout cannot change without a protocol version bump.
//!
//! For the current `PROTOCOL_VERSION` this test builds the framed encoding
//! of one fixed value per control message (each direction, every variant)
//! and the size, alignment, field offsets and iceoryx2 type name of each
//! hot-path batch, and compares them with `tests/golden/wire-vN.txt`.
//! A change of any message fails here; the fix is to bump
//! `PROTOCOL_VERSION` (`shared/src/wire/mod.rs`) and record the new
//! version's file with
//! `SWARM_PPL_BLESS=1 cargo test --release -p swarm-ppl-shared --test wire_layout`.
//! Blessing never overwrites an existing version's file: a layout once
//! released under a version stays that version's.

use std::fmt::Write as _;
use std::mem::{align_of, offset_of, size_of};
use std::path::PathBuf;
use std::time::Duration;
use swarm_ppl_shared::wire::hot::{MotorBatch, SensorBatch, MOTORS, SENSORS};
use swarm_ppl_shared::wire::to_agent::{AgentConfig, LaneStart, ToAgent};
use swarm_ppl_shared::wire::to_orchestrator::{
    AgentScores, AgentSnapshot, FailureKind, MuEntries, ToOrchestrator,
};
use swarm_ppl_shared::wire::wait::{PollMode, WaitPolicy};
use swarm_ppl_shared::wire::{encode_frame, Envelope, MAX_LANES, PROTOCOL_VERSION};

fn golden_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("wire-v{PROTOCOL_VERSION}.txt"))
}

/// One value of every request, each field set to something recognizable.
fn requests() -> Vec<ToAgent> {
    vec![
        ToAgent::Configure {
            config: AgentConfig {
                epsilon: 0.45,
                horizon: 1000,
                knn: 5,
            },
            wait: WaitPolicy {
                poll: PollMode::Yield,
                busy_budget: Duration::from_millis(20),
                idle_budget: Duration::from_millis(1),
                park_slice: Duration::from_micros(250),
                spin_before_yield: Duration::from_micros(30),
                always_notify: true,
                observe: true,
            },
        },
        ToAgent::Begin {
            lanes: vec![
                LaneStart {
                    id: 7,
                    theta: vec![0.5, -1.25],
                },
                LaneStart {
                    id: 8,
                    theta: vec![],
                },
            ],
        },
        ToAgent::End,
        ToAgent::Archive { id: 300 },
        ToAgent::DiscardPending,
        ToAgent::SetWeights {
            weights: vec![1.0, -0.0, 2.5e-3],
        },
        ToAgent::Checkpoint,
        ToAgent::Restore {
            snapshot: Box::new(AgentSnapshot {
                state: vec![1, 2, 3, 255],
            }),
        },
        ToAgent::Stop,
        ToAgent::SetExtra {
            vectors: vec![vec![0.5, -1.0], vec![]],
        },
    ]
}

/// One value of every agent message.
fn replies() -> Vec<ToOrchestrator> {
    vec![
        ToOrchestrator::Register {
            version: PROTOCOL_VERSION,
            agent: 3,
            pid: 4242,
        },
        ToOrchestrator::Ready,
        ToOrchestrator::Ack,
        ToOrchestrator::Scores {
            scores: vec![AgentScores {
                j: 1.5,
                extra: vec![0.5],
                sq_norm: 0.625,
                e_min: f64::INFINITY,
                e_knn: 0.25,
                entropy: 2.0,
                states: 17,
            }],
        },
        ToOrchestrator::Archived {
            mu: MuEntries {
                entries: vec![(0, 0.75), (9, 0.25)],
            },
        },
        ToOrchestrator::Snapshot {
            snapshot: Box::new(AgentSnapshot {
                state: vec![9, 8, 7],
            }),
        },
        ToOrchestrator::Parked,
        ToOrchestrator::Heartbeat,
        ToOrchestrator::Failed {
            kind: FailureKind::Input,
            message: "no".into(),
        },
    ]
}

fn frame_hex<T: serde::Serialize>(body: T) -> String {
    let envelope = Envelope {
        agent: 2,
        incarnation: 1,
        seq: 1 << 40,
        body,
    };
    let mut bytes = Vec::new();
    encode_frame(&envelope, &mut bytes).unwrap();
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// `name=offset` of each field, in declaration order.
macro_rules! offsets {
    ($t:ty: $($field:ident),*) => {
        [$(format!("{}@{}", stringify!($field), offset_of!($t, $field))),*].join(" ")
    };
}

fn type_name<T: iceoryx2::prelude::ZeroCopySend>() -> &'static str {
    // SAFETY: reads the name the derive attached; no layout is relied on.
    unsafe { <T as iceoryx2::prelude::ZeroCopySend>::type_name() }
}

fn layout() -> String {
    let mut out = format!(
        "# wire protocol v{PROTOCOL_VERSION}: framed encodings (hex) and hot-batch layouts\n\
         limits max_lanes={MAX_LANES} sensors={SENSORS} motors={MOTORS}\n"
    );
    for r in requests() {
        writeln!(out, "to_agent/{} {}", r.name(), frame_hex(&r)).unwrap();
    }
    for r in replies() {
        writeln!(out, "to_orchestrator/{} {}", r.name(), frame_hex(&r)).unwrap();
    }
    writeln!(
        out,
        "hot/SensorBatch {} size={} align={} {}",
        type_name::<SensorBatch>(),
        size_of::<SensorBatch>(),
        align_of::<SensorBatch>(),
        offsets!(SensorBatch: seq, agent, incarnation, step, group, lanes, flags, sensors)
    )
    .unwrap();
    writeln!(
        out,
        "hot/MotorBatch {} size={} align={} {}",
        type_name::<MotorBatch>(),
        size_of::<MotorBatch>(),
        align_of::<MotorBatch>(),
        offsets!(MotorBatch: seq, agent, incarnation, step, group, lanes, flags, motors)
    )
    .unwrap();
    out
}

#[test]
fn every_message_layout_is_pinned_for_its_protocol_version() {
    let produced = layout();
    let path = golden_file();
    match std::fs::read_to_string(&path) {
        Ok(want) if want == produced => {}
        Ok(want) => {
            let changed: Vec<&str> = produced
                .lines()
                .filter(|l| !want.lines().any(|w| w == *l))
                .map(|l| l.split(' ').next().unwrap_or(l))
                .collect();
            panic!(
                "the wire layout changed under protocol version {PROTOCOL_VERSION} \
                 ({}): bump PROTOCOL_VERSION in shared/src/wire/mod.rs, then record \
                 the new version with SWARM_PPL_BLESS=1 (an existing version's file \
                 is never overwritten)",
                changed.join(", ")
            );
        }
        Err(_) if std::env::var_os("SWARM_PPL_BLESS").is_some() => {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &produced).unwrap();
        }
        Err(e) => panic!(
            "{}: {e}: no layout recorded for protocol version {PROTOCOL_VERSION}; \
             record it with SWARM_PPL_BLESS=1",
            path.display()
        ),
    }
}

#[test]
fn hot_batch_type_names_carry_the_protocol_version() {
    // iceoryx2 refuses to connect ports whose type names differ, so a
    // layout change with a bump also keeps old and new peers apart.
    let suffix = format!("/v{PROTOCOL_VERSION}");
    assert!(type_name::<SensorBatch>().ends_with(&suffix));
    assert!(type_name::<MotorBatch>().ends_with(&suffix));
}

/// Position of a request in [`requests`]; exhaustive, so a new variant
/// does not compile until it has a fixture (and so a golden line).
fn request_slot(r: &ToAgent) -> usize {
    match r {
        ToAgent::Configure { .. } => 0,
        ToAgent::Begin { .. } => 1,
        ToAgent::End => 2,
        ToAgent::Archive { .. } => 3,
        ToAgent::DiscardPending => 4,
        ToAgent::SetWeights { .. } => 5,
        ToAgent::Checkpoint => 6,
        ToAgent::Restore { .. } => 7,
        ToAgent::Stop => 8,
        ToAgent::SetExtra { .. } => 9,
    }
}

/// Position of an agent message in [`replies`]; exhaustive as above.
fn reply_slot(r: &ToOrchestrator) -> usize {
    match r {
        ToOrchestrator::Register { .. } => 0,
        ToOrchestrator::Ready => 1,
        ToOrchestrator::Ack => 2,
        ToOrchestrator::Scores { .. } => 3,
        ToOrchestrator::Archived { .. } => 4,
        ToOrchestrator::Snapshot { .. } => 5,
        ToOrchestrator::Parked => 6,
        ToOrchestrator::Heartbeat => 7,
        ToOrchestrator::Failed { .. } => 8,
    }
}

#[test]
fn every_variant_is_in_the_fixture() {
    let slots: Vec<usize> = requests().iter().map(request_slot).collect();
    assert_eq!(slots, (0..10).collect::<Vec<_>>());
    let slots: Vec<usize> = replies().iter().map(reply_slot).collect();
    assert_eq!(slots, (0..9).collect::<Vec<_>>());
}
