//! The crate's layers, checked from its sources: every `crate::` path in library code (test
//! files and `#[cfg(test)] mod tests` blocks left out) must point to the same top-level
//! module or to one in a lower layer of [`LAYERS`], and the submodules of each module must
//! not import each other in a cycle. `ARCHITECTURE.md` draws the same table.
//!
//! How it reads the sources: a file's module is its path under `src/` (`engine/scanline/cut.rs`
//! is `engine::scanline::cut`, a `mod.rs` is its folder); a path `crate::a::b::…` names the
//! longest module prefix that exists; `super::` is resolved against the file's module. Lines
//! that are comments (`//`, `//!`, `///`) are skipped, so doc links do not count: a doc
//! comment may point anywhere.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Top-level modules from the bottom up; a module may use those in earlier rows, and those
/// in its own row only if it is itself listed there (rows are sets of independent modules
/// that must not import each other).
const LAYERS: &[&[&str]] = &[
    &[
        "num",
        "quadrature",
        "edge",
        "film",
        "blend",
        "texture",
        "simd",
    ],
    &["filter", "metrics"],
    &["error"],
    &["camera"],
    &["scene"],
    &["setup"],
    &["accel", "sample"],
    &["visibility", "builtin"],
    &["method", "animation"],
    &["frame"],
    &["engine"],
    &["render"],
    &["study", "compare", "temporal"],
];

/// Files that hold only tests (declared under `#[cfg(test)]`), besides everything in a
/// `tests/` folder.
const TEST_FILES: &[&str] = &["tests.rs", "testutil.rs"];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// `engine/scanline/cut.rs` → `["engine", "scanline", "cut"]`; `lib.rs` → `[]`.
fn module_of(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

/// Library code of a file: the text before its `#[cfg(test)] mod tests {` block (tests come
/// last in every file), without comment lines.
fn code(text: &str) -> String {
    let block = [
        "#[cfg(test)]\nmod tests {",
        "#[cfg(test)]\npub(crate) mod tests {",
    ]
    .iter()
    .filter_map(|p| text.find(p))
    .min();
    let text = match block {
        Some(i) => &text[..i],
        None => text,
    };
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every module path a file's code names through `crate::` or `super::`, as written (the
/// identifiers after the prefix).
fn named_paths(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    for prefix in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(k) = code[from..].find(prefix) {
            let start = from + k;
            from = start + prefix.len();
            if start > 0 && (bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_') {
                continue;
            }
            let mut base: Vec<String> = if prefix == "crate::" {
                Vec::new()
            } else {
                // `super` of module `a::b` is `a`, whether it is `a/b.rs` or `a/b/mod.rs`.
                let mut m = module.to_vec();
                m.pop();
                m
            };
            let rest = &code[from..];
            let mut rest_iter = rest;
            // Further `super::` hops.
            while let Some(r) = rest_iter.strip_prefix("super::") {
                base.pop();
                rest_iter = r;
            }
            let ident: String = rest_iter
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            for part in ident.split("::").filter(|p| !p.is_empty()) {
                base.push(part.to_string());
            }
            out.push(base);
        }
    }
    out
}

struct Crate {
    modules: BTreeSet<Vec<String>>,
    /// (from module, to module) for every resolved path.
    edges: BTreeSet<(Vec<String>, Vec<String>)>,
}

fn read_crate() -> Crate {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let modules: BTreeSet<Vec<String>> = files
        .iter()
        .map(|p| module_of(p.strip_prefix(&src).unwrap()))
        .collect();
    let mut edges = BTreeSet::new();
    for p in &files {
        let name = p.file_name().unwrap().to_string_lossy();
        let rel = p.strip_prefix(&src).unwrap();
        if TEST_FILES.contains(&name.as_ref()) || rel.iter().any(|c| c == "tests") {
            continue;
        }
        let from = module_of(rel);
        let text = std::fs::read_to_string(p).unwrap();
        for path in named_paths(&code(&text), &from) {
            // The longest prefix that is a module.
            let to = (0..=path.len())
                .rev()
                .map(|n| path[..n].to_vec())
                .find(|m| modules.contains(m))
                .unwrap_or_default();
            if to != from {
                edges.insert((from.clone(), to));
            }
        }
    }
    Crate { modules, edges }
}

fn layer_of(top: &str) -> Option<usize> {
    LAYERS.iter().position(|row| row.contains(&top))
}

#[test]
fn every_top_level_module_is_in_the_layer_table() {
    let c = read_crate();
    let tops: BTreeSet<&str> = c
        .modules
        .iter()
        .filter_map(|m| m.first().map(String::as_str))
        .filter(|t| !TEST_FILES.contains(&format!("{t}.rs").as_str()))
        .collect();
    for t in tops {
        assert!(layer_of(t).is_some(), "module `{t}` is missing from LAYERS");
    }
}

#[test]
fn no_module_imports_from_its_own_layer_or_above() {
    let c = read_crate();
    let mut wrong = Vec::new();
    for (from, to) in &c.edges {
        let (Some(a), Some(b)) = (from.first(), to.first()) else {
            continue; // lib.rs, or a path to the crate root's re-exports
        };
        if a == b {
            continue;
        }
        let (la, lb) = (layer_of(a).unwrap(), layer_of(b).unwrap());
        if lb >= la {
            wrong.push(format!("{} -> {}", from.join("::"), to.join("::")));
        }
    }
    assert!(
        wrong.is_empty(),
        "upward or sideways imports:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn no_root_paths_in_the_library() {
    // `crate::Image` and the like (the root's re-exports) would hide which layer is used.
    let c = read_crate();
    let rooted: Vec<String> = c
        .edges
        .iter()
        .filter(|(from, to)| to.is_empty() && !from.is_empty())
        .map(|(from, _)| from.join("::"))
        .collect();
    assert!(
        rooted.is_empty(),
        "paths through the crate root in: {rooted:?}"
    );
}

#[test]
fn sibling_submodules_do_not_import_each_other_in_a_cycle() {
    let c = read_crate();
    // Edges between siblings (same parent), as a graph per parent.
    let mut graph: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (from, to) in &c.edges {
        let n = from.len().min(to.len());
        let common = (0..n).take_while(|&k| from[k] == to[k]).count();
        if common < from.len() && common < to.len() {
            let a = from[..=common].to_vec();
            let b = to[..=common].to_vec();
            graph.entry(a).or_default().insert(b);
        }
    }
    // Depth-first search for a cycle.
    fn visit(
        n: &Vec<String>,
        g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
    ) -> Option<Vec<Vec<String>>> {
        match state.get(n) {
            Some(2) => return None,
            Some(1) => {
                let k = stack.iter().position(|m| m == n).unwrap();
                return Some(stack[k..].to_vec());
            }
            _ => {}
        }
        state.insert(n.clone(), 1);
        stack.push(n.clone());
        for m in g.get(n).into_iter().flatten() {
            if let Some(cycle) = visit(m, g, state, stack) {
                return Some(cycle);
            }
        }
        stack.pop();
        state.insert(n.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in graph.keys() {
        if let Some(cycle) = visit(n, &graph, &mut state, &mut Vec::new()) {
            let names: Vec<String> = cycle.iter().map(|m| m.join("::")).collect();
            panic!("import cycle: {}", names.join(" -> "));
        }
    }
}

#[test]
fn the_checker_sees_imports() {
    // The reader itself: it must find the edges this crate is known to have, or the tests
    // above would pass on nothing.
    let c = read_crate();
    let has = |a: &str, b: &str| {
        let split = |s: &str| s.split("::").map(String::from).collect::<Vec<_>>();
        c.edges.contains(&(split(a), split(b)))
    };
    assert!(has("engine", "frame"));
    assert!(has("engine::scanline::cut", "engine::scanline::spans"));
    assert!(has("frame", "setup"));
    assert!(c.edges.len() > 100, "{} edges", c.edges.len());
}
