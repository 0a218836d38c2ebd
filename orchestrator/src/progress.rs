//! The one progress display of a process that makes runs (`run`, `sweep`,
//! the default experiment): expert calls done of the total, and runs done
//! for a batch. It is a tracing span with a progress bar (tracing-indicatif):
//! when stderr is a terminal, [`crate::logging`] draws the bar and prints
//! log lines above it; otherwise no bar exists, the span's bar calls do
//! nothing and the same counts go out as plain `progress` log lines.

use indicatif::ProgressStyle;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;
use tracing::Span;
use tracing_indicatif::span_ext::IndicatifSpanExt;

/// How the bar looks: the calls count is the bar, runs and rate its message.
const TEMPLATE: &str = "{bar:30} {pos}/{len} expert calls  {msg}  {elapsed} ETA {eta}";

/// A handle on the process's progress display; clones share it (one per
/// sweep worker, say).
#[derive(Debug, Clone)]
pub struct Progress {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    span: Span,
    calls: AtomicU64,
    runs_done: AtomicUsize,
    runs: usize,
    started: Instant,
}

impl Progress {
    /// Start the display for `runs` runs that make `calls` expert calls in
    /// all (shown at once, empty).
    pub fn start(runs: usize, calls: u64) -> Self {
        // `indicatif.pb_show` marks the one span that gets a bar
        // (IndicatifFilter in `logging`); its value is never read.
        let span = tracing::info_span!("progress", indicatif.pb_show = tracing::field::Empty);
        span.pb_set_style(&ProgressStyle::with_template(TEMPLATE).expect("a valid template"));
        span.pb_set_length(calls);
        let progress = Progress {
            inner: Arc::new(Inner {
                span,
                calls: AtomicU64::new(0),
                runs_done: AtomicUsize::new(0),
                runs,
                started: Instant::now(),
            }),
        };
        progress.inner.span.pb_set_message(&progress.message());
        progress.inner.span.pb_start();
        progress
    }

    /// One expert call made (by any run).
    pub fn call_done(&self) {
        self.inner.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.span.pb_inc(1);
    }

    /// One run finished: the bar's message, and a log line (shown at
    /// `-v`, or by default when stderr is not a terminal).
    pub fn run_done(&self, algorithm: &str, index: usize) {
        self.inner.runs_done.fetch_add(1, Ordering::SeqCst);
        self.inner.span.pb_set_message(&self.message());
        tracing::info!(
            runs_done = self.inner.runs_done.load(Ordering::SeqCst),
            runs = self.inner.runs,
            algorithm,
            run = index,
            calls_per_s = format!("{:.2}", self.calls_per_second()),
            "progress"
        );
    }

    /// Expert calls per second since the display started.
    pub fn calls_per_second(&self) -> f64 {
        self.inner.calls.load(Ordering::Relaxed) as f64
            / self.inner.started.elapsed().as_secs_f64().max(1e-9)
    }

    fn message(&self) -> String {
        format!(
            "runs {}/{}  {:.1} calls/s",
            self.inner.runs_done.load(Ordering::SeqCst),
            self.inner.runs,
            self.calls_per_second()
        )
    }
}

/// Print `line` on stdout without tearing the bar (hidden while it prints).
pub fn println(line: &str) -> std::io::Result<()> {
    tracing_indicatif::suspend_tracing_indicatif(|| crate::stdout::line(line))
}
