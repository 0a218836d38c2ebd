//! Messages between the orchestrator and the robot agents, by direction.
//!
//! Two kinds of traffic (DESIGN §10):
//! - the **hot path**, one fixed-layout message per agent per world step
//!   carrying all its lanes ([`hot::SensorBatch`] down, [`hot::MotorBatch`]
//!   up), `#[repr(C)]` so it sits in shared memory as is;
//! - **control** messages of variable size ([`to_agent::ToAgent`],
//!   [`to_orchestrator::ToOrchestrator`]), each wrapped in an [`Envelope`]
//!   and framed by [`encode_frame`] / [`decode_frame`]: a magic number and
//!   the [`PROTOCOL_VERSION`] before the [`crate::codec`] bytes, so a
//!   peer of another version is named as such instead of failing to decode.
//!
//! [`wait`] holds the wait policy both sides use; [`ipc`] names the
//! iceoryx2 services.
//!
//! The wire is plain data: it imports no algorithm module (`agent`, `ppl`,
//! `bvr`, `policy`, `rank`, …), only the codec and the error type, so both
//! sides depend on it and it depends on neither (checked by
//! `shared/tests/wire_layout.rs`). Applying a request to an agent is the
//! agent's business (`robot_agent::handle`).

pub mod hot;
pub mod ipc;
pub mod to_agent;
pub mod to_orchestrator;
pub mod wait;

use crate::{codec, Error, Result};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// Version of the wire protocol. Bump it whenever a message changes; the
/// orchestrator refuses agents of another version at registration.
/// `shared/tests/wire_layout.rs` pins every message's encoding and every hot
/// batch's layout per version, so a change without a bump fails there.
/// What each version changed: docs/TRANSPORT.md, "Protocol versions".
pub const PROTOCOL_VERSION: u32 = 5;

/// Most lanes one hot-path message carries (the payload is fixed-size);
/// the bound lives in [`crate::limits::WIRE_LANES`].
pub const MAX_LANES: usize = crate::limits::WIRE_LANES;

/// First four bytes of every control frame: "SWPL".
pub const FRAME_MAGIC: [u8; 4] = *b"SWPL";

/// Bytes before the encoded envelope: magic and version.
pub const FRAME_HEADER_LEN: usize = 8;

/// A control message with its routing: which agent, which incarnation of
/// it (a respawned agent gets the next one), and the request it answers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Envelope<T> {
    /// Index of the agent (the robot) it comes from or goes to.
    pub agent: u32,
    /// Incarnation of that agent: 0 for the first process, +1 per respawn.
    pub incarnation: u32,
    /// Sequence number of the request (orchestrator → agent), or of the
    /// request answered (agent → orchestrator).
    pub seq: u64,
    /// The message.
    pub body: T,
}

/// Frame `envelope` into `out` (cleared first): magic, version, body.
pub fn encode_frame<T: Serialize>(envelope: &Envelope<T>, out: &mut Vec<u8>) -> Result<()> {
    out.clear();
    out.extend_from_slice(&FRAME_MAGIC);
    out.extend_from_slice(&PROTOCOL_VERSION.to_le_bytes());
    codec::encode_into(envelope, out)
}

/// The protocol version a frame claims, if it has a valid header.
pub fn frame_version(bytes: &[u8]) -> Option<u32> {
    if bytes.len() < FRAME_HEADER_LEN || bytes[..4] != FRAME_MAGIC {
        return None;
    }
    Some(u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]))
}

/// Decode a frame of this protocol version; `what` names it in errors.
pub fn decode_frame<T: DeserializeOwned>(bytes: &[u8], what: &str) -> Result<Envelope<T>> {
    match frame_version(bytes) {
        None => Err(Error::protocol(format!(
            "malformed {what}: {} bytes without the swarm-ppl frame header",
            bytes.len()
        ))),
        Some(v) if v != PROTOCOL_VERSION => Err(Error::protocol(format!(
            "{what} speaks wire protocol version {v}, this build speaks {PROTOCOL_VERSION}"
        ))
        .with_hint("build robot-agent and swarm-ppl from the same source")),
        Some(_) => codec::decode(&bytes[FRAME_HEADER_LEN..], what),
    }
}

#[cfg(test)]
mod tests;
