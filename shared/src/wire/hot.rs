//! Hot-path messages: one per agent per world step (per lane group), fixed
//! layout, written straight into shared memory (DESIGN §10).
//!
//! The type names carry the protocol version, so iceoryx2 itself refuses to
//! connect ports of two different layouts.

use super::MAX_LANES;
use crate::{Error, Result};
use iceoryx2::prelude::ZeroCopySend;

/// IR readings per robot and step (DESIGN §1): the robot's input, so also
/// the policy net's (`policy::SENSORS` is this constant).
pub const SENSORS: usize = 8;
/// Motor outputs per robot and step: o₁ (translation), o₂ (rotation).
pub const MOTORS: usize = 2;

/// [`SensorBatch::flags`]: the orchestrator blocks on its wake-up Event
/// for this reply (its wait policy observed load and moved to
/// [`crate::wire::wait::PollMode::Block`]), so the agent notifies it after
/// the motor batch; otherwise hot replies are not notified.
pub const WAKE_ME: u32 = 1;

/// Both batches, declared once: the same 32-byte header (the fields the
/// wire pins by name and offset) followed by one lane-major array; they
/// differ only in that array's name and width per lane, the accessor's name
/// and the iceoryx2 type name.
macro_rules! hot_batch {
    (
        $(#[$meta:meta])*
        $batch:ident, $type_name:literal,
        $values:ident: $width:expr, $values_doc:literal,
        $accessor:ident, $what:literal, $accessor_doc:literal
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, ZeroCopySend)]
        #[repr(C)]
        #[type_name($type_name)]
        pub struct $batch {
            /// Request sequence number (shared with control requests); a
            /// motor batch echoes the one of the sensor batch it answers.
            pub seq: u64,
            /// Agent index: the addressee of a sensor batch, the sender of a
            /// motor batch.
            pub agent: u32,
            /// Incarnation of that agent.
            pub incarnation: u32,
            /// World step.
            pub step: u32,
            /// Lane group (pipelining); 0 when all lanes form one group.
            pub group: u32,
            /// Lanes carried; lane l's values at `[l*width..(l+1)*width]`.
            pub lanes: u32,
            /// [`WAKE_ME`] or 0 (also keeps the array 8-aligned).
            pub flags: u32,
            #[doc = $values_doc]
            pub $values: [f64; MAX_LANES * $width],
        }

        impl $batch {
            /// An empty batch (all zeros).
            pub const fn zeroed() -> Self {
                $batch {
                    seq: 0,
                    agent: 0,
                    incarnation: 0,
                    step: 0,
                    group: 0,
                    lanes: 0,
                    flags: 0,
                    $values: [0.0; MAX_LANES * $width],
                }
            }

            #[doc = $accessor_doc]
            pub fn $accessor(&self) -> Result<&[f64]> {
                Ok(&self.$values[..checked_lanes(self.lanes, $what)? * $width])
            }
        }

        impl Default for $batch {
            fn default() -> Self {
                Self::zeroed()
            }
        }
    };
}

hot_batch!(
    /// Sensors of every lane of one agent for one step (orchestrator → agent).
    SensorBatch,
    "swarm_ppl::wire::SensorBatch/v5",
    sensors: SENSORS,
    "The IR readings, lane-major (8 per lane).",
    readings,
    "sensor batch",
    "The readings of the lanes carried, after checking `lanes`."
);
hot_batch!(
    /// Motors of every lane of one agent for one step (agent → orchestrator);
    /// its `flags` are always 0 (none defined yet).
    MotorBatch,
    "swarm_ppl::wire::MotorBatch/v5",
    motors: MOTORS,
    "The two outputs per lane, lane-major.",
    outputs,
    "motor batch",
    "The outputs of the lanes carried, after checking `lanes`."
);

fn checked_lanes(lanes: u32, what: &str) -> Result<usize> {
    let lanes = lanes as usize;
    if lanes > MAX_LANES {
        return Err(Error::protocol(format!(
            "malformed {what}: {lanes} lanes, at most {MAX_LANES} fit"
        )));
    }
    Ok(lanes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_have_no_hidden_padding() {
        assert_eq!(
            std::mem::size_of::<SensorBatch>(),
            32 + 8 * MAX_LANES * SENSORS
        );
        assert_eq!(
            std::mem::size_of::<MotorBatch>(),
            32 + 8 * MAX_LANES * MOTORS
        );
    }

    #[test]
    fn lane_counts_are_checked() {
        let mut b = SensorBatch::zeroed();
        b.lanes = 3;
        assert_eq!(b.readings().unwrap().len(), 24);
        b.lanes = MAX_LANES as u32 + 1;
        assert!(b.readings().is_err());
        let mut m = MotorBatch::zeroed();
        m.lanes = u32::MAX;
        assert!(m.outputs().is_err());
    }
}
