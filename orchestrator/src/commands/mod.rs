//! One module per subcommand: arguments in, a [`crate::runner`] request or
//! a [`crate::results`] read, output printed.

pub mod bench;
pub mod enumerate;
pub mod export;
pub mod logs;
pub mod merge;
pub mod plot;
pub mod rank;
pub mod render;
pub mod run;
pub mod scenario;
pub mod sweep;
pub mod teach;
pub mod watch;

/// `--shard I/N`'s share, the runner's ([`crate::runner::shard`]); named
/// here too for the tests and scripts that knew it here.
pub use crate::runner::shard;
pub use run::RunArgs;
