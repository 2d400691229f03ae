//! `api::from_json` names the same field as serde_path_to_error, the
//! path-tracking deserialiser it replaced: for the api's malformed-request
//! cases and for random mutations (a value replaced, a key dropped or
//! misspelt, an array cut or lengthened, compact or pretty text) of every
//! example request and of the plot inputs and options.
//!
//! Native only (proptest); `PROPTEST_CASES` sets the count per property.

#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use psp3::api::{from_json, Objects, Request};
use psp3::{HeatmapData, HeatmapOptions, RobotData, RobotView, SeriesData, SeriesOptions};
use serde::de::DeserializeOwned;
use serde_json::{json, Value};

/// The path serde_path_to_error gives ("" for the root, its `?` for a key
/// not read yet left out), or `None` if the text deserialises.
/// Like `serde_json::from_str`, trailing characters are an error of the
/// whole text. It reads through `from_json`'s [`Objects`], so that both
/// refuse a struct given as an array.
fn reference<T: DeserializeOwned>(text: &str) -> Option<String> {
    let mut de = serde_json::Deserializer::from_str(text);
    let e = match serde_path_to_error::deserialize::<_, T>(Objects(&mut de)) {
        Ok(_) => return de.end().err().map(|_| String::new()),
        Err(e) => e,
    };
    let path = e.path().to_string();
    let known: Vec<&str> = path.split('.').filter(|s| !s.is_empty() && *s != "?").collect();
    Some(known.join("."))
}

/// The same path; for a syntax error after an empty object that ends an
/// enum's value (`{"task": {"modes": {}, "x": 1}}`), which serde_json
/// reports exactly as an empty enum object (`{"task": {}}`), ours may name
/// that value too (`task.modes` for `task`).
fn same_path<T: DeserializeOwned>(text: &str) -> Result<(), TestCaseError> {
    let ours = from_json::<T>(text).err();
    let theirs = reference::<T>(text);
    if let (Some(e), Some(theirs)) = (&ours, &theirs) {
        let syntax = serde_json::from_str::<T>(text).err().is_some_and(|e| e.is_syntax());
        let one_more = e.path.strip_prefix(theirs.as_str()).is_some_and(|rest| {
            let rest = rest.strip_prefix('.').unwrap_or(rest);
            !rest.is_empty() && !rest.contains('.') && !rest.contains('[')
        });
        if syntax && one_more && text.contains("{}") {
            return Ok(());
        }
    }
    prop_assert_eq!(ours.as_ref().map(|e| e.path.clone()), theirs, "{}: {:?}", text, ours);
    Ok(())
}

#[test]
fn api_error_cases_name_the_same_field() {
    for text in [
        "not json",
        "",
        "{",
        r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inptus": [0.2,0,0]}}}"#,
        r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2,"a",0]}}}"#,
        r#"{"task": {"analysis": {"mode": ["z","alpha","beta"]}}}"#,
        r#"{"task": {"forward": {"q": [0.2, 0.2]}}}"#,
        r#"{"task": {"forward": {"q": [{}, 0.2, 0.2]}}}"#,
        r#"{"task": {"forward": {"q": [0.2, [], 0.2]}}}"#,
        r#"{"task": {"bogus": {}}}"#,
        r#"{"task": {}}"#,
        r#"{"task": 5}"#,
        "{\"task\":\n  {\"sweep\": {\"mode\": [\"x\",\"y\",\"z\"], \"fixedValue\": 0.2,\n   \"u\": {\"min\": -0.1, \"max\": 0.1, \"count\": -3}}}}",
        r#"{"task": {"trajectory": {"mode": ["z","alpha","beta"], "path": {"spiral": {}}}}}"#,
        r#"{"task": {"trajectory": {"mode": ["z","alpha","beta"], "path": {"line": {"start": [0.2,0,0], "end": "x"}}}}}"#,
        r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2,0,0], "modeMatrix": "bogus"}}}"#,
        r#"{"geometry": {"legAngles": [0, 1, "2"]}, "task": {"modes": {}}}"#,
        r#"{"geometry": {"a\u0062": 1}, "task": {"modes": {}}}"#,
        r#"{"task": {"modes": {}}} trailing"#,
        r#"{"task": {"forward": {"q": [NaN, 0.2, 0.2]}}}"#,
        r#"{"task": {"forward": {"q": [1e400, 0.2, 0.2]}}}"#,
        r#"{"task": {"forward": {"q": [0.1 0.2, 0.2]}}}"#,
        r#"{"task": {"forward": {"q": [0.1, 0.2, 0.2, 0.3]}}}"#,
        r#"{"task": {"forward": {"q": [0.1, 0.2,]}}}"#,
        r#"{"task": {"forward" {"q": [0.1, 0.2, 0.2]}}}"#,
        r#"{"task": {"forward": {"q": [0.1, 0.2, 0.2]}"#,
        r#"{"task": {"forward": {"q": [0.1, 0.2"#,
        r#"{"geometry": {"h": "é€😀"}, "task": {"modes": {}}}"#,
        "{\"geometry\": {\"h\": \"é\u{1}\"}, \"task\": {\"modes\": {}}}",
        // Structs and struct variants given as arrays, whatever they hold.
        r#"[{"task": {"modes": {}}}]"#,
        r#"{"geometry": [[1]], "task": {"modes": {}}}"#,
        r#"{"geometry": [], "task": {"modes": {}}}"#,
        r#"{"task": {"modes": [{}]}}"#,
        r#"{"task": {"modes": [[]]}}"#,
        r#"{"task": {"modes": []}}"#,
        r#"{"task": {"forward": [[0.1, 0.2, 0.2]]}}"#,
        r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2, "u": [{"min": 0}]}}}"#,
    ] {
        same_path::<Request>(text).unwrap();
    }
    for text in [
        r#"{"field": "nope"}"#,
        r#"{"field": "nope", "logScale": true}"#,
        r#"{"field": {"directMax": "1"}}"#,
        r#"{"field": {"sideways": 1}}"#,
        r#"{"field": "det", "marks": {"pose": [1, "2"]}}"#,
    ] {
        same_path::<HeatmapOptions>(text).unwrap();
    }
}

/// Every example request (tests/data/api: each kind of task), and a sweep
/// with a pose spec and a budget synthesis, reads through `from_json`
/// (its `Objects`) exactly as serde_json reads it: `Objects` changes what
/// is refused (a struct given as an array), never what a request says.
#[test]
fn from_json_reads_every_example_request_as_serde_json_does() {
    let mut texts: Vec<String> = ["analysis", "budget", "design", "forward", "modes", "sweep", "trajectory"]
        .iter()
        .map(|kind| {
            let path = format!("{}/tests/data/api/{kind}.request.json", env!("CARGO_MANIFEST_DIR"));
            std::fs::read_to_string(path).unwrap()
        })
        .collect();
    texts.push(
        r#"{"geometry": {"h": 0.08}, "task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2,
            "u": {"min": -0.06, "max": 0.06, "count": 9}, "v": {"min": -0.06, "max": 0.06, "count": 9},
            "poseSpec": {"x": 1e-5, "y": 1e-5}, "actuatorTolerance": [1e-3, 2e-3, 1e-3],
            "budget": {"tolerances": [{"name": "actuator", "tolerance": 1e-5}, {"name": "tool.x", "tolerance": 2e-5}],
                "free": ["tool.x"]}}}}"#
            .to_owned(),
    );
    for text in &texts {
        let theirs: Request = serde_json::from_str(text).unwrap();
        assert_eq!(from_json::<Request>(text).unwrap(), theirs, "{text}");
    }
}

/// The example requests of tests/data/api.
fn requests() -> Vec<Value> {
    ["analysis", "forward", "modes", "sweep", "trajectory"]
        .iter()
        .map(|kind| {
            let path = format!("{}/tests/data/api/{kind}.request.json", env!("CARGO_MANIFEST_DIR"));
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
        })
        .collect()
}

/// Something to put where a value was.
fn replacement() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(json!(null)),
        Just(json!(true)),
        Just(json!(-1)),
        Just(json!(0.5)),
        Just(json!(1e300)),
        Just(json!(18446744073709551615_u64)),
        Just(json!("x")),
        Just(json!("principal")),
        Just(json!([])),
        Just(json!([0.1, 0.2])),
        Just(json!([0.1, 0.2, 0.3, 0.4])),
        Just(json!({})),
        Just(json!({"min": 0, "max": 1, "count": 3})),
        Just(json!({"line": {"start": [0.2, 0, 0], "end": [0.3, 0, 0]}})),
    ]
}

/// The paths of every node of `v`.
fn nodes(v: &Value, here: Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let mut p = here.clone();
                p.push(json!(k));
                nodes(x, p, out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let mut p = here.clone();
                p.push(json!(i));
                nodes(x, p, out);
            }
        }
        _ => {}
    }
}

fn node_mut<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match k {
        Value::String(k) => &mut v[k.as_str()],
        k => &mut v[k.as_u64().unwrap() as usize],
    })
}

/// `base` with one random edit at a random node.
fn mutated(base: Value) -> impl Strategy<Value = Value> {
    let mut all = Vec::new();
    nodes(&base, Vec::new(), &mut all);
    (0..all.len(), 0..5_u8, replacement()).prop_map(move |(n, how, with)| {
        let mut v = base.clone();
        let path = &all[n];
        let node = node_mut(&mut v, path);
        match (how, node) {
            (0, Value::Object(m)) => {
                let first = m.keys().next().cloned();
                if let Some(k) = first {
                    m.remove(&k);
                }
            }
            (1, Value::Object(m)) => {
                m.insert("bogus".into(), with);
            }
            (2, Value::Array(a)) => {
                a.pop();
            }
            (3, Value::Array(a)) => a.push(with),
            (_, node) => *node = with,
        }
        v
    })
}

fn text(v: &Value, pretty: bool) -> String {
    if pretty {
        serde_json::to_string_pretty(v).unwrap()
    } else {
        v.to_string()
    }
}

fn plot_inputs() -> (Value, Value, Value) {
    let run = |req: &str| -> Value { serde_json::from_str(&psp3::run_json(req).unwrap()).unwrap() };
    let sweep = run(r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2,
        "u": {"min": -0.2, "max": 0.2, "count": 2}, "v": {"min": -0.2, "max": 0.2, "count": 2}}}}"#);
    let analysis = run(r#"{"task": {"analysis": {"mode": ["x","y","z"], "inputs": [0.0128, 0.0221, 0.2]}}}"#);
    let trajectory = run(r#"{"task": {"trajectory": {"mode": ["z","alpha","beta"],
        "path": {"line": {"start": [0.2, 0, 0], "end": [0.21, 0, 0]}}, "samples": 2}}}"#);
    (sweep["sweep"].clone(), analysis["analysis"].clone(), trajectory["trajectory"].clone())
}

proptest! {
    #[test]
    fn mutated_requests_name_the_same_field(
        v in prop::sample::select(requests()).prop_flat_map(mutated),
        pretty in any::<bool>(),
    ) {
        same_path::<Request>(&text(&v, pretty))?;
    }

    #[test]
    fn mutated_plot_inputs_name_the_same_field(
        (which, v) in {
            let (s, a, t) = plot_inputs();
            prop_oneof![
                mutated(s).prop_map(|v| (0, v)),
                mutated(a).prop_map(|v| (1, v)),
                mutated(t).prop_map(|v| (2, v)),
                mutated(json!({"field": "directMax1", "marks": {"pose": [0.1, 0.2]}, "pixelRatio": 2}))
                    .prop_map(|v| (3, v)),
                mutated(json!({"yaw": 1, "pitch": 0.3, "errorScale": null, "inset": true})).prop_map(|v| (4, v)),
                mutated(json!({"quantity": "qDot", "pixelRatio": 1})).prop_map(|v| (5, v)),
            ]
        },
        pretty in any::<bool>(),
    ) {
        let t = text(&v, pretty);
        match which {
            0 => same_path::<HeatmapData>(&t)?,
            1 => same_path::<RobotData>(&t)?,
            2 => same_path::<SeriesData>(&t)?,
            3 => same_path::<HeatmapOptions>(&t)?,
            4 => same_path::<RobotView>(&t)?,
            _ => same_path::<SeriesOptions>(&t)?,
        }
    }
}
