//! The process's tracing subscriber: log lines (`--log-format json|pretty`,
//! `--log-file`, `RUST_LOG`, `-v`) and, for a person at a terminal, the one
//! progress bar of [`crate::progress`], drawn below the log lines (they are
//! printed above it through tracing-indicatif's writer, never through it).
//!
//! Quiet at a terminal: warnings and the bar; `-v` (or `RUST_LOG=info`)
//! adds the per-call lines, `-vv` debug. When stderr is not a terminal (a
//! pipe, a test, CI) there is no bar and the default is `info`: plain log
//! lines, one per call. A `--log-file` gets `info` by default too.

use anyhow::{Context, Result};
use std::path::Path;
use swarm_ppl_shared::log_format::LogFormat;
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
    let default_filter = match verbose {
        0 if stderr_is_terminal && !to_file => "warn",
        0 | 1 => "info",
        2 => "debug",
        _ => "trace",
    };
    Plan {
        default_filter,
        progress_bar: stderr_is_terminal,
        ansi: stderr_is_terminal && !to_file,
    }
}

type Boxed = Box<dyn Layer<Registry> + Send + Sync>;

/// Install the global subscriber. Logs go to stderr, or to `file`.
pub fn init(format: LogFormat, file: Option<&Path>, verbose: u8) -> Result<()> {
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
    let mut layers = vec![lines];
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
