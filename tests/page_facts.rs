//! The page re-types none of the core's facts, and the TypeScript
//! declarations of `src/wasm/types.rs` match the JSON the api sends.
//!
//! 1. `www/` (the page's JavaScript and HTML) holds no status meaning, no
//!    packed field name, no hard-coded bound on a count and no default of
//!    the api: it reads them from the `describe` task at boot. A fact
//!    re-typed in the page fails here, as the old `STATUS_TEXT`,
//!    `MAP_FIELDS`, `field(0)…field(9)` and `count <= 401` would have.
//! 2. The key paths of every API golden response (`tests/data/api/*.keys`,
//!    the schema `tests/api.rs` holds the api to) and of the `describe`
//!    response are declared by the TypeScript `ApiResponse`, every key it
//!    declares is sent wherever its object is (not `null` or under an
//!    empty array in the golden), and every key of the golden requests is
//!    declared in
//!    `ApiRequest`; so a field renamed, added or dropped in `response.rs`
//!    or in the declarations fails here. The declarations are parsed by a
//!    small reader of the TypeScript subset they use (interfaces, aliases,
//!    unions, tuples, arrays, object literals).
//! 3. The plot types the page reads (`PlotFrame`, `HeatmapCell`) declare
//!    the keys of a drawn heatmap's frame and hover read-out, and
//!    `DisplayUnits` names describe's unit choices.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn describe() -> Value {
    let text = psp3::run_json(r#"{"task": {"describe": {}}}"#).unwrap();
    serde_json::from_str::<Value>(&text).unwrap()["describe"].clone()
}

/// The page's files: every `.js` and `.html` directly in `www/`.
fn page_files() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(root().join("www")).unwrap() {
        let path = entry.unwrap().path();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext == "js" || ext == "html" {
            out.push((path.file_name().unwrap().to_string_lossy().into_owned(), read(&path)));
        }
    }
    assert!(out.len() >= 8, "found only {} page files", out.len());
    out
}

/// Where `facts` (what, spelling) occur in `files`: "file: what".
fn occurrences(files: &[(String, String)], facts: &[(String, String)]) -> Vec<String> {
    let mut found = Vec::new();
    for (name, text) in files {
        for (what, spelling) in facts {
            if text.contains(spelling.as_str()) {
                found.push(format!("{name}: {what} ({spelling})"));
            }
        }
    }
    found
}

/// The facts the page must read from `describe` rather than spell out.
fn retyped_facts(d: &Value) -> Vec<(String, String)> {
    let mut facts = Vec::new();
    for s in d["statuses"].as_array().unwrap() {
        let meaning = s["meaning"].as_str().unwrap();
        facts.push((format!("the meaning of status {}", s["code"]), meaning.to_owned()));
    }
    for f in d["fields"].as_array().unwrap() {
        let name = f["name"].as_str().unwrap();
        for spelling in [format!("'{name}'"), format!("\"{name}\""), format!("{name}:")] {
            facts.push((format!("the packed field {name}"), spelling));
        }
    }
    // The budget's groups: the page lists them from describe. (A name that
    // is also a field's unit kind, `actuator`, is the page's to switch on.)
    let kinds: Vec<&str> = d["fields"].as_array().unwrap().iter().filter_map(|f| f["unit"].as_str()).collect();
    for g in d["budget"]["groups"].as_array().unwrap() {
        let (name, label) = (g["name"].as_str().unwrap(), g["label"].as_str().unwrap());
        let mut spellings = vec![format!("'{label}'"), format!("\"{label}\"")];
        if !kinds.contains(&name) {
            spellings.extend([format!("'{name}'"), format!("\"{name}\"")]);
        }
        for spelling in spellings {
            facts.push((format!("the budget group {name}"), spelling));
        }
    }
    // An analysis's statuses and conditioning grades: the page shows describe's meanings.
    for (list, what) in [("statuses", "the meaning of the pose status"), ("conditioning", "the meaning of the grade")] {
        for s in d["analysis"][list].as_array().unwrap() {
            let (name, meaning) = (s["name"].as_str().unwrap(), s["meaning"].as_str().unwrap());
            facts.push((format!("{what} {name}"), meaning.to_owned()));
        }
    }
    // A design chart's indices and their labels: the page lists them from describe.
    for i in d["design"]["indices"].as_array().unwrap() {
        let (name, label) = (i["name"].as_str().unwrap(), i["label"].as_str().unwrap());
        for spelling in [format!("'{name}'"), format!("\"{name}\""), format!("'{label}'"), format!("\"{label}\"")] {
            facts.push((format!("the design index {name}"), spelling));
        }
    }
    let rank = d["defaults"]["rankTolerance"].as_f64().unwrap();
    facts.push(("the default rank tolerance".into(), format!("\"{rank:e}\"")));
    facts
}

/// Unit labels written into the page: a bare `<small>` whose text is a
/// unit that describe names (shown or SI), which the page must label from
/// the core (`<small data-unit="kind">`).
fn typed_unit_labels(d: &Value, text: &str) -> Vec<String> {
    let mut names = BTreeSet::new();
    for u in d["units"].as_object().unwrap().values() {
        names.extend([&u["shown"], &u["si"]].into_iter().filter_map(|n| n.as_str()).map(str::to_owned));
        for c in u["choices"].as_array().into_iter().flatten() {
            names.extend(c["shown"].as_str().map(str::to_owned));
        }
    }
    names.into_iter().map(|n| format!("<small>{n}</small>")).filter(|label| text.contains(label.as_str())).collect()
}

/// A bound written into the page: a comparison of a count with a number,
/// or a `max` attribute on a count field.
fn count_bounds(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for (i, _) in text.match_indices("count") {
        let rest = text[i + "count".len()..].trim_start();
        let rest =
            rest.strip_prefix("<=").or(rest.strip_prefix(">=")).or(rest.strip_prefix('<')).or(rest.strip_prefix('>'));
        if let Some(rest) = rest {
            if rest.trim_start().starts_with(|c: char| c.is_ascii_digit()) {
                found.push(text[i..(i + 20).min(text.len())].to_owned());
            }
        }
    }
    for line in text.lines().filter(|l| l.contains("-count\"") && l.contains("max=\"")) {
        found.push(line.trim().to_owned());
    }
    found
}

#[test]
fn the_scan_finds_retyped_facts() {
    // The old page, in brief: it must fail the scan.
    let d = describe();
    let old = "const MAP_FIELDS = ['det', 'directMax0'];\n\
               const STATUS_TEXT = ['reachable', 'outside the actuator stroke'];\n\
               return { planarNorm: field(4) };\n\
               if (a.count >= 2 && a.count <= 401) ok();\n\
               <input id=\"rank-tol\" placeholder=\"1e-9\"><input id=\"map-u-count\" max=\"401\">\n\
               const GROUPS = ['basePoint.radial'];\n\
               const OK = 'within every workspace limit and well-conditioned';";
    let files = vec![("old.js".to_owned(), old.to_owned())];
    let found = occurrences(&files, &retyped_facts(&d));
    for what in [
        "packed field det",
        "packed field directMax0",
        "packed field planarNorm",
        "status 3",
        "rank tolerance",
        "budget group basePoint.radial",
        "pose status ok",
    ] {
        assert!(found.iter().any(|f| f.contains(what)), "the scan misses {what}: {found:?}");
    }
    assert_eq!(count_bounds(old).len(), 3, "{:?}", count_bounds(old));
    let labels = typed_unit_labels(&d, "<label><span>F<sub>x</sub> <small>N</small></span> <small>N·m</small>");
    assert_eq!(labels, ["<small>N</small>", "<small>N·m</small>"]);
}

#[test]
fn the_page_retypes_no_core_fact() {
    let d = describe();
    let files = page_files();
    let found = occurrences(&files, &retyped_facts(&d));
    assert!(found.is_empty(), "the page spells out facts it must read from describe:\n{}", found.join("\n"));
    for (name, text) in &files {
        let bounds = count_bounds(text);
        assert!(bounds.is_empty(), "{name} bounds a count itself (describe.limits has the core's): {bounds:?}");
        let labels = typed_unit_labels(&d, text);
        assert!(labels.is_empty(), "{name} types unit labels itself (describe.units has them): {labels:?}");
    }
    // What the page reads instead.
    let main = read(&root().join("www/core.js"));
    assert!(main.contains("describe: {}"), "the page no longer asks for describe");
}

// ------------------------------------------------------------ TypeScript --

/// A TypeScript type of the subset the declarations use.
#[derive(Debug, Clone)]
enum Ty {
    /// A name: an interface, an alias, or a primitive (`number`, `null`).
    Name(String),
    /// A string or number literal.
    Literal,
    /// `{ a: T; b?: U }`.
    Object(Vec<(String, Ty)>),
    /// `T[]`.
    Array(Box<Ty>),
    /// `[T, U]`.
    Tuple(Vec<Ty>),
    /// `T | U`.
    Union(Vec<Ty>),
}

struct Parser {
    tokens: Vec<String>,
    at: usize,
}

fn tokenize(text: &str) -> Vec<String> {
    let mut tokens = Vec::new();
    let mut chars = text.chars().peekable();
    while let Some(&c) = chars.peek() {
        if c.is_whitespace() {
            chars.next();
        } else if c == '/' {
            // `/** … */` or `// …`
            chars.next();
            if chars.peek() == Some(&'/') {
                for c in chars.by_ref() {
                    if c == '\n' {
                        break;
                    }
                }
            } else {
                let mut last = ' ';
                for c in chars.by_ref() {
                    if last == '*' && c == '/' {
                        break;
                    }
                    last = c;
                }
            }
        } else if c == '"' {
            chars.next();
            let mut s = String::from("\"");
            for c in chars.by_ref() {
                s.push(c);
                if c == '"' {
                    break;
                }
            }
            tokens.push(s);
        } else if c.is_alphanumeric() || c == '_' || c == '$' {
            let mut s = String::new();
            while let Some(&c) = chars.peek() {
                if c.is_alphanumeric() || c == '_' || c == '$' {
                    s.push(c);
                    chars.next();
                } else {
                    break;
                }
            }
            tokens.push(s);
        } else if c == '=' {
            chars.next();
            if chars.peek() == Some(&'>') {
                chars.next();
                tokens.push("=>".into());
            } else {
                tokens.push("=".into());
            }
        } else {
            chars.next();
            tokens.push(c.to_string());
        }
    }
    tokens
}

impl Parser {
    fn peek(&self) -> &str {
        self.tokens.get(self.at).map_or("", String::as_str)
    }

    fn next(&mut self) -> String {
        let t = self.peek().to_owned();
        self.at += 1;
        t
    }

    fn expect(&mut self, t: &str) {
        let got = self.next();
        assert_eq!(got, t, "TypeScript: expected `{t}` at token {}", self.at);
    }

    fn ty(&mut self) -> Ty {
        if self.peek() == "|" {
            self.next();
        }
        let mut alts = vec![self.postfix()];
        while self.peek() == "|" {
            self.next();
            alts.push(self.postfix());
        }
        if alts.len() == 1 {
            alts.pop().unwrap()
        } else {
            Ty::Union(alts)
        }
    }

    fn postfix(&mut self) -> Ty {
        let mut t = self.primary();
        while self.peek() == "[" && self.tokens.get(self.at + 1).map(String::as_str) == Some("]") {
            self.at += 2;
            t = Ty::Array(Box::new(t));
        }
        t
    }

    fn primary(&mut self) -> Ty {
        match self.next().as_str() {
            "(" => {
                let t = self.ty();
                self.expect(")");
                t
            }
            "[" => {
                let mut items = vec![self.ty()];
                while self.peek() == "," {
                    self.next();
                    items.push(self.ty());
                }
                self.expect("]");
                Ty::Tuple(items)
            }
            "{" => Ty::Object(self.members()),
            t if t.starts_with('"') || t.starts_with(|c: char| c.is_ascii_digit()) => Ty::Literal,
            t => Ty::Name(t.to_owned()),
        }
    }

    /// Members up to and including the closing `}`.
    fn members(&mut self) -> Vec<(String, Ty)> {
        let mut out = Vec::new();
        while self.peek() != "}" {
            let name = self.next();
            if self.peek() == "?" {
                self.next();
            }
            self.expect(":");
            out.push((name, self.ty()));
            while self.peek() == ";" || self.peek() == "," {
                self.next();
            }
        }
        self.expect("}");
        out
    }

    /// Every `interface` and `type` declaration.
    fn declarations(mut self) -> BTreeMap<String, Ty> {
        let mut out = BTreeMap::new();
        while self.at < self.tokens.len() {
            match self.next().as_str() {
                "export" => {}
                "interface" => {
                    let name = self.next();
                    self.expect("{");
                    out.insert(name, Ty::Object(self.members()));
                }
                "type" => {
                    let name = self.next();
                    self.expect("=");
                    let t = self.ty();
                    if self.peek() == ";" {
                        self.next();
                    }
                    out.insert(name, t);
                }
                t => panic!("TypeScript: unexpected `{t}` at token {}", self.at),
            }
        }
        out
    }
}

/// The declarations in `src/wasm/types.rs`'s `typescript_custom_section`.
fn declarations() -> BTreeMap<String, Ty> {
    let src = read(&root().join("src/wasm/types.rs"));
    let start = src.find("const TS_TYPES: &str = r#\"").expect("TS_TYPES in src/wasm/types.rs")
        + "const TS_TYPES: &str = r#\"".len();
    let end = start + src[start..].find("\"#;").unwrap();
    Parser { tokens: tokenize(&src[start..end]), at: 0 }.declarations()
}

/// Key paths of a type, as `tests/api.rs` writes them for JSON values.
fn ts_keys(t: &Ty, decls: &BTreeMap<String, Ty>, path: &str, out: &mut BTreeSet<String>, depth: usize) {
    assert!(depth < 40, "TypeScript: types nest too deep at {path}");
    match t {
        Ty::Name(n) => {
            if let Some(t) = decls.get(n) {
                ts_keys(t, decls, path, out, depth + 1);
            }
        }
        Ty::Literal => {}
        Ty::Object(members) => {
            for (k, t) in members {
                let p = format!("{path}.{k}");
                out.insert(p.clone());
                ts_keys(t, decls, &p, out, depth + 1);
            }
        }
        Ty::Array(t) => ts_keys(t, decls, &format!("{path}[]"), out, depth + 1),
        Ty::Tuple(items) => items.iter().for_each(|t| ts_keys(t, decls, &format!("{path}[]"), out, depth + 1)),
        Ty::Union(alts) => alts.iter().for_each(|t| ts_keys(t, decls, path, out, depth + 1)),
    }
}

/// Key paths of a JSON value (as in `tests/api.rs`).
fn json_keys(v: &Value, path: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = format!("{path}.{k}");
                out.insert(p.clone());
                json_keys(x, &p, out);
            }
        }
        Value::Array(a) => a.iter().for_each(|x| json_keys(x, &format!("{path}[]"), out)),
        _ => {}
    }
}

/// Paths of the objects in a JSON value, `""` for the root.
fn object_paths(v: &Value, path: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) => {
            out.insert(path.to_owned());
            m.iter().for_each(|(k, x)| object_paths(x, &format!("{path}.{k}"), out));
        }
        Value::Array(a) => a.iter().for_each(|x| object_paths(x, &format!("{path}[]"), out)),
        _ => {}
    }
}

/// The path of the object holding key path `k` (`.a.b[].c` → `.a.b[]`).
fn parent(k: &str) -> &str {
    &k[..k.rfind('.').unwrap_or(0)]
}

fn declared(decls: &BTreeMap<String, Ty>, name: &str, prefix: &str) -> BTreeSet<String> {
    let mut all = BTreeSet::new();
    ts_keys(&decls[name], decls, "", &mut all, 0);
    all.into_iter()
        .filter(|k| k == prefix || k.starts_with(&format!("{prefix}.")) || k.starts_with(&format!("{prefix}[")))
        .collect()
}

const KINDS: [&str; 7] = ["modes", "analysis", "forward", "trajectory", "sweep", "budget", "design"];

#[test]
fn typescript_responses_have_the_keys_of_the_goldens() {
    let decls = declarations();
    for kind in KINDS {
        let golden: BTreeSet<String> =
            read(&root().join(format!("tests/data/api/{kind}.keys"))).lines().map(str::to_owned).collect();
        let ts = declared(&decls, "ApiResponse", &format!(".{kind}"));
        let undeclared: Vec<_> = golden.difference(&ts).collect();
        // A declared key must be sent where its object is: not under an
        // array the golden has empty, nor under a `null`.
        let request = read(&root().join(format!("tests/data/api/{kind}.request.json")));
        let live: Value = serde_json::from_str(&psp3::run_json(&request).unwrap()).unwrap();
        let mut objects = BTreeSet::new();
        object_paths(&live, "", &mut objects);
        let unsent: Vec<_> = ts.iter().filter(|k| objects.contains(parent(k)) && !golden.contains(*k)).collect();
        assert!(undeclared.is_empty(), "{kind}: the api sends keys src/wasm/types.rs does not declare: {undeclared:?}");
        assert!(unsent.is_empty(), "{kind}: src/wasm/types.rs declares keys the api does not send: {unsent:?}");
    }
    // describe has no golden file: its live answer is the schema.
    let mut live = BTreeSet::new();
    json_keys(&serde_json::json!({ "describe": describe() }), "", &mut live);
    assert_eq!(live, declared(&decls, "ApiResponse", ".describe"), "describe: keys differ from DescribeResult");
}

#[test]
fn typescript_requests_declare_the_keys_of_the_goldens() {
    let decls = declarations();
    let ts = declared(&decls, "ApiRequest", "");
    for kind in KINDS {
        let request: Value =
            serde_json::from_str(&read(&root().join(format!("tests/data/api/{kind}.request.json")))).unwrap();
        let mut keys = BTreeSet::new();
        json_keys(&request, "", &mut keys);
        let undeclared: Vec<_> = keys.difference(&ts).collect();
        assert!(
            undeclared.is_empty(),
            "{kind}: the golden request has keys ApiRequest does not declare: {undeclared:?}"
        );
    }
    assert!(ts.contains(".task.describe"), "ApiRequest lacks the describe task");
}

/// Key paths of `value` serialised, as [`json_keys`] writes them.
fn keys_of(value: &impl serde::Serialize) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    json_keys(&serde_json::to_value(value).unwrap(), "", &mut out);
    out
}

/// The plot types the page reads declare what the plots return: the
/// `PlotFrame` of a drawn heatmap (a continuous field and a categorical
/// one, which between them have every key) and the `HeatmapCell` read-out
/// of a hover over it; and `DisplayUnits` names exactly describe's unit
/// choices.
#[test]
fn typescript_plot_frames_have_the_keys_drawn() {
    use plotters::prelude::*;
    use psp3::{draw_heatmap, HeatmapData, HeatmapField, HeatmapOptions, PlotBackend};

    let decls = declarations();
    let request = read(&root().join("tests/data/api/sweep.request.json"));
    let live: Value = serde_json::from_str(&psp3::run_json(&request).unwrap()).unwrap();
    let sweep: HeatmapData = serde_json::from_value(live["sweep"].clone()).unwrap();
    let (mut frames, mut cells) = (BTreeSet::new(), BTreeSet::new());
    for field in [HeatmapField::DirectMax(0), HeatmapField::Dominant(2)] {
        let mut sink = String::new();
        let root = PlotBackend::vector(SVGBackend::with_string(&mut sink, (480, 360))).into_drawing_area();
        let frame = draw_heatmap(&root, &sweep, &HeatmapOptions::new(field)).unwrap();
        frames.extend(keys_of(&frame));
        let (px, py) = frame.pixel_of(0.0, 0.0);
        cells.extend(keys_of(&frame.readout(&sweep, px, py).unwrap()));
    }
    assert_eq!(frames, declared(&decls, "PlotFrame", ""), "PlotFrame: keys differ from a drawn heatmap's");
    assert_eq!(cells, declared(&decls, "HeatmapCell", ""), "HeatmapCell: keys differ from a hover's read-out");

    let src = read(&root().join("src/wasm/types.rs"));
    let decl = src.split("export interface DisplayUnits {").nth(1).expect("DisplayUnits").split('}').next().unwrap();
    let d = describe();
    for kind in ["length", "angle"] {
        let names: Vec<&str> = decl
            .split(&format!("{kind}?:"))
            .nth(1)
            .unwrap_or_else(|| panic!("DisplayUnits.{kind}"))
            .split(';')
            .next()
            .unwrap()
            .split('|')
            .map(|n| n.trim().trim_matches('"'))
            .collect();
        let choices: Vec<&str> =
            d["units"][kind]["choices"].as_array().unwrap().iter().map(|c| c["shown"].as_str().unwrap()).collect();
        assert_eq!(names, choices, "DisplayUnits.{kind} and describe.units.{kind}.choices");
    }
}
