//! Architecture invariants (ARCHITECTURE.md), checked on the source text:
//! the core knows no serde, JS or I/O; only `src/wasm.rs` knows wasm-bindgen.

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
    for (path, text) in sources("src") {
        if path.ends_with("wasm.rs") {
            continue;
        }
        for banned in ["wasm_bindgen", "js_sys", "web_sys", "JsValue"] {
            assert!(!text.contains(banned), "{} mentions `{banned}` outside src/wasm.rs", path.display());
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
