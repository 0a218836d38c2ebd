//! # swarm-ppl-shared
//!
//! The library both halves of swarm-ppl use: the orchestrator (physics world,
//! ES, expert, RankSVM) and the robot agents (policy net, BvR, self-assessment).
//! It depends on no other crate of the workspace; the agent itself (its
//! learner state and request handling) lives in the `robot-agent` crate.
//!
//! It implements *Preference-based Policy Learning* (Akrour, Schoenauer,
//! Sebag, ECML-PKDD 2011) with the decisions of the project's docs/DESIGN.md where the
//! paper is vague. One module per concept:
//!
//! | module | concept |
//! |---|---|
//! | [`rng`] | seeded ChaCha streams, one per (run, role, index) |
//! | [`policy`] | the 8→10→2 tanh network (112 weights) |
//! | [`bvr`] | online ε-clustering, μ, Δ, entropy |
//! | [`rank`] | RankSVM solving problem (P) exactly; SVM^rank file I/O |
//! | [`es`] | the (1+λ)-ES and its σ rule |
//! | [`expert`] | scripted experts with ties, true returns |
//! | [`demonstrator`] | the seam between the PPL loop and whatever runs episodes |
//! | [`ppl`] | the algorithm family: PPL and its variants, Expert-Only, Novelty-Search; the learner toolkit, archive, α |
//! | [`riverswim`] | the 1-D and 2-D RiverSwim problems |
//! | [`limits`] | every bound on a run's inputs, defined once |
//! | [`scenario`] | the TOML scenario: schema, validation, source spans |
//! | [`teacher`] | the expert seam: protocols (all-pairs, insertion) and answerers |
//! | [`telemetry`] | the live feed of a run: fixed-layout records, service names |
//! | [`wire`] | messages between orchestrator and agents, by direction: plain data |
//! | [`codec`] | the one encode/decode seam for variable-size messages |
//! | [`error`] | the error type: kinds and hints |
#![deny(missing_docs)]

pub mod bvr;
pub mod codec;
pub mod demonstrator;
pub mod error;
pub mod es;
pub mod expert;
pub mod limits;
pub mod log_format;
pub mod names;
pub mod policy;
pub mod ppl;
pub mod rank;
pub mod riverswim;
pub mod rng;
pub mod scenario;
pub mod teacher;
pub mod telemetry;
pub mod wire;

pub use error::{Error, ErrorKind, Result};
