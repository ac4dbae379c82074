//! The house's shape, checked: no source file a reader cannot hold (600 lines; tests
//! 1 000), and no cycle of imports between the modules of a crate (a module may use its
//! ancestors' items, as a child uses its parent's face; any other loop fails).
#![cfg(not(target_arch = "wasm32"))]
#![allow(clippy::unwrap_used)] // test code

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The crates' source roots: (crate, its src folder).
fn crates() -> Vec<(String, PathBuf)> {
    let mut v = vec![("brakevib".to_owned(), Path::new(ROOT).join("src"))];
    for name in ["numerics", "physics", "study", "view"] {
        v.push((
            name.to_owned(),
            Path::new(ROOT).join("crates").join(name).join("src"),
        ));
    }
    v
}

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_file_is_longer_than_a_reader_can_hold() {
    let mut files = Vec::new();
    for (_, src) in crates() {
        rs_files(&src, &mut files);
    }
    for dir in ["tests", "benches"] {
        rs_files(&Path::new(ROOT).join(dir), &mut files);
    }
    for c in ["numerics", "physics", "study", "view"] {
        let t = Path::new(ROOT).join("crates").join(c).join("tests");
        if t.is_dir() {
            rs_files(&t, &mut files);
        }
    }
    let mut long = Vec::new();
    for f in &files {
        let rel = f.strip_prefix(ROOT).unwrap().to_string_lossy().into_owned();
        let is_test =
            rel.starts_with("tests/") || rel.contains("/tests/") || rel.ends_with("tests.rs");
        let limit = if is_test { 1000 } else { 600 };
        let n = std::fs::read_to_string(f).unwrap().lines().count();
        if n > limit {
            long.push(format!("{rel}: {n} lines (limit {limit})"));
        }
    }
    assert!(files.len() > 50, "found only {} files", files.len());
    assert!(
        long.is_empty(),
        "split these along their concerns: {long:#?}"
    );
}

/// The module path of a source file under `src` (`a/b.rs`, `a/b/mod.rs` → `a::b`).
fn module_of(src: &Path, f: &Path) -> Vec<String> {
    let rel = f.strip_prefix(src).unwrap();
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap();
    let stem = last.trim_end_matches(".rs");
    if !matches!(stem, "mod" | "lib" | "main") {
        parts.push(stem.to_owned());
    }
    parts
}

/// The paths a file names: `crate::a::b…` and `super::…` (resolved from `module`).
fn referenced(text: &str, module: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        for (start, base) in [
            ("crate::", Vec::new()),
            ("super::", {
                let mut m = module.to_vec();
                m.pop();
                m
            }),
        ] {
            let mut rest = code;
            while let Some(i) = rest.find(start) {
                // Not part of a longer identifier (`$crate::`, `mycrate::`).
                let before = rest[..i].chars().last();
                rest = &rest[i + start.len()..];
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
                    continue;
                }
                let mut path = base.clone();
                let mut tail = rest;
                loop {
                    let ident: String = tail
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if ident.is_empty() {
                        // `use super::{a, b}` or `crate::{…}`: each name in the braces.
                        if let Some(inner) = tail.strip_prefix('{') {
                            let inner = inner.split('}').next().unwrap_or("");
                            for name in inner.split(',') {
                                let name = name.trim().split("::").next().unwrap_or("").trim();
                                if !name.is_empty() && name != "self" {
                                    let mut p = path.clone();
                                    p.push(name.to_owned());
                                    out.push(p);
                                }
                            }
                        }
                        break;
                    }
                    path.push(ident.clone());
                    tail = &tail[ident.len()..];
                    match tail.strip_prefix("::") {
                        Some(t) => tail = t,
                        None => break,
                    }
                }
                out.push(path);
            }
        }
    }
    out
}

#[test]
fn no_crate_has_a_cycle_of_module_imports() {
    let mut cycles = Vec::new();
    for (name, src) in crates() {
        let mut files = Vec::new();
        rs_files(&src, &mut files);
        let modules: BTreeMap<Vec<String>, PathBuf> = files
            .iter()
            .map(|f| (module_of(&src, f), f.clone()))
            .collect();
        // The longest prefix of `path` that is a module of the crate.
        let resolve = |path: &[String]| -> Option<Vec<String>> {
            (1..=path.len())
                .rev()
                .map(|n| path[..n].to_vec())
                .find(|p| modules.contains_key(p))
        };
        let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
        for (m, f) in &modules {
            let text = std::fs::read_to_string(f).unwrap();
            for path in referenced(&text, m) {
                let Some(target) = resolve(&path) else {
                    continue;
                };
                // A module's own items, its ancestors' and its descendants' are no loop.
                if target.starts_with(m) || m.starts_with(&target) {
                    continue;
                }
                edges.entry(m.clone()).or_default().insert(target);
            }
        }
        // Depth-first search for a back edge.
        fn visit(
            n: &Vec<String>,
            edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
            state: &mut BTreeMap<Vec<String>, u8>,
            stack: &mut Vec<Vec<String>>,
            found: &mut Vec<String>,
        ) {
            state.insert(n.clone(), 1);
            stack.push(n.clone());
            for t in edges.get(n).into_iter().flatten() {
                match state.get(t).copied().unwrap_or(0) {
                    0 => visit(t, edges, state, stack, found),
                    1 => {
                        let i = stack.iter().position(|s| s == t).unwrap_or(0);
                        let names: Vec<String> = stack[i..].iter().map(|s| s.join("::")).collect();
                        found.push(format!("{} → {}", names.join(" → "), t.join("::")));
                    }
                    _ => {}
                }
            }
            stack.pop();
            state.insert(n.clone(), 2);
        }
        let mut state = BTreeMap::new();
        let mut found = Vec::new();
        for m in modules.keys() {
            if state.get(m).copied().unwrap_or(0) == 0 {
                visit(m, &edges, &mut state, &mut Vec::new(), &mut found);
            }
        }
        cycles.extend(found.into_iter().map(|c| format!("{name}: {c}")));
    }
    assert!(cycles.is_empty(), "module cycles: {cycles:#?}");
}

#[test]
fn the_cycle_check_sees_a_loop_and_passes_a_parent() {
    let m = |s: &str| s.split("::").map(String::from).collect::<Vec<_>>();
    let refs = referenced(
        "use crate::paper::run::{surface, nonlinear_because};\nuse super::{kmh, Results};",
        &m("paper::block"),
    );
    assert!(refs.contains(&m("paper::run::surface")));
    assert!(refs.contains(&m("paper::kmh")));
    assert!(referenced("$crate::choice::Choice", &m("a")).is_empty());
}
