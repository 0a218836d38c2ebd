//! The test rig, kept out of the product modules: used by the transport
//! tests (`tests/`), the criterion benches and the test orchestrator
//! binary, never by a `swarm-ppl` command.
//!
//! - [`synthetic`]: a fake world with feedback and no physics, behind
//!   [`crate::demonstrator::StepWorld`];
//! - [`workload`]: episode batches of random candidates through the
//!   production step loop, [`crate::demonstrator::WorldDemonstrator`], in
//!   the fake world or the physics world, with what the agents said
//!   recorded for bit-for-bit comparisons;
//! - [`tap`]: agents recorded as the step loop sees them, with a hook
//!   before every step (tests kill agents there);
//! - [`signals`]: SIGINT/SIGTERM routed to a flag that makes every agent
//!   wait fail at once (the test orchestrator's teardown).
//!
//! There is no step loop here: every test, bench and run drives
//! `WorldDemonstrator`'s.

pub mod signals;
pub mod synthetic;
pub mod tap;
pub mod workload;
