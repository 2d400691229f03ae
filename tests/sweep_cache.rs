//! A sweep answered from a [`SweepCache`] (the kinematics of a kept sweep
//! that differs only in its tolerances) is the sweep computed afresh, bit
//! for bit: on the closed-form route (Zαβ; XYZ past the fold of the flat
//! branch, with warm starts) and the generic one (twist mode matrix), with
//! both refinements, the exact checks, a guarantee; a request that
//! differs in anything the kinematics depend on is not answered from a
//! kept sweep; a budget sweep and one on two threads are not kept.
//!
//! The packed answers are compared by their meta's JSON text (serde_json
//! writes the shortest text that reads back as the same f64) and their
//! values' bits.

use psp3::api::{run_sweep_packed, PackedSweep, Request, SweepCache};
use serde_json::{json, Value};

fn request(v: &Value) -> Request {
    serde_json::from_value(v.clone()).unwrap_or_else(|e| panic!("{e}: {v}"))
}

fn packed(v: &Value, cache: Option<&mut SweepCache>) -> PackedSweep {
    run_sweep_packed(&request(v), &mut |_| {}, cache).unwrap_or_else(|e| panic!("{e:?}: {v}"))
}

fn assert_same(name: &str, got: &PackedSweep, want: &PackedSweep) {
    let text = |p: &PackedSweep| serde_json::to_string(&p.meta).unwrap();
    assert_eq!(got.fields(), want.fields(), "{name}: fields");
    assert_eq!(got.status, want.status, "{name}: status");
    assert_eq!(got.values.len(), want.values.len(), "{name}: values");
    let bits = |p: &PackedSweep| p.values.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(bits(got) == bits(want), "{name}: values differ");
    assert!(text(got) == text(want), "{name}: meta differs");
}

/// 41 × 37 cells, both refinements, the exact checks.
fn sweep(geometry: Value, mode: [&str; 3], half: f64, extra: Value) -> Value {
    let axis = |n: usize| json!({"min": -half, "max": half * 0.93, "count": n});
    let mut task = json!({"mode": mode, "fixedValue": 0.2, "u": axis(41), "v": axis(37), "threads": 1,
                          "refineBoundary": true, "refineExtremes": true, "exactChecks": true});
    for (k, x) in extra.as_object().unwrap() {
        task[k] = x.clone();
    }
    json!({"geometry": geometry, "limits": {"stroke": [0.05, 0.3]}, "task": {"sweep": task}})
}

fn with(base: &Value, changes: Value) -> Value {
    let mut r = base.clone();
    for (k, x) in changes.as_object().unwrap() {
        r["task"]["sweep"][k] = x.clone();
    }
    r
}

/// Sweeps `base`, then each tolerance variant of it (and, with a pose
/// spec, another spec and weights) from the cache, then
/// `base` again: each equals the same request swept without a cache, and
/// the cache holds one sweep throughout.
fn assert_tolerances_served_from_the_cache(name: &str, base: Value) {
    let first = packed(&base, None);
    assert!(first.status.contains(&0), "{name}: no reachable cell");
    assert!(first.status.iter().any(|&s| s >= 2), "{name}: no boundary to refine");
    let mut cache = SweepCache::new();
    assert_same(name, &packed(&base, Some(&mut cache)), &first);
    let mut variants =
        vec![json!({"actuatorTolerance": [2e-4, 3e-3, 1e-3]}), json!({"poseTolerance": [3e-5, 1e-6, 2e-5]})];
    if base["task"]["sweep"].get("poseSpec").is_some() {
        // Another spec, other weights: the guarantee's ∂pose/∂q is kept.
        variants.push(json!({"poseSpec": {"z": 2e-5, "beta": 3e-5}, "weights": [1.0, 2.0, 0.5]}));
    }
    for changes in variants {
        let r = with(&base, changes.clone());
        assert_same(&format!("{name} with {changes}"), &packed(&r, Some(&mut cache)), &packed(&r, None));
        assert_eq!(cache.len(), 1, "{name} with {changes}: kept as a new sweep");
    }
    assert_same(&format!("{name}, again"), &packed(&base, Some(&mut cache)), &first);
}

#[test]
fn zab_on_the_closed_form_route() {
    let base = sweep(json!({"h": 0.05}), ["z", "alpha", "beta"], 0.7, json!({"poseSpec": {"alpha": 1e-5}}));
    assert_tolerances_served_from_the_cache("Zαβ, h = 0.05 m", base);
}

#[test]
fn xyz_past_the_fold_with_warm_starts() {
    let base = sweep(json!({"h": 0.08}), ["x", "y", "z"], 0.075, json!({}));
    assert_tolerances_served_from_the_cache("XYZ, h = 0.08 m", base);
}

#[test]
fn the_generic_route() {
    let extra = json!({"modeMatrix": "twist", "poseSpec": {"z": 1e-5, "alpha": 1e-5}});
    let base = sweep(json!({"h": 0.0}), ["z", "alpha", "beta"], 0.7, extra);
    assert_tolerances_served_from_the_cache("Zαβ, twist mode matrix", base);
}

/// Each change of what the kinematics depend on is swept afresh and kept
/// beside the kept sweep (a miss: the cache goes from one sweep to two);
/// were it answered from the kept sweep, it would also differ from the
/// sweep without a cache.
#[test]
fn a_change_of_the_kinematics_is_not_answered_from_the_cache() {
    let base = sweep(json!({"h": 0.08}), ["x", "y", "z"], 0.075, json!({}));
    let mut geometry = base.clone();
    geometry["geometry"]["h"] = json!(0.07);
    let mut limits = base.clone();
    limits["limits"]["stroke"] = json!([0.05, 0.25]);
    // The generic route computes ∂pose/∂q only for a guarantee.
    let generic = with(&base, json!({"modeMatrix": "twist"}));
    let changes = [
        (base.clone(), geometry),
        (base.clone(), limits),
        (base.clone(), with(&base, json!({"fixedValue": 0.21}))),
        (base.clone(), with(&base, json!({"u": {"min": -0.075, "max": 0.07, "count": 41}}))),
        (base.clone(), with(&base, json!({"v": {"min": -0.075, "max": 0.07, "count": 36}}))),
        (base.clone(), with(&base, json!({"branch": "mirror"}))),
        (base.clone(), generic.clone()),
        (base.clone(), with(&base, json!({"refineBoundary": false}))),
        (base.clone(), with(&base, json!({"mode": ["y", "x", "z"]}))),
        (generic.clone(), with(&generic, json!({"poseSpec": {"x": 1e-5}}))),
    ];
    for (k, (before, r)) in changes.iter().enumerate() {
        let mut cache = SweepCache::new();
        packed(before, Some(&mut cache));
        let want = packed(r, None);
        assert_same(&format!("change {k}: {}", r["task"]["sweep"]), &packed(r, Some(&mut cache)), &want);
        assert_eq!(cache.len(), 2, "change {k}: answered from the kept sweep");
    }
}

/// The closed-form route always has ∂pose/∂q: a pose spec added is
/// answered from the kept sweep, as the sweep without a cache.
#[test]
fn a_pose_spec_added_on_the_closed_form_route_is_answered_from_the_cache() {
    let base = sweep(json!({"h": 0.08}), ["x", "y", "z"], 0.075, json!({}));
    let r = with(&base, json!({"poseSpec": {"x": 1e-5, "z": 2e-5}}));
    let mut cache = SweepCache::new();
    packed(&base, Some(&mut cache));
    assert_same("a pose spec added", &packed(&r, Some(&mut cache)), &packed(&r, None));
    assert_eq!(cache.len(), 1, "swept afresh");
}

/// A budget's cells need more than their matrices, and a sweep on two
/// threads is computed on them: neither is kept.
#[test]
fn a_budget_sweep_and_one_on_two_threads_are_not_kept() {
    let budget = json!({"budget": {"tolerances": [{"name": "actuator", "tolerance": 1e-6},
                                                  {"name": "tool.y", "tolerance": 1e-5}]}});
    let r = sweep(json!({"h": 0.0}), ["x", "y", "z"], 0.06, budget);
    let two = with(&sweep(json!({"h": 0.0}), ["x", "y", "z"], 0.06, json!({})), json!({"threads": 2}));
    for (name, r) in [("budget", r), ("two threads", two)] {
        let mut cache = SweepCache::new();
        assert_same(name, &packed(&r, Some(&mut cache)), &packed(&r, None));
        assert!(cache.is_empty(), "{name}: kept");
    }
}
