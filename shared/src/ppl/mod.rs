//! The PPL loop (paper §3, SPEC §5): demonstrate, rank, learn, self-train.

mod params;

pub use params::{Algorithm, AlphaRule, CConvention, PplParams};
