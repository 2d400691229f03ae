//! Architecture invariants (ARCHITECTURE.md), checked on the source text:
//! the core knows no serde, JS or I/O; only `src/wasm/` knows wasm-bindgen.

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn sources(sub: &str) -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(sub);
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    // Code only: comments may name what the code must not use.
    let code = |t: String| t.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n");
    files.into_iter().map(|p| (p.clone(), code(std::fs::read_to_string(&p).unwrap()))).collect()
}

#[test]
fn the_core_is_pure() {
    let files = sources("src/model");
    assert!(files.len() >= 10, "src/model not found");
    for (path, text) in files {
        for banned in
            ["serde", "wasm_bindgen", "js_sys", "web_sys", "std::fs", "std::io", "println!", "eprintln!", "plotters"]
        {
            assert!(!text.contains(banned), "{} uses `{banned}`: the core is nalgebra + std only", path.display());
        }
        assert!(!text.contains("crate::api"), "{}: the core must not depend on the api", path.display());
    }
}

#[test]
fn only_the_wasm_module_knows_wasm_bindgen() {
    let face = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/wasm");
    let files = sources("src");
    assert!(files.iter().any(|(p, _)| p.starts_with(&face)), "src/wasm/ not found");
    for (path, text) in files {
        if path.starts_with(&face) {
            continue;
        }
        for banned in ["wasm_bindgen", "js_sys", "web_sys", "JsValue"] {
            assert!(!text.contains(banned), "{} mentions `{banned}` outside src/wasm/", path.display());
        }
    }
}

#[test]
fn every_source_file_says_what_it_is_for() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("//!"), "{} does not open with a //! line", path.display());
    }
}

/// The model's modules in their layer order, read from the list in
/// `src/model/mod.rs`'s docs ("error → pose → … → trajectory").
fn model_layers() -> Vec<String> {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/model/mod.rs")).unwrap();
    let list: String = text
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .skip_while(|l| !l.contains('→'))
        .take_while(|l| !l.trim().is_empty())
        .collect::<Vec<_>>()
        .join(" ");
    list.split('→').map(|m| m.trim().trim_end_matches('.').to_string()).collect()
}

/// The model is layered without a circle: each module imports only from
/// modules listed before it in `src/model/mod.rs`, and every module is
/// listed.
#[test]
fn the_model_imports_only_downward() {
    let layers = model_layers();
    assert!(layers.len() >= 15, "no layer list in src/model/mod.rs: {layers:?}");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/model");
    let rank = |m: &str| layers.iter().position(|l| l == m);
    for (path, text) in sources("src/model") {
        let rel = path.strip_prefix(&root).unwrap();
        let top = rel.components().next().unwrap().as_os_str().to_str().unwrap().trim_end_matches(".rs").to_string();
        if top == "mod" {
            continue;
        }
        let me = rank(&top).unwrap_or_else(|| panic!("src/model/{top} is not in the layer list of src/model/mod.rs"));
        // Code outside the unit tests.
        let code = text.split("#[cfg(test)]").next().unwrap();
        let nested = rel.components().count() > 1;
        for (pattern, from_sub) in [("super::", false), ("crate::model::", true)] {
            for (k, _) in code.match_indices(pattern) {
                // `super::` inside a nested module (workspace/*) means a sibling.
                if pattern == "super::" && nested {
                    continue;
                }
                let rest = &code[k + pattern.len()..];
                let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                let Some(other) = rank(&name) else {
                    assert!(from_sub || name.is_empty(), "{}: unknown module `{name}`", path.display());
                    continue;
                };
                assert!(
                    other < me || name == top,
                    "{} imports `{name}`, which is above it in the layer order {layers:?}",
                    path.display()
                );
            }
        }
    }
}

/// The model's submodules are private: their contract is re-exported flat
/// from `src/model/mod.rs` (only the hidden `internals` is public).
#[test]
fn the_model_modules_are_private() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/model/mod.rs")).unwrap();
    for line in text.lines() {
        let l = line.trim_start();
        if l.starts_with("pub mod ") {
            assert_eq!(l, "pub mod internals {", "src/model/mod.rs: `{l}`: keep model modules private");
        }
    }
}

/// No source file in `src/` or `www/` is over 600 lines (one job per
/// module).
#[test]
fn no_source_file_is_over_600_lines() {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                if !p.ends_with("pkg") {
                    walk(&p, out);
                }
            } else if p.extension().is_some_and(|x| x == "rs" || x == "js" || x == "mjs") {
                out.push(p);
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    walk(&root.join("src"), &mut files);
    walk(&root.join("www"), &mut files);
    for f in files {
        let n = std::fs::read_to_string(&f).unwrap().lines().count();
        assert!(n <= 600, "{} has {n} lines (at most 600)", f.display());
    }
}
