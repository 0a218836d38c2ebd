//! [`FileCheck`]: the size, lines and SHA-256 of one file, as `summary.json`
//! records them for each deterministic file of a run and `integrity.rs`
//! checks them.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::io::Read;
use std::path::Path;

/// Size and SHA-256 of one file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileCheck {
    /// Its size.
    pub bytes: u64,
    /// Its SHA-256, lowercase hex.
    pub sha256: String,
    /// Its lines (`calls.csv`: the header and one per call; `archive.jsonl`:
    /// one per call).
    pub lines: u64,
}

impl FileCheck {
    /// Size, lines and SHA-256 of `path`, read once.
    pub fn of(path: &Path) -> std::io::Result<Self> {
        let mut file = std::fs::File::open(path)?;
        let mut hasher = Sha256::new();
        let mut buf = vec![0u8; 1 << 16];
        let (mut bytes, mut lines) = (0u64, 0u64);
        loop {
            let n = file.read(&mut buf)?;
            if n == 0 {
                break;
            }
            hasher.update(&buf[..n]);
            bytes += n as u64;
            lines += buf[..n].iter().filter(|&&b| b == b'\n').count() as u64;
        }
        Ok(FileCheck {
            bytes,
            sha256: format!("{:x}", hasher.finalize()),
            lines,
        })
    }
}
