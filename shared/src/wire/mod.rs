//! Messages between the orchestrator and the robot agents, by direction.
