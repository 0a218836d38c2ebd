//! `swarm-ppl watch [DIR]`: follow a running run live in the terminal
//! (the viewer is [`crate::watch`]); without DIR, list the runs that
//! publish telemetry on this machine. DIR is any level of a results
//! directory (`OUT`, `OUT/ALG`, `OUT/ALG/run-XXX`): the run running under
//! it is followed, several are listed to choose from.

use crate::telemetry::discover::running_runs;
use crate::telemetry::reader::Reader;
use crate::watch::follow;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use swarm_ppl_shared::telemetry::{TelemetryInfo, TELEMETRY_FILE};

/// Arguments of `watch`.
#[derive(Debug, Clone, clap::Args)]
pub struct WatchArgs {
    /// A results directory at any level (OUT, OUT/ALG or a run's
    /// directory, whose telemetry.json names the domain and services): the
    /// run running under it; omit to list the running runs.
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
    let info = choose(dir, &running_under(dir))?;
    let reader = Reader::open(&info)
        .with_context(|| format!("attaching to the run in {}", dir.display()))?;
    let mut terminal = ratatui::try_init().context("watch needs a terminal")?;
    let arena = crate::watch::ArenaShape::of_run(&info.run_dir);
    let result = follow(&mut terminal, &reader, &info, arena.as_ref(), args.fps);
    ratatui::restore();
    result
}

/// The running runs whose directory is `dir` or under it.
fn running_under(dir: &Path) -> Vec<TelemetryInfo> {
    let ipc_dir = crate::transport::ProcessOptions::default().ipc_dir();
    let Ok(dir) = dir.canonicalize() else {
        return Vec::new();
    };
    running_runs(&ipc_dir)
        .into_iter()
        .filter(|r| r.run_dir.canonicalize().is_ok_and(|d| d.starts_with(&dir)))
        .collect()
}

/// The one run to follow under `dir`, given the `running` ones there.
pub fn choose(dir: &Path, running: &[TelemetryInfo]) -> Result<TelemetryInfo> {
    match running {
        [one] => return Ok(one.clone()),
        [] => {}
        several => {
            let list: Vec<String> = several
                .iter()
                .map(|r| format!("  swarm-ppl watch {}", r.run_dir.display()))
                .collect();
            bail!(
                "{} runs are running under {}; watch one of them:\n{}",
                several.len(),
                dir.display(),
                list.join("\n")
            );
        }
    }
    if !dir.exists() {
        bail!("{} does not exist", dir.display());
    }
    if dir.join(TELEMETRY_FILE).is_file() {
        let info = TelemetryInfo::from_run_dir(dir)?;
        bail!(
            "the run in {} is not running (its telemetry domain {} is gone); \
             `swarm-ppl watch` without a directory lists running runs",
            dir.display(),
            info.domain
        );
    }
    bail!(
        "no run is running under {} (no live telemetry there); it may have ended, \
         not started yet, or run with --no-telemetry; `swarm-ppl watch` without a \
         directory lists running runs",
        dir.display()
    )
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

#[cfg(test)]
mod tests {
    use super::*;

    fn running(run_dir: &str) -> TelemetryInfo {
        crate::watch::tests::info_at(run_dir)
    }

    #[test]
    fn any_level_picks_the_one_running_run_or_lists_several() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path();
        let one = running("/r/live/ppl-bvr/run-000");
        assert_eq!(choose(out, std::slice::from_ref(&one)).unwrap(), one);
        let two = [one.clone(), running("/r/live/ppl-bvr/run-001.partial")];
        let e = choose(out, &two).unwrap_err().to_string();
        assert!(e.starts_with("2 runs are running under"), "{e}");
        assert!(
            e.contains("swarm-ppl watch /r/live/ppl-bvr/run-001.partial"),
            "{e}"
        );
        // Nothing running under an OUT directory: said so, not "the run has
        // not started" (the hint of a missing telemetry.json, before).
        let e = choose(out, &[]).unwrap_err().to_string();
        assert!(e.starts_with("no run is running under"), "{e}");
        assert!(choose(&out.join("missing"), &[]).is_err());
    }
}
