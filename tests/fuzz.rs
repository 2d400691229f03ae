//! A proptest-based fuzzer of the api entry point: arbitrary bytes and
//! arbitrary structured requests must never panic, and every answer is
//! either a response or an error of the request, never an internal one.
//!
//! The rule ([`check`]): an answer passes when it is
//! - a response (a JSON object), or
//! - for text that does not deserialise into a `Request`, the error at the
//!   JSON path `api::from_json` names (`request` for the root), or
//! - for a request that deserialises, an error whose message does not say
//!   "this is a bug" (the finite guard's: a NaN or ∞ reached the response)
//!   and whose field is a JSON path into the request below `geometry`,
//!   `limits` or `task.<kind>` (never the bare `task` of an internal
//!   error), every step of it but the last present in the request (the
//!   last may name a missing field that another one requires).
//!
//! A panic fails the property too. The regression corpus
//! `tests/data/fuzz/*.json` holds the interesting cases found so far, each
//! with the field its error must name (or `null` when it must succeed).
//!
//! The budget is `PSP3_FUZZ_CASES` per property (default 2 000, a few
//! seconds); the long run is `PSP3_FUZZ_CASES=500000 cargo test --release
//! --test fuzz` (three properties: 1.5·10⁶ inputs), recorded in
//! BENCHMARKS.md.

use proptest::prelude::*;
use serde_json::{json, Value};

fn cases() -> u32 {
    std::env::var("PSP3_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(2000)
}

/// Holds the answer to `text` to the rule of the module docs.
fn check(text: &str) {
    let parsed = psp3::api::from_json::<psp3::api::Request>(text);
    let e = match psp3::run_json(text) {
        Ok(out) => {
            let v: Value = serde_json::from_str(&out).expect("responses are JSON");
            assert!(v.is_object() && parsed.is_ok(), "{text}: {out}");
            return;
        }
        Err(e) => e,
    };
    assert!(!e.field.is_empty() && !e.message.is_empty(), "{text}: empty error {e:?}");
    match parsed {
        Err(p) => {
            let want = if p.path.is_empty() { "request".to_string() } else { p.path };
            assert_eq!(e.field, want, "{text}: a malformed request's error names another field");
        }
        Ok(_) => {
            assert!(!e.message.contains("this is a bug"), "{text}: internal error {e:?}");
            let request: Value = serde_json::from_str(text).expect("a request is JSON");
            assert!(names_a_field(&request, &e.field), "{text}: error on no field of the request: {e:?}");
        }
    }
}

/// Whether `path` (`a.b[2].c`) is a field below `geometry`, `limits` or
/// `task.<kind>` whose every step but the last is present in `request`.
fn names_a_field(request: &Value, path: &str) -> bool {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = part.split_once('[').map_or((part, ""), |(k, r)| (k, r));
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric()) {
            return false;
        }
        steps.push(Step::Key(key));
        while !rest.is_empty() {
            let Some((k, r)) = rest.split_once(']') else { return false };
            let Ok(k) = k.parse() else { return false };
            steps.push(Step::Index(k));
            rest = r.strip_prefix('[').unwrap_or(r);
            if !r.is_empty() && !r.starts_with('[') {
                return false;
            }
        }
    }
    let depth_ok = match steps.first() {
        Some(Step::Key("geometry" | "limits")) => true,
        Some(Step::Key("task")) => steps.len() >= 3,
        _ => false,
    };
    let mut at = request;
    for step in &steps[..steps.len().saturating_sub(1)] {
        let next = match step {
            Step::Key(k) => at.get(k),
            Step::Index(i) => at.get(i),
        };
        match next {
            Some(v) => at = v,
            None => return false,
        }
    }
    depth_ok
}

enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

/// Numbers a user might type, the nasty ones included.
fn number() -> impl Strategy<Value = Value> {
    prop_oneof![
        (-1.0f64..1.0).prop_map(Value::from),
        (-0.1f64..0.5).prop_map(Value::from),
        Just(json!(0)),
        Just(json!(-0.0)),
        Just(json!(1e308)),
        Just(json!(-1e308)),
        Just(json!(5e-324)),
        Just(json!(1e-300)),
        Just(json!(std::f64::consts::FRAC_PI_2)),
        Just(json!(std::f64::consts::PI)),
        Just(json!(1000000)),
        Just(json!(1e300)),
        Just(json!(-1e-7)),
        Just(json!(1001)),
        Just(json!("0.2")),
        Just(Value::Null),
        Just(json!(true)),
    ]
}

fn vec_of(n: usize) -> impl Strategy<Value = Value> {
    prop_oneof![
        8 => prop::collection::vec(number(), n..=n).prop_map(Value::from),
        1 => prop::collection::vec(number(), 0..6).prop_map(Value::from),
        1 => number(),
    ]
}

fn mode() -> impl Strategy<Value = Value> {
    let var = prop_oneof![
        Just("x"),
        Just("y"),
        Just("z"),
        Just("alpha"),
        Just("beta"),
        Just("gamma"),
        Just("delta"),
        Just("")
    ];
    prop_oneof![
        4 => prop::collection::vec(var, 3..=3).prop_map(|v| json!(v)),
        2 => Just(json!(["x", "y", "z"])),
        2 => Just(json!(["z", "alpha", "beta"])),
        1 => prop::collection::vec(prop_oneof![Just("x"), Just("z")], 0..5).prop_map(|v| json!(v)),
        1 => number(),
    ]
}

fn count() -> impl Strategy<Value = Value> {
    prop_oneof![
        (0u64..12).prop_map(Value::from),
        Just(json!(1002)),
        Just(json!(u64::MAX)),
        Just(json!(-3)),
        Just(json!(2.5))
    ]
}

fn axis() -> impl Strategy<Value = Value> {
    (number(), number(), count()).prop_map(|(a, b, n)| json!({"min": a, "max": b, "count": n}))
}

fn optional(s: impl Strategy<Value = Value>) -> impl Strategy<Value = Option<Value>> {
    prop::option::weighted(0.5, s)
}

fn object(fields: Vec<(&'static str, Option<Value>)>) -> Value {
    Value::Object(fields.into_iter().filter_map(|(k, v)| v.map(|v| (k.to_string(), v))).collect())
}

fn branch() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(json!("principal")),
        Just(json!("mirror")),
        Just(json!("flat")),
        Just(json!("newton")),
        Just(json!("other7")),
        Just(json!("forward")),
        Just(json!("<img>")),
    ]
}

fn task() -> impl Strategy<Value = Value> {
    let matrix = prop_oneof![Just(json!("poseRates")), Just(json!("twist")), Just(json!("bogus"))];
    let analysis = (
        (mode(), vec_of(3), optional(vec_of(3)), optional(vec_of(3)), optional(vec_of(6))),
        (optional(vec_of(3)), optional(vec_of(3)), optional(branch()), optional(number()), optional(matrix.clone())),
    )
        .prop_map(|((m, x, dq, dx, w), (r, a, b, tol, kind))| {
            json!({"analysis": object(vec![("mode", Some(m)), ("inputs", Some(x)), ("actuatorTolerance", dq), ("poseTolerance", dx), ("wrench", w), ("inputRates", r), ("inputAccelerations", a), ("branch", b), ("rankTolerance", tol), ("modeMatrix", kind)])})
        });
    let forward = (vec_of(3), optional(vec_of(6)))
        .prop_map(|(q, p)| json!({"forward": object(vec![("q", Some(q)), ("initialPose", p)])}));
    let sweep = (
        (mode(), number(), axis(), axis(), optional((0u64..4).prop_map(Value::from))),
        (optional(branch()), optional(vec_of(3)), optional(vec_of(3)), optional(matrix), optional(any::<bool>().prop_map(Value::from))),
    )
        .prop_map(|((m, f, u, v, k), (b, dq, dx, kind, refine))| {
            json!({"sweep": object(vec![("mode", Some(m)), ("fixedValue", Some(f)), ("u", Some(u)), ("v", Some(v)), ("fixedIndex", k), ("branch", b), ("actuatorTolerance", dq), ("poseTolerance", dx), ("modeMatrix", kind), ("refineBoundary", refine)])})
        });
    let axes = prop_oneof![
        Just(json!([0, 1])),
        Just(json!([1, 2])),
        Just(json!([2, 0])),
        Just(json!([1, 1])),
        Just(json!([0, 3]))
    ];
    let path = prop_oneof![
        (vec_of(3), vec_of(3)).prop_map(|(a, b)| json!({"line": {"start": a, "end": b}})),
        (vec_of(3), number(), optional(axes.clone()), optional(number()))
            .prop_map(|(c, r, a, n)| json!({"circle": object(vec![("center", Some(c)), ("radius", Some(r)), ("axes", a), ("turns", n)])})),
        (vec_of(3), number(), number(), optional(axes), optional(number()))
            .prop_map(|(c, r, p, a, n)| json!({"helix": object(vec![("center", Some(c)), ("radius", Some(r)), ("pitch", Some(p)), ("axes", a), ("turns", n)])})),
        (prop::collection::vec(number(), 0..5), prop::collection::vec(vec_of(3), 0..5))
            .prop_map(|(t, x)| json!({"samples": {"times": t, "inputs": x}})),
    ];
    let timing = prop_oneof![Just(json!("uniform")), Just(json!("cycloidal"))];
    let trajectory = (mode(), path, optional(number()), optional(count()), optional(timing), optional(branch()))
        .prop_map(|(m, p, d, n, law, b)| json!({"trajectory": object(vec![("mode", Some(m)), ("path", Some(p)), ("duration", d), ("samples", n), ("timing", law), ("branch", b)])}));
    prop_oneof![Just(json!({"modes": {}})), analysis, forward, sweep, trajectory, Just(json!({"bogus": {}}))]
}

/// Requests that succeed, every optional number given: the templates of
/// [`sane_requests_with_a_hostile_number`].
const SANE: [&str; 10] = [
    r#"{"geometry": {"a": 0.181, "legAngles": [0, 2.0944, 4.1888], "branchAngles": [0.1, 2.1, 4.2], "h": 0.01},
        "limits": {"stroke": [0.0, 0.4], "branchLength": [0.0, 0.5], "maxTilt": 1.2},
        "task": {"analysis": {"mode": ["z", "alpha", "beta"], "inputs": [0.2, 0.1, -0.05],
            "actuatorTolerance": [0.001, 0.002, 0.001], "poseTolerance": [1e-5, 2e-5, 1e-5],
            "wrench": [1, 2, 3, 0.1, 0.2, 0.3], "inputRates": [0.01, 0.1, 0.2],
            "inputAccelerations": [0.02, 0.1, -0.3], "rankTolerance": 1e-9}}}"#,
    r#"{"geometry": {"h": 0.08}, "task": {"analysis": {"mode": ["x", "y", "z"], "inputs": [0.01, 0.02, 0.2],
            "actuatorTolerance": [0.001, 0.001, 0.001], "poseTolerance": [1e-5, 1e-5, 1e-5],
            "inputRates": [0.01, 0.02, 0.03], "inputAccelerations": [0.1, 0.2, 0.3], "wrench": [0, 0, 3, 0, 0, 0]}}}"#,
    r#"{"task": {"forward": {"q": [0.25, 0.2, 0.22], "initialPose": [0.0, 0.0, 0.2, 0.05, -0.05, 0.0]}}}"#,
    r#"{"task": {"sweep": {"mode": ["x", "y", "z"], "fixedIndex": 2, "fixedValue": 0.2,
            "u": {"min": -0.05, "max": 0.05, "count": 4}, "v": {"min": -0.04, "max": 0.05, "count": 3},
            "actuatorTolerance": [0.001, 0.001, 0.001], "poseTolerance": [1e-5, 1e-5, 1e-5]}}}"#,
    r#"{"geometry": {"a": 0.2, "h": -0.05}, "task": {"sweep": {"mode": ["z", "alpha", "beta"], "fixedValue": 0.2,
            "u": {"min": -0.3, "max": 0.3, "count": 3}, "v": {"min": -0.3, "max": 0.2, "count": 4},
            "actuatorTolerance": [0.001, 0.003, 0.001], "poseTolerance": [1e-5, 1e-4, 1e-5]}}}"#,
    r#"{"task": {"trajectory": {"mode": ["z", "alpha", "beta"], "duration": 2.0, "samples": 5,
            "path": {"helix": {"center": [0.2, 0.0, 0.0], "radius": 0.1, "axes": [1, 2], "pitch": 0.01, "turns": 1.5}}}}}"#,
    r#"{"task": {"trajectory": {"mode": ["x", "y", "z"], "duration": 1.0, "samples": 5, "timing": "cycloidal",
            "path": {"circle": {"center": [0.0, 0.0, 0.2], "radius": 0.02, "axes": [0, 1], "turns": 2}}}}}"#,
    r#"{"task": {"trajectory": {"mode": ["z", "alpha", "beta"],
            "path": {"samples": {"times": [0, 0.1, 0.25, 0.4], "inputs": [[0.2, 0, 0], [0.21, 0.1, 0], [0.22, 0.1, 0.1], [0.2, 0, 0]]}}}}}"#,
    r#"{"geometry": {"h": 0.08}, "task": {"specification": {"mode": ["x", "y", "z"], "inputs": [0.0214, 0.037, 0.2],
            "poseSpec": {"x": 1e-5, "y": 2e-5, "z": 1e-5, "alpha": 1e-4, "beta": 1e-4, "gamma": 1e-4},
            "weights": [1, 2, 1], "monteCarlo": {"samples": 20, "seed": 5, "bins": 7}}}}"#,
    r#"{"task": {"design": {"u": {"parameter": "h", "min": 0.0, "max": 0.08, "count": 2},
            "v": {"parameter": "legAngles[1]", "min": 1.9, "max": 2.3, "count": 2},
            "sweep": {"mode": ["x", "y", "z"], "fixedValue": 0.2, "u": {"min": -0.02, "max": 0.02, "count": 3},
                      "v": {"min": -0.02, "max": 0.02, "count": 3}, "poseSpec": {"x": 1e-5}}}}}"#,
];

/// The numbers of `v` but the sizes and indices (`count`, the number
/// `samples`, `fixedIndex`, `axes`: held to their ranges by the other
/// properties, and slow at their largest), as pointers to them.
/// The geometry's numbers are included: `Geometry::new` bounds `a` to
/// [1 mm, 100 m] and |h| < 10 a (`data/fuzz/huge-base-radius.json` is the
/// case that hung before).
fn number_leaves(v: &mut Value) -> Vec<&mut Value> {
    match v {
        Value::Number(_) => vec![v],
        Value::Array(a) => a.iter_mut().flat_map(number_leaves).collect(),
        Value::Object(m) => m
            .iter_mut()
            .filter(|(k, x)| x.is_object() || !matches!(k.as_str(), "count" | "samples" | "fixedIndex" | "axes"))
            .flat_map(|(_, x)| number_leaves(x))
            .collect(),
        _ => Vec::new(),
    }
}

/// What replaces one number of a sane request: a huge, tiny or special
/// value, or the number scaled by 10^k.
#[derive(Debug, Clone)]
enum Hostile {
    Value(f64),
    Scaled(i32),
}

fn hostile() -> impl Strategy<Value = Hostile> {
    prop_oneof![
        prop_oneof![
            Just(1e300),
            Just(-1e300),
            Just(f64::MAX),
            Just(-f64::MAX),
            Just(5e-324),
            Just(-5e-324),
            Just(1e-300),
            Just(0.0),
            Just(-0.0),
            Just(1e20),
            Just(-1e20),
            Just(std::f64::consts::FRAC_PI_2),
            Just(-std::f64::consts::PI),
        ]
        .prop_map(Hostile::Value),
        (-330i32..310).prop_map(Hostile::Scaled),
    ]
}

fn request() -> impl Strategy<Value = Value> {
    let geometry = (optional(number()), optional(vec_of(3)), optional(vec_of(3)), optional(number()))
        .prop_map(|(a, l, b, h)| object(vec![("a", a), ("legAngles", l), ("branchAngles", b), ("h", h)]));
    let limits = (optional(vec_of(2)), optional(vec_of(2)), optional(number()))
        .prop_map(|(s, b, t)| object(vec![("stroke", s), ("branchLength", b), ("maxTilt", t)]));
    (optional(geometry), optional(limits), task(), optional(Just(json!(1))))
        .prop_map(|(g, l, t, extra)| object(vec![("geometry", g), ("limits", l), ("task", Some(t)), ("extra", extra)]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn arbitrary_requests_never_panic(req in request()) {
        check(&req.to_string());
    }

    /// Bounds: every finite number a request may hold, in a request that
    /// is otherwise sane, gives a response or a validation error.
    #[test]
    fn sane_requests_with_a_hostile_number(template in 0..SANE.len(), leaf in any::<prop::sample::Index>(), h in hostile()) {
        let mut req: Value = serde_json::from_str(SANE[template]).unwrap();
        let mut leaves = number_leaves(&mut req);
        let x = leaf.get_mut(&mut leaves);
        **x = json!(match h {
            Hostile::Value(v) => v,
            Hostile::Scaled(k) => x.as_f64().unwrap() * 10f64.powi(k),
        });
        check(&req.to_string());
    }
}

#[test]
fn sane_templates_succeed() {
    for text in SANE {
        psp3::run_json(text).unwrap_or_else(|e| panic!("{text}: {e}"));
    }
}

#[test]
fn regression_corpus() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let case: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let text = match &case["request"] {
            Value::String(s) => s.clone(),
            v => v.to_string(),
        };
        let result = psp3::run_json(&text);
        match case["errorField"].as_str() {
            Some(field) => {
                let e = result.expect_err(&format!("{}: expected an error", path.display()));
                assert_eq!(e.field, field, "{}: {}", path.display(), e.message);
            }
            None => {
                result.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            }
        }
        n += 1;
    }
    assert!(n >= 10, "only {n} corpus cases");
}
