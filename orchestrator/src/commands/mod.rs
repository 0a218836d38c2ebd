//! One module per subcommand.

pub mod rank;
pub mod render;
pub mod riverswim;
pub mod run;
pub mod run_args;
pub mod scenario;

pub use run_args::RunArgs;
