//! Streams one run's records to its directory.

use super::csv_fields::writer;
use super::{create_dir, CallRecord, RunInfo, RunSummary, TimingRecord};
use anyhow::Result;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use swarm_ppl_shared::ppl::{self, Archived};
use swarm_ppl_shared::{Error, ErrorKind};

/// The open files of one run.
pub struct RunFiles {
    dir: PathBuf,
    calls: csv::Writer<File>,
    timing: csv::Writer<File>,
    archive: BufWriter<File>,
}

fn open(path: &Path) -> Result<File, Error> {
    File::create(path).map_err(|e| Error::io(path, e))
}

/// A write error about `file` of `dir`, its cause kept.
fn write_error(
    dir: &Path,
    file: &str,
    e: impl Into<Box<dyn std::error::Error + Send + Sync>>,
) -> Error {
    Error::new(
        ErrorKind::Io,
        format!("{}: cannot write", dir.join(file).display()),
    )
    .with_source(e)
}

impl RunFiles {
    /// Create `dir` and its files; `info` goes to `run.json`.
    pub fn create(dir: &Path, info: &RunInfo) -> Result<Self> {
        create_dir(dir)?;
        // A rerun replaces an unfinished run: remove its end marker first.
        let _ = std::fs::remove_file(RunSummary::path(dir));
        info.write(dir)?;
        let mut calls = writer(open(&dir.join("calls.csv"))?);
        calls.write_record(CallRecord::HEADER)?;
        let mut timing = writer(open(&dir.join("timing.csv"))?);
        timing.write_record(TimingRecord::HEADER)?;
        let archive = BufWriter::new(open(&dir.join("archive.jsonl"))?);
        Ok(RunFiles {
            dir: dir.to_path_buf(),
            calls,
            timing,
            archive,
        })
    }

    /// Append one expert call; flushed at once so a crash loses nothing done.
    pub fn record(&mut self, r: &ppl::CallRecord, shown: &Archived) -> Result<(), Error> {
        let dir = &self.dir;
        self.calls
            .serialize(CallRecord::from(r))
            .map_err(|e| write_error(dir, "calls.csv", e))?;
        self.timing
            .serialize(TimingRecord::from(r))
            .map_err(|e| write_error(dir, "timing.csv", e))?;
        serde_json::to_writer(&mut self.archive, shown)
            .map_err(|e| write_error(dir, "archive.jsonl", e))?;
        writeln!(self.archive).map_err(|e| write_error(dir, "archive.jsonl", e))?;
        self.calls
            .flush()
            .map_err(|e| write_error(dir, "calls.csv", e))?;
        self.timing
            .flush()
            .map_err(|e| write_error(dir, "timing.csv", e))?;
        self.archive
            .flush()
            .map_err(|e| write_error(dir, "archive.jsonl", e))?;
        Ok(())
    }

    /// Write `summary.json` (atomically), with the checksums of the files
    /// as they are on disk: the run is complete. Returns what it wrote.
    pub fn finish(self, mut summary: RunSummary) -> Result<RunSummary> {
        let RunFiles {
            dir,
            calls,
            timing,
            archive,
        } = self;
        // Every record was flushed; closing the files first keeps the
        // checksums of exactly what the readers will read.
        drop((calls, timing, archive));
        summary.files = super::integrity::checks(&dir)?;
        summary.write(&dir)?;
        Ok(summary)
    }
}
