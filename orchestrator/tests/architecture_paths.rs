//! Every repository path docs/ARCHITECTURE.md names exists: the map may be
//! coarse, but it may not point at a file or folder that moved away.
//! A path is a `backticked` span that starts with one of the repository's
//! top-level folders; an item after it (`params.rs::Algorithm`) is not
//! part of the path.

use std::path::Path;

/// The repository's top-level folders a path in the document starts with.
const ROOTS: [&str; 8] = [
    "shared/",
    "orchestrator/",
    "robot-agent/",
    "tests/",
    "scripts/",
    "docs/",
    "scenarios/",
    "examples/",
];

/// The paths `doc` names, in order (fenced blocks, e.g. a diagram, left
/// out: their fences are backticks too).
fn named_paths(doc: &str) -> Vec<String> {
    let mut prose = String::new();
    let mut fenced = false;
    for line in doc.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced {
            prose.push_str(line);
            prose.push('\n');
        }
    }
    prose
        .split('`')
        .skip(1)
        .step_by(2)
        .filter(|span| ROOTS.iter().any(|r| span.starts_with(r)))
        .map(|span| span.split("::").next().unwrap_or(span).to_string())
        .collect()
}

#[test]
fn every_path_the_architecture_names_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let doc = std::fs::read_to_string(root.join("docs/ARCHITECTURE.md")).unwrap();
    let paths = named_paths(&doc);
    // A check that found nothing would pass vacuously.
    assert!(paths.len() > 50, "only {} paths found", paths.len());
    let missing: Vec<&String> = paths.iter().filter(|p| !root.join(p).exists()).collect();
    assert!(
        missing.is_empty(),
        "docs/ARCHITECTURE.md names paths that do not exist: {missing:?}"
    );
}

#[test]
fn a_path_is_a_backticked_span_under_a_top_level_folder() {
    let doc = "see `shared/src/ppl/params.rs::Algorithm`, `Teacher` and `scripts/` \
               (not `run-XXX/`)\n```\n`docs/in-a-diagram.md`\n```\n";
    assert_eq!(named_paths(doc), ["shared/src/ppl/params.rs", "scripts/"]);
}
