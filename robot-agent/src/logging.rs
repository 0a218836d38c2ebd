//! The agent's log: tracing to stderr or a file, pretty or JSON, filtered
//! by `RUST_LOG`, else by the orchestrator's `-v` count (`--verbose`):
//! `info` to a file (one line per expert call), `warn` to stderr, as
//! [`swarm_ppl_shared::log_format::default_filter`] says. A file is opened
//! on its first line, so an agent that logs nothing leaves none. Every
//! event is inside the `agent{id=…}` span that [`crate::run`] enters.

use crate::args::LogFormat;
use anyhow::Context;
use std::path::Path;
use tracing_subscriber::EnvFilter;

/// Install the global subscriber, after `verbose` `-v` flags.
pub fn init(file: Option<&Path>, format: LogFormat, verbose: u8) -> anyhow::Result<()> {
    let default = swarm_ppl_shared::log_format::default_filter(verbose, file.is_none());
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(default));
    let builder = tracing_subscriber::fmt().with_env_filter(filter);
    let result = match (file, format) {
        (None, LogFormat::Pretty) => builder.with_writer(std::io::stderr).try_init(),
        (None, LogFormat::Json) => builder
            .json()
            .with_current_span(true)
            .with_writer(std::io::stderr)
            .try_init(),
        (Some(path), format) => {
            let f = swarm_ppl_shared::log_format::LazyLogFile::new(path)
                .context("cannot open the log file")?;
            let writer = std::sync::Mutex::new(f);
            match format {
                LogFormat::Pretty => builder.with_ansi(false).with_writer(writer).try_init(),
                LogFormat::Json => builder
                    .json()
                    .with_current_span(true)
                    .with_writer(writer)
                    .try_init(),
            }
        }
    };
    result.map_err(|e| anyhow::anyhow!("cannot install the log subscriber: {e}"))
}
