//! `archive.jsonl`: one [`Archived`] per line, every policy shown.

use anyhow::{Context, Result};
use std::io::BufRead;
use std::path::Path;
use swarm_ppl_shared::ppl::Archived;

/// Every policy of an `archive.jsonl`, in call order; an error names the
/// file and line.
pub fn read_archive(path: &Path) -> Result<Vec<Archived>> {
    let file = std::fs::File::open(path).map_err(|e| swarm_ppl_shared::Error::io(path, e))?;
    let mut out = Vec::new();
    for (k, line) in std::io::BufReader::new(file).lines().enumerate() {
        let line = line.map_err(|e| swarm_ppl_shared::Error::io(path, e))?;
        if line.trim().is_empty() {
            continue;
        }
        let shown: Archived = serde_json::from_str(&line)
            .with_context(|| format!("{}:{}: not an archived policy", path.display(), k + 1))?;
        out.push(shown);
    }
    Ok(out)
}
