//! # swarm-ppl-shared
//!
//! The library both halves of swarm-ppl use: the orchestrator (physics world,
//! ES, expert, RankSVM) and the robot agents (policy net, BvR, self-assessment).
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
//! | [`agent`] | one robot's learner state: BvR table, archive μ's, w slice |
//! | [`demonstrator`] | the seam between the PPL loop and whatever runs episodes |
//! | [`ppl`] | the PPL loop, α schedule, init, archive |
//! | [`baselines`] | PPL_param, Expert-Only, Novelty-Search, PPL w/o init |
//! | [`riverswim`] | the 1-D and 2-D RiverSwim problems |
//! | [`scenario`] | the TOML scenario schema |
//! | [`teacher`] | the expert seam: protocols (all-pairs, insertion) and answerers |
//! | [`wire`] | messages between orchestrator and agents, by direction |
//! | [`codec`] | the one encode/decode seam for variable-size messages |
//! | [`error`] | the error type: kinds and hints |
#![deny(missing_docs)]

pub mod agent;
pub mod baselines;
pub mod bvr;
pub mod codec;
pub mod demonstrator;
pub mod error;
pub mod es;
pub mod expert;
pub mod policy;
pub mod ppl;
pub mod rank;
pub mod riverswim;
pub mod rng;
pub mod scenario;
pub mod teacher;
pub mod wire;

pub use error::{Error, ErrorKind, Result};
