//! Sweeps on several threads (issue 13, "Parallel everywhere"): the answer
//! is the serial one bit for bit, whatever the number of threads, on every
//! route (closed forms with warm starts, the generic route), with the
//! refinements, the guarantee and the budget.
//!
//! The responses are compared as JSON text: serde_json writes the shortest
//! text that reads back as the same f64, so equal text is equal bits.

use serde_json::{json, Value};

fn answer(request: &Value, threads: usize) -> String {
    let mut r = request.clone();
    r["task"]["sweep"]["threads"] = json!(threads);
    psp3::run_json(&r.to_string()).unwrap_or_else(|e| panic!("{e}"))
}

fn assert_same_on_any_number_of_threads(name: &str, request: Value) {
    let serial = answer(&request, 1);
    let v: Value = serde_json::from_str(&serial).unwrap();
    let status = v["sweep"]["status"].as_array().unwrap();
    assert!(status.iter().any(|s| s == 0), "{name}: no reachable cell");
    for threads in [2, 3] {
        assert!(answer(&request, threads) == serial, "{name}: {threads} threads differ from one");
    }
}

/// 37 rows: blocks of rows split unevenly between threads.
fn sweep(geometry: Value, mode: [&str; 3], half: f64, extra: Value) -> Value {
    let axis = |n: usize| json!({"min": -half, "max": half * 0.93, "count": n});
    let mut task = json!({"mode": mode, "fixedValue": 0.2, "u": axis(41), "v": axis(37),
                          "refineBoundary": true, "refineExtremes": true});
    for (k, x) in extra.as_object().unwrap() {
        task[k] = x.clone();
    }
    json!({"geometry": geometry, "task": {"sweep": task}})
}

#[test]
fn zab_with_guarantee_and_budget() {
    let extra = json!({
        "poseSpec": {"z": 1e-5, "alpha": 1e-5, "beta": 1e-5},
        "budget": {"tolerances": [{"name": "actuator", "tolerance": 1e-6}, {"name": "tool.y", "tolerance": 1e-5}],
                   "free": ["actuator"]}
    });
    assert_same_on_any_number_of_threads(
        "Zαβ, h = 0.08 m",
        sweep(json!({"h": 0.08}), ["z", "alpha", "beta"], 0.6, extra),
    );
}

#[test]
fn xyz_past_the_fold_of_the_flat_branch() {
    // h = 0.08 m: the flat branch folds at r ≈ 65 mm, inside the region, so
    // warm starts and the fold table both matter.
    let extra = json!({"poseSpec": {"x": 1e-5, "y": 1e-5, "z": 1e-5}});
    assert_same_on_any_number_of_threads("XYZ, h = 0.08 m", sweep(json!({"h": 0.08}), ["x", "y", "z"], 0.075, extra));
}

#[test]
fn xyz_through_the_centre_iks() {
    assert_same_on_any_number_of_threads("XYZ, h = 0", sweep(json!({}), ["x", "y", "z"], 0.07, json!({})));
}

#[test]
fn the_generic_route_on_a_skew_layout() {
    // Legs and branches off 0/120/240°: no closed form, every cell by the
    // generic continuation.
    let g = json!({"h": 0.05, "legAngles": [0.0, 1.9198621771937625, 4.101523742186674],
                   "branchAngles": [0.3490658503988659, 1.7453292519943295, 4.363323129985824]});
    let mut r = sweep(g, ["x", "y", "z"], 0.05, json!({}));
    r["task"]["sweep"]["u"]["count"] = json!(11);
    r["task"]["sweep"]["v"]["count"] = json!(19);
    assert_same_on_any_number_of_threads("XYZ, skew layout", r);
}

#[test]
fn threads_out_of_range_name_the_field() {
    let r = sweep(json!({}), ["z", "alpha", "beta"], 0.5, json!({}));
    for bad in [0, 257] {
        let mut r = r.clone();
        r["task"]["sweep"]["threads"] = json!(bad);
        let e = psp3::run_json(&r.to_string()).unwrap_err();
        assert!(e.field == "task.sweep.threads" && e.message.contains("1 to 256"), "{bad}: {e:?}");
    }
}

// A sweep shared among workers that share no memory (the page's pool):
// parts evaluated apart and assembled give the packed answer of the whole
// sweep bit for bit.

fn request(v: &Value) -> psp3::api::Request {
    serde_json::from_value(v.clone()).unwrap()
}

/// The packed answer as text and bits: meta as JSON, status, values' bits.
fn fingerprint(p: &psp3::api::PackedSweep) -> (String, Vec<u8>, Vec<u64>) {
    (serde_json::to_string(&p.meta).unwrap(), p.status.clone(), p.values.iter().map(|x| x.to_bits()).collect())
}

fn assert_parts_assemble_to_the_sweep(name: &str, v: Value) {
    let r = request(&v);
    let whole = psp3::api::run_sweep_packed(&r, &mut |_| {}, None).unwrap();
    assert!(whole.status.contains(&0), "{name}: no reachable cell");
    for of in [1, 2, 3, 7] {
        // In reverse: the order of the parts does not matter.
        let parts: Vec<Vec<f64>> = (0..of).rev().map(|k| psp3::api::run_sweep_part(&r, k, of).unwrap()).collect();
        let mut seen = Vec::new();
        let assembled = psp3::api::run_sweep_assembled(&r, &parts, &mut |f| seen.push(f)).unwrap();
        assert!(fingerprint(&assembled) == fingerprint(&whole), "{name}: {of} parts differ from the whole sweep");
        assert_eq!(seen.last(), Some(&1.0), "{name}: progress ends at 1");
    }
}

#[test]
fn parts_assemble_to_the_sweep_on_the_fast_routes() {
    let extra = json!({"poseSpec": {"x": 1e-5, "y": 1e-5, "z": 1e-5}});
    assert_parts_assemble_to_the_sweep("XYZ, h = 0.08 m", sweep(json!({"h": 0.08}), ["x", "y", "z"], 0.075, extra));
    let extra = json!({
        "poseSpec": {"z": 1e-5, "alpha": 1e-5, "beta": 1e-5},
        "budget": {"tolerances": [{"name": "actuator", "tolerance": 1e-6}, {"name": "tool.y", "tolerance": 1e-5}],
                   "free": ["actuator"]}
    });
    assert_parts_assemble_to_the_sweep("Zαβ with budget", sweep(json!({}), ["z", "alpha", "beta"], 0.6, extra));
}

#[test]
fn parts_assemble_to_the_sweep_on_the_generic_route() {
    let g = json!({"h": 0.05, "legAngles": [0.0, 1.9198621771937625, 4.101523742186674]});
    let mut r = sweep(g, ["x", "y", "z"], 0.05, json!({}));
    r["task"]["sweep"]["u"]["count"] = json!(9);
    r["task"]["sweep"]["v"]["count"] = json!(17);
    assert_parts_assemble_to_the_sweep("XYZ, skew legs", r);
}

#[test]
fn parts_that_do_not_make_the_sweep_are_refused_by_name() {
    let v = sweep(json!({}), ["z", "alpha", "beta"], 0.5, json!({}));
    let r = request(&v);
    let part = |k, of| psp3::api::run_sweep_part(&r, k, of).unwrap();
    let e = psp3::api::run_sweep_part(&r, 2, 2).unwrap_err();
    assert!(e.field == "part" && e.message.contains("2 of 2"), "{e:?}");
    let assembled = |parts: &[Vec<f64>]| psp3::api::run_sweep_assembled(&r, parts, &mut |_| {}).unwrap_err();
    // 37 rows: blocks 0 to 4.
    let e = assembled(&[part(0, 2)]);
    assert!(e.field == "parts" && e.message.contains("block 1 of 5 is in no part"), "{e:?}");
    let e = assembled(&[part(0, 2), part(1, 2), part(1, 2)]);
    assert!(e.field == "parts" && e.message.contains("block 1 is in two parts"), "{e:?}");
    let mut cut = part(1, 2);
    cut.pop();
    let e = assembled(&[part(0, 2), cut]);
    assert!(e.field == "parts[1]" && e.message.contains("not a part of this sweep"), "{e:?}");
    // A part of another grid.
    let mut other = v.clone();
    other["task"]["sweep"]["u"]["count"] = json!(40);
    let foreign = psp3::api::run_sweep_part(&request(&other), 1, 2).unwrap();
    let e = assembled(&[part(0, 2), foreign]);
    assert!(e.field == "parts[1]" && e.message.contains("cell count"), "{e:?}");
    let not_a_sweep = request(&json!({"task": {"modes": {}}}));
    assert_eq!(psp3::api::run_sweep_part(&not_a_sweep, 0, 1).unwrap_err().field, "task");
}
