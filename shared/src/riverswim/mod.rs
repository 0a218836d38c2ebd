//! The RiverSwim problems (DESIGN §7, §8).
//!
//! - [`oned`]: the paper's 1-D chain (§3.6), where problem (P) has a closed
//!   form (Prop. 1) that the tests check against the RankSVM.
//! - [`grid`]: the 4×4 grid world of paper §4.2 (DESIGN §7).
//! - [`enumerate`]: every distinct BvR of the grid world.
//! - [`experiment`]: the enumerative optimisation — PPL, its variants and
//!   Novelty-Search as an argmax over all distinct BvRs.

pub mod enumerate;
pub mod experiment;
pub mod grid;
pub mod oned;
