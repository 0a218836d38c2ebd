//! Build-time facts for provenance and the embedded scenarios:
//! - `SWARM_PPL_GIT_COMMIT`: `git rev-parse HEAD` of the checkout when
//!   built, empty without git (uncommitted edits are not detected: the
//!   script reruns when HEAD moves, not on every source change);
//! - `SWARM_PPL_DEP_VERSIONS`: `iceoryx2=…,rapier2d=…` from Cargo.lock;
//! - `OUT_DIR/embedded_scenarios.rs`: every `scenarios/*.toml`, by name.
//!
//! Written by hand: the few lines below need no crate (vergen and friends
//! would pull in a dozen for one `git rev-parse`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let root = manifest.parent().expect("the workspace root").to_path_buf();
    println!("cargo:rustc-env=SWARM_PPL_GIT_COMMIT={}", git_commit(&root));
    println!(
        "cargo:rustc-env=SWARM_PPL_DEP_VERSIONS={}",
        dep_versions(&root.join("Cargo.lock"), &["iceoryx2", "rapier2d"])
    );
    embed_scenarios(&root.join("scenarios"));
    println!(
        "cargo:rerun-if-changed={}",
        root.join("Cargo.lock").display()
    );
    // HEAD moves on checkout, the branch it names on commit. Without git
    // (a source tarball) neither is watched.
    let branch = git(&root, &["rev-parse", "--symbolic-full-name", "HEAD"]);
    for f in ["HEAD"].into_iter().chain(branch.as_deref()) {
        if let Some(p) = git_path(&root, f) {
            println!("cargo:rerun-if-changed={}", p.display());
        }
    }
}

fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn git_path(root: &Path, name: &str) -> Option<PathBuf> {
    let p = PathBuf::from(git(root, &["rev-parse", "--git-path", name])?);
    let p = if p.is_absolute() { p } else { root.join(p) };
    p.exists().then_some(p)
}

fn git_commit(root: &Path) -> String {
    git(root, &["rev-parse", "HEAD"]).unwrap_or_default()
}

/// `name=version` of each package in Cargo.lock, comma-separated.
fn dep_versions(lock: &Path, names: &[&str]) -> String {
    let text = std::fs::read_to_string(lock).unwrap_or_default();
    let mut found = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let Some(name) = line
            .strip_prefix("name = \"")
            .and_then(|n| n.strip_suffix('"'))
        else {
            continue;
        };
        if names.contains(&name) {
            if let Some(v) = lines
                .next()
                .and_then(|l| l.strip_prefix("version = \""))
                .and_then(|v| v.strip_suffix('"'))
            {
                found.push(format!("{name}={v}"));
            }
        }
    }
    found.join(",")
}

fn embed_scenarios(dir: &Path) {
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "toml"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    let mut code = String::from(
        "/// Every `scenarios/*.toml` of the source tree: (name, text).\n\
         pub const EMBEDDED: &[(&str, &str)] = &[\n",
    );
    for f in &files {
        let name = f.file_stem().expect("a file name").to_string_lossy();
        code.push_str(&format!(
            "    ({name:?}, include_str!({:?})),\n",
            f.display().to_string()
        ));
    }
    code.push_str("];\n");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets it"));
    std::fs::write(out.join("embedded_scenarios.rs"), code).expect("writing OUT_DIR");
}
