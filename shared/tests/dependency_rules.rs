//! The dependency rules of docs/ARCHITECTURE.md that the compiler does not
//! check by itself:
//! - `swarm-ppl-shared` depends on no other crate of the workspace
//!   (orchestrator → robot-agent → shared, never back);
//! - the wire (`src/wire/`) and the codec it frames with are plain data:
//!   they import only the codec, the error type and the plain bounds from
//!   the crate, never an algorithm module (`ppl`, `bvr`, `policy`, `rank`,
//!   `teacher`, `demonstrator`, …).

use std::path::{Path, PathBuf};

/// What the wire may import from its own crate.
const WIRE_MAY_IMPORT: [&str; 7] = [
    "wire",
    "codec",
    "error",
    "Error",
    "ErrorKind",
    "Result",
    "limits",
];

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The first path segment of every path into this crate in `source`
/// (`crate::…` in code, `swarm_ppl_shared::…` in doc tests), including each
/// item of a `crate::{a, b::c}` group.
fn crate_imports(source: &str) -> Vec<String> {
    let mut found = Vec::new();
    for root in ["crate::", "swarm_ppl_shared::"] {
        scan(source, root, &mut found);
    }
    found
}

fn scan(source: &str, root: &str, found: &mut Vec<String>) {
    for (at, _) in source.match_indices(root) {
        // `other_crate::` is not `crate::`.
        let before = source[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let rest = &source[at + root.len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 1;
            let end = group
                .char_indices()
                .find(|&(_, c)| {
                    depth += match c {
                        '{' => 1,
                        '}' => -1,
                        _ => 0,
                    };
                    depth == 0
                })
                .map_or(group.len(), |(i, _)| i);
            for item in group[..end].split(',') {
                let head = item.trim().split("::").next().unwrap_or("");
                let head = head.trim_start_matches('{').trim();
                if !head.is_empty() {
                    found.push(head.to_string());
                }
            }
        } else {
            let head: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            found.push(head);
        }
    }
}

#[test]
fn the_wire_imports_no_algorithm_module() {
    let src = manifest_dir().join("src");
    let mut files = Vec::new();
    rust_files(&src.join("wire"), &mut files);
    files.push(src.join("codec.rs"));
    let mut offences = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        for head in crate_imports(&text) {
            if !WIRE_MAY_IMPORT.contains(&head.as_str()) {
                offences.push(format!("{}: crate::{head}", file.display()));
            }
        }
    }
    assert!(
        offences.is_empty(),
        "the wire must stay plain data (docs/ARCHITECTURE.md, Dependency rules):\n{}",
        offences.join("\n")
    );
}

#[test]
fn the_import_scanner_sees_groups_and_paths() {
    let heads = crate_imports(
        "use crate::{codec, bvr::Mu, Error};\nlet x = crate::policy::SENSORS;\n\
         /// use swarm_ppl_shared::ppl::run;",
    );
    assert_eq!(heads, ["codec", "bvr", "Error", "policy", "ppl"]);
    assert!(crate_imports("use other_crate::x;").is_empty());
}

#[test]
fn shared_depends_on_no_other_workspace_crate() {
    let root = manifest_dir().join("..");
    let workspace: toml::Table =
        toml::from_str(&std::fs::read_to_string(root.join("Cargo.toml")).unwrap()).unwrap();
    let members = workspace["workspace"]["members"].as_array().unwrap();
    let names: Vec<String> = members
        .iter()
        .map(|m| {
            let manifest = root.join(m.as_str().unwrap()).join("Cargo.toml");
            let t: toml::Table =
                toml::from_str(&std::fs::read_to_string(manifest).unwrap()).unwrap();
            t["package"]["name"].as_str().unwrap().to_string()
        })
        .collect();
    let own: toml::Table =
        toml::from_str(&std::fs::read_to_string(manifest_dir().join("Cargo.toml")).unwrap())
            .unwrap();
    let own_name = own["package"]["name"].as_str().unwrap();
    for section in ["dependencies", "dev-dependencies", "build-dependencies"] {
        let Some(deps) = own.get(section).and_then(|d| d.as_table()) else {
            continue;
        };
        for dep in deps.keys() {
            assert!(
                dep == own_name || !names.contains(dep),
                "{own_name} [{section}] depends on workspace crate {dep}: \
                 shared is the bottom of orchestrator → robot-agent → shared"
            );
        }
    }
}
