//! `swarm-ppl enumerate riverswim2d`: count the distinct BvRs of the 2-D
//! RiverSwim (DESIGN §7) and print the counts.

use clap::Args;
use serde_json::json;
use std::time::Instant;
use swarm_ppl_shared::riverswim::enumerate as bvr_enum;
use swarm_ppl_shared::riverswim::grid::HORIZON;

/// `swarm-ppl enumerate riverswim2d`: count the distinct BvRs.
#[derive(Debug, Clone, Args)]
pub struct EnumerateArgs {
    /// Horizon H (DESIGN §7: 16).
    #[arg(long, default_value_t = HORIZON)]
    pub horizon: usize,
}

/// Print the enumeration's counts as one JSON object.
pub fn enumerate(args: EnumerateArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let (_, stats) = bvr_enum::enumerate(args.horizon)?;
    let seconds = start.elapsed().as_secs_f64();
    let mut v = serde_json::to_value(&stats)?;
    v["seconds"] = json!(seconds);
    crate::stdout::line(v)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_zero_horizon_is_an_error() {
        assert!(enumerate(EnumerateArgs { horizon: 0 }).is_err());
    }
}
