//! The process's tracing subscriber: log lines (`--log-format json|pretty`,
//! `--log-file`, `RUST_LOG`, `-v`) and, for a person at a terminal, the one
//! progress bar of [`crate::progress`], drawn below the log lines (they are
//! printed above it through tracing-indicatif's writer, never through it).
//!
//! Quiet at a terminal: warnings and the bar; `-v` (or `RUST_LOG=info`)
//! adds the per-call lines, `-vv` debug. When stderr is not a terminal (a
//! pipe, a test, CI) there is no bar and the default is `info`: plain log
//! lines, one per call. A `--log-file` gets `info` by default too.
//!
//! Each run also keeps its own log, `orchestrator.log` in its directory
//! ([`RunLog`]): JSON lines at `info` (or what `-v`/`RUST_LOG` say),
//! whatever the terminal shows, beside its agents' `agent-logs/agent-N.log`
//! in the same format, so `swarm-ppl logs RUN_DIR` can merge them in time
//! order. The agents get this process's `-v` count ([`verbosity`]).

use anyhow::{Context, Result};
use std::cell::RefCell;
use std::io::Write;
use std::path::Path;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU8, Ordering};
use swarm_ppl_shared::log_format::{default_filter, LazyLogFile, LogFormat};
use tracing_indicatif::filter::IndicatifFilter;
use tracing_indicatif::IndicatifLayer;
use tracing_subscriber::fmt::writer::BoxMakeWriter;
use tracing_subscriber::layer::SubscriberExt;
use tracing_subscriber::util::SubscriberInitExt;
use tracing_subscriber::{EnvFilter, Layer, Registry};

/// What a process shows, from where its logs and stderr go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plan {
    /// The filter when `RUST_LOG` is not set (`RUST_LOG` wins over `-v`).
    pub default_filter: &'static str,
    /// Draw the progress bar (stderr is a terminal).
    pub progress_bar: bool,
    /// Colours in log lines (a terminal, and no log file).
    pub ansi: bool,
}

/// The plan for a stderr that is (or not) a terminal, with logs going to a
/// file (or not), after `verbose` `-v` flags.
pub fn plan(stderr_is_terminal: bool, to_file: bool, verbose: u8) -> Plan {
    let default_filter = default_filter(verbose, stderr_is_terminal && !to_file);
    Plan {
        default_filter,
        progress_bar: stderr_is_terminal,
        ansi: stderr_is_terminal && !to_file,
    }
}

type Boxed = Box<dyn Layer<Registry> + Send + Sync>;

/// The `-v` count [`init`] was given (0 before it is called).
static VERBOSITY: AtomicU8 = AtomicU8::new(0);

/// The process's `-v` count, which the agents it starts log at.
pub fn verbosity() -> u8 {
    VERBOSITY.load(Ordering::Relaxed)
}

/// File name of a run's own log in its directory.
pub const RUN_LOG_FILE: &str = "orchestrator.log";

thread_local! {
    /// The log of the run this thread is driving (a run is driven on one
    /// thread from start to end: `run`, or one sweep worker).
    static RUN_LOG: RefCell<Option<LazyLogFile>> = const { RefCell::new(None) };
}

/// While alive, this thread's log lines also go to a run's
/// `orchestrator.log` (opened on its first line).
#[derive(Debug)]
pub struct RunLog {
    _not_send: std::marker::PhantomData<*const ()>,
}

impl RunLog {
    /// Start logging this thread's lines to `dir`/[`RUN_LOG_FILE`].
    pub fn start(dir: &Path) -> swarm_ppl_shared::Result<Self> {
        let file = LazyLogFile::new(&dir.join(RUN_LOG_FILE))?;
        RUN_LOG.with(|r| *r.borrow_mut() = Some(file));
        Ok(RunLog {
            _not_send: std::marker::PhantomData,
        })
    }

    /// Where a run directory's own log is.
    pub fn path(dir: &Path) -> PathBuf {
        dir.join(RUN_LOG_FILE)
    }
}

impl Drop for RunLog {
    fn drop(&mut self) {
        RUN_LOG.with(|r| {
            if let Some(mut f) = r.borrow_mut().take() {
                let _ = f.flush();
            }
        });
    }
}

/// Writes to the current thread's run log, or nowhere.
struct RunLogWriter;

impl Write for RunLogWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        RUN_LOG.with(|r| match r.borrow_mut().as_mut() {
            Some(f) => f.write(buf),
            None => Ok(buf.len()),
        })
    }

    fn flush(&mut self) -> std::io::Result<()> {
        RUN_LOG.with(|r| match r.borrow_mut().as_mut() {
            Some(f) => f.flush(),
            None => Ok(()),
        })
    }
}

/// The layer writing each thread's lines to its run's log, if it has one.
fn run_log_layer(verbose: u8) -> Boxed {
    let filter = EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| EnvFilter::new(default_filter(verbose, false)));
    tracing_subscriber::fmt::layer()
        .json()
        .with_current_span(true)
        .with_writer(|| RunLogWriter)
        .with_filter(filter)
        .boxed()
}

/// Install the global subscriber. Logs go to stderr, or to `file`.
pub fn init(format: LogFormat, file: Option<&Path>, verbose: u8) -> Result<()> {
    VERBOSITY.store(verbose, Ordering::Relaxed);
    let plan = plan(
        std::io::IsTerminal::is_terminal(&std::io::stderr()),
        file.is_some(),
        verbose,
    );
    let filter =
        EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(plan.default_filter));
    let bars = plan.progress_bar.then(IndicatifLayer::<Registry>::new);
    let writer = match (file, &bars) {
        (Some(path), _) => {
            let f = swarm_ppl_shared::log_format::open_log_file(path)
                .context("cannot open the log file")?;
            BoxMakeWriter::new(std::sync::Mutex::new(f))
        }
        (None, Some(bars)) => BoxMakeWriter::new(bars.get_stderr_writer()),
        (None, None) => BoxMakeWriter::new(std::io::stderr),
    };
    let lines = tracing_subscriber::fmt::layer()
        .with_target(false)
        .with_ansi(plan.ansi)
        .with_writer(writer);
    // The filter is the log lines' own: the bar's span is not a log line
    // and shows at every level.
    let lines: Boxed = match format {
        LogFormat::Pretty => lines.with_filter(filter).boxed(),
        LogFormat::Json => lines.json().with_filter(filter).boxed(),
    };
    let mut layers = vec![lines, run_log_layer(verbose)];
    if let Some(bars) = bars {
        // Only the span marked `indicatif.pb_show` (crate::progress) gets a bar.
        layers.push(
            bars.with_max_progress_bars(1, None)
                .with_filter(IndicatifFilter::new(false))
                .boxed(),
        );
    }
    // A second init (tests calling run twice) keeps the first subscriber.
    let _ = tracing_subscriber::registry().with(layers).try_init();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quiet_with_a_bar_at_a_terminal_plain_lines_elsewhere() {
        let terminal = plan(true, false, 0);
        assert_eq!(terminal.default_filter, "warn");
        assert!(terminal.progress_bar && terminal.ansi);
        assert_eq!(plan(true, false, 1).default_filter, "info");
        assert_eq!(plan(true, false, 2).default_filter, "debug");
        let pipe = plan(false, false, 0);
        assert_eq!(pipe.default_filter, "info");
        assert!(!pipe.progress_bar && !pipe.ansi);
        let file = plan(true, true, 0);
        assert_eq!(file.default_filter, "info");
        assert!(file.progress_bar && !file.ansi);
    }
}
