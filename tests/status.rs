//! A pose's status (issue 12): the conditioning grade against condition
//! numbers derived by hand and by finite differences, rates withheld at
//! (or numerically at) an inverse-kinematic singularity the same way in an
//! analysis and a trajectory, limit violations with their excess, and
//! errors that carry their bound as numbers.

use nalgebra::Matrix3;
use psp3::model::{Conditioning, DEFAULT_TOLERANCE, ILL_CONDITIONED, NEAR_FACTOR};
use serde_json::Value;

/// The FUM robot's base radius (m), the characteristic length.
const A: f64 = 0.181;

fn respond(request: &str) -> Value {
    let r: Value = serde_json::from_str(&psp3::run_json(request).unwrap_or_else(|e| panic!("{request}: {e}"))).unwrap();
    r
}

/// The analysis of `inputs` in `mode` on the FUM robot with h = 0 (with
/// input rates and accelerations, so the rates' presence is tested).
fn analysis(mode: &str, inputs: [f64; 3]) -> Value {
    let req = format!(
        r#"{{"geometry": {{"h": 0.0}}, "task": {{"analysis": {{"mode": {mode}, "inputs": {inputs:?},
            "inputRates": [0.01, 0.0, 0.0], "inputAccelerations": [0.02, 0.0, 0.0]}}}}}}"#
    );
    respond(&req)["analysis"].clone()
}

fn q_of(a: &Value) -> [f64; 3] {
    let s = &a["solutions"][a["chosen"].as_u64().unwrap() as usize];
    std::array::from_fn(|i| s["q"][i].as_f64().unwrap())
}

/// σmax/σmin of ∂q/∂inputs by central differences of the analyses' q, its
/// angle columns divided by a (homogeneous units: κ of the inverse is κ of
/// the mode matrix with its angle rows multiplied by a).
fn fd_kappa(mode: &str, inputs: [f64; 3], angle: [bool; 3], step: f64) -> f64 {
    let mut d = Matrix3::zeros();
    for k in 0..3 {
        let (mut p, mut m) = (inputs, inputs);
        p[k] += step;
        m[k] -= step;
        let (qp, qm) = (q_of(&analysis(mode, p)), q_of(&analysis(mode, m)));
        let scale = if angle[k] { 1.0 / A } else { 1.0 };
        for i in 0..3 {
            d[(i, k)] = (qp[i] - qm[i]) / (2.0 * step) * scale;
        }
    }
    let sv = d.singular_values();
    sv.max() / sv.min()
}

const XYZ: &str = r#"["x","y","z"]"#;
const ZAB: &str = r#"["z","alpha","beta"]"#;

#[test]
fn grade_thresholds_are_the_documented_ones() {
    let t = DEFAULT_TOLERANCE;
    assert_eq!(ILL_CONDITIONED, 10.0);
    assert!((1.0 / (NEAR_FACTOR * t) / 1e6 - 1.0).abs() < 1e-12);
    assert_eq!(Conditioning::of(10.0, false, t), Conditioning::WellConditioned);
    assert_eq!(Conditioning::of(10.5, false, t), Conditioning::IllConditioned);
    assert_eq!(Conditioning::of(2e6, false, t), Conditioning::NearSingular);
    assert_eq!(Conditioning::of(1e9, false, t), Conditioning::Singular);
    assert_eq!(Conditioning::of(2.0, true, t), Conditioning::Singular);
    assert_eq!(Conditioning::of(f64::NAN, false, t), Conditioning::Singular);
    assert!(Conditioning::IllConditioned.rates_given() && !Conditioning::NearSingular.rates_given());
}

#[test]
fn the_home_pose_is_well_conditioned_with_kappa_root_two() {
    // By hand: at the flat pose with h = 0, q_i = z + a (α s_i − β c_i) to
    // first order (θ_i = 0°, 120°, 240°), so ∂q/∂(z, α/a, β/a) has
    // orthogonal columns of squared norms 3, 3/2, 3/2: κ = √2.
    let a = analysis(ZAB, [0.2, 0.0, 0.0]);
    let c = &a["status"]["conditioning"];
    assert_eq!(a["status"]["code"], "ok");
    assert_eq!(c["grade"], "wellConditioned");
    let kappa = c["kappa"].as_f64().unwrap();
    assert!((kappa - 2f64.sqrt()).abs() < 1e-9, "κ = {kappa}");
    assert!((fd_kappa(ZAB, [0.2, 0.0, 0.0], [false, true, true], 1e-6) - 2f64.sqrt()).abs() < 1e-6);
    assert_eq!(a["status"]["ratesUndefined"], false);
    assert!(a["velocity"]["qDot"].is_array());
}

#[test]
fn a_hundredth_of_a_millimetre_from_the_xyz_centre_is_ill_conditioned() {
    // XYZ, h = 0: the centre is an IKS of the mode (MODEL §7); 10 µm off it
    // the mode matrix is regular but its gains differ by ~10².
    let inputs = [1e-5, 0.0, 0.2];
    let a = analysis(XYZ, inputs);
    let c = &a["status"]["conditioning"];
    assert_eq!(a["status"]["code"], "illConditioned", "{}", a["status"]);
    assert_eq!(c["grade"], "illConditioned");
    assert_eq!(c["nearest"], "modeIks");
    let kappa = c["kappa"].as_f64().unwrap();
    let fd = fd_kappa(XYZ, inputs, [false; 3], 1e-9);
    assert!((kappa / fd - 1.0).abs() < 1e-3, "κ = {kappa}, by differences {fd}");
    assert!(kappa > ILL_CONDITIONED && kappa < 1e6);
    assert_eq!(a["singularity"]["condMode"].as_f64().unwrap(), kappa);
    // Three length inputs over three actuator lengths: det has no unit.
    assert_eq!(a["singularity"]["detModeUnit"], "1");
    // Rates are still given (ill-conditioned, not near-singular).
    assert_eq!(a["status"]["ratesUndefined"], false);
    assert!(a["velocity"]["qDot"].is_array());
}

#[test]
fn rates_are_withheld_numerically_at_an_iks() {
    for x in [1e-18, 0.0] {
        let a = analysis(XYZ, [x, 0.0, 0.2]);
        assert_eq!(a["status"]["code"], "singular", "x = {x}: {}", a["status"]);
        assert_eq!(a["status"]["conditioning"]["grade"], "singular");
        assert!(a["status"]["conditioning"]["kappa"].is_null());
        assert_eq!(a["status"]["ratesUndefined"], true);
        assert!(a["velocity"].is_null() && a["acceleration"].is_null(), "x = {x}");
        assert!(a["singularity"]["singular"].as_array().unwrap().contains(&Value::from("modeIks")), "x = {x}");
        // The pose itself is an answer: q = z at the centre, q − z growing
        // as √x on the principal branch (~0.04 m at x = 2 mm).
        assert!(q_of(&a).iter().all(|q| (q - 0.2).abs() < 1e-6), "x = {x}: q = {:?}", q_of(&a));
    }
}

#[test]
fn a_trajectory_through_the_iks_withholds_the_rates_there_only() {
    // The issue's line: (−10, 0, 200) mm → (10, 0, 200) mm, 11 samples; the
    // middle one is the centre x = 0, the IKS of XYZ at h = 0 (MODEL §7).
    let r = respond(
        r#"{"geometry": {"h": 0.0}, "task": {"trajectory": {"mode": ["x","y","z"],
            "path": {"line": {"start": [-0.01, 0.0, 0.2], "end": [0.01, 0.0, 0.2]}},
            "duration": 1.0, "samples": 11, "timing": "uniform"}}}"#,
    );
    let t = &r["trajectory"];
    for k in 0..11 {
        assert!(t["q"][0][k].as_f64().is_some(), "sample {k}: the pose is solved");
        let q_dot = t["qDot"][0][k].as_f64();
        let grade = t["conditioning"][k].as_str().unwrap_or_else(|| panic!("sample {k}: conditioning"));
        if k == 5 {
            assert!(grade == "nearSingular" || grade == "singular", "sample 5: {grade}");
            assert!(q_dot.is_none(), "sample 5: q̇ must be null, got {q_dot:?}");
            assert!(t["qDdot"][0][k].is_null() && t["poseRates"][0][k].is_null());
            let why = t["failures"][k].as_str().expect("sample 5 says why its rates are null");
            assert!(why.contains("rate") && why.contains(grade), "{why}");
        } else {
            // 2 mm or more off the centre: rates given, and bounded (the
            // line is 20 mm/s; 0.2 m/s would be a gain of 10).
            assert!(grade == "wellConditioned" || grade == "illConditioned", "sample {k}: {grade}");
            assert!(q_dot.is_some_and(|v| v.abs() < 1.0), "sample {k}: q̇ = {q_dot:?}");
            assert!(t["failures"][k].is_null(), "sample {k}: {}", t["failures"][k]);
        }
    }
}

#[test]
fn an_out_of_limits_pose_says_which_limit_and_by_how_much() {
    // z = 2 m on the flat pose: q_i = 2 m on every leg, the stroke ends at
    // 0.4 m, so each leg exceeds it by 1.6 m.
    let a = respond(r#"{"limits": {"stroke": [0.0, 0.4]}, "task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [2.0, 0, 0]}}}"#)
        ["analysis"]
        .clone();
    assert_eq!(a["status"]["code"], "outOfLimits");
    let v = a["solutions"][0]["violations"].as_array().unwrap();
    assert_eq!(v.len(), 3, "{v:?}");
    for (i, v) in v.iter().enumerate() {
        assert_eq!(v["limit"], "stroke");
        assert_eq!(v["leg"], i + 1);
        assert_eq!(v["unit"], "length");
        assert!((v["excess"].as_f64().unwrap() - 1.6).abs() < 1e-12, "{v}");
        assert_eq!(v["max"], 0.4);
    }
    // The statuses and grades are described by the core for the page.
    let d = respond(r#"{"task": {"describe": {}}}"#);
    let names: Vec<&str> =
        d["describe"]["analysis"]["statuses"].as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["ok", "illConditioned", "nearSingular", "singular", "outOfLimits"]);
    let sets: Vec<&str> = d["describe"]["analysis"]["singularSets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(sets, ["inverseKinematic", "direct", "constraint", "modeIks"]);
    let above: Vec<Option<f64>> =
        d["describe"]["analysis"]["conditioning"].as_array().unwrap().iter().map(|g| g["above"].as_f64()).collect();
    let want = [None, Some(10.0), Some(1e6), Some(1e9)];
    for (got, want) in above.iter().zip(want) {
        assert_eq!(got.is_some(), want.is_some());
        if let (Some(g), Some(w)) = (got, want) {
            assert!((g / w - 1.0).abs() < 1e-12, "{got:?} vs {want:?}");
        }
    }
}

#[test]
fn errors_carry_their_bound_as_numbers() {
    let e = psp3::run_json(r#"{"geometry": {"a": 0.0}, "task": {"modes": {}}}"#).unwrap_err();
    assert_eq!(e.field, "geometry.a");
    let b = e.bound.as_ref().expect("a bound");
    assert_eq!(
        (b.value, b.min, b.max, b.min_inclusive, b.unit.as_str()),
        (0.0, Some(1e-3), Some(100.0), true, "length")
    );

    let e = psp3::run_json(
        r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2, 0, 0], "actuatorTolerance": [-0.001, 0.001, 0.001]}}}"#,
    )
    .unwrap_err();
    assert!(e.field.starts_with("task.analysis.actuatorTolerance"), "{e}");
    let b = e.bound.as_ref().expect("a bound");
    assert_eq!((b.value, b.min, b.min_inclusive, b.unit.as_str()), (-0.001, Some(0.0), false, "length"));

    let e = psp3::run_json(r#"{"geometry": {"legAngles": [0.0, 2.0, 100.0]}, "task": {"modes": {}}}"#).unwrap_err();
    assert!(e.field.starts_with("geometry.legAngles"), "{e}");
    assert_eq!(e.bound.as_ref().expect("a bound").unit, "angle");

    // A budget tolerance in an angle group: the bound is in radians, with
    // the angle kind, so the page can say it in its angle unit.
    let e = psp3::run_json(
        r#"{"task": {"budget": {"mode": ["x","y","z"], "inputs": [0, 0, 0.2],
            "tolerances": [{"name": "actuatorDirection.radial", "tolerance": -1e-3}]}}}"#,
    )
    .unwrap_err();
    assert_eq!(e.field, "task.budget.tolerances[0].tolerance", "{e}");
    let b = e.bound.as_ref().expect("a bound");
    assert_eq!((b.value, b.min, b.unit.as_str()), (-1e-3, Some(0.0), "angle"));
}
