//! The published values of MODEL.md §10 and a workspace sweep, through the
//! api as compiled for the target: under Node for wasm32
//! (`wasm-bindgen-test-runner`), and as a plain test natively, so both
//! builds are held to the same paper numbers; and the limits `describe`
//! states are the ones the api holds requests to.

use serde_json::{json, Value};
use wasm_bindgen_test::wasm_bindgen_test;

fn run(request: Value) -> Value {
    serde_json::from_str(&psp3::run_json(&request.to_string()).unwrap()).unwrap()
}

fn near(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol, "{what}: got {got}, want {want} ± {tol}");
}

#[wasm_bindgen_test(unsupported = test)]
fn home_pose_values_of_model_section_10() {
    let r = run(json!({"task": {"analysis": {"mode": ["z", "alpha", "beta"], "inputs": [0.2, 0.0, 0.0]}}}));
    let a = &r["analysis"];
    let j = &a["jacobians"]["jdjm"];
    near(j[2][0].as_f64().unwrap(), 0.3333, 5e-5, "JDJM vz");
    near(j[3][1].as_f64().unwrap(), 3.1898, 5e-5, "JDJM ωx");
    near(j[4][0].as_f64().unwrap(), -3.6832, 5e-5, "JDJM ωy");
    near(a["singularity"]["detMode"].as_f64().unwrap(), 11.75, 5e-3, "det");
    let d = &a["sensitivity"]["direct"]["maxError"];
    near(d[1].as_f64().unwrap().to_degrees(), 0.365, 1e-3, "max δα (deg)");
    near(d[2].as_f64().unwrap().to_degrees(), 0.422, 1e-3, "max δβ (deg)");
    let inv = &a["sensitivity"]["inverse"];
    near(inv["maxActuatorError"][0].as_f64().unwrap(), 1.18e-5, 1e-7, "max δq1");
    near(inv["maxActuatorError"][1].as_f64().unwrap(), 1.25e-5, 1e-7, "max δq2");
    near(inv["volume"].as_f64().unwrap(), 0.68e-15, 0.01e-15, "inverse volume");
}

#[wasm_bindgen_test(unsupported = test)]
fn xyz_point_with_tool_of_model_section_10() {
    let r = run(
        json!({"geometry": {"h": 0.08}, "task": {"analysis": {"mode": ["x", "y", "z"], "inputs": [0.0214, 0.0370, 0.2]}}}),
    );
    let a = &r["analysis"];
    near(a["singularity"]["detMode"].as_f64().unwrap().abs(), 0.0319, 1e-4, "|det|");
    let d = &a["sensitivity"]["direct"];
    near(d["maxError"][0].as_f64().unwrap(), 3.34e-4, 2e-6, "max δx");
    near(d["maxError"][1].as_f64().unwrap(), 5.79e-4, 2e-6, "max δy");
    near(d["planarNorm"].as_f64().unwrap(), 6.687e-4, 2e-7, "xy norm");
    near(d["volume"].as_f64().unwrap(), 2.55e-10, 2e-12, "volume");
}

#[wasm_bindgen_test(unsupported = test)]
fn xyz_sweep_maximax_and_minimax() {
    // Fig. 10 / §8.2 of the paper (XYZ, h = 0, z = 0.2 m): maximax
    // (5.37, 5.52, 10)e-4 m, minimax 0.306e-4 m; see tests/paper_values.rs.
    let r = run(json!({"task": {"sweep": {"mode": ["x", "y", "z"], "fixedValue": 0.2,
        "u": {"min": -0.07, "max": 0.07, "count": 41}, "v": {"min": -0.07, "max": 0.07, "count": 41}}}}));
    let s = &r["sweep"];
    near(s["maximax"][0]["value"].as_f64().unwrap(), 5.37e-4, 0.02 * 5.37e-4, "maximax x");
    near(s["maximax"][1]["value"].as_f64().unwrap(), 5.52e-4, 0.02 * 5.52e-4, "maximax y");
    near(s["maximax"][2]["value"].as_f64().unwrap(), 1e-3, 1e-9, "maximax z");
    near(s["minimax"][0]["value"].as_f64().unwrap(), 0.306e-4, 0.005 * 0.306e-4, "minimax q1");
    assert_eq!(s["status"].as_array().unwrap().len(), 41 * 41);
    // The centre is the IKS of XYZ for h = 0.
    assert_eq!(s["status"][20 * 41 + 20], 1);
}

#[wasm_bindgen_test(unsupported = test)]
fn describe_states_the_limits_the_api_holds_requests_to() {
    let d = run(json!({"task": {"describe": {}}}));
    let max = d["describe"]["limits"]["maxGrid"].as_u64().unwrap();
    let sweep = |count: u64| {
        json!({"task": {"sweep": {"mode": ["z", "alpha", "beta"], "fixedValue": 0.2,
            "u": {"min": -0.1, "max": 0.1, "count": count}, "v": {"min": -0.1, "max": 0.1, "count": 2}}}})
        .to_string()
    };
    // maxGrid values on an axis are accepted, one more is refused at u.count.
    assert!(psp3::run_json(&sweep(max)).is_ok());
    let e = psp3::run_json(&sweep(max + 1)).unwrap_err();
    assert_eq!(e.field, "task.sweep.u.count", "{}", e.message);
    // The status names are the ones a sweep's codes stand for: code 1 is
    // the IKS at the centre of an XYZ sweep (h = 0), see above.
    assert_eq!(d["describe"]["statuses"][1]["name"], "singular");
}

/// The Monte-Carlo draws are the same on both targets: SplitMix64 and the
/// polar method written out in Python (seed 1, three samples) predict the
/// mean z error at the Zαβ home pose to first order, δz = Σ δq_i / 3 (the
/// z row of JDJM there, MODEL.md §10); in a 0.1 µm box the second-order
/// rest is below 1e-17 m (5e-10 m in a 1 mm box) and the solves close the
/// loop to 1e-13 m, so a draw that differed would show.
#[wasm_bindgen_test(unsupported = test)]
fn monte_carlo_draws_match_an_independent_generator() {
    for (distribution, mean) in [("uniform", 2.490642104061756e-8), ("normal", 1.514161757640417e-8)] {
        let r = run(json!({"task": {"specification": {"mode": ["z", "alpha", "beta"], "inputs": [0.2, 0.0, 0.0],
            "poseSpec": {"z": 1e-5}, "actuatorTolerance": [1e-7, 1e-7, 1e-7], "exact": false,
            "monteCarlo": {"samples": 3, "seed": 1, "distribution": distribution}}}}));
        let z = &r["specification"]["monteCarlo"]["components"][2];
        near(z["mean"].as_f64().unwrap(), mean, 1e-14, distribution);
    }
}

/// A design chart in row blocks is the whole chart bit for bit on this
/// target too (the page shares a chart's rows among its workers so).
#[wasm_bindgen_test(unsupported = test)]
fn design_row_blocks_make_the_whole_chart() {
    let request = |rows: Option<(usize, usize)>| {
        let mut r = json!({"task": {"design": {
            "u": {"parameter": "a", "min": 0.15, "max": 0.25, "count": 3},
            "v": {"parameter": "h", "min": 0.0, "max": 0.1, "count": 3},
            "sweep": {"mode": ["z", "alpha", "beta"], "fixedValue": 0.2,
                "u": {"min": -0.4, "max": 0.4, "count": 7}, "v": {"min": -0.4, "max": 0.4, "count": 7},
                "poseSpec": {"alpha": 1e-4, "beta": 1e-4}}}}});
        if let Some((start, end)) = rows {
            r["task"]["design"]["rows"] = json!({"start": start, "end": end});
        }
        run(r)["design"].clone()
    };
    let whole = request(None);
    let (a, b) = (request(Some((0, 2))), request(Some((2, 3))));
    let join = |key: &str| {
        let mut all = a[key].as_array().unwrap().clone();
        all.extend(b[key].as_array().unwrap().iter().cloned());
        Value::from(all).to_string()
    };
    assert_eq!(join("v"), whole["v"].to_string());
    assert_eq!(join("designs"), whole["designs"].to_string());
}
