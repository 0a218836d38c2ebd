//! No import circles in any crate of the workspace (`shared`, `robot-agent`,
//! `orchestrator`): between a crate's top-level modules (`crate::a` ↔
//! `crate::b`), and between the files of one module (`ppl/learner.rs` ↔
//! `ppl/algorithms/ppl.rs`, `commands/plot.rs` ↔ `commands/plot_draw.rs`).
//! Between the crates, Cargo itself refuses a circle.
//!
//! The check reads the sources: every `crate::…` and `super::…` path in a
//! file (in `use` lines and inline, comments stripped) is resolved to the
//! longest module it names. A file's references to its own ancestors are
//! left out (a child naming its parent's re-exports, a parent naming its
//! children: containment, not import); every other reference is an edge.
//! A `#[cfg(test)] mod tests` block at the end of a file is an inline
//! module there, so its `super` is the file itself.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Module = Vec<String>;

/// Every source file of `src/` and its module path.
fn modules(src: &Path) -> BTreeMap<Module, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(src).unwrap().with_extension("");
            let mut m: Module = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().to_string())
                .collect();
            if m.last().is_some_and(|l| l == "mod" || l == "lib") {
                m.pop();
            }
            out.insert(m, std::fs::read_to_string(&path).unwrap());
        }
    }
    out
}

fn ident_end(s: &str) -> usize {
    s.find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len())
}

/// The paths (as segment lists) starting at `s`: `a::b::c`, or
/// `a::{b, c::d}` giving `a::b` and `a::c`.
fn paths_at(s: &str) -> Vec<Vec<String>> {
    let mut prefix = Vec::new();
    let mut rest = s;
    loop {
        let n = ident_end(rest);
        if n == 0 {
            break;
        }
        prefix.push(rest[..n].to_string());
        rest = &rest[n..];
        match rest.strip_prefix("::") {
            Some(r) => rest = r,
            None => return vec![prefix],
        }
    }
    let Some(inner) = rest.strip_prefix('{') else {
        return vec![prefix];
    };
    let mut out = Vec::new();
    let mut depth = 0;
    let mut start = 0;
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                out.extend(item(&prefix, &inner[start..i]));
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.extend(item(&prefix, &inner[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    out
}

fn item(prefix: &[String], text: &str) -> Option<Vec<String>> {
    let t = text.trim();
    let n = ident_end(t);
    (n > 0).then(|| {
        let mut p = prefix.to_vec();
        p.push(t[..n].to_string());
        p
    })
}

/// The modules `file` (module `me`) refers to.
fn references(me: &Module, text: &str, known: &BTreeSet<Module>) -> BTreeSet<Module> {
    let mut out = BTreeSet::new();
    let code: String = text
        .lines()
        .map(|l| l.split("//").next().unwrap())
        .collect::<Vec<_>>()
        .join("\n");
    let tests_from = code.find("#[cfg(test)]\nmod tests").unwrap_or(code.len());
    let code = code.as_str();
    for (i, _) in code
        .match_indices("crate::")
        .chain(code.match_indices("super::"))
    {
        let in_tests = i >= tests_from;
        let before = code[..i].chars().last();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let is_super = code[i..].starts_with("super::");
        if is_super && i >= 7 && code[..i].ends_with("super::") {
            continue; // the tail of a `super::super::` chain
        }
        let mut base: Module = if is_super {
            let mut m = me.clone();
            if in_tests {
                m.push("tests".into());
            }
            m
        } else {
            Vec::new()
        };
        let mut rest = if is_super { &code[i..] } else { &code[i + 7..] };
        while let Some(r) = rest.strip_prefix("super::") {
            base.pop();
            rest = r;
        }
        for path in paths_at(rest) {
            let mut full = base.clone();
            full.extend(path);
            if full.len() == 1 && ["Error", "ErrorKind", "Result"].contains(&full[0].as_str()) {
                full = vec!["error".into()];
            }
            let target = (0..=full.len())
                .rev()
                .map(|n| full[..n].to_vec())
                .find(|m| known.contains(m))
                .unwrap_or_default();
            let related = target.starts_with(me) || me.starts_with(&target);
            if !related {
                out.insert(target);
            }
        }
    }
    out
}

/// A cycle in `graph`, if there is one.
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        done: &mut BTreeSet<String>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        if let Some(k) = path.iter().position(|p| p == n) {
            let mut c = path[k..].to_vec();
            c.push(n.to_string());
            return Some(c);
        }
        if done.contains(n) {
            return None;
        }
        path.push(n.to_string());
        for m in graph.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, graph, done, path) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(n.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|n| visit(n, graph, &mut done, &mut Vec::new()))
}

/// The `src/` of every crate of the workspace, or the one tree
/// MODULE_GRAPH_SRC names (e.g. an older checkout's src/).
fn crate_sources() -> Vec<std::path::PathBuf> {
    if let Some(src) = std::env::var_os("MODULE_GRAPH_SRC") {
        return vec![src.into()];
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    ["shared", "robot-agent", "orchestrator"]
        .iter()
        .map(|c| root.join(c).join("src"))
        .collect()
}

/// The graphs of the crate in `src`: between its top-level modules, and
/// between files under one top-level module.
fn graphs_of(src: &Path) -> [BTreeMap<String, BTreeSet<String>>; 2] {
    let files = modules(src);
    let known: BTreeSet<Module> = files.keys().cloned().collect();
    let (mut top, mut within) = (BTreeMap::new(), BTreeMap::new());
    for (me, text) in &files {
        for target in references(me, text, &known) {
            if me.is_empty() || target.is_empty() {
                continue;
            }
            if me[0] != target[0] {
                top.entry(me[0].clone())
                    .or_insert_with(BTreeSet::new)
                    .insert(target[0].clone());
            } else {
                within
                    .entry(me.join("::"))
                    .or_insert_with(BTreeSet::new)
                    .insert(target.join("::"));
            }
        }
    }
    [top, within]
}

/// The shared crate's graphs (or MODULE_GRAPH_SRC's).
fn graphs() -> [BTreeMap<String, BTreeSet<String>>; 2] {
    graphs_of(&crate_sources()[0])
}

#[test]
fn no_import_circles_between_modules_or_files() {
    for src in crate_sources() {
        let [top, within] = graphs_of(&src);
        let at = src.display();
        assert!(cycle(&top).is_none(), "{at}: modules: {:?}", cycle(&top));
        assert!(
            cycle(&within).is_none(),
            "{at}: files: {:?}",
            cycle(&within)
        );
    }
}

#[test]
fn the_check_reads_every_crate() {
    let sources = crate_sources();
    if sources.len() == 1 {
        return; // MODULE_GRAPH_SRC: one tree only
    }
    let [top, within] = graphs_of(&sources[2]);
    assert!(top["runner"].contains("transport"), "{top:?}");
    assert!(
        within["commands::plot::draw"].contains("commands::plot::stats"),
        "{within:?}"
    );
    let [agent_top, _] = graphs_of(&sources[1]);
    assert!(agent_top["serve"].contains("handle"), "{agent_top:?}");
}

#[test]
fn the_check_sees_the_imports_it_must() {
    let [top, within] = graphs();
    // Known edges: a check that found none would pass vacuously.
    assert!(top["riverswim"].contains("ppl"), "{top:?}");
    assert!(top["ppl"].contains("rank"), "{top:?}");
    assert!(top["scenario"].contains("limits"), "{top:?}");
    assert!(
        within["ppl::algorithms::ppl"].contains("ppl::learner"),
        "{within:?}"
    );
    assert!(
        within["ppl::learner"].contains("ppl::archive"),
        "{within:?}"
    );
    // And it finds a circle when there is one.
    let mut with_circle = top.clone();
    with_circle
        .entry("rank".into())
        .or_default()
        .insert("ppl".into());
    assert!(cycle(&with_circle).is_some());
}
