//! The guaranteed actuator tolerance over a sweep (issue 10, MODEL.md §11)
//! and the extremes refined between the grid's cells, against independent
//! references: ∂pose/∂q by central differences of the forward kinematics,
//! the paper's JDJM at the home pose, and the same sweep on finer grids.

mod common;

use nalgebra::{Matrix6x3, Vector3, Vector6};
use psp3::model::{
    forward, solve_branch, sweep, Axis, CellSpec, CellStatus, Geometry, Guarantee, Limits, Mode, Objective, Plane,
    PoseSpec, PoseVar, Refinement, Sweep,
};

const BOTH: Refinement = Refinement { boundary: true, extremes: true };

/// ±`t` on each of the mode's inputs, equal weights.
fn on_inputs(mode: Mode, t: f64) -> Guarantee {
    let mut w = [None; 6];
    for v in mode.vars() {
        w[v.index()] = Some(t);
    }
    Guarantee { spec: PoseSpec::new(w).unwrap(), weights: Vector3::repeat(1.0) }
}

/// The cells of `mode` on `g` with the paper's tolerances and `guarantee`.
fn cells<'a>(g: &'a Geometry, limits: &'a Limits, mode: Mode, guarantee: Guarantee) -> CellSpec<'a> {
    CellSpec {
        geometry: g,
        limits,
        mode,
        branch: None,
        pose_rates: true,
        actuator_tolerance: Vector3::repeat(1e-3),
        pose_tolerance: Vector3::repeat(1e-5),
        singular_tolerance: 1e-9,
        guarantee: Some(guarantee),
        budget: None,
        conditioning: false,
    }
}

fn run(g: &Geometry, mode: Mode, guarantee: Guarantee, range: f64, n: usize, refine: Refinement) -> Sweep {
    let limits = Limits::default();
    let spec = cells(g, &limits, mode, guarantee);
    let axis = Axis { min: -range, max: range * 0.9, count: n };
    let plane = Plane { fixed: mode.position(PoseVar::Z).unwrap(), value: 0.2, u: axis, v: axis };
    sweep(&spec, &plane, refine).unwrap()
}

/// ∂pose/∂q at the pose solved for `inputs`, by central differences of
/// the forward kinematics (the Euler angles differenced directly).
fn pose_jacobian_by_differences(g: &Geometry, mode: Mode, inputs: [f64; 3]) -> Matrix6x3<f64> {
    let c = solve_branch(g, mode, inputs, None).unwrap().solved.config;
    let e = 1e-7;
    let mut j = Matrix6x3::zeros();
    for k in 0..3 {
        let at = |d: f64| {
            let mut q: [f64; 3] = c.q.into();
            q[k] += d;
            Vector6::from(forward(g, q, Some(c.pose)).unwrap().solved.config.pose.to_array())
        };
        j.set_column(k, &((at(e) - at(-e)) / (2.0 * e)));
    }
    j
}

/// s* = min over the constrained components of t_k / Σ_j |J_kj| w_j, by hand.
fn by_hand(j: &Matrix6x3<f64>, g: &Guarantee) -> (f64, PoseVar) {
    PoseVar::ALL
        .into_iter()
        .filter_map(|v| {
            g.spec.get(v).map(|t| (t / (0..3).map(|c| j[(v.index(), c)].abs() * g.weights[c]).sum::<f64>(), v))
        })
        .fold((f64::INFINITY, PoseVar::X), |a, b| if b.0 < a.0 { b } else { a })
}

#[test]
fn the_home_pose_value_follows_from_the_papers_jdjm() {
    // MODEL §10: at home (h = 0) the Zαβ rows of ∂pose/∂q are z: (1/3)(1, 1, 1),
    // α: (0, 3.1898, −3.1898), β: (−3.6832, 1.8416, 1.8416); with ±10 µm (rad)
    // on z, α, β the β row binds: s* = 1e-5 / 7.3664.
    let s = run(&Geometry::fum(0.0), Mode::ZAB, on_inputs(Mode::ZAB, 1e-5), 0.5, 51, BOTH);
    let r = s.refined(Objective::Guaranteed).unwrap();
    let want = 1e-5 / (3.6832 + 2.0 * 1.8416);
    assert!((r.extreme.value - want).abs() < 2e-4 * want, "{} vs {want}", r.extreme.value);
    assert!(r.extreme.u.abs() < 1e-6 && r.extreme.v.abs() < 1e-6, "at ({}, {})", r.extreme.u, r.extreme.v);
    assert_eq!(r.binding, Some(PoseVar::Beta));
    // The paper's index there (Algorithm 2, MODEL §10: max δq ≈ 1.25e-5 m)
    // is about 9 times the guarantee: it is no guarantee.
    let paper = s.minimax[1].unwrap().value;
    assert!(paper > 8.0 * r.extreme.value, "paper's index {paper} vs s* {}", r.extreme.value);
}

#[test]
fn every_cell_matches_the_forward_kinematics_by_hand() {
    // XYZ with h = 0.08 m, a spec on x, y and the parasitic γ too.
    let g = Geometry::fum(0.08);
    let spec = PoseSpec::new([Some(1e-5), Some(2e-5), None, None, None, Some(5e-5)]).unwrap();
    let guarantee = Guarantee { spec, weights: Vector3::new(1.0, 2.0, 0.5) };
    let s = run(&g, Mode::XYZ, guarantee, 0.05, 9, Refinement::default());
    let mut checked = 0;
    let mut min = (f64::INFINITY, PoseVar::X);
    for (k, st) in s.status.iter().enumerate() {
        if !st.reachable() {
            continue;
        }
        let (iu, iv) = (k % 9, k / 9);
        let inputs = s.plane.inputs(s.plane.u.value(iu), s.plane.v.value(iv));
        let (want, binding) = by_hand(&pose_jacobian_by_differences(&g, Mode::XYZ, inputs), &guarantee);
        assert!((s.guaranteed[k] - want).abs() < 1e-6 * want, "cell {k}: {} vs {want}", s.guaranteed[k]);
        if want < min.0 {
            min = (want, binding);
        }
        checked += 1;
    }
    assert!(checked >= 25, "{checked} cells");
    // The grid minimum is the exhaustive scan's, with its binding component.
    let e = s.guaranteed_min.unwrap();
    assert!((e.value - min.0).abs() < 1e-6 * min.0);
    assert_eq!(s.guaranteed_binding, Some(min.1));
}

#[test]
fn the_guarantee_is_tight_at_its_binding_component() {
    // Random actuator errors inside s*·w never push a first-order pose
    // error past the spec; at s*(1 + 1e-6) the worst vertex does, at the
    // binding component.
    let g = Geometry::fum(0.08);
    let guarantee = on_inputs(Mode::XYZ, 1e-5);
    let inputs = [0.0214, 0.0370, 0.2];
    let j = pose_jacobian_by_differences(&g, Mode::XYZ, inputs);
    let (s, binding) = by_hand(&j, &guarantee);
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..10_000 {
        let dq = Vector3::new(uniform(), uniform(), uniform()).component_mul(&guarantee.weights) * s;
        let dx = j * dq;
        for (v, t) in guarantee.spec.constrained() {
            assert!(dx[v.index()].abs() <= t * (1.0 + 1e-12), "{} = {} beyond {t}", v.name(), dx[v.index()]);
        }
    }
    let row = j.row(binding.index());
    let worst: f64 = (0..3).map(|c| row[c].abs() * guarantee.weights[c] * s * (1.0 + 1e-6)).sum();
    assert!(worst > guarantee.spec.get(binding).unwrap());
    // The sweep's own cell value agrees (a one-cell plane at that point).
    let limits = Limits::default();
    let cell = psp3::model::evaluate(&cells(&g, &limits, Mode::XYZ, guarantee), inputs);
    assert_eq!(cell.status, CellStatus::Reachable);
    assert!((cell.guaranteed - s).abs() < 1e-6 * s && cell.binding == Some(binding));
}

#[test]
fn refined_extremes_agree_across_grids_and_never_lose_to_the_grid() {
    // Fields whose extreme lies inside the region or on the rectangle's
    // edge (those on a curved edge of the reachable region converge to
    // about 1e-4 only: see BENCHMARKS.md, issue 10). The minimax fields
    // have kinks (sums of |·|), the guaranteed one a min over components.
    let cases: [(f64, Mode, f64, &[Objective]); 3] = [
        (0.0, Mode::XYZ, 0.05, &[Objective::InverseMax(0), Objective::InverseMax(1), Objective::PlanarNorm]),
        (0.08, Mode::XYZ, 0.05, &[Objective::InverseMax(0), Objective::InverseMax(1), Objective::InverseMax(2)]),
        (0.0, Mode::ZAB, 0.5, &[Objective::InverseMax(1), Objective::DirectMax(2), Objective::Guaranteed]),
    ];
    for (h, mode, range, smooth) in cases {
        let g = Geometry::fum(h);
        let sweeps: Vec<Sweep> =
            [51, 101, 201].iter().map(|&n| run(&g, mode, on_inputs(mode, 1e-5), range, n, BOTH)).collect();
        for s in &sweeps {
            for o in Objective::ALL {
                let (Some(e), Some(r)) = (s.extreme(o), s.refined(o)) else { continue };
                assert!(r.extreme.value == e.value || o.maximises() == (r.extreme.value > e.value), "{o:?} lost");
            }
        }
        for &o in smooth {
            let fine = sweeps[2].refined(o).unwrap().extreme.value;
            for s in &sweeps[..2] {
                let v = s.refined(o).unwrap().extreme.value;
                assert!((v - fine).abs() <= 1e-6 * fine.abs(), "h = {h} {}: {o:?} {v} vs {fine}", mode.name());
            }
            // And better than the finest grid's own cells.
            let grid = sweeps[2].extreme(o).unwrap().value;
            assert!(if o.maximises() { fine >= grid } else { fine <= grid }, "{o:?}");
        }
    }
}

#[test]
fn the_api_sweep_reports_coverage_the_guarantee_and_field_errors() {
    let ask = |extra: &str| {
        psp3::run_json(&format!(
            r#"{{"geometry": {{"h": 0.08}}, "task": {{"sweep": {{"mode": ["x","y","z"], "fixedValue": 0.2,
                "u": {{"min": -0.07, "max": 0.07, "count": 15}}, "v": {{"min": -0.07, "max": 0.07, "count": 15}}{extra}}}}}}}"#
        ))
    };
    let ok: serde_json::Value =
        serde_json::from_str(&ask(r#", "poseSpec": {"x": 1e-5, "y": 1e-5, "z": 1e-5}"#).unwrap()).unwrap();
    let s = &ok["sweep"];
    let c = &s["coverage"];
    let counts: Vec<u64> = c["byStatus"].as_array().unwrap().iter().map(|n| n.as_u64().unwrap()).collect();
    assert_eq!(counts.iter().sum::<u64>(), 225);
    assert_eq!(c["reachable"].as_u64(), Some(counts[0] + counts[1]));
    assert!(counts[CellStatus::NoSolution as usize] > 0, "the fold leaves cells without a solution");
    let g = &s["guarantee"];
    assert_eq!(g["regionOk"], true);
    // z binds everywhere for XYZ on the FUM robot: its row of ∂pose/∂q is
    // (1/3)(1, 1, 1) + … with Σ|·| = 1, larger than the x and y rows', so
    // s* = 10 µm (the map's minimax, the paper's index, is 31.6 µm: 3×).
    assert_eq!(g["binding"], "z");
    let min = g["min"]["refined"]["value"].as_f64().unwrap();
    assert!((min - 1e-5).abs() < 1e-9, "{min}");
    let paper = s["minimax"][0]["refined"]["value"].as_f64().unwrap();
    assert!(paper > 3.0 * min, "paper's index {paper}");
    // The same region with requireReachable: the spec fails, and says why.
    let strict: serde_json::Value = serde_json::from_str(
        &ask(r#", "poseSpec": {"z": 1e-5}, "requireReachable": true, "refineExtremes": false"#).unwrap(),
    )
    .unwrap();
    let g = &strict["sweep"]["guarantee"];
    assert_eq!(g["regionOk"], false);
    let why = g["failure"].as_str().unwrap();
    assert!(why.contains("not all reachable") && why.contains("noSolution"), "{why}");
    // No box guarantees the spec there; the minimum over the reachable cells stays.
    assert!(g["actuatorTolerance"].is_null() && g["binding"].is_null(), "{g}");
    assert!(g["min"]["value"].as_f64().unwrap() > 0.0);
    assert!(strict["sweep"]["maximax"][0].get("refined").is_none());
    // Bad specs name their field.
    for (extra, field) in [
        (r#", "poseSpec": {}"#, "task.sweep.poseSpec"),
        (r#", "poseSpec": {"beta": -1e-5}"#, "task.sweep.poseSpec.beta"),
        (r#", "poseSpec": {"z": 1e-5, "zeta": 1}"#, "task.sweep.poseSpec"),
        (r#", "poseSpec": {"z": 1e-5}, "weights": [1, 0, 1]"#, "task.sweep.weights[1]"),
        (r#", "weights": [1, 1, 1]"#, "task.sweep.weights"),
    ] {
        let e = ask(extra).unwrap_err();
        assert!(e.field.starts_with(field), "{extra}: {} ({})", e.field, e.message);
    }
}

#[test]
fn the_api_sweep_checks_its_first_order_figures_exactly() {
    let ask = |h: f64, spec: &str| -> serde_json::Value {
        let r = psp3::run_json(&format!(
            r#"{{"geometry": {{"h": {h}}}, "task": {{"sweep": {{"mode": ["x","y","z"], "fixedValue": 0.2,
                "u": {{"min": -0.03, "max": 0.03, "count": 13}}, "v": {{"min": -0.03, "max": 0.03, "count": 13}}{spec}}}}}}}"#
        ))
        .unwrap();
        serde_json::from_str::<serde_json::Value>(&r).unwrap()["sweep"].clone()
    };
    // h = 0.08 m, ±10 µm on x, y, z: the guaranteed box holds exactly at
    // its binding point (the exact worst z error is the spec, to rounding).
    let s = ask(0.08, r#", "poseSpec": {"x": 1e-5, "y": 1e-5, "z": 1e-5}"#);
    let exact = &s["guarantee"]["exact"];
    assert_eq!(exact["holds"], true, "{exact}");
    let z = exact["worst"][2].as_f64().unwrap();
    assert!((z - 1e-5).abs() < 1e-11, "exact worst z {z}");
    let checks = s["firstOrderChecks"].as_array().unwrap();
    assert_eq!(checks[0]["at"], "guarantee");
    assert!(checks.iter().any(|c| c["at"] == "maximax0"));
    // Each check names the components its ratio is over: the spec's for
    // the guarantee, the extreme's own input for a maximax.
    assert_eq!(checks[0]["components"], serde_json::json!(["x", "y", "z"]));
    let m2 = checks.iter().find(|c| c["at"] == "maximax2").unwrap();
    assert_eq!(m2["components"], serde_json::json!(["z"]));
    // Every check is one the describe task explains.
    let d: serde_json::Value = serde_json::from_str(&psp3::run_json(r#"{"task": {"describe": {}}}"#).unwrap()).unwrap();
    let known: Vec<&str> =
        d["describe"]["firstOrderChecks"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(
        known,
        ["guarantee", "maximax0", "maximax1", "maximax2", "maximaxPlanarNorm", "nearSingular", "nearFold"]
    );
    // h = 0: the centre cell is the IKS of XYZ; there x and y move only to
    // second order (x + iy ≈ (a/4)(α − iβ)²): their linear bound is 0, the
    // exact error of a 1 mm box is not. Flagged, with no finite ratio.
    let s = ask(0.0, "");
    let checks = s["firstOrderChecks"].as_array().unwrap();
    let centre = checks.iter().find(|c| c["at"] == "nearSingular" && c["u"] == 0.0 && c["v"] == 0.0);
    let centre = centre.expect("the IKS cell is checked");
    assert_eq!(centre["components"], serde_json::json!(["x", "y", "z"]), "{centre}");
    for c in checks {
        assert!(known.contains(&c["at"].as_str().unwrap()), "{c}");
    }
    assert_eq!(centre["reliable"], false, "{centre}");
    assert!(centre["ratio"].is_null(), "{centre}");
    // 5 mm away the same box is nearly linear.
    let off = checks.iter().find(|c| c["at"] == "nearSingular" && c["u"] == 0.0 && c["v"] != 0.0).unwrap();
    assert!(off["ratio"].as_f64().unwrap() < 1.05 && off["reliable"] == true, "{off}");
    // Without exactChecks nothing is solved.
    let s = ask(0.0, r#", "exactChecks": false"#);
    assert!(s["firstOrderChecks"].as_array().unwrap().is_empty());
}
