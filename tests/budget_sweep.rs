//! The error budget over a sweep (MODEL.md §12, issue 11): every cell
//! equals the budget at its pose computed by the analysis route (JDJM and
//! the error Jacobian of a separate solve); the synthesis's scale is tight
//! (the scaled tolerances hold the spec at every reachable cell, 1 % more
//! breaks it at the binding cell) and its binding cell is the one an
//! exhaustive scan of the cells finds; with only the actuators free it is
//! the guaranteed tolerance of MODEL.md §11.

// Components k index several arrays at once.
#![allow(clippy::needless_range_loop)]

use nalgebra::Vector3;
use psp3::model::{
    error_jacobian, linear_map, solve_branch, source_jacobian, sweep, Axis, Budget, CellSpec, Geometry, Guarantee,
    Limits, Mode, Plane, PoseSpec, PoseVar, Refinement, SourceVector, Synthesis, GROUPS, SOURCE_COUNT,
};

/// Tolerances: 10 µm actuators, 20 µm base points, 50 µrad actuator
/// directions, 5 µm tool offsets, the rest 0; the base points free.
fn budget(spec: PoseSpec) -> Budget {
    let mut tol = SourceVector::zeros();
    let mut free = [false; SOURCE_COUNT];
    for p in 0..SOURCE_COUNT {
        let name = GROUPS[psp3::model::source_group(p)].name;
        tol[p] = match name.split('.').next().unwrap() {
            "actuator" => 1e-5,
            "basePoint" => 2e-5,
            "actuatorDirection" => 5e-5,
            "tool" => 5e-6,
            _ => 0.0,
        };
        free[p] = name.starts_with("basePoint");
    }
    Budget { tolerances: tol, synthesis: Some(Synthesis { spec, free }) }
}

fn spec_xyz() -> PoseSpec {
    PoseSpec::new([Some(1e-4), Some(1e-4), Some(5e-5), None, None, Some(2e-4)]).unwrap()
}

fn cell_spec<'a>(g: &'a Geometry, l: &'a Limits, mode: Mode, b: Option<&'a Budget>) -> CellSpec<'a> {
    CellSpec {
        geometry: g,
        limits: l,
        mode,
        branch: None,
        pose_rates: true,
        actuator_tolerance: Vector3::repeat(1e-5),
        pose_tolerance: Vector3::repeat(1e-5),
        singular_tolerance: 1e-9,
        guarantee: None,
        budget: b,
        conditioning: false,
    }
}

/// The robots and planes checked: the FUM robot (closed-form route) in
/// XYZ and Zαβ, and a skewed layout (generic route) about its flat pose.
fn cases() -> Vec<(&'static str, Geometry, Mode, Plane)> {
    let skew = Geometry::new(0.2, [0.0, 1.9, 4.4], [0.1, 2.0, 4.2], 0.05).unwrap();
    let flat = solve_branch(&skew, Mode::ZAB, [0.2, 0.0, 0.0], None).unwrap().solved.config.pose.position;
    let axis = |c: f64, r: f64| Axis { min: c - r, max: c + r * 0.9, count: 9 };
    let xyz = |cx: f64, cy: f64, r: f64| Plane { fixed: 2, value: 0.2, u: axis(cx, r), v: axis(cy, r) };
    vec![
        ("FUM h = 0.08 XYZ", Geometry::fum(0.08), Mode::XYZ, xyz(0.0, 0.0, 0.045)),
        (
            "FUM h = 0 Zαβ",
            Geometry::fum(0.0),
            Mode::ZAB,
            Plane { fixed: 0, value: 0.2, u: axis(0.0, 0.5), v: axis(0.0, 0.5) },
        ),
        ("skew XYZ", skew, Mode::XYZ, xyz(flat.x, flat.y, 0.012)),
    ]
}

#[test]
fn every_cell_is_the_budget_at_its_pose() {
    let l = Limits::default();
    let b = budget(spec_xyz());
    for (name, g, mode, plane) in cases() {
        let s = sweep(&cell_spec(&g, &l, mode, Some(&b)), &plane, Refinement::default()).unwrap();
        let sb = s.budget.as_ref().unwrap();
        let mut compared = 0;
        for iv in 0..plane.v.count {
            for iu in 0..plane.u.count {
                let k = iv * plane.u.count + iu;
                if !s.status[k].reachable() {
                    assert!(sb.worst[0][k].is_nan(), "{name}: an unreachable cell has a budget");
                    continue;
                }
                let x = plane.inputs(plane.u.value(iu), plane.v.value(iv));
                let c = solve_branch(&g, mode, x, None).unwrap().solved.config;
                let sj = source_jacobian(&linear_map(&g, &c).unwrap(), &error_jacobian(&g, &c).unwrap());
                let at = b.at(&sj);
                let close = |a: f64, e: f64| (a - e).abs() <= 1e-9 * e.abs().max(1e-9);
                for comp in 0..6 {
                    assert!(close(sb.worst[comp][k], at.worst[comp]), "{name} {x:?}: worst[{comp}]");
                    assert!(
                        close(sb.statistical[comp][k], at.statistical()[comp]),
                        "{name} {x:?}: statistical[{comp}]"
                    );
                    // The dominant group, where it dominates clearly.
                    let mut g = at.groups.iter().map(|v| v[comp]).collect::<Vec<_>>();
                    g.sort_by(|a, b| b.total_cmp(a));
                    if g[0] > g[1] * (1.0 + 1e-6) {
                        assert_eq!(sb.dominant[comp][k], at.dominant[comp].map(|d| d as u8), "{name} {x:?}: {comp}");
                    }
                }
                let [w, st] = at.synthesis.unwrap();
                assert!(close(sb.scale[0][k], w.scale) && close(sb.scale[1][k], st.scale), "{name} {x:?}: scale");
                compared += 1;
            }
        }
        assert!(compared >= 30, "{name}: only {compared} reachable cells");
    }
}

#[test]
fn the_synthesis_is_tight_at_the_cell_an_exhaustive_scan_finds() {
    let l = Limits::default();
    let spec = spec_xyz();
    let b = budget(spec);
    for (name, g, mode, plane) in cases() {
        let s = sweep(&cell_spec(&g, &l, mode, Some(&b)), &plane, Refinement::default()).unwrap();
        let sb = s.budget.as_ref().unwrap();
        let min = sb.scale_min[0].unwrap();
        // Every reachable cell's budget at the scaled tolerances, from its
        // own solve: the worst ratio error / half-width, and where.
        let at_scale = |scale: f64| {
            let scaled = Budget { tolerances: b.scaled(scale), synthesis: None };
            let mut worst: (f64, f64, f64, Option<PoseVar>) = (0.0, f64::NAN, f64::NAN, None);
            for iv in 0..plane.v.count {
                for iu in 0..plane.u.count {
                    if !s.status[iv * plane.u.count + iu].reachable() {
                        continue;
                    }
                    let (u, v) = (plane.u.value(iu), plane.v.value(iv));
                    let c = solve_branch(&g, mode, plane.inputs(u, v), None).unwrap().solved.config;
                    let sj = source_jacobian(&linear_map(&g, &c).unwrap(), &error_jacobian(&g, &c).unwrap());
                    let e = scaled.at(&sj).worst;
                    for (var, t) in spec.constrained() {
                        let r = e[var.index()] / t;
                        if r > worst.0 {
                            worst = (r, u, v, Some(var));
                        }
                    }
                }
            }
            worst
        };
        let (r, u, v, var) = at_scale(min.value);
        assert!((r - 1.0).abs() < 1e-9, "{name}: the scaled tolerances reach {r} of the spec, not 1");
        assert_eq!((u, v), (min.u, min.v), "{name}: an exhaustive scan binds elsewhere");
        assert_eq!(var, sb.binding[0], "{name}: binding component");
        let (r, u, v, _) = at_scale(min.value * 1.01);
        assert!(r > 1.0 && (u, v) == (min.u, min.v), "{name}: 1 % more keeps the spec ({r})");
    }
}

#[test]
fn with_only_the_actuators_free_the_synthesis_is_the_guaranteed_tolerance() {
    // Actuators at 1 mm and nothing else: the scale s of the synthesis
    // makes the box s · 1 mm; the guaranteed tolerance with unit weights
    // is s* m (MODEL.md §11). Both fit the same spec: s · 1e-3 = s*.
    let l = Limits::default();
    let spec = spec_xyz();
    let mut tol = SourceVector::zeros();
    let mut free = [false; SOURCE_COUNT];
    for p in 0..3 {
        (tol[p], free[p]) = (1e-3, true);
    }
    let b = Budget { tolerances: tol, synthesis: Some(Synthesis { spec, free }) };
    for (name, g, mode, plane) in cases() {
        let cs = CellSpec {
            guarantee: Some(Guarantee { spec, weights: Vector3::repeat(1.0) }),
            ..cell_spec(&g, &l, mode, Some(&b))
        };
        let s = sweep(&cs, &plane, Refinement::default()).unwrap();
        let sb = s.budget.as_ref().unwrap();
        let mut finite = 0;
        for k in 0..s.status.len() {
            let (a, e) = (sb.scale[0][k] * 1e-3, s.guaranteed[k]);
            if e.is_finite() {
                assert!((a - e).abs() <= 1e-12 * e, "{name}: cell {k}: {a} vs s* = {e}");
                finite += 1;
            } else {
                assert!(!a.is_finite() || a == e, "{name}: cell {k}: {a} vs s* = {e}");
            }
        }
        assert!(finite > 30, "{name}: {finite} cells compared");
    }
}

/// Tool offsets never change the angles (MODEL §12): with only tool.x free
/// and the spec on α alone, no free source moves a constrained component,
/// at a pose or anywhere over a map. The synthesis is unbounded (null)
/// there, binds nowhere, and the response is well formed (it used to hold
/// an infinite `at` and the scale read from the Jacobians' rounding).
#[test]
fn a_synthesis_that_no_free_source_bounds_is_unbounded() {
    let budget = r#"{"tolerances": [{"name": "actuator", "tolerance": 1e-6}, {"name": "tool.x", "tolerance": 1e-6}],
                     "free": ["tool.x"]}"#;
    let ask = |task: String| -> serde_json::Value {
        let text = psp3::run_json(&format!(r#"{{"geometry": {{"h": 0.02}}, "task": {task}}}"#))
            .unwrap_or_else(|e| panic!("{task}: {e}"));
        serde_json::from_str(&text).unwrap()
    };
    let pose = ask(format!(
        r#"{{"budget": {{"mode": ["x","y","z"], "inputs": [0.002, -0.001, 0.2], "poseSpec": {{"alpha": 1e-3}}, {}}}}}"#,
        &budget[1..budget.len() - 1]
    ));
    let map = ask(format!(
        r#"{{"sweep": {{"mode": ["x","y","z"], "fixedValue": 0.2, "refineExtremes": false, "poseSpec": {{"alpha": 1e-3}},
            "u": {{"min": -0.004, "max": 0.004, "count": 5}}, "v": {{"min": -0.004, "max": 0.004, "count": 5}},
            "budget": {budget}}}}}"#
    ));
    for (what, s) in [("pose", &pose["budget"]["synthesis"]), ("map", &map["sweep"]["budget"]["synthesis"])] {
        for stack in ["worstCase", "statistical"] {
            let x = &s[stack];
            assert!(x["scale"].is_null() && x["binding"].is_null() && x["at"].is_null(), "{what} {stack}: {x}");
            assert_eq!(x["feasible"], true, "{what} {stack}");
        }
    }
}

/// A tool offset never turns the platform (MODEL §12): with only tool.x
/// toleranced, α, β and γ have no error at all, and so no dominant source
/// (the solve's rounding, 10⁻²¹ rad, named tool.x as α's); x's share is
/// all tool.x's.
#[test]
fn a_component_that_no_source_moves_has_no_error_and_no_dominant_source() {
    let text = psp3::run_json(
        r#"{"geometry": {"h": 0.02}, "task": {"budget": {"mode": ["x","y","z"], "inputs": [0.002, -0.001, 0.2],
            "tolerances": [{"name": "tool.x", "tolerance": 1e-5}]}}}"#,
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let components = v["budget"]["components"].as_array().unwrap();
    for c in components {
        let name = c["name"].as_str().unwrap();
        if ["alpha", "beta", "gamma"].contains(&name) {
            assert_eq!((c["worst"].as_f64(), c["dominant"].is_null()), (Some(0.0), true), "{c}");
        }
    }
    assert_eq!(components[0]["dominant"], "tool.x");
    assert!(components[0]["worst"].as_f64().unwrap() > 0.9e-5, "{}", components[0]);
}
