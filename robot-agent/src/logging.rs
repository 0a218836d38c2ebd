//! The agent's log: tracing to stderr or a file, pretty or JSON, filtered
//! by `RUST_LOG` (default `warn`). Every event is inside the `agent{id=…}`
//! span that [`crate::run`] enters.

use crate::args::LogFormat;
use anyhow::Context;
use std::path::Path;
use tracing_subscriber::EnvFilter;

/// Level when `RUST_LOG` is not set.
const DEFAULT_FILTER: &str = "warn";

/// Install the global subscriber.
pub fn init(file: Option<&Path>, format: LogFormat) -> anyhow::Result<()> {
    let filter =
        EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(DEFAULT_FILTER));
    let builder = tracing_subscriber::fmt().with_env_filter(filter);
    let result = match (file, format) {
        (None, LogFormat::Pretty) => builder.with_writer(std::io::stderr).try_init(),
        (None, LogFormat::Json) => builder
            .json()
            .with_current_span(true)
            .with_writer(std::io::stderr)
            .try_init(),
        (Some(path), format) => {
            let f = swarm_ppl_shared::log_format::open_log_file(path)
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
