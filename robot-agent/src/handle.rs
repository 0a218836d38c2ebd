//! The agent's side of the protocol: apply one request to an
//! [`AgentCore`] and produce its reply. The `robot-agent` process and the
//! orchestrator's in-process agent threads both serve through this, so they
//! share every check and give the numbers of the single-thread loop.

use crate::core::{AgentConfig, AgentCore, AgentState};
use crate::groups::GroupCursor;
use swarm_ppl_shared::demonstrator::CandidateId;
use swarm_ppl_shared::policy::MOTORS;
use swarm_ppl_shared::wire::hot::{MotorBatch, SensorBatch};
use swarm_ppl_shared::wire::to_agent::ToAgent;
use swarm_ppl_shared::wire::to_orchestrator::{MuEntries, ToOrchestrator};
use swarm_ppl_shared::wire::MAX_LANES;
use swarm_ppl_shared::{Error, Result};

/// One agent's learner behind the protocol.
#[derive(Debug, Clone)]
pub struct AgentServer {
    core: AgentCore,
    cursor: GroupCursor,
}

impl AgentServer {
    /// A fresh agent.
    pub fn new(config: AgentConfig) -> Self {
        AgentServer {
            core: AgentCore::new(config),
            cursor: GroupCursor::default(),
        }
    }

    /// The learner, for inspection.
    pub fn core(&self) -> &AgentCore {
        &self.core
    }

    /// Apply a control request; its reply.
    pub fn handle(&mut self, request: ToAgent) -> Result<ToOrchestrator> {
        match request {
            ToAgent::Configure { .. } => Err(Error::protocol(
                "configure sent twice: an agent is configured once, right after it registers",
            )),
            ToAgent::Begin { lanes } => {
                if lanes.len() > MAX_LANES {
                    return Err(Error::input(format!(
                        "an episode batch of {} lanes; the wire carries at most {MAX_LANES}",
                        lanes.len()
                    )));
                }
                let refs: Vec<(CandidateId, &[f64])> =
                    lanes.iter().map(|l| (l.id, l.theta.as_slice())).collect();
                self.core.begin(&refs)?;
                self.cursor.begin();
                Ok(ToOrchestrator::Ack)
            }
            ToAgent::End => Ok(ToOrchestrator::Scores {
                scores: self.core.end(),
            }),
            ToAgent::Archive { id } => Ok(ToOrchestrator::Archived {
                mu: MuEntries {
                    entries: self.core.archive(id)?.entries,
                },
            }),
            ToAgent::DiscardPending => {
                self.core.discard_pending();
                Ok(ToOrchestrator::Ack)
            }
            ToAgent::SetWeights { weights } => {
                self.core.set_weights(weights);
                Ok(ToOrchestrator::Ack)
            }
            ToAgent::SetExtra { vectors } => {
                self.core.set_extra(vectors);
                Ok(ToOrchestrator::Ack)
            }
            ToAgent::Checkpoint => Ok(ToOrchestrator::Snapshot {
                snapshot: Box::new(self.core.state().to_snapshot()?),
            }),
            ToAgent::Restore { snapshot } => {
                self.core.restore(AgentState::from_snapshot(&snapshot)?)?;
                Ok(ToOrchestrator::Ack)
            }
            ToAgent::Stop => Ok(ToOrchestrator::Ack),
        }
    }

    /// The reply half of one world step of one lane group: read `batch`,
    /// write the motors and the echoed header into `out`. Groups must come
    /// in lane order and steps in order ([`GroupCursor`]). Send `out`, then
    /// call [`AgentServer::settle`] to cluster the step while the
    /// orchestrator steps its physics (every later request settles it
    /// anyway).
    pub fn act(&mut self, batch: &SensorBatch, out: &mut MotorBatch) -> Result<()> {
        let readings = batch.readings()?;
        let lanes = batch.lanes as usize;
        let active = self.core.active_lanes();
        let first = self.cursor.next(batch.step, batch.group, lanes, active)?;
        self.core
            .respond_lanes(first, readings, &mut out.motors[..lanes * MOTORS]);
        out.seq = batch.seq;
        out.agent = batch.agent;
        out.incarnation = batch.incarnation;
        out.step = batch.step;
        out.group = batch.group;
        out.lanes = batch.lanes;
        out.flags = 0;
        Ok(())
    }

    /// The learning half of the last step: cluster it (see
    /// [`AgentCore::settle`]).
    pub fn settle(&mut self) {
        self.core.settle();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_ppl_shared::policy::{SENSORS, THETA_LEN};
    use swarm_ppl_shared::wire::to_agent::LaneStart;
    use swarm_ppl_shared::wire::wait::WaitPolicy;
    use swarm_ppl_shared::ErrorKind;

    fn config() -> AgentConfig {
        AgentConfig {
            epsilon: 0.45,
            horizon: 4,
            knn: 1,
        }
    }

    fn begin(lanes: usize) -> ToAgent {
        ToAgent::Begin {
            lanes: (0..lanes)
                .map(|l| LaneStart {
                    id: l as u64,
                    theta: vec![0.1 * l as f64; THETA_LEN],
                })
                .collect(),
        }
    }

    #[test]
    fn serves_like_the_core() {
        let mut server = AgentServer::new(config());
        let mut core = AgentCore::new(config());
        assert_eq!(server.handle(begin(2)).unwrap(), ToOrchestrator::Ack);
        let theta: Vec<Vec<f64>> = (0..2).map(|l| vec![0.1 * l as f64; THETA_LEN]).collect();
        core.begin(&[(0, &theta[0]), (1, &theta[1])]).unwrap();
        let mut batch = SensorBatch::zeroed();
        batch.lanes = 2;
        batch.seq = 7;
        let mut out = MotorBatch::zeroed();
        let mut expect = [0.0; 4];
        for step in 0..4u32 {
            for (i, s) in batch.sensors[..2 * SENSORS].iter_mut().enumerate() {
                *s = ((step as usize * 16 + i) % 5) as f64 / 5.0;
            }
            batch.step = step;
            server.act(&batch, &mut out).unwrap();
            core.act(&batch.sensors[..2 * SENSORS], &mut expect);
            assert_eq!(&out.motors[..4], &expect);
            assert_eq!((out.seq, out.step, out.lanes), (7, step, 2));
        }
        let scores = core.end();
        assert_eq!(
            server.handle(ToAgent::End).unwrap(),
            ToOrchestrator::Scores { scores }
        );
        let entries = core.archive(1).unwrap().entries;
        assert_eq!(
            server.handle(ToAgent::Archive { id: 1 }).unwrap(),
            ToOrchestrator::Archived {
                mu: MuEntries { entries }
            }
        );
        let ToOrchestrator::Snapshot { snapshot } = server.handle(ToAgent::Checkpoint).unwrap()
        else {
            panic!("checkpoint answered with something else");
        };
        let mut restored = AgentServer::new(config());
        restored.handle(ToAgent::Restore { snapshot }).unwrap();
        assert_eq!(restored.core().state(), core.state());
        // Pending candidates travel in the snapshot: lane 0's candidate,
        // ended but not archived, can still be archived after a restore.
        assert!(matches!(
            restored.handle(ToAgent::Archive { id: 0 }).unwrap(),
            ToOrchestrator::Archived { .. }
        ));
    }

    #[test]
    fn refuses_what_does_not_fit() {
        let mut server = AgentServer::new(config());
        let err = server.handle(begin(MAX_LANES + 1)).unwrap_err();
        assert_eq!(err.kind(), ErrorKind::Input);
        server.handle(begin(2)).unwrap();
        let mut batch = SensorBatch::zeroed();
        batch.lanes = 3;
        let mut out = MotorBatch::zeroed();
        assert_eq!(
            server.act(&batch, &mut out).unwrap_err().kind(),
            ErrorKind::Protocol
        );
        batch.lanes = 2;
        batch.group = 1;
        assert!(
            server.act(&batch, &mut out).is_err(),
            "group 1 before group 0"
        );
        assert!(server.handle(ToAgent::Archive { id: 99 }).is_err());
        let again = ToAgent::Configure {
            config: config(),
            wait: WaitPolicy::adaptive(1, 1),
        };
        assert!(server.handle(again).is_err());
    }

    #[test]
    fn a_snapshot_of_another_table_is_an_error_reply() {
        // Before: restored, then the next step tripped the state table's
        // assertion on the vector's length (the agent died).
        let mut server = AgentServer::new(config());
        let other = AgentState {
            table: swarm_ppl_shared::bvr::StateTable::new(3, 0.45),
            archive: Vec::new(),
            weights: Vec::new(),
            extra: Vec::new(),
            pending: Vec::new(),
        };
        let snapshot = Box::new(other.to_snapshot().unwrap());
        let err = server.handle(ToAgent::Restore { snapshot }).unwrap_err();
        assert_eq!(err.kind(), ErrorKind::Protocol);
        assert!(err.message().contains("3 components"), "{err}");
        // The agent still works.
        server.handle(begin(1)).unwrap();
    }

    #[test]
    fn settings_out_of_bounds_are_refused_by_check() {
        for epsilon in [0.0, -1.0, f64::NAN] {
            let bad = AgentConfig {
                epsilon,
                ..config()
            };
            let err = bad.check().unwrap_err();
            assert_eq!(err.kind(), ErrorKind::Input);
            assert!(err.message().contains("epsilon"), "{err}");
        }
        assert!(AgentConfig { knn: 0, ..config() }.check().is_err());
        config().check().unwrap();
    }
}
