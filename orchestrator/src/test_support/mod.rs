//! The test rig, kept out of the product modules: used by the transport
//! tests (`tests/`), the criterion benches and the test orchestrator
//! binary, never by a `swarm-ppl` command.
//!
//! - [`synthetic`]: a fake lockstep world with feedback and a workload
//!   driver, for transport-level tests that need no physics;
//! - [`signals`]: SIGINT/SIGTERM routed to a flag that makes every agent
//!   wait fail at once (the test orchestrator's teardown).
//!
//! Whole PPL runs, `swarm-ppl bench` and the PPL-run equivalence tests
//! drive the production step loop, [`crate::demonstrator::WorldDemonstrator`].

pub mod signals;
pub mod synthetic;
