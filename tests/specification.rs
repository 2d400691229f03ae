//! The `specification` task's JSON contract, without goldens: the fields
//! are there, errors name their field, and the guarantee is tight (a box
//! just larger than the guaranteed one breaks the spec at the binding
//! component, to first order, by the response's own ∂pose/∂q).

use serde_json::{json, Value};

fn run(task: Value) -> Result<Value, psp3::ApiError> {
    let req = json!({ "geometry": { "h": 0.08 }, "task": { "specification": task } });
    psp3::run_json(&req.to_string()).map(|s| serde_json::from_str::<Value>(&s).unwrap()["specification"].clone())
}

fn base() -> Value {
    json!({ "mode": ["x","y","z"], "inputs": [0.0214, 0.037, 0.2], "poseSpec": { "x": 1e-5, "y": 1e-5, "z": 1e-5 } })
}

fn with(mut t: Value, key: &str, v: Value) -> Value {
    t[key] = v;
    t
}

fn field_of(task: Value) -> String {
    run(task).unwrap_err().field
}

#[test]
fn the_response_has_the_contract_fields() {
    let t = with(base(), "monteCarlo", json!({ "samples": 500, "seed": 3, "distribution": "normal", "bins": 9 }));
    let s = run(t).unwrap();
    for key in [
        "robot",
        "mode",
        "inputs",
        "branch",
        "pose",
        "poseJacobian",
        "weights",
        "poseSpec",
        "guaranteed",
        "paperIndex",
        "checked",
        "uncheckedReason",
        "exact",
        "monteCarlo",
    ] {
        assert!(s.get(key).is_some(), "specification.{key} missing");
    }
    assert_eq!(s["branch"], "flat");
    assert_eq!(s["poseJacobian"].as_array().unwrap().len(), 6);
    assert_eq!(s["poseSpec"]["beta"], Value::Null);
    let g = &s["guaranteed"];
    assert!(g["scale"].as_f64().unwrap() > 0.0);
    assert_eq!(g["components"].as_array().unwrap().len(), 6);
    let names: Vec<&str> = g["components"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["x", "y", "z", "alpha", "beta", "gamma"]);
    for c in g["components"].as_array().unwrap() {
        for k in ["spec", "perScale", "linear", "margin"] {
            assert!(c.get(k).is_some(), "component {k}");
        }
    }
    let p = &s["paperIndex"];
    assert!(p["note"].as_str().unwrap().contains("not a guarantee"));
    assert_eq!(p["ratio"].as_array().unwrap().len(), 3);
    assert_eq!(s["checked"]["source"], "guaranteed");
    let e = &s["exact"];
    for k in ["worst", "linear", "ratio", "worstAt", "holds", "failedSolves"] {
        assert!(e.get(k).is_some(), "exact.{k}");
    }
    let mc = &s["monteCarlo"];
    assert_eq!(
        (mc["samples"].as_u64(), mc["seed"].as_u64(), mc["distribution"].as_str()),
        (Some(500), Some(3), Some("normal"))
    );
    assert_eq!(mc["sigma"].as_array().unwrap().len(), 3);
    for c in mc["components"].as_array().unwrap() {
        for k in ["name", "mean", "std", "q95", "q99", "q999", "outside", "histogram"] {
            assert!(c.get(k).is_some(), "monteCarlo component {k}");
        }
        assert_eq!(c["histogram"]["counts"].as_array().unwrap().len(), 9);
    }
    // Omitted: no Monte-Carlo; exact off: no exact check.
    let s = run(with(base(), "exact", json!(false))).unwrap();
    assert!(s["exact"].is_null() && s["monteCarlo"].is_null() && s["checked"].is_object());
    // A constrained set without all three mode inputs: no paper index.
    let s = run(with(base(), "poseSpec", json!({ "z": 1e-5, "gamma": 1e-4 }))).unwrap();
    assert!(s["paperIndex"].is_null());
}

#[test]
fn errors_name_their_field() {
    assert_eq!(field_of(with(base(), "poseSpec", json!({}))), "task.specification.poseSpec");
    assert_eq!(field_of(with(base(), "poseSpec", json!({ "beta": -1e-5 }))), "task.specification.poseSpec.beta");
    assert_eq!(field_of(with(base(), "poseSpec", json!({ "x": 0.0 }))), "task.specification.poseSpec.x");
    assert!(field_of(with(base(), "poseSpec", json!({ "delta": 1e-5 }))).starts_with("task.specification.poseSpec"));
    assert_eq!(field_of(with(base(), "weights", json!([1, 0, 1]))), "task.specification.weights[1]");
    assert_eq!(field_of(with(base(), "weights", json!([1, 1, -2]))), "task.specification.weights[2]");
    assert_eq!(
        field_of(with(base(), "actuatorTolerance", json!([1e-5, 0, 1e-5]))),
        "task.specification.actuatorTolerance[1]"
    );
    for samples in [0u64, 10_000_000] {
        let t = with(base(), "monteCarlo", json!({ "samples": samples }));
        assert_eq!(field_of(t), "task.specification.monteCarlo.samples", "samples {samples}");
    }
    assert_eq!(field_of(with(base(), "monteCarlo", json!({ "bins": 0 }))), "task.specification.monteCarlo.bins");
    assert_eq!(
        field_of(with(base(), "monteCarlo", json!({ "seed": 1u64 << 60 }))),
        "task.specification.monteCarlo.seed"
    );
    assert!(field_of(with(base(), "monteCarlo", json!({ "distribution": "cauchy" })))
        .starts_with("task.specification.monteCarlo"));
    assert_eq!(field_of(with(base(), "inputs", json!([0.5, 0.5, 0.2]))), "task.specification.inputs");
    assert_eq!(field_of(with(base(), "mode", json!(["x", "y", "alpha"]))), "task.specification.mode");
}

/// Σ_j |J_kj| e_j, from the response's own ∂pose/∂q.
fn extent(s: &Value, k: usize, e: &[f64]) -> f64 {
    let row = s["poseJacobian"][k].as_array().unwrap();
    row.iter().zip(e).map(|(j, e)| j.as_f64().unwrap().abs() * e).sum()
}

#[test]
fn the_guarantee_is_tight_at_the_binding_component() {
    for (mode, inputs, spec, weights) in [
        (
            json!(["x", "y", "z"]),
            json!([0.0214, 0.037, 0.2]),
            json!({ "x": 1e-5, "y": 1e-5, "z": 1e-5 }),
            json!([1, 1, 1]),
        ),
        (
            json!(["z", "alpha", "beta"]),
            json!([0.2, 0.1, -0.2]),
            json!({ "x": 1e-5, "y": 1e-5, "alpha": 2e-5 }),
            json!([1, 2, 0.5]),
        ),
    ] {
        let t = json!({ "mode": mode, "inputs": inputs, "poseSpec": spec, "weights": weights, "exact": false });
        let s = run(t.clone()).unwrap();
        let g = &s["guaranteed"];
        let b: Vec<f64> = g["actuatorTolerance"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let names = ["x", "y", "z", "alpha", "beta", "gamma"];
        let k = names.iter().position(|n| *n == g["binding"].as_str().unwrap()).unwrap();
        let t_k = spec[names[k]].as_f64().unwrap();
        // At the guaranteed box every constrained component is within its
        // spec; the binding one reaches it.
        for (m, name) in names.iter().enumerate() {
            if let Some(t_m) = spec[*name].as_f64() {
                assert!(extent(&s, m, &b) <= t_m * (1.0 + 1e-12), "{name}");
            }
        }
        assert!((extent(&s, k, &b) - t_k).abs() <= 1e-12 * t_k);
        // Given the guaranteed box × (1 + 1e-6): the binding component's
        // linear extent (the exact check's `linear`) passes its spec.
        let bigger: Vec<f64> = b.iter().map(|x| x * (1.0 + 1e-6)).collect();
        let s2 = run(with(with(t.clone(), "actuatorTolerance", json!(bigger)), "exact", json!(true))).unwrap();
        assert_eq!(s2["checked"]["source"], "given");
        let linear = s2["exact"]["linear"][k].as_f64().unwrap();
        assert!(linear > t_k, "{linear} ≤ {t_k}");
        assert!((linear - extent(&s, k, &bigger)).abs() <= 1e-12 * t_k);
        // The guaranteed box holds to first order by construction; one 1 %
        // larger fails to first order already (beyond within_spec's 10⁻⁶),
        // and so exactly.
        let at = |e: &[f64]| run(with(with(t.clone(), "actuatorTolerance", json!(e)), "exact", json!(true))).unwrap();
        assert_eq!(at(&b)["exact"]["linearHolds"], true);
        let larger: Vec<f64> = b.iter().map(|x| x * 1.01).collect();
        let e = &at(&larger)["exact"];
        assert_eq!((&e["linearHolds"], &e["holds"]), (&json!(false), &json!(false)), "{e}");
    }
}

#[test]
fn an_unbounded_guarantee_checks_nothing_unless_a_box_is_given() {
    // XYZ, h = 0, at the centre: x and y do not move to first order.
    let req = |extra: Value| {
        let mut t = json!({ "mode": ["x","y","z"], "inputs": [0, 0, 0.2], "poseSpec": { "x": 1e-5 } });
        for (k, v) in extra.as_object().unwrap() {
            t[k] = v.clone();
        }
        let r = psp3::run_json(&json!({ "task": { "specification": t } }).to_string()).unwrap();
        serde_json::from_str::<Value>(&r).unwrap()["specification"].clone()
    };
    let s = req(json!({ "monteCarlo": {} }));
    assert!(s["guaranteed"]["scale"].is_null() && s["guaranteed"]["binding"].is_null());
    assert!(s["checked"].is_null() && s["exact"].is_null() && s["monteCarlo"].is_null());
    assert!(s["uncheckedReason"].as_str().unwrap().contains("actuatorTolerance"));
    // With a box: x moves at second order, the exact check says how much.
    let s = req(json!({ "actuatorTolerance": [1e-3, 1e-3, 1e-3], "monteCarlo": { "samples": 200 } }));
    assert_eq!(s["checked"]["source"], "given");
    assert!(s["uncheckedReason"].is_null());
    assert!(s["exact"]["worst"][0].as_f64().unwrap() > 0.0);
    assert!(s["exact"]["ratio"][0].is_null(), "the linear bound of x is 0 here");
    assert_eq!(s["monteCarlo"]["samples"], 200);
}

#[test]
fn the_cli_runs_a_specification() {
    let bin = env!("CARGO_BIN_EXE_psp3");
    let req = json!({ "task": { "specification": base() } }).to_string();
    let mut child = std::process::Command::new(bin)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child.stdin.take().unwrap().write_all(req.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["specification"]["guaranteed"]["binding"].as_str().map(str::len).map(|n| n > 0), Some(true));
}

/// At the guaranteed box of a small spec the exact worst case meets the
/// spec up to rounding: its excess over the linear bound is second order,
/// a fraction of the spec that shrinks with it (y of XYZ here: 2.7·10⁻⁶
/// at ±1 µm, so 10⁻⁹ and less at ±1 nm and below), while the exact error
/// is a difference of two solved poses, which rounding leaves uncertain by
/// some 10⁻¹⁷: a relative slack alone failed a picometre spec by noise (a
/// reviewer's case: Zαβ at (0.2, 0.3, 0.2), z ±10⁻¹² m). A box 1 % larger
/// still fails.
#[test]
fn the_exact_check_of_a_small_specs_guaranteed_box_holds_down_to_the_smallest_half_width() {
    for t in [1e-12, 1e-11, 1e-10, 1e-9] {
        for (mode, inputs, component) in [
            (json!(["z", "alpha", "beta"]), json!([0.2, 0.3, 0.2]), "z"),
            (json!(["z", "alpha", "beta"]), json!([0.2, 0.3, 0.2]), "alpha"),
            (json!(["x", "y", "z"]), json!([0.0214, 0.037, 0.2]), "y"),
        ] {
            let s = run(json!({ "mode": mode, "inputs": inputs, "poseSpec": { component: t } })).unwrap();
            let e = &s["exact"];
            assert_eq!(e["holds"], true, "{component} ±{t}: {e}");
        }
    }
    // A box 1 % larger fails, at the smallest spec too: the slack is far
    // below 1 % of it.
    for t in [1e-12, 1e-5] {
        let s = run(json!({ "mode": ["x","y","z"], "inputs": [0.0214, 0.037, 0.2], "poseSpec": { "z": t } })).unwrap();
        let tol: Vec<f64> = s["guaranteed"]["actuatorTolerance"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() * 1.01)
            .collect();
        let box_ = json!({ "mode": ["x","y","z"], "inputs": [0.0214, 0.037, 0.2], "poseSpec": { "z": t }, "actuatorTolerance": tol });
        let larger = run(box_).unwrap();
        assert_eq!(larger["exact"]["holds"], false, "±{t}: {}", larger["exact"]);
    }
}

/// At (30, 0, 200) mm in XYZ (h = 0) with ±1 mm on x, the guaranteed box
/// fills x to first order and the exact worst goes past it (the
/// nonlinearity of a 0.4 mm box): `excess` says by how much, (worst − t) / t,
/// and the box divided by 1 + excess holds the spec exactly, as the
/// second-order argument of `excess` promises.
#[test]
fn a_box_smaller_by_the_excess_holds_the_spec() {
    // The FUM robot itself (h = 0), not this file's h = 0.08 m.
    let run = |task: Value| -> Value {
        let text = psp3::run_json(&json!({ "task": { "specification": task } }).to_string()).unwrap();
        serde_json::from_str::<Value>(&text).unwrap()["specification"].clone()
    };
    let t = json!({ "mode": ["x", "y", "z"], "inputs": [0.03, 0.0, 0.2], "poseSpec": { "x": 1e-3 }, "exact": true });
    let s = run(t.clone());
    let e = &s["exact"];
    assert_eq!((&e["holds"], &e["linearHolds"]), (&json!(false), &json!(true)), "{e}");
    let worst = e["worst"][0].as_f64().unwrap();
    let excess = e["excess"].as_f64().unwrap();
    assert!((excess - (worst - 1e-3) / 1e-3).abs() < 1e-12, "{excess}");
    assert!(excess > 0.0 && excess < 0.05, "{excess}");
    let smaller: Vec<f64> = s["guaranteed"]["actuatorTolerance"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap() / (1.0 + excess))
        .collect();
    let again = run(with(t, "actuatorTolerance", json!(smaller)));
    assert_eq!(again["exact"]["holds"], true, "{}", again["exact"]);
    assert!(again["exact"]["excess"].as_f64().unwrap() <= 0.0);
}
