//! One module per subcommand.

pub mod bench;
pub mod plot;
pub mod rank;
pub mod render;
pub mod riverswim;
pub mod run;
pub mod run_args;
pub mod scenario;
pub mod sweep;
pub mod sweep_manifest;
pub mod teach;

pub use run_args::RunArgs;
