//! API goldens: for each request kind, `tests/data/api/<kind>.request.json`
//! → a response that contains `<kind>.expected.json` (values derived by
//! hand: the flat home pose, vertical translations, statics of a vertical
//! force) and has exactly the key paths of `<kind>.keys` (the schema).
//! Plus malformed requests → named errors, and the CLI on the same JSON.
//!
//! To accept a deliberate schema change, regenerate the `.keys` files with
//! `PSP3_BLESS_KEYS=1 cargo test --test api` and review the diff.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use serde_json::Value;

const KINDS: [&str; 7] = ["modes", "analysis", "forward", "trajectory", "sweep", "budget", "design"];

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/api").join(name)
}

fn respond(kind: &str) -> Value {
    let req = std::fs::read_to_string(data(&format!("{kind}.request.json"))).unwrap();
    serde_json::from_str(&psp3::run_json(&req).unwrap_or_else(|e| panic!("{kind}: {e}"))).unwrap()
}

/// Every number in `want` equals the one in `got` to 1e-8 (absolute, or
/// relative for large values); objects match by subset, arrays entry by entry.
fn contains(got: &Value, want: &Value, path: &str) {
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            for (k, wv) in w {
                let gv = g.get(k).unwrap_or_else(|| panic!("{path}.{k} missing"));
                contains(gv, wv, &format!("{path}.{k}"));
            }
        }
        (Value::Array(g), Value::Array(w)) => {
            assert_eq!(g.len(), w.len(), "{path}: length");
            for (i, (gv, wv)) in g.iter().zip(w).enumerate() {
                contains(gv, wv, &format!("{path}[{i}]"));
            }
        }
        (Value::Number(g), Value::Number(w)) => {
            let (g, w) = (g.as_f64().unwrap(), w.as_f64().unwrap());
            assert!((g - w).abs() <= 1e-8 * w.abs().max(1.0), "{path}: got {g}, want {w}");
        }
        _ => assert_eq!(got, want, "{path}"),
    }
}

/// Key paths of a JSON value, array indices collapsed to `[]`.
fn keys(v: &Value, path: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = format!("{path}.{k}");
                out.insert(p.clone());
                keys(x, &p, out);
            }
        }
        Value::Array(a) => {
            for x in a {
                keys(x, &format!("{path}[]"), out);
            }
        }
        _ => {}
    }
}

fn no_nan_or_inf(v: &Value) {
    // serde_json cannot hold NaN/inf as numbers; make sure none slipped in
    // as strings either.
    if let Value::String(s) = v {
        assert!(!matches!(s.as_str(), "NaN" | "inf" | "-inf" | "Infinity"), "non-finite string {s}");
    }
    match v {
        Value::Object(m) => m.values().for_each(no_nan_or_inf),
        Value::Array(a) => a.iter().for_each(no_nan_or_inf),
        _ => {}
    }
}

#[test]
fn goldens_for_every_request_kind() {
    for kind in KINDS {
        let got = respond(kind);
        let want: Value =
            serde_json::from_str(&std::fs::read_to_string(data(&format!("{kind}.expected.json"))).unwrap()).unwrap();
        contains(&got, &want, kind);
        no_nan_or_inf(&got);
        let mut k = BTreeSet::new();
        keys(&got, "", &mut k);
        let text: String = k.iter().map(|s| format!("{s}\n")).collect();
        let file = data(&format!("{kind}.keys"));
        if std::env::var_os("PSP3_BLESS_KEYS").is_some() {
            std::fs::write(&file, &text).unwrap();
        }
        let expected = std::fs::read_to_string(&file).unwrap_or_default();
        assert_eq!(text, expected, "{kind}: response keys differ from {}", file.display());
    }
}

#[test]
fn modes_classification_matches_model_section_2() {
    let r = respond("modes");
    let modes = r["modes"]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 20);
    let feasible: Vec<&str> =
        modes.iter().filter(|m| m["feasible"] == true).map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(feasible, ["XYZ", "XZα", "XZβ", "XZγ", "YZα", "YZβ", "YZγ", "Zαβ", "Zαγ", "Zβγ"]);
    let r3 = modes.iter().find(|m| m["name"] == "αβγ").unwrap();
    assert!(r3["reason"].as_str().unwrap().contains("R3"));
}

#[test]
fn sweep_centre_is_the_home_pose() {
    let r = respond("sweep");
    // Cell (1, 1) of the 3×3 grid is α = β = 0: det(JDJM_Zαβ) = 11.75.
    assert!((r["sweep"]["det"][4].as_f64().unwrap() - 11.75).abs() < 5e-3);
}

fn error_of(request: &str) -> psp3::ApiError {
    psp3::run_json(request).expect_err(request)
}

#[test]
fn malformed_requests_name_the_field() {
    let cases: &[(&str, &str, &str)] = &[
        ("not json", "request", "expected"),
        (
            r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inptus": [0.2,0,0]}}}"#,
            "task.analysis.inptus",
            "unknown field",
        ),
        (
            r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2,"a",0]}}}"#,
            "task.analysis.inputs[1]",
            r#"must be a number, not the string "a""#,
        ),
        (
            r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2,
                "u": {"min": -0.1, "max": 0.1, "count": 2.5}, "v": {"min": -0.1, "max": 0.1, "count": 3}}}}"#,
            "task.sweep.u.count",
            "must be a whole number from 0 to ",
        ),
        (r#"{"task": {"analysis": {"mode": ["z","alpha","beta"]}}}"#, "task.analysis", "missing field `inputs`"),
        // Out of reach in a mode without a continued branch: no branch's
        // name (the first multi-start solution's, `newton`) in the message.
        (
            r#"{"task": {"analysis": {"mode": ["x","z","alpha"], "inputs": [0.5, 0.2, 0]}}}"#,
            "task.analysis.inputs",
            "no inverse solution found: no start of the multi-start search converged",
        ),
        (r#"{"geometry": {"a": -1}, "task": {"modes": {}}}"#, "geometry.a", "> 0"),
        (
            r#"{"task": {"budget": {"mode": ["x","y","z"], "inputs": [0,0,0.2],
                "tolerances": [{"name": "basePoint.sideways", "tolerance": 1e-5}]}}}"#,
            "task.budget.tolerances[0].name",
            "unknown error-source group `basePoint.sideways` (groups: actuator, basePoint.radial",
        ),
        (
            r#"{"task": {"budget": {"mode": ["x","y","z"], "inputs": [0,0,0.2],
                "tolerances": [{"name": "actuator", "tolerance": 1e-5}, {"name": "basePoint.radial", "tolerance": [1e-5, -1e-6, 0]}]}}}"#,
            "task.budget.tolerances[1].tolerance[1]",
            "from 0 to 0.0181 m, got -0.000001",
        ),
        (
            r#"{"task": {"budget": {"mode": ["x","y","z"], "inputs": [0,0,0.2],
                "tolerances": [{"name": "tool.x", "tolerance": [1e-5, 1e-5, 1e-5]}]}}}"#,
            "task.budget.tolerances[0].tolerance",
            "the tool's groups take one half-width",
        ),
        (
            r#"{"task": {"budget": {"mode": ["x","y","z"], "inputs": [0,0,0.2],
                "tolerances": [{"name": "tool.x", "tolerance": 1e-5}, {"name": "tool.x", "tolerance": 2e-5}]}}}"#,
            "task.budget.tolerances[1].name",
            "given twice",
        ),
        (
            r#"{"task": {"budget": {"mode": ["x","y","z"], "inputs": [0,0,0.2],
                "tolerances": [{"name": "tool.x", "tolerance": 1e-5}], "free": ["tool.x"]}}}"#,
            "task.budget.free",
            "needs a poseSpec",
        ),
        (
            r#"{"task": {"budget": {"mode": ["x","y","z"], "inputs": [0,0,0.2], "poseSpec": {"x": 1e-5},
                "tolerances": [{"name": "tool.x", "tolerance": 1e-5}], "free": ["tool.y"]}}}"#,
            "task.budget.free",
            "no free group has a tolerance above 0",
        ),
        (
            r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2,
                "u": {"min": -0.01, "max": 0.01, "count": 3}, "v": {"min": -0.01, "max": 0.01, "count": 3},
                "budget": {"tolerances": [{"name": "branchDirection.tilt", "tolerance": 0.2}]}}}}"#,
            "task.sweep.budget.tolerances[0].tolerance",
            "from 0 to 0.1 rad, got 0.2",
        ),
        (r#"{"geometry": {"legAngles": [0, 0, 2]}, "task": {"modes": {}}}"#, "geometry.legAngles", "coincide"),
        (r#"{"limits": {"stroke": [0.4, 0.1]}, "task": {"modes": {}}}"#, "limits.stroke", "q_min < q_max"),
        (
            r#"{"task": {"analysis": {"mode": ["x","y","alpha"], "inputs": [0,0,0]}}}"#,
            "task.analysis.mode",
            "not feasible",
        ),
        (
            r#"{"task": {"analysis": {"mode": ["z","alpha","delta"], "inputs": [0,0,0]}}}"#,
            "task.analysis.mode[2]",
            "unknown pose variable",
        ),
        (
            r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2, 2.0, 0]}}}"#,
            "task.analysis.inputs[1]",
            "90°",
        ),
        (
            r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2,0,0], "actuatorTolerance": [0.001, 0, 0.001]}}}"#,
            "task.analysis.actuatorTolerance[1]",
            "> 0",
        ),
        (
            r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2, "u": {"min": -0.1, "max": 0.1, "count": 0}, "v": {"min": -0.1, "max": 0.1, "count": 5}}}}"#,
            "task.sweep.u.count",
            "2 to 1000",
        ),
        (r#"{"task": {"forward": {"q": [0.2, 0.2]}}}"#, "task.forward.q", "invalid length"),
        (
            r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2, "branch": "other0", "u": {"min": -0.1, "max": 0.1, "count": 3}, "v": {"min": -0.1, "max": 0.1, "count": 3}}}}"#,
            "task.sweep.branch",
            "unknown branch",
        ),
        (
            r#"{"task": {"trajectory": {"mode": ["z","alpha","beta"], "path": {"line": {"start": [0.2,0,0], "end": [0.3,0,0]}}, "samples": 1}}}"#,
            "task.trajectory.samples",
            "2 to",
        ),
        // Physical ranges: 1e300 is finite but no tolerance (it made the
        // volume ∞, refused as an internal error, before the bound).
        (
            r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2,0,0], "actuatorTolerance": [1e300, 1e300, 1e300]}}}"#,
            "task.analysis.actuatorTolerance[0]",
            "≤ 1",
        ),
        (
            r#"{"task": {"analysis": {"mode": ["x","y","z"], "inputs": [0, 0, 2000]}}}"#,
            "task.analysis.inputs[2]",
            "±1000 m",
        ),
        // A circle of α, β of radius 100° leaves ±90° at the first sample:
        // the error is on the path, the sample named in the message.
        (
            r#"{"task": {"trajectory": {"mode": ["z","alpha","beta"], "path": {"circle": {"center": [0.2,0,0], "radius": 1.75, "axes": [1, 2]}}}}}"#,
            "task.trajectory.path",
            "sample 0 (t = 0 s): alpha = 1.75 rad is beyond ±90°",
        ),
        // A path of samples needs two: its rates are differences between them.
        (
            r#"{"task": {"trajectory": {"mode": ["z","alpha","beta"], "path": {"samples": {"times": [0], "inputs": [[0.2, 0, 0]]}}}}}"#,
            "task.trajectory.path.samples.times",
            "need 2 to",
        ),
        // The branch is parsed once, before solving, with the names allowed.
        (
            r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2,0,0], "branch": "forward"}}}"#,
            "task.analysis.branch",
            "principal, mirror, flat, newton, other1",
        ),
        // The ±90° check of the inputs holds the sweep's axes and fixed value.
        (
            r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2, "u": {"min": -0.5, "max": 0.5, "count": 3}, "v": {"min": -1.6, "max": 0.5, "count": 3}}}}"#,
            "task.sweep.v.min",
            "beta = -1.6 rad is beyond ±90°",
        ),
        (
            r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedIndex": 1, "fixedValue": 2.0, "u": {"min": 0.1, "max": 0.3, "count": 3}, "v": {"min": -0.5, "max": 0.5, "count": 3}}}}"#,
            "task.sweep.fixedValue",
            "alpha = 2 rad is beyond ±90°",
        ),
    ];
    for (req, field, words) in cases {
        let e = error_of(req);
        assert_eq!(e.field, *field, "{req}: {e}");
        assert!(e.message.contains(words), "{req}: message {:?} lacks {words:?}", e.message);
    }
}

#[test]
fn unreachable_and_singular_poses_are_answers_not_crashes() {
    // Beyond the flat branch's fold (h = 0.08 m): a named error, not a wrong pose.
    let e = error_of(
        r#"{"geometry": {"h": 0.08}, "task": {"analysis": {"mode": ["x","y","z"], "inputs": [0.09, 0, 0.2], "branch": "flat"}}}"#,
    );
    assert!(e.field.starts_with("task.analysis"), "{e}");
    // At the XYZ IKS (centre, h = 0) the inverse sensitivity is unbounded.
    let r: Value = serde_json::from_str(
        &psp3::run_json(r#"{"task": {"analysis": {"mode": ["x","y","z"], "inputs": [0, 0, 0.2]}}}"#).unwrap(),
    )
    .unwrap();
    let a = &r["analysis"];
    assert_eq!(a["sensitivity"]["inverse"]["bounded"], false);
    assert!(a["sensitivity"]["inverse"]["maxActuatorError"].is_null());
    assert!(a["singularity"]["singular"].as_array().unwrap().contains(&Value::from("modeIks")));
    assert_eq!(a["singularity"]["nearSingular"], true);
    assert!(a["singularity"]["condMode"].is_null());
    // Outside the stroke: the solution says which limit failed.
    let r: Value = serde_json::from_str(
        &psp3::run_json(r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.45, 0, 0]}}}"#).unwrap(),
    )
    .unwrap();
    let s = &r["analysis"]["solutions"][0];
    assert_eq!(s["inWorkspace"], false);
    assert_eq!(s["violations"][0]["limit"], "stroke");
}

#[test]
fn cli_prints_the_response_and_fails_with_a_json_error() {
    let bin = env!("CARGO_BIN_EXE_psp3");
    let out = Command::new(bin).arg(data("analysis.request.json")).output().unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["analysis"]["solutions"][0]["q"][0], 0.2);

    let mut child = Command::new(bin).arg("--table").stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(br#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2,0,0]}}}"#)
        .unwrap();
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("200.0000 mm") && text.contains("det mode 11.7487"), "{text}");
    // The paper's home-pose volume, 3.085e-4 m·deg², in SI with its unit.
    assert!(text.contains("volume 9.3990e-8 m·rad²"), "{text}");

    let mut child = Command::new(bin).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(br#"{"task": {"bogus": {}}}"#).unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["error"]["field"], "task");

    let out = Command::new(bin).arg("--frobnicate").output().unwrap();
    assert_eq!(out.status.code(), Some(2));

    // A budget as a table: the golden's 1 mm tool offset along x_T moves x
    // by 1 mm (R = I at home), the tool's x may be 2 mm for ±2 mm.
    let out = Command::new(bin).arg("--table").arg(data("budget.request.json")).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("tool offset, x_T") && text.contains("1000.000 µm  100.0 %"), "{text}");
    assert!(text.contains("synthesis (worst case): scale 2.0000"), "{text}");
}

#[test]
fn a_built_machine_through_the_api() {
    // A tool 0.1 mm longer than designed (tool.z = +1e-4 m in {T}): at the
    // XYZ home pose (0, 0, 200) mm the star sits 0.1 mm lower, flat, so
    // every actuator reads 199.9 mm (MODEL.md §1: q_i = t_z at the flat
    // pose). The echo names the deviation.
    let req = r#"{"geometry": {"deviations": [{"name": "tool.z", "value": 1e-4}]},
        "task": {"analysis": {"mode": ["x","y","z"], "inputs": [0, 0, 0.2]}}}"#;
    let v: Value = serde_json::from_str(&psp3::run_json(req).unwrap()).unwrap();
    let a = &v["analysis"];
    for i in 0..3 {
        let q = a["solutions"][0]["q"][i].as_f64().unwrap();
        assert!((q - 0.1999).abs() < 1e-12, "q{i} = {q}");
    }
    assert_eq!(a["robot"]["deviations"], serde_json::json!([{"name": "tool.z", "value": 1e-4}]));
    let nominal: Value = serde_json::from_str(
        &psp3::run_json(r#"{"task": {"analysis": {"mode": ["x","y","z"], "inputs": [0, 0, 0.2]}}}"#).unwrap(),
    )
    .unwrap();
    assert_eq!(nominal["analysis"]["robot"]["deviations"], serde_json::json!([]));
    for (geometry, field, says) in [
        (
            r#"{"deviations": [{"name": "actuator", "value": 1e-4}]}"#,
            "geometry.deviations[0].name",
            "unknown part group",
        ),
        (r#"{"deviations": [{"name": "tool.x", "value": [0, 0, 0]}]}"#, "geometry.deviations[0].value", "one value"),
        (
            r#"{"deviations": [{"name": "basePoint.axial", "value": 1}]}"#,
            "geometry.deviations",
            "basePoint.axial of leg 1",
        ),
    ] {
        let req = format!(r#"{{"geometry": {geometry}, "task": {{"modes": {{}}}}}}"#);
        let e = psp3::run_json(&req).unwrap_err();
        assert!(e.field == field && e.message.contains(says), "{req}: {e:?}");
    }
}

#[test]
fn sweeps_report_progress_block_by_block() {
    let mut req: psp3::api::Request =
        serde_json::from_str(&std::fs::read_to_string(data("sweep.request.json")).unwrap()).unwrap();
    for threads in [1, 2] {
        let psp3::api::Task::Sweep(t) = &mut req.task else { panic!("not a sweep") };
        t.v.count = 20;
        t.threads = Some(threads);
        let mut seen = Vec::new();
        psp3::api::run_with_progress(&req, &mut |f| seen.push(f)).unwrap();
        // 20 rows in blocks of 8: after each block, the fraction of rows
        // done (on two threads the blocks are handed out together).
        let want: &[f64] = if threads == 1 { &[0.4, 0.8, 1.0] } else { &[1.0] };
        assert_eq!(seen, want, "{threads} threads");
    }
}

#[test]
fn sweeps_with_singular_and_unreachable_cells_hold_no_nan() {
    // XYZ, h = 0, through the IKS at the centre and out past the stroke.
    let out = psp3::run_json(
        r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2,
            "u": {"min": -0.09, "max": 0.09, "count": 19}, "v": {"min": -0.09, "max": 0.09, "count": 19}}}}"#,
    )
    .unwrap();
    assert!(!out.contains("NaN") && !out.contains("inf"), "non-finite text in the response");
    let v: Value = serde_json::from_str(&out).unwrap();
    let s = &v["sweep"];
    let status: Vec<u64> = s["status"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
    assert_eq!(status[9 * 19 + 9], 1, "the centre is the IKS");
    assert!(status.contains(&3), "some cells beyond the stroke");
    for (k, &c) in status.iter().enumerate() {
        let inv = &s["inverseMax"][0][k];
        let det = &s["det"][k];
        match c {
            0 => assert!(inv.is_f64() && det.is_f64(), "cell {k}"),
            1 => assert!(inv.is_null() && det.is_f64(), "IKS cell {k}: inverse unbounded, det defined"),
            _ => assert!(inv.is_null() && det.is_null(), "unreachable cell {k}"),
        }
    }
}

/// The planar norm adds the errors of two inputs of one kind (MODEL.md
/// §8: XYZ's x, y; Zαβ's α, β). XZα's pair is x and α, a length and an
/// angle: the norm is not defined there, `null` in an analysis and in
/// every cell of a sweep, while Zαγ's (α, γ) has one; `planarKind` names
/// the quantity a pair shares, null for XZα.
#[test]
fn the_planar_norm_of_a_length_and_an_angle_is_not_defined() {
    let ask = |task: &str| -> Value { serde_json::from_str(&psp3::run_json(task).unwrap()).unwrap() };
    let a = ask(r#"{"task": {"analysis": {"mode": ["x","z","alpha"], "inputs": [0.0, 0.2, 0.0]}}}"#);
    let d = &a["analysis"]["sensitivity"]["direct"];
    assert_eq!(d["planarPair"], serde_json::json!(["x", "alpha"]));
    assert!(d["planarNorm"].is_null() && d["planarKind"].is_null(), "{d}");
    assert!(d["maxError"][0].as_f64().unwrap() > 0.0);
    let s = ask(r#"{"task": {"sweep": {"mode": ["x","z","alpha"], "fixedIndex": 1, "fixedValue": 0.2,
            "u": {"min": -0.02, "max": 0.02, "count": 5}, "v": {"min": -0.2, "max": 0.2, "count": 5}, "exactChecks": false}}}"#);
    let s = &s["sweep"];
    assert!(s["reachableCount"].as_u64().unwrap() > 0);
    assert!(s["planarNorm"].as_array().unwrap().iter().all(Value::is_null), "{}", s["planarNorm"]);
    assert!(s["maximaxPlanarNorm"].is_null() && s["planarKind"].is_null());
    // det of XZα's mode matrix: (m · m · rad) / m³ = rad/m, the analysis's unit.
    assert_eq!(s["detUnit"], "rad/m");
    assert_eq!(a["analysis"]["singularity"]["detModeUnit"], "rad/m");
    let a = ask(r#"{"task": {"analysis": {"mode": ["z","alpha","gamma"], "inputs": [0.2, 0.0, 0.0]}}}"#);
    let d = &a["analysis"]["sensitivity"]["direct"];
    assert!(d["planarNorm"].as_f64().unwrap() > 0.0 && d["planarKind"] == "angle", "{d}");
    let a = ask(r#"{"task": {"analysis": {"mode": ["x","y","z"], "inputs": [0.0, 0.0, 0.2]}}}"#);
    assert_eq!(a["analysis"]["sensitivity"]["direct"]["planarKind"], "length");
}
