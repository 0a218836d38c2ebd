//! `swarm-ppl export DIR… -o runs.csv`: every run under the directories
//! (any level of the layout) as one long, tidy CSV
//! ([`crate::results::export`]); `-o -` writes to stdout.

use crate::flags::ReadFlags;
use crate::results::export::{export_csv, Labelled};
use crate::results::select::skipped_note;
use crate::results::{find_runs, Unfinished};
use anyhow::Result;
use std::io::Write as _;
use std::path::PathBuf;

/// Arguments of `export`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExportArgs {
    /// Results directories (OUT, OUT/ALG or OUT/ALG/run-XXX); each is one
    /// `experiment` value, its path as given.
    #[arg(required = true, num_args = 1..)]
    pub dirs: Vec<PathBuf>,
    /// The CSV to write (`-`: stdout).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Unfinished or damaged runs.
    #[command(flatten)]
    pub read: ReadFlags,
}

/// Execute `export`.
pub fn execute(args: &ExportArgs) -> Result<()> {
    let mut runs = Vec::new();
    let mut skipped = Vec::new();
    for dir in &args.dirs {
        let experiment = crate::results::layout::dir_label(dir);
        let found = find_runs(dir, Unfinished::skip_if(args.read.skip_unfinished))?;
        skipped.extend(found.skipped);
        runs.extend(found.runs.into_iter().map(|run| Labelled {
            experiment: experiment.clone(),
            run,
        }));
    }
    if let Some(note) = skipped_note(&skipped) {
        eprintln!("{note}");
    }
    let bytes = export_csv(&runs)?;
    if args.output.as_os_str() == "-" {
        std::io::stdout().lock().write_all(&bytes)?;
    } else {
        crate::results::write_atomic(&args.output, &bytes)?;
        let rows = bytes
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            .saturating_sub(1);
        let json = serde_json::json!({ "csv": args.output, "runs": runs.len(), "rows": rows });
        crate::stdout::line(crate::stdout::result(&json, || {
            format!(
                "export: {}: {} runs, {rows} rows (one per run and expert call; columns in \
                 docs/RESULTS-FORMAT.md)\n\
                 next: load it with pandas, R or a spreadsheet",
                args.output.display(),
                runs.len(),
            )
        }))?;
    }
    Ok(())
}
