//! The PPL algorithm family (paper §3–§4.1, DESIGN §5, §6) in one room.
//!
//! - [`params`]: the learning parameters and the [`Algorithm`] names;
//! - [`record`]: the run-record types ([`RunSpec`], [`CallRecord`],
//!   [`RunObserver`], [`RunResult`]);
//! - [`archive`]: the archive Π_t and the expert's [`Verdict`] on a new
//!   policy, also used by the 2-D RiverSwim; the concatenation of μ's;
//! - `alpha`: the α_t schedule; [`selection`]: which candidate a PPL call
//!   shows;
//! - [`learner`]: the toolkit the algorithms are written with (demonstrate,
//!   evolve, show, records); [`fitness`]: the criteria the ES maximises;
//! - [`algorithms`]: one file per algorithm behind one dispatch, [`run`]
//!   (the scripted expert) or [`run_with`] (any [`Teacher`](crate::teacher::Teacher)).
//!
//! [`run`] drives any [`Demonstrator`](crate::demonstrator::Demonstrator):
//! the loop never depends on what runs the episodes.

pub mod algorithms;
mod alpha;
pub mod archive;
pub mod fitness;
pub mod learner;
pub mod params;
pub mod record;
pub mod selection;

pub use algorithms::{run, run_with};
pub use alpha::AlphaSchedule;
pub use archive::{Archive, Archived, Shown, Verdict};
pub use params::{Algorithm, AlphaRule, CConvention, PplParams};
pub use record::{CallRecord, RunObserver, RunResult, RunSpec};
pub use selection::Selection;
