//! `swarm-ppl logs RUN_DIR [--agent N] [--json]`: a run's logs as one
//! stream in time order — its own `orchestrator.log` and its agents'
//! `agent-logs/agent-N.log`, all JSON lines with a timestamp
//! ([`crate::logging`]) — each line labelled by who wrote it.
//!
//! Lines are ordered by their timestamps (RFC 3339 UTC with a fixed number
//! of digits, so they order as text), a file's own lines keeping their
//! order on a tie. A line that is not a JSON object with a `timestamp`
//! (a panic message, say) is kept, right after the line before it in its
//! file.

use anyhow::{bail, Context, Result};
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};

/// Arguments of `logs`.
#[derive(Debug, Clone, clap::Args)]
pub struct LogsArgs {
    /// The run's directory (`OUT/ALG/run-XXX`).
    pub run_dir: PathBuf,
    /// Only this agent's lines (with the orchestrator's, for context).
    #[arg(long)]
    pub agent: Option<usize>,
    /// One JSON object per line, each with a `source` field
    /// ("orchestrator", "agent-3"), instead of readable lines.
    #[arg(long)]
    pub json: bool,
}

/// One line of one log.
#[derive(Debug, Clone)]
pub struct Line {
    /// Who wrote it: "orchestrator" or "agent-N".
    pub source: String,
    /// Its timestamp (RFC 3339), or the one of the line before it.
    pub timestamp: String,
    /// The line as logged.
    pub value: Value,
}

/// Execute `logs`.
pub fn execute(args: &LogsArgs) -> Result<()> {
    let lines = merged(&args.run_dir, args.agent)?;
    for line in &lines {
        if args.json {
            let mut v = match &line.value {
                Value::Object(m) => m.clone(),
                other => Map::from_iter([("message".to_string(), other.clone())]),
            };
            v.insert("source".into(), Value::String(line.source.clone()));
            crate::stdout::line(Value::Object(v))?;
        } else {
            crate::stdout::line(readable(line))?;
        }
    }
    Ok(())
}

/// The run's log files: the orchestrator's, then each agent's in order.
fn sources(run_dir: &Path, agent: Option<usize>) -> Result<Vec<(String, PathBuf)>> {
    if !run_dir.is_dir() {
        bail!(
            "{} is not a directory; give a run's directory (OUT/ALG/run-XXX)",
            run_dir.display()
        );
    }
    let mut files = Vec::new();
    let own = crate::logging::RunLog::path(run_dir);
    if own.is_file() {
        files.push(("orchestrator".to_string(), own));
    }
    let agents = run_dir.join("agent-logs");
    let mut found = Vec::new();
    if agents.is_dir() {
        for entry in std::fs::read_dir(&agents).with_context(|| agents.display().to_string())? {
            let entry = entry?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if let Some(n) = name
                .strip_prefix("agent-")
                .and_then(|s| s.strip_suffix(".log"))
                .and_then(|s| s.parse::<usize>().ok())
            {
                found.push((n, entry.path()));
            }
        }
    }
    found.sort();
    if let Some(a) = agent {
        if !found.iter().any(|(n, _)| *n == a) {
            bail!(
                "agent {a} left no log in {} (agents with a log: {:?})",
                agents.display(),
                found.iter().map(|(n, _)| *n).collect::<Vec<_>>()
            );
        }
        found.retain(|(n, _)| *n == a);
    }
    files.extend(found.into_iter().map(|(n, p)| (format!("agent-{n}"), p)));
    if files.is_empty() {
        bail!(
            "{} holds no log (orchestrator.log, agent-logs/agent-N.log); \
             runs made before logs were kept in the run directory have none",
            run_dir.display()
        );
    }
    Ok(files)
}

/// Every line of the run's logs (only `agent`'s among the agents', when
/// given) in time order.
pub fn merged(run_dir: &Path, agent: Option<usize>) -> Result<Vec<Line>> {
    let mut lines = Vec::new();
    for (source, path) in sources(run_dir, agent)? {
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let mut last = String::new();
        for raw in text.lines().filter(|l| !l.trim().is_empty()) {
            let value = serde_json::from_str::<Value>(raw)
                .ok()
                .filter(Value::is_object)
                .unwrap_or_else(|| Value::String(raw.to_string()));
            if let Some(ts) = value.get("timestamp").and_then(Value::as_str) {
                last = ts.to_string();
            }
            lines.push(Line {
                source: source.clone(),
                timestamp: last.clone(),
                value,
            });
        }
    }
    // Stable: a file's lines keep their order on equal timestamps.
    lines.sort_by(|a, b| a.timestamp.cmp(&b.timestamp));
    Ok(lines)
}

/// `04:01:02.123456 INFO  agent-1      shown policy call=3 states=40 …`
fn readable(line: &Line) -> String {
    let Value::Object(m) = &line.value else {
        return format!(
            "{:<15} {:<5} {:<12} {}",
            "",
            "",
            line.source,
            line.value.as_str().unwrap_or("")
        );
    };
    let time = line
        .timestamp
        .split_once('T')
        .map_or(line.timestamp.as_str(), |(_, t)| t.trim_end_matches('Z'));
    let level = m.get("level").and_then(Value::as_str).unwrap_or("");
    let mut text = String::new();
    if let Some(Value::Object(fields)) = m.get("fields") {
        if let Some(msg) = fields.get("message") {
            text.push_str(&plain(msg));
        }
        for (k, v) in fields.iter().filter(|(k, _)| *k != "message") {
            text.push_str(&format!(" {k}={}", plain(v)));
        }
    }
    format!("{time:<15} {level:<5} {:<12} {text}", line.source)
}

fn plain(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_merge_in_time_order_and_keep_their_file_order_on_ties() {
        let dir = tempfile::tempdir().unwrap();
        let run = dir.path();
        std::fs::create_dir(run.join("agent-logs")).unwrap();
        let line = |ts: &str, msg: &str| {
            format!(r#"{{"timestamp":"{ts}","level":"INFO","fields":{{"message":"{msg}"}}}}"#)
        };
        std::fs::write(
            run.join("orchestrator.log"),
            [
                line("2026-01-01T00:00:01.000000Z", "o1"),
                line("2026-01-01T00:00:03.000000Z", "o2"),
            ]
            .join("\n"),
        )
        .unwrap();
        std::fs::write(
            run.join("agent-logs/agent-0.log"),
            format!("{}\nnot json\n", line("2026-01-01T00:00:02.000000Z", "a0")),
        )
        .unwrap();
        std::fs::write(
            run.join("agent-logs/agent-1.log"),
            line("2026-01-01T00:00:02.000000Z", "a1"),
        )
        .unwrap();
        let order: Vec<String> = merged(run, None)
            .unwrap()
            .iter()
            .map(|l| format!("{}:{}", l.source, readable(l).rsplit(' ').next().unwrap()))
            .collect();
        assert_eq!(
            order,
            [
                "orchestrator:o1",
                "agent-0:a0",
                "agent-0:json",
                "agent-1:a1",
                "orchestrator:o2"
            ]
        );
        let one = merged(run, Some(1)).unwrap();
        assert!(one.iter().all(|l| l.source != "agent-0"));
        let e = merged(run, Some(7)).unwrap_err();
        assert!(e.to_string().contains("agent 7 left no log"), "{e}");
        assert!(merged(&run.join("nope"), None).is_err());
    }
}
