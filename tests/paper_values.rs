//! The paper's published numbers (MODEL.md §10, Tables 3–8 and the
//! workspace-wide maximax/minimax), read from `tests/data/paper_tables.json`
//! (decoded from the paper's text; see `paper_tables.md`) and compared at
//! the printed precision through the public JSON api.

use serde_json::{json, Value};

fn tables() -> Value {
    serde_json::from_str(include_str!("data/paper_tables.json")).expect("paper_tables.json parses")
}

fn run(request: Value) -> Value {
    let out = psp3::run_json(&request.to_string()).unwrap_or_else(|e| panic!("{request}: {e}"));
    serde_json::from_str(&out).unwrap()
}

fn analysis(mode: &str, h: f64, inputs: &Value, dq: f64, dx: f64) -> Value {
    let mode = if mode == "xyz" { json!(["x", "y", "z"]) } else { json!(["z", "alpha", "beta"]) };
    let r = run(json!({
        "geometry": {"h": h},
        "task": {"analysis": {"mode": mode, "inputs": inputs, "actuatorTolerance": [dq, dq, dq], "poseTolerance": [dx, dx, dx]}}
    }));
    r["analysis"].clone()
}

/// Within two units of the last printed digit (the paper truncates some
/// cells and rounds its input coordinates), or `rel` relative.
fn close(ours: f64, cell: &Value, rel: f64, what: &str) {
    let want = cell["si"].as_f64().unwrap();
    let ulp = cell["ulpSi"].as_f64().unwrap();
    let tol = (2.0 * ulp).max(rel * want.abs());
    assert!((ours - want).abs() <= tol, "{what}: ours {ours:.6e}, paper {want:.6e} (tolerance {tol:.1e})");
}

#[test]
fn home_jacobian_of_eq_47() {
    // MODEL.md §10: JDJM at x = y = 0, z = 0.2 m, h = 0 (4-digit values).
    let want = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.3333, 0.3333, 0.3333],
        [0.0, 3.1898, -3.1898],
        [-3.6832, 1.8416, 1.8416],
        [0.0, 0.0, 0.0],
    ];
    let a = analysis("zab", 0.0, &json!([0.2, 0.0, 0.0]), 1e-3, 1e-5);
    let jdjm = &a["jacobians"]["jdjm"];
    for (r, row) in want.iter().enumerate() {
        for (c, w) in row.iter().enumerate() {
            let v = jdjm[r][c].as_f64().unwrap();
            assert!((v - w).abs() <= 5e-5, "JDJM[{r}][{c}] = {v}, MODEL.md {w}");
        }
    }
    assert!((a["singularity"]["detMode"].as_f64().unwrap() - 11.75).abs() < 5e-3);
    assert!((a["singularity"]["detJfijm"].as_f64().unwrap().abs() - 0.040).abs() < 5e-4);
}

fn check_row(table: &Value, row: &Value) -> usize {
    let mode = table["mode"].as_str().unwrap();
    let h = table["h"].as_f64().unwrap();
    let direct = table["kind"] == "direct";
    let dq = table["actuatorTolerance"].as_f64().unwrap_or(1e-3);
    let dx = table["poseTolerance"][0].as_f64().unwrap_or(1e-5);
    let a = analysis(mode, h, &row["inputs"], dq, dx);
    let id = row["id"].as_str().unwrap();
    // F (Tables 4 and 7) lies within 1e-5 of |det| = 0: compare it relatively.
    let rel = if id.ends_with("-F") { 1e-3 } else { 0.0 };
    let mut checked = 0;
    for (name, cell) in row["values"].as_object().unwrap() {
        if cell["usable"] != true {
            continue;
        }
        let what = format!("{id} {name}");
        let d = &a["sensitivity"]["direct"];
        let inv = &a["sensitivity"]["inverse"];
        if cell["infinite"] == true {
            assert_eq!(inv["bounded"], false, "{what}: the paper prints infinity");
            assert!(inv["maxActuatorError"].is_null() && inv["volume"].is_null(), "{what}");
            checked += 1;
            continue;
        }
        let ours = match (name.as_str(), direct) {
            ("absDet", _) => a["singularity"]["detMode"].as_f64().unwrap().abs(),
            ("maxZ", true) if mode == "zab" => d["maxError"][0].as_f64().unwrap(),
            ("maxX", true) => d["maxError"][0].as_f64().unwrap(),
            ("maxY", true) => d["maxError"][1].as_f64().unwrap(),
            ("maxZ", true) => d["maxError"][2].as_f64().unwrap(),
            ("maxAlpha", true) => d["maxError"][1].as_f64().unwrap(),
            ("maxBeta", true) => d["maxError"][2].as_f64().unwrap(),
            ("xyNorm", true) | ("angleNorm", true) => d["planarNorm"].as_f64().unwrap(),
            ("volume", true) => d["volume"].as_f64().unwrap(),
            ("maxQ1", false) => inv["maxActuatorError"][0].as_f64().unwrap(),
            ("maxQ2", false) => inv["maxActuatorError"][1].as_f64().unwrap(),
            ("maxQ3", false) | ("maxQ3Corrected", false) => inv["maxActuatorError"][2].as_f64().unwrap(),
            ("volume", false) => inv["volume"].as_f64().unwrap(),
            other => panic!("{what}: unmapped column {other:?}"),
        };
        close(ours, cell, rel, &what);
        checked += 1;
    }
    checked
}

#[test]
fn tables_3_to_8_at_printed_precision() {
    let t = tables();
    let mut cells = 0;
    let mut rows = 0;
    for table in t["tables"].as_array().unwrap() {
        for row in table["rows"].as_array().unwrap() {
            if row["usable"] == true {
                cells += check_row(table, row);
                rows += 1;
            }
        }
    }
    // Guard against the data file silently losing rows.
    assert!(rows >= 35 && cells >= 170, "only {rows} rows / {cells} cells checked");
}

#[test]
fn workspace_maximax_and_minimax_xyz_h0() {
    // Fig. 10 and §8.2: XYZ, h = 0, z = 0.2 m, δq = 1 mm, δX = 1e-5 m, with
    // the stroke [0, 0.4] m inferred in MODEL.md §9.
    let r = run(json!({"task": {"sweep": {
        "mode": ["x", "y", "z"], "fixedValue": 0.2,
        "u": {"min": -0.07, "max": 0.07, "count": 71}, "v": {"min": -0.07, "max": 0.07, "count": 71}
    }}}));
    let s = &r["sweep"];
    let t = tables();
    let ws = t["workspace"].as_array().unwrap();
    let maximax = ws.iter().find(|w| w["id"] == "ws-xyz-h0-maximax").unwrap();
    let minimax = ws.iter().find(|w| w["id"] == "ws-xyz-h0-minimax").unwrap();
    // The paper's grid is unknown; its maxima are 0.4 % and 1.1 % below the
    // true ones: compare at 2 %.
    for (k, name) in ["maxX", "maxY", "maxZ"].iter().enumerate() {
        let want = maximax["values"][name]["si"].as_f64().unwrap();
        let ours = s["maximax"][k]["value"].as_f64().unwrap();
        assert!((ours - want).abs() <= 0.02 * want, "maximax {name}: ours {ours:.4e}, paper {want:.4e}");
    }
    // The minimax of actuator 1 sits on the stroke boundary (refined by
    // bisection); the paper prints 0.306e-4 m for all three. The box of pose
    // errors is not rotation-invariant, so actuators 2 and 3 differ (3 %).
    let want = minimax["values"]["maxQ1"]["si"].as_f64().unwrap();
    let q1 = s["minimax"][0]["value"].as_f64().unwrap();
    assert!((q1 - want).abs() <= 0.005 * want, "minimax q1: ours {q1:.4e}, paper {want:.4e}");
    for k in 1..3 {
        let qk = s["minimax"][k]["value"].as_f64().unwrap();
        assert!((qk - want).abs() <= 0.04 * want, "minimax q{}: ours {qk:.4e}, paper {want:.4e}", k + 1);
    }
}
