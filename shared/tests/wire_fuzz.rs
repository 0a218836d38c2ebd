//! Every decode path of the wire on arbitrary and on damaged input (issue
//! 16, item 6): control frames both ways, the hot batches' lane counts, and
//! the state table inside an agent's snapshot never panic; what they refuse
//! is an `ErrorKind::Protocol` error saying what was malformed.
//!
//! A coverage-guided fuzzer would search further; it needs a nightly
//! toolchain (not installed here). With one, a target calling
//! `decode_frame::<ToAgent>` and `decode_frame::<ToOrchestrator>` on the
//! fuzzer's bytes runs with
//! `cargo +nightly fuzz run decode_frame -- -max_total_time=60`
//! (docs/RELIABILITY.md, section 6).

use proptest::prelude::*;
use swarm_ppl_shared::bvr::StateTable;
use swarm_ppl_shared::codec;
use swarm_ppl_shared::wire::hot::{MotorBatch, SensorBatch};
use swarm_ppl_shared::wire::to_agent::{AgentConfig, LaneStart, ToAgent};
use swarm_ppl_shared::wire::to_orchestrator::{AgentSnapshot, ToOrchestrator};
use swarm_ppl_shared::wire::{
    decode_frame, encode_frame, Envelope, FRAME_HEADER_LEN, FRAME_MAGIC, MAX_LANES,
    PROTOCOL_VERSION,
};
use swarm_ppl_shared::ErrorKind;

/// A decode result is a value or a clear protocol error, never a panic.
fn clear<T>(r: swarm_ppl_shared::Result<T>) -> Result<(), TestCaseError> {
    if let Err(e) = r {
        prop_assert_eq!(e.kind(), ErrorKind::Protocol, "{}", e);
        prop_assert!(!e.message().is_empty());
        prop_assert!(
            e.message().contains("malformed") || e.message().contains("version"),
            "says what was wrong: {}",
            e
        );
    }
    Ok(())
}

/// Some valid requests, to damage.
fn requests() -> Vec<ToAgent> {
    vec![
        ToAgent::Configure {
            config: AgentConfig {
                epsilon: 0.45,
                horizon: 2000,
                knn: 5,
            },
            wait: swarm_ppl_shared::wire::wait::WaitPolicy::adaptive(3, 2),
        },
        ToAgent::Begin {
            lanes: vec![
                LaneStart {
                    id: 7,
                    theta: vec![0.25; 112],
                };
                3
            ],
        },
        ToAgent::Archive { id: 99 },
        ToAgent::SetWeights {
            weights: vec![1.0, -2.0, 3.5],
        },
        ToAgent::SetExtra {
            vectors: vec![vec![1.0, -2.0], vec![3.5]],
        },
        ToAgent::Restore {
            snapshot: Box::new(AgentSnapshot {
                state: vec![1, 2, 3, 4],
            }),
        },
        ToAgent::End,
    ]
}

/// Some valid replies, to damage.
fn replies() -> Vec<ToOrchestrator> {
    vec![
        ToOrchestrator::Ack,
        ToOrchestrator::Snapshot {
            snapshot: Box::new(AgentSnapshot { state: vec![9; 40] }),
        },
        ToOrchestrator::Failed {
            kind: swarm_ppl_shared::wire::to_orchestrator::FailureKind::Input,
            message: "no".into(),
        },
    ]
}

fn framed<T: serde::Serialize>(body: T) -> Vec<u8> {
    let mut out = Vec::new();
    let env = Envelope {
        agent: 1,
        incarnation: 0,
        seq: 5,
        body,
    };
    encode_frame(&env, &mut out).unwrap();
    out
}

/// How a valid frame is damaged.
#[derive(Debug, Clone)]
enum Damage {
    Truncate(usize),
    Flip(usize, u8),
    Append(Vec<u8>),
    /// Overwrite 8 bytes of the body (a length prefix, say) with `u64::MAX`-ish.
    Huge(usize),
}

fn damage() -> impl Strategy<Value = Damage> {
    prop_oneof![
        any::<usize>().prop_map(Damage::Truncate),
        (any::<usize>(), 1u8..=255).prop_map(|(i, x)| Damage::Flip(i, x)),
        prop::collection::vec(any::<u8>(), 1..16).prop_map(Damage::Append),
        any::<usize>().prop_map(Damage::Huge),
    ]
}

fn apply(mut bytes: Vec<u8>, d: &Damage) -> Vec<u8> {
    match *d {
        Damage::Truncate(n) => bytes.truncate(n % (bytes.len() + 1)),
        Damage::Flip(i, x) => {
            let i = i % bytes.len();
            bytes[i] ^= x;
        }
        Damage::Append(ref tail) => bytes.extend_from_slice(tail),
        Damage::Huge(i) => {
            let body = bytes.len() - FRAME_HEADER_LEN;
            let at = FRAME_HEADER_LEN + i % body.max(1);
            for b in bytes.iter_mut().skip(at).take(8) {
                *b = 0xfe;
            }
        }
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn arbitrary_bytes_decode_to_a_clear_error(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
        clear(decode_frame::<ToAgent>(&bytes, "request"))?;
        clear(decode_frame::<ToOrchestrator>(&bytes, "reply"))?;
    }

    #[test]
    fn arbitrary_bodies_behind_a_valid_header_decode_to_a_clear_error(
        body in prop::collection::vec(any::<u8>(), 0..256),
    ) {
        let mut bytes = FRAME_MAGIC.to_vec();
        bytes.extend_from_slice(&PROTOCOL_VERSION.to_le_bytes());
        bytes.extend_from_slice(&body);
        clear(decode_frame::<ToAgent>(&bytes, "request"))?;
        clear(decode_frame::<ToOrchestrator>(&bytes, "reply"))?;
    }

    #[test]
    fn damaged_requests_and_replies_decode_to_a_clear_error(
        which in any::<prop::sample::Index>(),
        d in damage(),
    ) {
        let reqs = requests();
        let req = &reqs[which.index(reqs.len())];
        let bytes = apply(framed(req.clone()), &d);
        clear(decode_frame::<ToAgent>(&bytes, "request"))?;
        let reps = replies();
        let rep = &reps[which.index(reps.len())];
        let bytes = apply(framed(rep.clone()), &d);
        clear(decode_frame::<ToOrchestrator>(&bytes, "reply"))?;
    }

    #[test]
    fn any_lane_count_in_a_hot_batch_is_checked(lanes in any::<u32>(), group in any::<u32>()) {
        let mut s = SensorBatch::zeroed();
        s.lanes = lanes;
        s.group = group;
        let mut m = MotorBatch::zeroed();
        m.lanes = lanes;
        match (s.readings(), m.outputs()) {
            (Ok(r), Ok(o)) => {
                prop_assert!(lanes as usize <= MAX_LANES);
                prop_assert_eq!(r.len(), lanes as usize * 8);
                prop_assert_eq!(o.len(), lanes as usize * 2);
            }
            (r, o) => {
                prop_assert!(lanes as usize > MAX_LANES);
                clear(r)?;
                clear(o)?;
            }
        }
    }

    #[test]
    fn arbitrary_snapshot_tables_decode_to_a_clear_error(
        bytes in prop::collection::vec(any::<u8>(), 0..128),
    ) {
        // The state table is what a `Restore` carries; its checks (dimension,
        // ε, whole states) must hold on any bytes.
        let r = codec::decode::<StateTable>(&bytes, "agent snapshot");
        if let Err(e) = r {
            prop_assert_eq!(e.kind(), ErrorKind::Protocol, "{}", e);
        }
    }
}
