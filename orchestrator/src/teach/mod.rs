//! `swarm-ppl teach`: a person as the expert, through a web page.
//!
//! The learning loop runs as in `run`, with a [`human::HumanAnswerer`]
//! behind the same expert seam as the scripted experts
//! (`swarm_ppl_shared::teacher`): each comparison the protocol asks is put
//! on the [`board::Board`], the page ([`server`], [`page`]) shows both
//! demonstrations replayed ([`view`]) and posts the person's answer, which
//! is fsynced to `answers.jsonl` ([`answers`]) before it is acknowledged.
//! A session started again with the same command replays those answers and
//! resumes at the same question. [`review`] serves a finished run
//! read-only. See docs/TEACH.md.

pub mod answers;
pub mod board;
pub mod human;
pub mod page;
pub mod review;
pub mod server;
pub mod session;
pub mod view;
