//! Helpers the orchestrator's CLI tests share: where the checkout is, a
//! shipped scenario with a shorter horizon so a test is quick, and running
//! the `swarm-ppl` binary of this build. Each test crate uses a subset, so
//! the helpers allow dead code one by one.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root (the checkout).
#[allow(dead_code)]
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// A scenario file like `name` but with a shorter horizon, so tests are quick.
#[allow(dead_code)]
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

/// Run this build's `swarm-ppl` with `args`, logging warnings only.
#[allow(dead_code)]
pub fn swarm_ppl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .unwrap()
}

/// `swarm-ppl args`, which must succeed: its stdout.
#[allow(dead_code)]
pub fn ok(args: &[&str]) -> String {
    let o = swarm_ppl(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// `swarm-ppl args`, which must fail: its stderr.
#[allow(dead_code)]
pub fn refused(args: &[&str]) -> String {
    let o = swarm_ppl(args);
    assert!(!o.status.success(), "{args:?} was accepted");
    String::from_utf8(o.stderr).unwrap()
}

/// `swarm-ppl run SCENARIO --queries Q --transport local EXTRA… --out OUT`
/// (PPL_BvR, one run), which must succeed: its run directory
/// `OUT/ppl-bvr/run-000`.
#[allow(dead_code)]
pub fn local_run(scenario: &str, queries: usize, extra: &[&str], out: &Path) -> PathBuf {
    let queries = queries.to_string();
    let mut args = vec![
        "run",
        scenario,
        "--queries",
        &queries,
        "--transport",
        "local",
    ];
    args.extend(extra);
    args.extend(["--out", out.to_str().unwrap()]);
    ok(&args);
    out.join("ppl-bvr/run-000")
}

/// `run.json` of run directory `run`, parsed.
#[allow(dead_code)]
pub fn run_info(run: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(run.join("run.json")).unwrap()).unwrap()
}
