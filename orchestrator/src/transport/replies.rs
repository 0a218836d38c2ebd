//! What the orchestrator makes of agents' replies, shared by the thread and
//! process transports: a reply of the wrong kind or a `Failed` becomes an
//! error naming the agent.

use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{AgentScores, CandidateId};
use swarm_ppl_shared::wire::to_agent::LaneStart;
use swarm_ppl_shared::wire::to_orchestrator::AgentSnapshot;
use swarm_ppl_shared::wire::to_orchestrator::ToOrchestrator;
use swarm_ppl_shared::wire::MAX_LANES;
use swarm_ppl_shared::{Error, ErrorKind, Result};

/// The lanes of a `begin`, as the wire carries them, after checking that
/// they fit in a hot-path message.
pub fn lane_starts(lanes: &[(CandidateId, &[f64])]) -> Result<Vec<LaneStart>> {
    if lanes.len() > MAX_LANES {
        return Err(Error::input(format!(
            "an episode batch of {} lanes; agents outside this process take at most {MAX_LANES}",
            lanes.len()
        ))
        .with_hint("split the candidates into batches of at most 16 lanes"));
    }
    Ok(lanes
        .iter()
        .map(|&(id, theta)| LaneStart {
            id,
            theta: theta.to_vec(),
        })
        .collect())
}

/// The error an agent reported for `request`.
pub fn agent_failure(agent: usize, request: &str, reply: ToOrchestrator) -> Error {
    match reply {
        ToOrchestrator::Failed { kind, message } => Error::new(
            ErrorKind::from(kind),
            format!("agent {agent} failed {request}: {message}"),
        ),
        other => Error::protocol(format!(
            "agent {agent} answered {request} with {}",
            other.name()
        )),
    }
}

/// An `Ack`, or the agent's error.
pub fn ack(agent: usize, request: &str, reply: ToOrchestrator) -> Result<()> {
    match reply {
        ToOrchestrator::Ack => Ok(()),
        other => Err(agent_failure(agent, request, other)),
    }
}

/// The scores of an `End`, checked against the number of lanes.
pub fn scores(agent: usize, lanes: usize, reply: ToOrchestrator) -> Result<Vec<AgentScores>> {
    match reply {
        ToOrchestrator::Scores { scores } if scores.len() == lanes => Ok(scores),
        ToOrchestrator::Scores { scores } => Err(Error::protocol(format!(
            "agent {agent} sent {} scores for {lanes} lanes",
            scores.len()
        ))),
        other => Err(agent_failure(agent, "end", other)),
    }
}

/// The μ of an `Archive`.
pub fn archived(agent: usize, reply: ToOrchestrator) -> Result<Mu> {
    match reply {
        ToOrchestrator::Archived { mu } => Ok(Mu {
            entries: mu.entries,
        }),
        other => Err(agent_failure(agent, "archive", other)),
    }
}

/// The snapshot of a `Checkpoint`.
pub fn snapshot(agent: usize, reply: ToOrchestrator) -> Result<AgentSnapshot> {
    match reply {
        ToOrchestrator::Snapshot { snapshot } => Ok(*snapshot),
        other => Err(agent_failure(agent, "checkpoint", other)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use swarm_ppl_shared::wire::to_orchestrator::FailureKind;

    #[test]
    fn failures_name_the_agent_and_keep_their_kind() {
        let err = ack(
            3,
            "archive",
            ToOrchestrator::Failed {
                kind: FailureKind::Input,
                message: "candidate 9 is not pending".into(),
            },
        )
        .unwrap_err();
        assert_eq!(err.kind(), ErrorKind::Input);
        assert!(err.message().contains("agent 3"), "{err}");
        let err = archived(1, ToOrchestrator::Ack).unwrap_err();
        assert_eq!(err.kind(), ErrorKind::Protocol);
        assert!(scores(0, 2, ToOrchestrator::Scores { scores: vec![] }).is_err());
    }

    #[test]
    fn too_many_lanes_are_refused() {
        let theta = [0.0; 3];
        let lanes: Vec<(CandidateId, &[f64])> = (0..17).map(|i| (i, &theta[..])).collect();
        assert_eq!(lane_starts(&lanes).unwrap_err().kind(), ErrorKind::Input);
        assert_eq!(lane_starts(&lanes[..16]).unwrap().len(), 16);
    }
}
