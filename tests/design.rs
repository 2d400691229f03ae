//! The `design` task (issue 13): every design row equals a separate sweep
//! of that design, the guaranteed tolerance at the home pose against a
//! hand derivation, designs that are not robots are rows with a reason,
//! and bad requests name their field.

use serde_json::{json, Value};

fn respond(request: &Value) -> Value {
    let text = psp3::run_json(&request.to_string()).unwrap_or_else(|e| panic!("{request}: {e}"));
    serde_json::from_str(&text).unwrap()
}

/// Zαβ at z = 200 mm over α, β ∈ ±`half` rad (`n` × `n`), with a tilt spec
/// of `t` rad on α and β.
fn sweep_task(half: f64, n: usize, t: f64) -> Value {
    json!({"mode": ["z", "alpha", "beta"], "fixedValue": 0.2,
           "u": {"min": -half, "max": half, "count": n}, "v": {"min": -half, "max": half, "count": n},
           "poseSpec": {"alpha": t, "beta": t}, "refineBoundary": false, "refineExtremes": false,
           "exactChecks": false})
}

fn design_request(u: (&str, f64, f64), v: (&str, f64, f64), sweep: Value) -> Value {
    json!({"task": {"design": {
        "u": {"parameter": u.0, "min": u.1, "max": u.2, "count": 2},
        "v": {"parameter": v.0, "min": v.1, "max": v.2, "count": 2},
        "sweep": sweep}}})
}

#[test]
fn every_row_is_the_sweep_of_its_design() {
    // As a chart sweeps by default (the grid's extremes); with the extremes
    // refined between the cells (a design reports what the sweep does);
    // and with requireReachable over a region that is not all reachable
    // (±0.6 rad: the tilt limit cuts its corners).
    let plain = sweep_task(0.6, 15, 1e-4);
    let mut refined = plain.clone();
    refined["refineExtremes"] = json!(true);
    refined["refineBoundary"] = json!(true);
    let mut strict = plain.clone();
    strict["requireReachable"] = json!(true);
    let mut failures = 0;
    for sweep in [plain, refined, strict] {
        let d = respond(&design_request(("h", 0.0, 0.08), ("a", 0.15, 0.25), sweep.clone()));
        let rows = d["design"]["designs"].as_array().unwrap();
        assert_eq!(rows.len(), 4);
        for (k, row) in rows.iter().enumerate() {
            // u fastest: k = iv · 2 + iu.
            let (h, a) = ([0.0, 0.08][k % 2], [0.15, 0.25][k / 2]);
            assert_eq!((row["u"].as_f64().unwrap(), row["v"].as_f64().unwrap()), (h, a));
            let s = respond(&json!({"geometry": {"a": a, "h": h}, "task": {"sweep": sweep}}));
            let s = &s["sweep"];
            let at = format!("design {k} of {sweep}");
            assert_eq!(row["cells"], s["coverage"]["cells"], "{at}");
            assert_eq!(row["reachable"], s["coverage"]["reachable"], "{at}");
            // The sweep's extreme: refined where it was.
            let best =
                |e: &Value| if e["refined"].is_object() { e["refined"]["value"].clone() } else { e["value"].clone() };
            for i in 0..3 {
                assert_eq!(row["maximax"][i], best(&s["maximax"][i]), "{at} maximax {i}");
                assert_eq!(row["minimax"][i], best(&s["minimax"][i]), "{at} minimax {i}");
            }
            assert!(row["error"].is_null());
            assert!(row["maximax"][1].is_number(), "{at}: {row}");
            assert_eq!(row["guaranteedTolerance"], s["guarantee"]["actuatorTolerance"], "{at}");
            assert_eq!(row["binding"], s["guarantee"]["binding"], "{at}");
            assert_eq!(row["guaranteeFailure"], s["guarantee"]["failure"], "{at}");
            if s["guarantee"]["regionOk"] == true {
                assert!(row["guaranteedTolerance"][0].is_number() && row["guaranteeFailure"].is_null(), "{at}: {row}");
            } else {
                // No box guarantees the spec where the robot cannot reach.
                failures += 1;
                assert!(row["guaranteedTolerance"].is_null() && row["binding"].is_null(), "{at}: {row}");
            }
        }
    }
    assert!(failures > 0, "the strict region is all reachable: nothing checks requireReachable");
}

#[test]
fn two_threads_give_the_serial_answer_bit_for_bit() {
    let mut r = design_request(("h", 0.0, 0.08), ("legAngles[1]", 1.9, 2.3), sweep_task(0.5, 21, 1e-4));
    // Three designs a row, so the rows split unevenly between threads.
    r["task"]["design"]["u"]["count"] = json!(3);
    let answer = |threads: usize| {
        let mut r = r.clone();
        r["task"]["design"]["threads"] = json!(threads);
        psp3::run_json(&r.to_string())
    };
    let serial = answer(1).unwrap();
    assert_eq!(answer(2).unwrap(), serial);
    assert_eq!(answer(3).unwrap(), serial);
    let e = answer(0).unwrap_err();
    assert_eq!(e.field, "task.design.threads", "{e}");
}

#[test]
fn the_guaranteed_tolerance_at_home_grows_with_the_base_radius_as_derived_by_hand() {
    // At the flat pose (h any), q_i = z + a (α s_i − β c_i) to first order
    // (θ = 0°, 120°, 240°), so β = −Σ c_i q_i / (3a/2): the worst |δβ| over
    // the box |δq_i| ≤ δ is (1 + ½ + ½) δ / (3a/2) = 4δ / (3a), and α's
    // (Σ |s_i| = √3) is smaller. A spec |δβ| ≤ t therefore needs δ* = 3ta/4,
    // binding on β. The region is a hair around the home pose.
    let t = 1e-4;
    let d = respond(&design_request(("a", 0.1, 0.2), ("h", 0.0, 0.05), sweep_task(1e-9, 2, t)));
    for row in d["design"]["designs"].as_array().unwrap() {
        let a = row["u"].as_f64().unwrap();
        let want = 0.75 * t * a;
        for i in 0..3 {
            let got = row["guaranteedTolerance"][i].as_f64().unwrap();
            assert!((got / want - 1.0).abs() < 1e-6, "a = {a}: {got} vs {want}");
        }
        assert_eq!(row["binding"], "beta");
        assert_eq!(row["reachableFraction"], 1.0);
    }
}

#[test]
fn the_conditioning_index_of_flat_poses_is_one_over_root_two_for_every_design() {
    // At a flat pose (h any) ∂q/∂(z, α/a, β/a) has orthogonal columns of
    // squared norms 3, 3/2, 3/2 (tests/status.rs): κ = √2 whatever a, so
    // the mean of 1/κ over a region of flat poses (z varies, α = 0, β a
    // hair) is 1/√2.
    let sweep = json!({"mode": ["z", "alpha", "beta"], "fixedIndex": 1, "fixedValue": 0.0,
                       "u": {"min": 0.1, "max": 0.3, "count": 3}, "v": {"min": -1e-9, "max": 1e-9, "count": 2}});
    let d = respond(&design_request(("a", 0.12, 0.3), ("h", 0.0, 0.05), sweep));
    for row in d["design"]["designs"].as_array().unwrap() {
        let gci = row["conditioningIndex"].as_f64().unwrap();
        assert!((gci - 0.5f64.sqrt()).abs() < 1e-9, "{row}");
    }
}

#[test]
fn the_conditioning_index_is_the_mean_of_one_over_kappa_of_the_analyses() {
    // An independent route: an analysis at every cell's pose (the generic
    // singularity report, not the sweep's closed-form cells), 1/condMode
    // averaged over the poses within the workspace (0 where singular).
    let (n, half) = (5, 0.4);
    let sweep = json!({"mode": ["z", "alpha", "beta"], "fixedValue": 0.2,
                       "u": {"min": -half, "max": half, "count": n}, "v": {"min": -half, "max": half, "count": n}});
    let d = respond(&design_request(("h", 0.0, 0.06), ("a", 0.181, 0.2), sweep));
    let row = &d["design"]["designs"][1];
    let (h, a) = (row["u"].as_f64().unwrap(), row["v"].as_f64().unwrap());
    assert_eq!((h, a), (0.06, 0.181));
    let (mut sum, mut count) = (0.0, 0);
    for iv in 0..n {
        for iu in 0..n {
            let at = |k: usize| -half + 2.0 * half * k as f64 / (n - 1) as f64;
            let r = respond(&json!({"geometry": {"a": a, "h": h},
                "task": {"analysis": {"mode": ["z", "alpha", "beta"], "inputs": [0.2, at(iu), at(iv)]}}}));
            let an = &r["analysis"];
            if an["solutions"][an["chosen"].as_u64().unwrap() as usize]["inWorkspace"] == true {
                sum += an["singularity"]["condMode"].as_f64().map_or(0.0, |k| 1.0 / k);
                count += 1;
            }
        }
    }
    assert_eq!(row["reachable"], count);
    let gci = row["conditioningIndex"].as_f64().unwrap();
    assert!((gci - sum / count as f64).abs() < 1e-9, "{gci} vs {}", sum / count as f64);
    assert!(gci < 0.5f64.sqrt(), "tilted poses are worse conditioned than the flat one");
}

#[test]
fn a_design_that_is_not_a_robot_is_a_row_with_its_reason() {
    let d = respond(&design_request(("a", 0.0005, 0.2), ("h", 0.0, 0.05), sweep_task(0.3, 5, 1e-4)));
    let rows = d["design"]["designs"].as_array().unwrap();
    for row in rows {
        let a = row["u"].as_f64().unwrap();
        if a < 1e-3 {
            let why = row["error"].as_str().expect("a reason");
            assert!(why.contains("base radius"), "{why}");
            assert!(row["reachableFraction"].is_null() && row["maximax"][0].is_null());
        } else {
            assert!(row["error"].is_null(), "{}", row["error"]);
            assert!(row["reachable"].as_u64().unwrap() > 0);
        }
    }
    // The parameters' kinds, for the page's units.
    assert_eq!(d["design"]["parameters"], json!(["a", "h"]));
    assert_eq!(d["design"]["units"], json!(["length", "length"]));
}

#[test]
fn bad_design_requests_name_the_field() {
    let sweep = sweep_task(0.3, 5, 1e-4);
    let error = |r: Value| psp3::run_json(&r.to_string()).unwrap_err();
    let e = error(design_request(("radius", 0.1, 0.2), ("h", 0.0, 0.05), sweep.clone()));
    assert_eq!(e.field, "task.design.u.parameter", "{e}");
    assert!(e.message.contains("legAngles[1]"), "{e}");
    let e = error(design_request(("h", 0.0, 0.05), ("h", 0.0, 0.1), sweep.clone()));
    assert_eq!(e.field, "task.design.v.parameter", "{e}");
    // A budget would be computed per cell and charted nowhere.
    let mut budget = sweep.clone();
    budget["budget"] = json!({"tolerances": [{"name": "tool.x", "tolerance": 1e-5}]});
    let e = error(design_request(("a", 0.1, 0.2), ("h", 0.0, 0.05), budget));
    assert_eq!(e.field, "task.design.sweep.budget", "{e}");
    let e = error(design_request(("legAngles[1]", 2.0, 100.0), ("h", 0.0, 0.05), sweep.clone()));
    assert_eq!(e.field, "task.design.u.max", "{e}");
    assert_eq!(e.bound.as_ref().unwrap().unit, "angle");
    let mut bad_sweep = sweep.clone();
    bad_sweep["u"]["count"] = json!(1);
    let e = error(design_request(("a", 0.1, 0.2), ("h", 0.0, 0.05), bad_sweep));
    assert_eq!(e.field, "task.design.sweep.u.count", "{e}");
    let mut big = design_request(("a", 0.1, 0.2), ("h", 0.0, 0.05), sweep_task(0.3, 1000, 1e-4));
    big["task"]["design"]["u"]["count"] = json!(101);
    big["task"]["design"]["v"]["count"] = json!(101);
    let e = error(big);
    assert_eq!(e.field, "task.design", "{e}");
}

/// A 3 × 4 chart (u: h, v: a, a row of three designs) and the same chart
/// asked for in row blocks.
fn chart_in_blocks(blocks: &[(usize, usize)]) -> (Value, Vec<Value>) {
    let mut r = design_request(("h", 0.0, 0.08), ("a", 0.15, 0.25), sweep_task(0.4, 9, 1e-4));
    r["task"]["design"]["u"]["count"] = json!(3);
    r["task"]["design"]["v"]["count"] = json!(4);
    r["task"]["design"]["threads"] = json!(1);
    let whole = respond(&r)["design"].clone();
    let parts = blocks
        .iter()
        .map(|&(start, end)| {
            let mut r = r.clone();
            r["task"]["design"]["rows"] = json!({"start": start, "end": end});
            respond(&r)["design"].clone()
        })
        .collect();
    (whole, parts)
}

#[test]
fn row_blocks_concatenated_are_the_whole_chart_bit_for_bit() {
    let (whole, parts) = chart_in_blocks(&[(0, 1), (1, 3), (3, 4)]);
    let (mut v, mut designs) = (Vec::new(), Vec::new());
    for p in &parts {
        // Every block has the whole chart's axes but for v, its own rows.
        assert_eq!(p["u"], whole["u"]);
        assert_eq!(
            (&p["parameters"], &p["units"], &p["mode"]),
            (&whole["parameters"], &whole["units"], &whole["mode"])
        );
        v.extend(p["v"].as_array().unwrap().iter().cloned());
        designs.extend(p["designs"].as_array().unwrap().iter().cloned());
    }
    // The v values are the whole chart's (a + k (b − a)/3, not a block's own
    // linspace), and each row's indices are the same numbers: compared as
    // JSON text, which prints every f64 so that it reads back exactly.
    assert_eq!(Value::from(v).to_string(), whole["v"].to_string());
    assert_eq!(Value::from(designs).to_string(), whole["designs"].to_string());
    assert_eq!(parts[1]["designs"].as_array().unwrap().len(), 2 * 3);
    assert_eq!(parts[1]["designs"][0]["v"], whole["v"][1]);
}

#[test]
fn bad_row_blocks_name_the_field_and_bound() {
    let mut r = design_request(("h", 0.0, 0.08), ("a", 0.15, 0.25), sweep_task(0.3, 5, 1e-4));
    let mut error = |rows: Value| {
        r["task"]["design"]["rows"] = rows;
        psp3::run_json(&r.to_string()).unwrap_err()
    };
    // v has 2 rows: start 0 or 1, end from start + 1 to 2.
    let e = error(json!({"start": 2, "end": 3}));
    assert_eq!(e.field, "task.design.rows.start", "{e}");
    let b = e.bound.expect("a bound");
    assert_eq!((b.value, b.min, b.max), (2.0, Some(0.0), Some(1.0)));
    let e = error(json!({"start": 1, "end": 1}));
    assert_eq!(e.field, "task.design.rows.end", "{e}");
    let b = e.bound.expect("a bound");
    assert_eq!((b.value, b.min, b.max), (1.0, Some(2.0), Some(2.0)));
    let e = error(json!({"start": 0, "end": 3}));
    assert_eq!(e.field, "task.design.rows.end", "{e}");
    let e = error(json!({"start": 0, "stop": 1}));
    assert!(e.field.starts_with("task.design.rows"), "{e}");
}

/// Without a pose spec there is no guarantee to fail: `requireReachable`
/// over a region that is not all reachable gives no `guaranteeFailure`
/// (a sweep's `guarantee` is absent then too).
#[test]
fn without_a_spec_a_design_has_no_guarantee_to_fail() {
    let mut sweep = sweep_task(0.6, 15, 1e-4);
    sweep.as_object_mut().unwrap().remove("poseSpec");
    sweep["requireReachable"] = json!(true);
    let d = respond(&design_request(("h", 0.0, 0.08), ("a", 0.15, 0.25), sweep));
    let rows = d["design"]["designs"].as_array().unwrap();
    assert!(rows.iter().any(|r| r["reachable"].as_u64() < r["cells"].as_u64()), "every region all reachable");
    for row in rows {
        assert!(row["guaranteeFailure"].is_null() && row["guaranteedTolerance"].is_null(), "{row}");
    }
}
