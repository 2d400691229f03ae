//! The geometric error budget (MODEL.md §12) against independent
//! references: the error Jacobian G against central differences of the
//! exact kinematics of the built machine re-solved by `forward` (another
//! solver than G's implicit function theorem), for all 39 parameters at
//! several poses, on the FUM robot and on a non-symmetric layout; the
//! parameters whose effect is known by hand; and the Jacobians of a built
//! machine against central differences in q.

// Components k and parameters p index several arrays at once.
#![allow(clippy::needless_range_loop)]

use nalgebra::Vector3;
use psp3::model::{
    error_jacobian, exact_error, forward, linear_map, monte_carlo_sources, solve_branch, Configuration, Deviations,
    Distribution, Geometry, Mode, MonteCarloOptions, PoseVar, SourceVector, BASE_POINT, BRANCH_DIRECTION,
    BRANCH_OFFSET, JOINT_OFFSET, PARAMETER_COUNT, PER_LEG, TOOL,
};

/// The pose of `g` with the actuators at `q`, by `forward` started at `near`.
fn pose_at(g: &Geometry, q: &Vector3<f64>, near: &Configuration) -> [f64; 6] {
    forward(g, [q.x, q.y, q.z], Some(near.pose)).expect("forward kinematics").solved.config.pose.to_array()
}

/// A skewed layout: legs and branches off 0/120/240°, h ≠ 0.
fn skew() -> Geometry {
    Geometry::new(0.2, [0.0, 1.9, 4.4], [0.1, 2.0, 4.2], 0.05).unwrap()
}

/// Small deviations on every parameter (a built machine, not the design).
fn built(g: &Geometry) -> Geometry {
    let d = Deviations::from_fn(|p, _| 2e-4 * (((p * 7919) % 13) as f64 - 6.0) / 6.0);
    g.built(&d).unwrap()
}

/// The configurations checked: poses in both modes on each robot.
fn cases() -> Vec<(&'static str, Geometry, Configuration)> {
    let mut out = Vec::new();
    let robots = [("FUM h = 0", Geometry::fum(0.0)), ("FUM h = 0.08", Geometry::fum(0.08)), ("skew", skew())];
    for (name, g) in robots.iter().flat_map(|(n, g)| [(*n, *g), (*n, built(g))]) {
        // XYZ poses about the flat pose's tip (off the origin on the skew
        // layout), where the flat branch reaches.
        let flat = solve_branch(&g, Mode::ZAB, [0.2, 0.0, 0.0], None).unwrap().solved.config.pose.position;
        for (mode, x) in [
            (Mode::XYZ, [flat.x, flat.y, 0.2]),
            (Mode::XYZ, [flat.x + 0.012, flat.y - 0.02, 0.22]),
            (Mode::ZAB, [0.2, 0.25, -0.15]),
        ] {
            let c = solve_branch(&g, mode, x, None)
                .unwrap_or_else(|e| panic!("{name} {} at {x:?}: {e}", mode.name()))
                .solved
                .config;
            out.push((name, g, c));
        }
    }
    out
}

#[test]
fn error_jacobian_matches_central_differences_for_all_39_parameters() {
    let h = 1e-6;
    for (name, g, c) in cases() {
        let gm = error_jacobian(&g, &c).unwrap();
        for p in 0..PARAMETER_COUNT {
            let at = |s: f64| {
                let mut d = *g.deviations();
                d[p] += s;
                pose_at(&g.built(&d).unwrap(), &c.q, &c)
            };
            let (plus, minus) = (at(h), at(-h));
            for k in 0..6 {
                let fd = (plus[k] - minus[k]) / (2.0 * h);
                assert!(
                    (gm[(k, p)] - fd).abs() < 1e-6 * fd.abs().max(1.0),
                    "{name} at {:?}: G[{k}, {p}] = {} vs central difference {fd}",
                    c.pose.to_array(),
                    gm[(k, p)]
                );
            }
        }
    }
}

#[test]
fn a_built_machines_jacobian_matches_central_differences_in_q() {
    // The paper's Jacobians with the built machine's d_i and tilted
    // branches (jacobian.rs module docs) against its exact kinematics.
    let h = 1e-6;
    for (name, g, c) in cases() {
        let j = linear_map(&g, &c).unwrap();
        for i in 0..3 {
            let mut dq = Vector3::zeros();
            dq[i] = h;
            let (plus, minus) = (pose_at(&g, &(c.q + dq), &c), pose_at(&g, &(c.q - dq), &c));
            for k in 0..6 {
                let fd = (plus[k] - minus[k]) / (2.0 * h);
                assert!((j[(k, i)] - fd).abs() < 1e-6 * fd.abs().max(1.0), "{name}: J[{k}, {i}] {} vs {fd}", j[(k, i)]);
            }
        }
    }
}

#[test]
fn parameters_known_by_hand() {
    for (name, g, c) in cases() {
        let gm = error_jacobian(&g, &c).unwrap();
        let j = linear_map(&g, &c).unwrap();
        let r = c.pose.rotation();
        let tol = 1e-9;
        // A tool offset δp_T moves the tip by R δp_T and turns nothing.
        for a in 0..3 {
            for k in 0..3 {
                assert!((gm[(k, TOOL + a)] - r[(k, a)]).abs() < tol, "{name}: tool column {a}, row {k}");
                assert!(gm[(3 + k, TOOL + a)].abs() < tol, "{name}: a tool offset turns the MS");
            }
        }
        for i in 0..3 {
            let leg = PER_LEG * i;
            for k in 0..6 {
                // A_i's axial error is an actuator zero error of leg i.
                if g.is_nominal() {
                    assert!((gm[(k, leg + BASE_POINT + 2)] - j[(k, i)]).abs() < tol, "{name}: A_{i}.z, row {k}");
                }
                // o_i and A_i act identically (only their sum enters).
                for a in 0..3 {
                    let (base, joint) = (gm[(k, leg + BASE_POINT + a)], gm[(k, leg + JOINT_OFFSET + a)]);
                    assert!((base - joint).abs() < tol, "{name}: o_{i} vs A_{i}, component {a}, row {k}");
                }
            }
        }
        // Rotating every base point about z_B by ε (tangential a_i ε, a_i the
        // radius of A_i) rotates the whole machine: the tip turns about z_B
        // (δx = −y ε, δy = x ε), γ grows by ε, α and β stay.
        if g.is_nominal() {
            let p = c.pose.position;
            let want = [-p.y, p.x, 0.0, 0.0, 0.0, 1.0];
            for k in 0..6 {
                let got: f64 = (0..3).map(|i| g.a() * gm[(k, PER_LEG * i + BASE_POINT + 1)]).sum();
                assert!((got - want[k]).abs() < tol, "{name}: rotated base, row {k}: {got} vs {}", want[k]);
            }
        }
        // A common shift s of every branch offset and the tool offset in
        // {T} has no effect (the origin of {T} is arbitrary): here s = z_T,
        // the branch offsets' normal component and the tool's z.
        for k in 0..6 {
            let shift: f64 = (0..3).map(|i| gm[(k, PER_LEG * i + BRANCH_OFFSET + 1)]).sum::<f64>() + gm[(k, TOOL + 2)];
            assert!(shift.abs() < tol, "{name}: a common z_T shift of {{T}} moves row {k} by {shift}");
        }
    }
}

#[test]
fn an_in_plane_turn_of_a_branch_is_an_offset_at_its_joint() {
    // Turning u_i in the MS plane by δψ moves the point b_i u_i by
    // b_i δψ ŵ_i: to first order the same as an in-plane branch offset of
    // b_i δψ, so G's in-plane-angle column is b_i times the offset's.
    for (name, g, c) in cases().into_iter().filter(|(_, g, _)| g.is_nominal()) {
        let gm = error_jacobian(&g, &c).unwrap();
        for i in 0..3 {
            let leg = PER_LEG * i;
            for k in 0..6 {
                let sum = gm[(k, leg + BRANCH_DIRECTION)] - c.b[i] * gm[(k, leg + BRANCH_OFFSET)];
                assert!(sum.abs() < 1e-9, "{name}: leg {i}, row {k}: {sum}");
            }
        }
    }
}

#[test]
fn the_home_pose_sensitivity_quoted_in_the_model() {
    // MODEL.md §12: at the home pose with h = 0 a 1 mm tangential error of
    // one base point moves y by about 0.67 mm (2/3: the three legs share
    // the translation of the star's plane).
    let g = Geometry::fum(0.0);
    let c = solve_branch(&g, Mode::XYZ, [0.0, 0.0, 0.2], None).unwrap().solved.config;
    let gm = error_jacobian(&g, &c).unwrap();
    let dy = gm[(PoseVar::Y.index(), BASE_POINT + 1)];
    assert!((dy - 2.0 / 3.0).abs() < 1e-9, "∂y/∂A_1,tangential = {dy}");
}

#[test]
fn exact_errors_of_a_tool_offset_and_their_monte_carlo() {
    // At the home pose (R = I) a tool offset error δp_T moves the tip by
    // exactly δp_T (P = T + R p_T; the loop holds T fixed): the exact error
    // is linear. A Monte-Carlo of tool.x alone, uniform in ±t, gives x
    // errors uniform in ±t: |x| has quantiles 0.95 t, 0.99 t, 0.999 t.
    let g = Geometry::fum(0.0);
    let c = solve_branch(&g, Mode::XYZ, [0.0, 0.0, 0.2], None).unwrap().solved.config;
    let mut e = SourceVector::zeros();
    e[3 + TOOL] = 1e-4;
    e[3 + TOOL + 2] = -3e-5;
    let x = exact_error(&g, &c, &e).unwrap();
    let want = [1e-4, 0.0, -3e-5, 0.0, 0.0, 0.0];
    for k in 0..6 {
        assert!((x[k] - want[k]).abs() < 1e-13, "component {k}: {} vs {}", x[k], want[k]);
    }
    let t = 1e-4;
    let mut tol = SourceVector::zeros();
    tol[3 + TOOL] = t;
    let opts = MonteCarloOptions { samples: 20_000, seed: 3, distribution: Distribution::Uniform, bins: 10 };
    let mc = monte_carlo_sources(&g, &c, &tol, None, &opts);
    assert_eq!(mc.failed_solves, 0);
    let q = mc.components[0].quantiles;
    for (got, p) in q.iter().zip([0.95, 0.99, 0.999]) {
        assert!((got / t - p).abs() < 0.01, "quantile {p}: {}", got / t);
    }
    assert!(mc.components[1].quantiles[2] < 1e-12 && mc.components[3].quantiles[2] < 1e-12);
}

/// The statistical synthesis is the largest scale whose statistical bound
/// (3σ capped at the worst case) meets the spec: the free tolerances times
/// it hold statistically on every constrained component, and 1 % more do
/// not on the binding one. Here x is moved by few sources (its 3σ is
/// above its worst case, so the worst case is its bound) and z by many:
/// the better of the two stackings' own scales would be too small.
#[test]
fn the_statistical_synthesis_is_the_largest_scale_that_holds_statistically() {
    let ask = |tol: f64, synthesis: &str| -> serde_json::Value {
        let r = psp3::run_json(&format!(
            r#"{{"task": {{"budget": {{"mode": ["z","alpha","beta"], "inputs": [0.2, 0, 0],
                "poseSpec": {{"x": 2e-5, "z": 3.4e-5}}, "exact": false,
                "tolerances": [{{"name": "actuator", "tolerance": {tol}}}, {{"name": "basePoint.axial", "tolerance": {tol}}},
                               {{"name": "tool.x", "tolerance": {tol}}}]{synthesis}}}}}}}"#
        ))
        .unwrap();
        serde_json::from_str::<serde_json::Value>(&r).unwrap()["budget"].clone()
    };
    let b = ask(1e-5, r#", "free": ["actuator", "basePoint.axial", "tool.x"]"#);
    let st = &b["synthesis"]["statistical"];
    let scale = st["scale"].as_f64().unwrap();
    let binding = st["binding"].as_str().unwrap().to_owned();
    let worst_case = b["synthesis"]["worstCase"]["scale"].as_f64().unwrap();
    assert!(scale > worst_case, "statistical {scale}, worst case {worst_case}");
    let holds = |s: f64| -> Vec<(String, bool)> {
        let c = ask(1e-5 * s, "");
        c["components"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| !c["spec"].is_null())
            .map(|c| (c["name"].as_str().unwrap().to_owned(), c["holdsStatistical"].as_bool().unwrap()))
            .collect()
    };
    let at = holds(scale * (1.0 - 1e-9));
    assert!(at.iter().all(|(_, h)| *h), "at the scale: {at:?}");
    let above = holds(scale * 1.01);
    assert!(above.iter().any(|(n, h)| *n == binding && !h), "1 % more: {above:?}, binding {binding}");
}

/// The budget's exact check (the api's `budget.exact`) finds the worst
/// vertex of the box where first order gives some sources no sign. The
/// golden request: XYZ at home, h = 0, actuators ±1 mm (no first-order
/// effect on x there, MODEL §12) and tool.x sized to ±2 mm by the
/// synthesis, spec x ±2 mm. The reference: every vertex of that box,
/// solved by `forward` on the machine built with the tool offset; the
/// worst lies at actuator signs mixed, 2.4 µm past the spec, where the
/// vertex signed by first order alone (all actuators +) is inside it.
#[test]
fn the_budgets_exact_check_finds_the_worst_vertex() {
    let request =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/api/budget.request.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&psp3::run_json(&request).unwrap()).unwrap();
    let check = &v["budget"]["exact"][0];
    assert_eq!(check["component"], "x");
    let tool = v["budget"]["synthesis"]["worstCase"]["tolerances"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["name"] == "tool.x")
        .unwrap()["tolerance"][0]
        .as_f64()
        .unwrap();
    assert!((tool - 2e-3).abs() < 1e-15, "tool.x sized to {tool}");
    let g = Geometry::fum(0.0);
    let c = solve_branch(&g, Mode::XYZ, [0.0, 0.0, 0.2], None).unwrap().solved.config;
    let mut worst = 0.0f64;
    for bits in 0..16 {
        let sign = |i: usize| if bits >> i & 1 == 1 { -1.0 } else { 1.0 };
        let mut d = Deviations::zeros();
        d[TOOL] = sign(3) * tool;
        let dq = Vector3::new(sign(0), sign(1), sign(2)) * 1e-3;
        worst = worst.max(pose_at(&g.built(&d).unwrap(), &(c.q + dq), &c)[0].abs());
    }
    assert!(worst > 2e-3 * (1.0 + 1e-4), "no vertex breaks the spec: {worst}");
    let exact = check["exact"].as_f64().unwrap();
    assert!((exact - worst).abs() <= 1e-12, "exact check {exact}, worst vertex {worst}");
    assert_eq!(check["holds"], false);
}
