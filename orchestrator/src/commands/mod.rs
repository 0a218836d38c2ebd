//! One module per subcommand: arguments in, a [`crate::runner`] request or
//! a [`crate::results`] read, output printed.

pub mod bench;
pub mod export;
pub mod merge;
pub mod plot;
pub mod plot_draw;
pub mod plot_stats;
pub mod rank;
pub mod render;
mod render_draw;
pub mod render_gif;
mod render_scene;
pub mod riverswim;
pub mod run_args;
pub mod scenario;
pub mod shard;
pub mod sweep;
pub mod teach;
pub mod watch;

pub use run_args::RunArgs;
