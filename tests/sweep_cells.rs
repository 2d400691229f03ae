//! Every reachable sweep cell equals an analysis at the same pose on the
//! same named branch — all six per-cell fields, on every route (the closed
//! forms on the symmetric layout for XYZ h = 0, XYZ h ≠ 0 and Zαβ; the
//! generic continuation on two non-symmetric layouts) — and on every layout
//! the sweep's reachable region is the one the branch's continuation from
//! the flat pose reaches (MODEL.md §3, issue 9). The references are the
//! api's analysis task (a different code path: the multi-start solver, the
//! 6×6 JDJM, the sensitivity of one pose) and, for the region, an
//! independent fixed-step march written here.

use psp3::model::{loop_block, loop_jacobian, solve, Configuration, Geometry, Mode, Pose, PoseVar};
use serde_json::{json, Value};

mod common;
use common::{deg, issue9_geometry, skew_geometry};

fn geometry_json(g: &Geometry) -> Value {
    json!({"a": g.a(), "legAngles": g.leg_angles(), "branchAngles": g.branch_angles(), "h": g.h()})
}

fn run(request: Value) -> Value {
    let text = psp3::run_json(&request.to_string()).unwrap_or_else(|e| panic!("{request}: {e}"));
    serde_json::from_str(&text).unwrap()
}

fn num(v: &Value) -> Option<f64> {
    v.as_f64()
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-7 * b.abs().max(1e-12), "{what}: sweep {a} vs analysis {b}");
}

/// A sweep of `mode` on `branch` over a square of half-width `r` (u, v)
/// with the fixed input at `fixed`, and for each reachable cell the
/// analysis at that pose on that branch. Returns (cells compared, cells
/// with status noSolution).
fn compare(g: &Geometry, mode: [&str; 3], branch: &str, fixed: f64, r: f64, n: usize) -> (usize, usize) {
    compare_within(g, json!({"stroke": [-1, 1]}), mode, branch, fixed, r, n)
}

/// [`compare`] under `limits`.
fn compare_within(
    g: &Geometry,
    limits: Value,
    mode: [&str; 3],
    branch: &str,
    fixed: f64,
    r: f64,
    n: usize,
) -> (usize, usize) {
    let axis = json!({"min": -r, "max": r * 0.93, "count": n});
    let tol = json!([1e-3, 2e-3, 0.5e-3]);
    let pose_tol = json!([1e-5, 2e-5, 3e-5]);
    let sweep = run(json!({"geometry": geometry_json(g), "limits": limits, "task": {"sweep": {
        "mode": mode, "fixedValue": fixed, "u": axis, "v": axis, "branch": branch,
        "actuatorTolerance": tol, "poseTolerance": pose_tol, "refineBoundary": false}}}));
    let s = &sweep["sweep"];
    let (us, vs) = (s["uValues"].as_array().unwrap(), s["vValues"].as_array().unwrap());
    let fixed_index = s["fixedIndex"].as_u64().unwrap() as usize;
    let (mut compared, mut no_solution) = (0, 0);
    for (iv, v) in vs.iter().enumerate() {
        for (iu, u) in us.iter().enumerate() {
            let k = iv * us.len() + iu;
            let status = s["status"][k].as_u64().unwrap();
            no_solution += usize::from(status == 2);
            let mut inputs = [0.0; 3];
            let swept: Vec<usize> = (0..3).filter(|&i| i != fixed_index).collect();
            inputs[fixed_index] = fixed;
            inputs[swept[0]] = u.as_f64().unwrap();
            inputs[swept[1]] = v.as_f64().unwrap();
            let analysis = || {
                json!({"geometry": geometry_json(g), "limits": limits, "task": {"analysis": {
                    "mode": mode, "inputs": inputs, "branch": branch,
                    "actuatorTolerance": tol, "poseTolerance": pose_tol}}})
            };
            if status == 2 {
                // No solution on the branch: the analysis finds none either.
                let a = psp3::run_json(&analysis().to_string());
                assert!(
                    a.is_err(),
                    "{} {branch} at {inputs:?}: the sweep has no solution, the analysis has",
                    mode.concat()
                );
            }
            if status != 0 {
                continue;
            }
            let a = run(analysis());
            let a = &a["analysis"];
            let what = |f: &str| format!("{} {branch} at {inputs:?}: {f}", mode.concat());
            close(num(&s["det"][k]).unwrap(), num(&a["singularity"]["detMode"]).unwrap(), &what("det"));
            let d = &a["sensitivity"]["direct"];
            let i = &a["sensitivity"]["inverse"];
            for j in 0..3 {
                close(num(&s["directMax"][j][k]).unwrap(), num(&d["maxError"][j]).unwrap(), &what("directMax"));
                close(
                    num(&s["inverseMax"][j][k]).unwrap(),
                    num(&i["maxActuatorError"][j]).unwrap(),
                    &what("inverseMax"),
                );
            }
            close(num(&s["planarNorm"][k]).unwrap(), num(&d["planarNorm"]).unwrap(), &what("planarNorm"));
            close(num(&s["directVolume"][k]).unwrap(), num(&d["volume"]).unwrap(), &what("directVolume"));
            close(num(&s["inverseVolume"][k]).unwrap(), num(&i["volume"]).unwrap(), &what("inverseVolume"));
            compared += 1;
        }
    }
    (compared, no_solution)
}

#[test]
fn sweep_cells_equal_analyses_on_the_closed_form_route() {
    for (h, mode, branch, r) in [
        (0.0, ["x", "y", "z"], "principal", 0.07),
        (0.0, ["x", "y", "z"], "mirror", 0.07),
        (0.08, ["x", "y", "z"], "flat", 0.045),
        (0.0, ["z", "alpha", "beta"], "principal", 0.8),
        (0.08, ["z", "alpha", "beta"], "principal", 0.8),
    ] {
        let (compared, _) = compare(&Geometry::fum(h), mode, branch, 0.2, r, 9);
        assert!(compared >= 30, "h = {h}, {mode:?} {branch}: only {compared} cells compared");
    }
}

/// A tool longer than the base radius (a = 0.12 m, h = 0.2 m; a = 0.1 m,
/// h = 0.3 m; a = 0.05 m, h = 0.3 m): on the half-lines opposite the legs
/// (60°, 180°, 300°) the fold of the `flat` branch has a cusp, and beyond
/// it the rays from the centre on either side of the half-line reach two
/// mirror solutions. A cell's analysis continues its own ray, so the
/// sweep's warm starts must not carry one side's solution across to the
/// other, and its fold table must not reject a cell that its ray reaches
/// (beside a cut, and where rays end at the tilt limit). Every cell's
/// status and metrics are the analysis's, over a grid that crosses the
/// three half-lines.
#[test]
fn sweep_cells_equal_analyses_across_the_cusps_of_a_long_tool() {
    let limits = json!({"stroke": [-10, 10], "branchLength": [-10, null]});
    for (a, h) in [(0.12, 0.2), (0.1, 0.3), (0.05, 0.3)] {
        let g = Geometry::new(a, [0.0, deg(120.0), deg(240.0)], [0.0, deg(120.0), deg(240.0)], h).unwrap();
        let (compared, no_solution) = compare_within(&g, limits.clone(), ["x", "y", "z"], "flat", 0.2, 1.5 * h, 51);
        assert!(compared >= 700 && no_solution >= 100, "a = {a}, h = {h}: {compared} compared, {no_solution} unsolved");
    }
}

#[test]
fn sweep_cells_equal_analyses_on_non_symmetric_layouts() {
    for (g, mode, branch, r) in [
        (issue9_geometry(0.08), ["x", "y", "z"], "flat", 0.045),
        (skew_geometry(0.0), ["x", "y", "z"], "principal", 0.06),
        (skew_geometry(0.0), ["x", "y", "z"], "mirror", 0.06),
        (skew_geometry(0.05), ["z", "alpha", "beta"], "principal", 0.6),
    ] {
        let (compared, _) = compare(&g, mode, branch, 0.2, r, 7);
        assert!(compared >= 15, "{mode:?} {branch}: only {compared} cells compared");
    }
}

/// The branch's continuation, re-done here by a plain march: Newton on the
/// mode's 9 loop equations in 400 equal steps along the path from the flat
/// pose, each step required to keep the sign of the 9×9 determinant and
/// to move the tilt by less than 0.3 rad. Returns how far it got (0 to 1).
fn march(g: &Geometry, mode: Mode, from: [f64; 3], to: [f64; 3], start: Configuration) -> f64 {
    let unknowns = mode.unknown_coords();
    let det = |c: &Configuration| loop_block(&loop_jacobian(g, c), &unknowns).determinant();
    let sign = det(&start).signum();
    let mut c = start;
    let steps = 400;
    for k in 1..=steps {
        let s = k as f64 / steps as f64;
        let mut trial = c;
        let mut p = trial.pose.to_array();
        for (i, v) in mode.vars().iter().enumerate() {
            p[v.index()] = from[i] + s * (to[i] - from[i]);
        }
        trial.pose = Pose::from_array(p);
        match solve(g, &trial, &unknowns) {
            Ok(r)
                if det(&r.config).signum() == sign
                    && (r.config.pose.alpha - c.pose.alpha).abs().max((r.config.pose.beta - c.pose.beta).abs())
                        < 0.3 =>
            {
                c = r.config
            }
            _ => return (k - 1) as f64 / steps as f64,
        }
    }
    1.0
}

/// The issue's robot (legs at 0°/110°/250°, h = 0.05 m): `flat` is a branch
/// of it, and an XYZ sweep at z = 0.2 m stays on it — a cell is reachable
/// exactly where the march from the flat pose gets there, and the cells
/// past the fold are `noSolution` (status 2).
#[test]
fn the_flat_branch_of_a_non_symmetric_robot_ends_at_its_fold() {
    let g = issue9_geometry(0.05);
    let flat = psp3::model::flat_pose(&g, 0.2).unwrap().config;
    let centre = [flat.pose.position.x, flat.pose.position.y, 0.2];
    let (r, n) = (0.05, 15);
    let axis = json!({"min": -r, "max": r, "count": n});
    let s = run(json!({"geometry": geometry_json(&g), "limits": {"stroke": [-1, 1]}, "task": {"sweep": {
        "mode": ["x", "y", "z"], "fixedValue": 0.2, "u": axis, "v": axis, "branch": "flat", "refineBoundary": false}}}));
    let s = &s["sweep"];
    let value = |k: usize| -r + 2.0 * r * k as f64 / (n - 1) as f64;
    let (mut inside, mut outside, mut near) = (0, 0, 0);
    for iv in 0..n {
        for iu in 0..n {
            let target = [value(iu), value(iv), 0.2];
            let reached = march(&g, Mode::XYZ, centre, target, flat);
            let status = s["status"][iv * n + iu].as_u64().unwrap();
            // Within 1 % of its end the plain march's resolution decides.
            if (0.99..1.0).contains(&reached) {
                near += 1;
                continue;
            }
            if reached == 1.0 {
                assert_eq!(status, 0, "({}, {}): the march reaches it, the sweep says {status}", target[0], target[1]);
                inside += 1;
            } else {
                assert_eq!(
                    status, 2,
                    "({}, {}): beyond the fold at {reached}, the sweep says {status}",
                    target[0], target[1]
                );
                outside += 1;
            }
        }
    }
    assert!(inside > 20 && outside > 20, "{inside} inside, {outside} outside, {near} undecided");
    // And the analysis accepts the branch by name there.
    let a = run(json!({"geometry": geometry_json(&g), "task": {"analysis": {
        "mode": ["x", "y", "z"], "inputs": [0.01, 0.02, 0.2], "branch": "flat"}}}));
    let chosen = a["analysis"]["chosen"].as_u64().unwrap() as usize;
    assert_eq!(a["analysis"]["solutions"][chosen]["branch"], "flat");
}

/// On the skew layout with h = 0 the principal and mirror sweeps are mirror
/// images: the same cells have a solution (the limits may differ: q_i is
/// mirrored about z), and α, β have opposite signs (checked through the
/// analysis of one cell).
#[test]
fn principal_and_mirror_cover_the_same_region_on_a_skew_layout() {
    let g = skew_geometry(0.0);
    let flat = psp3::model::flat_pose(&g, 0.2).unwrap().config;
    let (r, n) = (0.06, 9);
    let axis = json!({"min": -r, "max": r, "count": n});
    let status = |branch: &str| {
        let s = run(json!({"geometry": geometry_json(&g), "limits": {"stroke": [-1, 1]}, "task": {"sweep": {
            "mode": ["x", "y", "z"], "fixedValue": 0.2, "u": axis, "v": axis, "branch": branch,
            "refineBoundary": false}}}));
        let solved: Vec<bool> = s["sweep"]["status"].as_array().unwrap().iter().map(|c| c != 2).collect();
        solved
    };
    let principal = status("principal");
    assert!(principal.iter().filter(|&&c| c).count() > n * n / 2, "{principal:?}");
    assert_eq!(principal, status("mirror"));
    let at = [0.02, -0.03, 0.2];
    let tilt = |branch: &str| {
        let a = run(json!({"geometry": geometry_json(&g), "task": {"analysis": {
            "mode": ["x", "y", "z"], "inputs": at, "branch": branch}}}));
        let c = a["analysis"]["chosen"].as_u64().unwrap() as usize;
        let p = &a["analysis"]["solutions"][c]["pose"];
        (p["alpha"].as_f64().unwrap(), p["beta"].as_f64().unwrap())
    };
    let (p, m) = (tilt("principal"), tilt("mirror"));
    assert!(p.0.abs() > deg(1.0) && (p.0 + m.0).abs() < 1e-12 && (p.1 + m.1).abs() < 1e-12, "{p:?} vs {m:?}");
    assert_eq!(flat.pose.get(PoseVar::Z), 0.2);
}
