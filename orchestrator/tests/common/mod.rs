//! Helpers the orchestrator's CLI tests share: where the checkout is, and a
//! shipped scenario with a shorter horizon so a test is quick.

use std::path::{Path, PathBuf};

/// The workspace root (the checkout).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// A scenario file like `name` but with a shorter horizon, so tests are quick.
pub fn short_scenario(dir: &Path, name: &str, horizon: u32) -> PathBuf {
    let text = std::fs::read_to_string(repo_root().join("scenarios").join(name)).unwrap();
    assert!(text.contains("horizon = 2000"), "{name} states its horizon");
    let path = dir.join(name);
    std::fs::write(
        &path,
        text.replace("horizon = 2000", &format!("horizon = {horizon}")),
    )
    .unwrap();
    path
}
