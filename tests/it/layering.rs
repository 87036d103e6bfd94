//! The module picture is acyclic: no top-level module of the crate imports from one that imports
//! it back (directly or through others).
//!
//! The test reads `src/`, takes every `crate::<module>` path outside comments as an edge from the
//! file's top-level module to `<module>`, and looks for a cycle. The crate root (`lib.rs`) only
//! declares modules and re-exports, so it is not a node; a module's reference to itself is not an
//! edge. The order it prints (bottom first) is the layering `docs/architecture.md` describes.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("read src") {
        let p = entry.expect("dir entry").path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The top-level module a file belongs to (`src/waves/rao.rs` → `waves`).
fn top_module(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?.to_owned();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_owned();
    (name != "lib").then_some(name)
}

/// Code with `//` comments removed (doc links name modules without importing them).
fn code_lines(text: &str) -> impl Iterator<Item = &str> {
    text.lines().map(|l| match l.find("//") {
        Some(i) => &l[..i],
        None => l,
    })
}

/// Every `crate::name` in `line`, including those inside `use crate::{a::x, b::y}` groups.
fn crate_refs(line: &str, out: &mut BTreeSet<String>) {
    let mut rest = line;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for item in group[..end].split(',') {
                let name: String = item
                    .trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !name.is_empty() {
                    out.insert(name);
                }
            }
        } else {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
}

fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let modules: BTreeSet<String> = files.iter().filter_map(|f| top_module(&src, f)).collect();
    let mut g: BTreeMap<String, BTreeSet<String>> = modules
        .iter()
        .map(|m| (m.clone(), BTreeSet::new()))
        .collect();
    for f in &files {
        let Some(from) = top_module(&src, f) else {
            continue;
        };
        let text = std::fs::read_to_string(f).expect("read source");
        let mut refs = BTreeSet::new();
        for line in code_lines(&text) {
            crate_refs(line, &mut refs);
        }
        for to in refs {
            assert!(
                modules.contains(&to),
                "{} refers to `crate::{to}`, which is not a module (import through the module \
                 that defines it, not through a re-export at the crate root)",
                f.display()
            );
            if to != from {
                g.get_mut(&from).expect("node").insert(to);
            }
        }
    }
    g
}

/// A topological order (dependencies first; `error` last), or the modules left on a cycle.
fn layers(g: &BTreeMap<String, BTreeSet<String>>) -> Result<Vec<String>, Vec<String>> {
    let mut left: BTreeMap<&String, BTreeSet<&String>> = g
        .iter()
        .map(|(k, v)| (k, v.iter().collect::<BTreeSet<_>>()))
        .collect();
    let mut order = Vec::new();
    loop {
        let mut ready: Vec<&String> = left
            .iter()
            .filter(|(_, deps)| deps.is_empty())
            .map(|(k, _)| *k)
            .collect();
        // The crate-wide error is the documented top: printed last, after every module it
        // could wrap (a module ready in the same round as it goes first).
        if left.len() > 1 && ready.len() > 1 {
            ready.retain(|m| m.as_str() != "error");
        }
        if ready.is_empty() {
            break;
        }
        for r in ready {
            left.remove(r);
            for deps in left.values_mut() {
                deps.remove(r);
            }
            order.push(r.clone());
        }
    }
    if left.is_empty() {
        Ok(order)
    } else {
        Err(left.keys().map(|k| (*k).clone()).collect())
    }
}

#[test]
fn module_imports_are_acyclic() {
    let g = graph();
    match layers(&g) {
        Ok(order) => println!("layers, bottom first: {}", order.join(" < ")),
        Err(cycle) => {
            let detail: Vec<String> = cycle.iter().map(|m| format!("{m} -> {:?}", g[m])).collect();
            panic!("modules on an import cycle:\n{}", detail.join("\n"));
        }
    }
}

#[test]
fn the_bottom_and_the_top() {
    let g = graph();
    // The base: validation imports nothing but the float bound.
    let allowed: BTreeSet<String> = ["scalar".to_owned()].into();
    assert!(g["validate"].is_subset(&allowed), "{:?}", g["validate"]);
    assert!(g["scalar"].is_empty(), "{:?}", g["scalar"]);
    // The top: nothing imports the crate-wide error.
    for (m, deps) in &g {
        assert!(
            !deps.contains("error") || m == "error",
            "{m} imports `error`"
        );
    }
}

#[test]
fn the_plant_description_sits_above_the_loop() {
    let g = graph();
    // `spec` builds the closed loop's objects from one description: it uses `simulation`, and
    // only the crate-wide error (the top) may use it.
    assert!(g["spec"].contains("simulation"), "{:?}", g["spec"]);
    for (m, deps) in &g {
        assert!(
            !deps.contains("spec") || m == "error",
            "{m} imports `spec`, which sits above every module but `error`"
        );
    }
}

#[test]
fn the_parser_sees_grouped_and_inline_paths() {
    let mut refs = BTreeSet::new();
    crate_refs(
        "use crate::{frames::PointMotion, ship::ShipMotion}; let x = crate::trig::sin_cos(a);",
        &mut refs,
    );
    let want: BTreeSet<String> = ["frames", "ship", "trig"].map(str::to_owned).into();
    assert_eq!(refs, want);
    let mut g = BTreeMap::new();
    g.insert("a".to_owned(), ["b".to_owned()].into());
    g.insert("b".to_owned(), ["a".to_owned()].into());
    assert!(layers(&g).is_err());
}

/// Inside `simulation/` (the closed loop) the module file only declares its files and
/// re-exports them, so no file of the module imports back from the module that contains it:
/// every `super::` path in code names a sibling file (`super::config::SimConfig`), never an
/// item of `mod.rs`.
#[test]
fn the_loops_files_do_not_import_from_their_module() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/simulation");
    let module = std::fs::read_to_string(dir.join("mod.rs")).expect("read mod.rs");
    let mut siblings = BTreeSet::new();
    for line in code_lines(&module) {
        let line = line.trim();
        if line.is_empty() || line.starts_with("#[") {
            continue;
        }
        // A private file or a public submodule (`pub mod columns;`): both only declarations.
        if let Some(name) = line
            .strip_prefix("mod ")
            .or_else(|| line.strip_prefix("pub mod "))
        {
            siblings.insert(name.trim_end_matches(';').to_owned());
            continue;
        }
        assert!(
            line.starts_with("pub use ")
                || line.starts_with("pub(crate) use ")
                || line.starts_with("//"),
            "simulation/mod.rs defines more than declarations and re-exports: `{line}`"
        );
    }
    assert!(
        siblings.contains("plant") && siblings.contains("system") && siblings.contains("any_plant"),
        "{siblings:?}"
    );
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).expect("read simulation/") {
        let path = entry.expect("entry").path();
        if path.file_name().is_some_and(|n| n == "mod.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("read file");
        // Above the unit tests (whose `use super::*` is the file itself).
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        for line in code_lines(code) {
            let mut rest = line;
            while let Some(i) = rest.find("super::") {
                rest = &rest[i + "super::".len()..];
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                let name = if name.is_empty() && rest.starts_with('{') {
                    panic!(
                        "{}: a grouped `super::{{…}}` import: name the sibling file",
                        path.display()
                    );
                } else {
                    name
                };
                assert!(
                    siblings.contains(&name),
                    "{}: `super::{name}` is not a sibling file of simulation/",
                    path.display()
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 10, "{checked}");
}

/// Proptest replays the failures saved for `tests/it/<name>.rs` from
/// `tests/proptest-regressions/<name>.txt` (its source-parallel persistence; likewise for
/// `tests/closed_loop/`). A file saved
/// anywhere else under `tests/` is never read, so a regression kept there would never run.
#[test]
fn proptest_regressions_sit_where_proptest_reads_them() {
    let tests = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let mut stray = Vec::new();
    let mut stack = vec![tests.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("read tests") {
            let p = entry.expect("dir entry").path();
            if p.is_dir() {
                stack.push(p);
            } else if p.to_string_lossy().ends_with(".proptest-regressions") {
                stray.push(p);
            }
        }
    }
    assert!(
        stray.is_empty(),
        "regression files proptest does not read: {stray:?}"
    );
    let saved = tests.join("proptest-regressions");
    for entry in std::fs::read_dir(&saved).expect("read tests/proptest-regressions") {
        let p = entry.expect("dir entry").path();
        let stem = p.file_stem().and_then(|s| s.to_str()).expect("file name");
        let found = ["it", "closed_loop"]
            .iter()
            .any(|bin| tests.join(bin).join(format!("{stem}.rs")).is_file());
        assert!(found, "{} has no test file of that name", p.display());
    }
}
