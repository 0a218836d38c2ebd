//! The order in which an agent accepts lane groups (DESIGN §10 pipelining).
//!
//! The orchestrator may split an episode batch's lanes into consecutive
//! groups and send each group of a step as its own sensor batch. An agent
//! must see its lanes in lane order and the steps in order, so that its
//! state table grows as in the single-thread loop; [`GroupCursor`] checks
//! that each batch is the one that comes next, and says which lanes it
//! carries. The agent needs no other knowledge of groups.

use swarm_ppl_shared::{Error, Result};

/// Where an agent is within the current episode batch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GroupCursor {
    /// The step being served, once a batch of this episode arrived.
    step: Option<u32>,
    /// The group expected next within that step.
    next_group: u32,
    /// The first lane of that group.
    next_lane: usize,
}

impl GroupCursor {
    /// A new episode batch starts.
    pub fn begin(&mut self) {
        *self = GroupCursor::default();
    }

    /// Accept a batch of `step`, group `group`, carrying `lanes` lanes of
    /// a batch of `active`; the first lane it carries. A batch out of
    /// order is a protocol error naming what was expected.
    pub fn next(&mut self, step: u32, group: u32, lanes: usize, active: usize) -> Result<usize> {
        let expected = match self.step {
            None => (None, 0),
            Some(s) if self.next_lane == active => (s.checked_add(1), 0),
            Some(s) => (Some(s), self.next_group),
        };
        let step_ok = expected.0.is_none_or(|s| s == step);
        let first = if expected.1 == 0 { 0 } else { self.next_lane };
        if !step_ok || group != expected.1 || first + lanes > active {
            let want = match expected.0 {
                Some(s) => format!("step {s} group {}", expected.1),
                None => "group 0 of the first step".to_string(),
            };
            return Err(Error::protocol(format!(
                "sensor batch of step {step} group {group} ({lanes} lanes) arrived, {want} was expected \
                 (the episode batch has {active} lanes)"
            )));
        }
        self.step = Some(step);
        self.next_group = group + 1;
        self.next_lane = first + lanes;
        Ok(first)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_come_in_lane_order_and_steps_in_order() {
        let mut c = GroupCursor::default();
        assert_eq!(c.next(0, 0, 4, 7).unwrap(), 0);
        assert_eq!(c.next(0, 1, 3, 7).unwrap(), 4);
        assert_eq!(c.next(1, 0, 4, 7).unwrap(), 0);
        // Group 0 again before group 1 of step 1.
        assert!(c.next(2, 0, 4, 7).is_err());
        let mut c = GroupCursor::default();
        c.next(5, 0, 7, 7).unwrap();
        assert!(c.next(5, 0, 7, 7).is_err(), "a step repeated");
        assert!(c.next(7, 0, 7, 7).is_err(), "a step skipped");
        assert_eq!(c.next(6, 0, 7, 7).unwrap(), 0);
        let mut c = GroupCursor::default();
        assert!(c.next(0, 1, 3, 7).is_err(), "group 1 first");
        c.begin();
        c.next(0, 0, 4, 7).unwrap();
        assert!(c.next(0, 1, 4, 7).is_err(), "more lanes than the batch");
        c.begin();
        assert_eq!(c.next(0, 0, 4, 7).unwrap(), 0);
    }
}
