//! The PPL loop (paper §3, SPEC §5): demonstrate, rank, learn, self-train.

mod alpha;
mod params;

pub use alpha::AlphaSchedule;
pub use params::{Algorithm, AlphaRule, CConvention, PplParams};
