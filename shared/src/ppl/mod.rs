//! The PPL loop (paper §3, DESIGN §5): demonstrate, rank, learn, self-train.
//!
//! [`run`] drives any [`Demonstrator`](crate::demonstrator::Demonstrator):
//! the loop never depends on what runs the episodes.

mod alpha;
pub mod archive;
pub mod learner;
mod params;

pub use alpha::AlphaSchedule;
pub use archive::{Archive, Archived};
pub use learner::{run, run_with, CallRecord, RunObserver, RunResult, RunSpec};
pub use params::{Algorithm, AlphaRule, CConvention, PplParams};
