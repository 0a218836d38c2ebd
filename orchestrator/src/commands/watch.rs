//! `swarm-ppl watch [RUN_DIR]`: follow a running run live in the terminal
//! (the viewer is [`crate::watch`]); without RUN_DIR, list the runs that
//! publish telemetry on this machine.

use crate::telemetry::discover::running_runs;
use crate::telemetry::reader::Reader;
use crate::watch::follow;
use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use swarm_ppl_shared::telemetry::TelemetryInfo;

/// Arguments of `watch`.
#[derive(Debug, Clone, clap::Args)]
pub struct WatchArgs {
    /// The run's directory (its telemetry.json names the domain and
    /// services); omit to list the running runs.
    pub run_dir: Option<PathBuf>,
    /// Redraws per second.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=30))]
    pub fps: u32,
}

/// Execute `watch`.
pub fn execute(args: &WatchArgs) -> Result<()> {
    swarm_ppl_shared::wire::ipc::quiet_iceoryx_logs();
    let Some(dir) = &args.run_dir else {
        return list();
    };
    let info = TelemetryInfo::from_run_dir(dir)?;
    if !info.root.exists() {
        bail!(
            "the run in {} is not running (its telemetry domain {} is gone); \
             `swarm-ppl watch` without a directory lists running runs",
            dir.display(),
            info.domain
        );
    }
    let reader = Reader::open(&info)
        .with_context(|| format!("attaching to the run in {}", dir.display()))?;
    let mut terminal = ratatui::try_init().context("watch needs a terminal")?;
    let result = follow(&mut terminal, &reader, &info, args.fps);
    ratatui::restore();
    result
}

fn list() -> Result<()> {
    let ipc_dir = crate::transport::ProcessOptions::default().ipc_dir();
    let runs = running_runs(&ipc_dir);
    if runs.is_empty() {
        crate::stdout::line(format_args!(
            "no running run publishes telemetry under {}",
            ipc_dir.display()
        ))?;
        return Ok(());
    }
    for run in runs {
        crate::stdout::line(format_args!("{}\t{}", run.domain, run.run_dir.display()))?;
    }
    Ok(())
}
