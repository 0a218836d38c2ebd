//! One long, tidy CSV of many runs for pandas or R: one row per (run,
//! expert call), keyed by experiment, scenario, algorithm, run and seed,
//! then every column of the run's `calls.csv`. Robot runs and 2-D
//! RiverSwim runs have different columns, so one export holds one kind.

use super::csv_fields::writer;
use super::layout::{FoundRun, RunKind};
use super::riverswim::RiverSwimExperimentHead;
use super::{read_calls, read_riverswim_calls, CallRecord, RiverSwimCallRecord, RunInfo};
use anyhow::{bail, Context, Result};
use serde::Serialize;

/// The key columns every exported row starts with.
pub const KEY_COLUMNS: [&str; 5] = ["experiment", "scenario", "algorithm", "run", "seed"];

/// A run to export and the experiment label it goes under.
#[derive(Debug, Clone)]
pub struct Labelled {
    /// The experiment's label (the directory given).
    pub experiment: String,
    /// The run.
    pub run: FoundRun,
}

/// The export of `runs` as CSV bytes (header, then rows in `runs` order).
pub fn export_csv(runs: &[Labelled]) -> Result<Vec<u8>> {
    let Some(first) = runs.first() else {
        bail!("nothing to export: no finished runs");
    };
    let kind = first.run.kind;
    if let Some(other) = runs.iter().find(|r| r.run.kind != kind) {
        bail!(
            "{} and {} are different kinds of run (robot vs 2-D RiverSwim) with different \
             columns; export them separately",
            first.run.dir.display(),
            other.run.dir.display()
        );
    }
    let mut header: Vec<&str> = KEY_COLUMNS.to_vec();
    header.extend(match kind {
        RunKind::Robot => CallRecord::HEADER.as_slice(),
        RunKind::RiverSwim => RiverSwimCallRecord::HEADER.as_slice(),
    });
    let mut out = writer(Vec::new());
    out.write_record(&header)?;
    for r in runs {
        let (scenario, seed) = match kind {
            // Published copies keep only calls.csv and summary.json: the
            // seed and the scenario's name are in both.
            RunKind::Robot if RunInfo::path(&r.run.dir).is_file() => {
                let info = RunInfo::read(&r.run.dir)?;
                (info.scenario_name, info.seed)
            }
            RunKind::Robot => {
                let summary = super::RunSummary::read(&r.run.dir)?;
                (summary.scenario_name.unwrap_or_default(), summary.seed)
            }
            RunKind::RiverSwim => {
                let alg_dir = if r.run.calls.ends_with("calls.csv") {
                    r.run.dir.parent().unwrap_or(&r.run.dir).to_path_buf()
                } else {
                    r.run.dir.clone()
                };
                let head = RiverSwimExperimentHead::read(&alg_dir)?;
                ("riverswim2d".to_string(), head.run_seed(r.run.index))
            }
        };
        let key = [
            r.experiment.clone(),
            scenario,
            r.run.algorithm.to_string(),
            r.run.index.to_string(),
            seed.to_string(),
        ];
        match kind {
            RunKind::Robot => write_rows(&mut out, &key, &read_calls(&r.run.calls)?)?,
            RunKind::RiverSwim => write_rows(&mut out, &key, &read_riverswim_calls(&r.run.calls)?)?,
        }
    }
    out.into_inner().context("flushing the export")
}

/// Rows of one run: its key, then each record's fields as calls.csv
/// spells them (the same serializer, so the same bytes per field).
fn write_rows<T: Serialize>(
    out: &mut csv::Writer<Vec<u8>>,
    key: &[String],
    rows: &[T],
) -> Result<()> {
    for row in rows {
        let mut one = writer(Vec::new());
        one.serialize(row)?;
        let bytes = one.into_inner().context("a row")?;
        let fields = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(bytes.as_slice())
            .into_records()
            .next()
            .context("a serialized row")??;
        out.write_record(key.iter().map(String::as_str).chain(fields.iter()))?;
    }
    Ok(())
}
