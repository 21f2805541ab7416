//! No circles between the files of a crate: within every crate of the
//! workspace, the graph of `crate::module` and `super::module` paths in the
//! code (comments and test modules left out) has no cycle. Cargo already
//! refuses circles between crates; this guards the style rule one level
//! down, where the compiler allows them.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

#[test]
fn no_file_of_a_crate_depends_on_itself_through_others() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates");
    let mut circles = Vec::new();
    let mut crates: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    crates.sort();
    for krate in crates {
        let src = krate.join("src");
        if !src.is_dir() {
            continue;
        }
        let graph = module_graph(&src);
        for cycle in cycles(&graph) {
            circles.push(format!("{}: {}", krate.display(), cycle.join(", ")));
        }
    }
    assert!(
        circles.is_empty(),
        "circles between files:\n{}",
        circles.join("\n")
    );
}

/// The finder itself finds a circle it is shown (a test that can fail).
#[test]
fn a_circle_of_three_files_is_found() {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")] {
        g.entry(a.into()).or_default().insert(b.into());
        g.entry(b.into()).or_default();
    }
    g.entry("d".into()).or_default();
    let found = cycles(&g);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0], ["a", "b", "c"]);
}

/// Module name (`plot::figure`, `""` for lib.rs) -> the modules it names.
fn module_graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mut texts = BTreeMap::new();
    collect(src, src, &mut texts);
    let names: BTreeSet<String> = texts.keys().cloned().collect();
    let reexports = reexports(texts.get("").map_or("", String::as_str), &names);
    texts
        .iter()
        .map(|(name, text)| {
            let mut out = BTreeSet::new();
            let parent = name.rsplit_once("::").map_or("", |(p, _)| p);
            for (prefix, base) in [("crate::", String::new()), ("super::", parent.to_string())] {
                for (at, _) in text.match_indices(prefix) {
                    let before = text[..at].chars().next_back();
                    if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                        continue;
                    }
                    for path in paths_at(&text[at + prefix.len()..]) {
                        let path: Vec<&str> = path.split("::").collect();
                        // The longest prefix of the path that is a module, or
                        // for `crate::Item`, the module lib.rs re-exports it from.
                        let module = (1..=path.len()).rev().find_map(|k| {
                            let rel = path[..k].join("::");
                            let full = if base.is_empty() {
                                rel
                            } else {
                                format!("{base}::{rel}")
                            };
                            names.contains(&full).then_some(full)
                        });
                        let module = module.or_else(|| {
                            (prefix == "crate::")
                                .then(|| reexports.get(path[0]).cloned())
                                .flatten()
                        });
                        if let Some(m) = module {
                            out.insert(m);
                        }
                    }
                }
            }
            out.remove(name);
            out.remove("");
            (name.clone(), out)
        })
        .collect()
}

/// The paths a `crate::` or `super::` prefix leads to: one (`a::b`), or
/// each of a group (`{a::b, c}`, nested groups by their leading path).
fn paths_at(rest: &str) -> Vec<String> {
    let ident = |c: char| c.is_alphanumeric() || c == '_' || c == ':';
    if !rest.starts_with('{') {
        return vec![rest.split(|c| !ident(c)).next().unwrap_or("").to_string()];
    }
    let (mut depth, mut end) = (0, rest.len());
    for (i, c) in rest.char_indices() {
        depth += match c {
            '{' => 1,
            '}' => -1,
            _ => 0,
        };
        if depth == 0 {
            end = i;
            break;
        }
    }
    let mut out = Vec::new();
    let (mut depth, mut item) = (0, String::new());
    for c in rest[1..end].chars().chain([',']) {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                let lead: String = item.trim().chars().take_while(|&c| ident(c)).collect();
                out.push(lead.trim_end_matches(':').to_string());
                item.clear();
                continue;
            }
            _ => {}
        }
        item.push(c);
    }
    out
}

/// Item name -> the module lib.rs's `pub use module::{...}` takes it from
/// (`crate::Item` names that module).
fn reexports(lib: &str, names: &BTreeSet<String>) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for stmt in lib.split(';') {
        let Some(at) = stmt.find("pub use ") else {
            continue;
        };
        let body: String = stmt[at + 8..].split_whitespace().collect();
        let (module, items) = match body.split_once("::{") {
            Some((m, rest)) => (m.to_string(), rest.trim_end_matches('}').to_string()),
            None => match body.rsplit_once("::") {
                Some((m, item)) => (m.to_string(), item.to_string()),
                None => continue,
            },
        };
        if !names.contains(&module) {
            continue;
        }
        for item in items.split(',').filter(|i| !i.is_empty()) {
            let name = item.rsplit("::").next().unwrap_or(item);
            out.insert(name.to_string(), module.clone());
        }
    }
    out
}

/// Each .rs file under `dir` as (module name, its code without comments
/// and without its `#[cfg(test)] mod tests`).
fn collect(src: &Path, dir: &Path, out: &mut BTreeMap<String, String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            collect(src, &path, out);
            continue;
        }
        if path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let rel = path.strip_prefix(src).unwrap().with_extension("");
        let mut name = rel.to_string_lossy().replace('/', "::");
        for leaf in ["lib", "main", "mod"] {
            if name == leaf {
                name.clear();
            } else if let Some(p) = name.strip_suffix(&format!("::{leaf}")) {
                name = p.to_string();
            }
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let code = text.split("#[cfg(test)]\nmod tests").next().unwrap_or("");
        let code: String = code
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        out.insert(name, code);
    }
}

/// The circles of `g`: its strongly connected components of more than one
/// module, each as its sorted members.
fn cycles(g: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    let reach = |from: &str| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.to_string()];
        while let Some(v) = stack.pop() {
            for w in g.get(&v).into_iter().flatten() {
                if seen.insert(w.clone()) {
                    stack.push(w.clone());
                }
            }
        }
        seen
    };
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for v in g.keys() {
        if done.contains(v) || !reach(v).contains(v) {
            continue;
        }
        // Its component: the modules it reaches that reach it back.
        let comp: Vec<String> = reach(v)
            .into_iter()
            .filter(|w| reach(w).contains(v))
            .collect();
        done.extend(comp.iter().cloned());
        out.push(comp);
    }
    out
}
