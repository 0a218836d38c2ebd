//! `swarm-ppl bench [--robots 1,2,8,64] [--lanes L]`: robot-steps per second
//! of the same workload in-process and multi-process, measured side by
//! side in one run, and their ratios (printed as one JSON object).

use anyhow::{ensure, Result};

/// Arguments of `bench`.
#[derive(Debug, Clone, clap::Args)]
pub struct BenchArgs {
    /// Robot counts to measure (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "1,2,8")]
    pub robots: Vec<usize>,
    /// Lanes (episodes side by side) per world step.
    #[arg(long, default_value_t = 7)]
    pub lanes: usize,
    /// World steps per timed episode.
    #[arg(long, default_value_t = 2000)]
    pub steps: u32,
}

/// Execute `bench`.
pub fn execute(args: &BenchArgs) -> Result<()> {
    ensure!(!args.robots.is_empty(), "--robots needs at least one count");
    ensure!(
        args.robots.iter().all(|&n| (1..=64).contains(&n)),
        "--robots: each count must be in 1..=64"
    );
    ensure!((1..=16).contains(&args.lanes), "--lanes must be in 1..=16");
    let report = crate::transport::bench::bench_transports(&args.robots, args.lanes, args.steps);
    println!("{report}");
    println!("{}", crate::telemetry::bench::step_loop_cost(args.lanes)?);
    Ok(())
}
