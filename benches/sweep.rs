//! Sweep throughput (issue "Speed"): cells per second of a 201×201 sweep at
//! z = 0.2 m with the full per-cell work (inverse position, mode matrix,
//! direct and inverse sensitivity), plus one full single-pose analysis
//! through the JSON api. Run with `cargo bench --bench sweep`; results are
//! recorded in BENCHMARKS.md, never asserted. `cargo bench --bench sweep --
//! "(c)"` runs only the lines whose name contains `(c)`, `-- "(a) Zαβ, h =
//! 0, α, β ∈ [−30°, 30°] plain"` one line (for a profiler); "plain, 2
//! threads" is the same sweep on two threads.

use std::hint::black_box;
use std::time::Instant;

use nalgebra::Vector3;
use psp3::model::{
    sweep, sweep_with_progress, Axis, CellSpec, Geometry, Guarantee, Limits, Mode, Plane, PoseSpec, PoseVar, Refinement,
};

/// The paper's per-cell work on `g` in `mode`: 1 mm actuators, 10 µm
/// pose tolerances, no guarantee, no budget.
fn plain_spec<'a>(g: &'a Geometry, limits: &'a Limits, mode: Mode) -> CellSpec<'a> {
    CellSpec {
        geometry: g,
        limits,
        mode,
        branch: None,
        pose_rates: true,
        actuator_tolerance: Vector3::repeat(1e-3),
        pose_tolerance: Vector3::repeat(1e-5),
        singular_tolerance: 1e-9,
        guarantee: None,
        budget: None,
        conditioning: false,
    }
}

fn best_of<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            black_box(f());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The first argument that is not a flag: run only the lines whose name
/// contains it.
fn only() -> Option<String> {
    std::env::args().skip(1).find(|a| !a.starts_with("--"))
}

fn main() {
    let only = only();
    let wanted = |name: &str| only.as_ref().is_none_or(|f| name.contains(f.as_str()));
    let n = 201;
    let limits = Limits::default();
    let cases = [
        ("(a) Zαβ, h = 0, α, β ∈ [−30°, 30°]", 0.0, Mode::ZAB, 30f64.to_radians()),
        ("(b) XYZ, h = 0, x, y ∈ [−0.06, 0.06] m", 0.0, Mode::XYZ, 0.06),
        ("(c) XYZ, h = 0.08 m, x, y ∈ [−0.06, 0.06] m", 0.08, Mode::XYZ, 0.06),
        ("(c') Zαβ, h = 0.08 m, α, β ∈ [−30°, 30°]", 0.08, Mode::ZAB, 30f64.to_radians()),
    ];
    println!("sweep of {n}×{n} = {} cells, z = 0.2 m, best of 5 runs, one thread", n * n);
    for (name, h, mode, r) in cases {
        let g = Geometry::fum(h);
        let spec = plain_spec(&g, &limits, mode);
        let axis = Axis { min: -r, max: r, count: n };
        let plane = Plane { fixed: mode.position(PoseVar::Z).unwrap(), value: 0.2, u: axis, v: axis };
        // The guaranteed tolerance of issue 10: ±10 µm on x, y, z (XYZ) or
        // on z, α, β (Zαβ, 10 µrad), equal weights.
        let spec_of = |vars: [PoseVar; 3]| {
            let mut t = [None; 6];
            for v in vars {
                t[v.index()] = Some(1e-5);
            }
            Guarantee { spec: PoseSpec::new(t).unwrap(), weights: Vector3::repeat(1.0) }
        };
        let guaranteed = CellSpec { guarantee: Some(spec_of(mode.vars())), ..spec };
        let runs = [
            ("plain", &spec, Refinement { boundary: false, extremes: false }),
            ("boundary", &spec, Refinement { boundary: true, extremes: false }),
            ("+guaranteed", &guaranteed, Refinement { boundary: false, extremes: false }),
            ("+guaranteed boundary", &guaranteed, Refinement { boundary: true, extremes: false }),
            ("+guaranteed boundary extremes", &guaranteed, Refinement { boundary: true, extremes: true }),
        ];
        for (what, spec, refine) in runs.into_iter().filter(|r| wanted(&format!("{name} {}", r.0))) {
            let t = best_of(5, || sweep(spec, &plane, refine).unwrap());
            println!("{name:<46} {what:<30} {:8.1} ms  {:>12.0} cells/s", t * 1e3, (n * n) as f64 / t);
        }
        // The plain sweep on 2 threads (issue 13: at least 1.8 × one).
        let what = "plain, 2 threads";
        if wanted(&format!("{name} {what}")) {
            let plain = Refinement { boundary: false, extremes: false };
            let t = best_of(5, || sweep_with_progress(&spec, &plane, plain, 2, &mut |_| {}).unwrap());
            println!("{name:<46} {what:<30} {:8.1} ms  {:>12.0} cells/s", t * 1e3, (n * n) as f64 / t);
        }
    }
    if wanted("fold table of (c)") {
        let t = best_of(5, || psp3::model::internals::FoldTable::new(0.181, 0.08));
        println!("fold table of (c), built once per XYZ sweep with h ≠ 0    {:8.2} ms", t * 1e3);
    }
    // The same sweeps through run_json (JSON in and out), as the wasm
    // benchmark (scripts/bench-wasm.mjs) runs them: the wasm/native ratio.
    for (name, req) in json_sweeps().into_iter().filter(|c| wanted(c.0)) {
        let t = best_of(5, || psp3::run_json(&req).unwrap());
        println!("{name:<46} via run_json          {:8.1} ms  {:>12.0} cells/s", t * 1e3, (n * n) as f64 / t);
        // What the page's worker does: parse, sweep, pack into flat arrays.
        let t = best_of(5, || {
            let r: psp3::api::Request = serde_json::from_str(&req).unwrap();
            psp3::api::run_sweep_packed(&r, &mut |_| {}, None).unwrap()
        });
        println!("{name:<46} packed                {:8.1} ms  {:>12.0} cells/s", t * 1e3, (n * n) as f64 / t);
        // The page's worker after a change of the actuator tolerance: the
        // kinematics kept from the sweep before (api::SweepCache).
        let with_tolerance = |t: f64| -> psp3::api::Request {
            let mut v: serde_json::Value = serde_json::from_str(&req).unwrap();
            v["task"]["sweep"]["actuatorTolerance"] = serde_json::json!([t, 1e-3, 1e-3]);
            serde_json::from_value(v).unwrap()
        };
        let (one, two) = (with_tolerance(1e-3), with_tolerance(2e-3));
        let mut cache = psp3::api::SweepCache::new();
        let mut flip = false;
        let t = best_of(5, || {
            flip = !flip;
            psp3::api::run_sweep_packed(if flip { &one } else { &two }, &mut |_| {}, Some(&mut cache)).unwrap()
        });
        println!("{name:<46} packed, tolerance changed {:5.1} ms  {:>12.0} cells/s", t * 1e3, (n * n) as f64 / t);
    }
    let analyses = [
        (
            "(d) one full XYZ analysis through run_json",
            r#"{"task": {"analysis": {"mode": ["x","y","z"], "inputs": [0.0128, 0.0221, 0.2],
        "wrench": [1,2,3,0.1,0.2,0.3], "inputRates": [0.01,0,0], "inputAccelerations": [0,0.02,0]}}}"#,
        ),
        (
            "(d') one full Zαβ analysis through run_json",
            r#"{"task": {"analysis": {"mode": ["z","alpha","beta"], "inputs": [0.2, -0.3, 0.5]}}}"#,
        ),
    ];
    for (name, req) in analyses.into_iter().filter(|c| wanted(c.0)) {
        let t = best_of(20, || psp3::run_json(req).unwrap());
        println!("{name:<52} {:8.3} ms", t * 1e3);
    }
    if wanted("(e)") || wanted("(f)") {
        exact_checks();
    }
    budget(&wanted);
}

/// Issue 11: the error Jacobian G at one pose, and the budget over a 201²
/// map (all 42 sources, worst case and statistical, dominant group) with a
/// synthesis, natively, plain grid (the page's map) and through the
/// packed api as the page's worker runs it.
fn budget(wanted: &dyn Fn(&str) -> bool) {
    use psp3::model::{error_jacobian, solve_branch, Budget, SourceVector, Synthesis, SOURCE_COUNT};
    for (name, h, mode, inputs) in [
        ("(g) G at the home pose, XYZ, h = 0", 0.0, Mode::XYZ, [0.0, 0.0, 0.2]),
        ("(g') G, Zαβ, h = 0.08 m, (200 mm, 20°, −15°)", 0.08, Mode::ZAB, [0.2, 0.35, -0.26]),
    ]
    .into_iter()
    .filter(|c| wanted(c.0))
    {
        let g = Geometry::fum(h);
        let c = solve_branch(&g, mode, inputs, None).unwrap().solved.config;
        let reps = 10_000;
        let t = best_of(5, || {
            for _ in 0..reps {
                black_box(error_jacobian(&g, black_box(&c)).unwrap());
            }
        });
        println!("{name:<52} {:8.2} µs", t / reps as f64 * 1e6);
    }
    let limits = Limits::default();
    let n = 201;
    let spec = [Some(1e-5), Some(1e-5), Some(1e-5), None, None, None];
    let budget = Budget {
        tolerances: SourceVector::repeat(1e-5),
        synthesis: Some(Synthesis { spec: PoseSpec::new(spec).unwrap(), free: [true; SOURCE_COUNT] }),
    };
    for (name, h, mode, r) in [
        ("(h) budget map, XYZ, h = 0, x, y ∈ [−0.06, 0.06] m", 0.0, Mode::XYZ, 0.06),
        ("(h') budget map, Zαβ, h = 0.08 m, α, β ∈ [−30°, 30°]", 0.08, Mode::ZAB, 30f64.to_radians()),
    ]
    .into_iter()
    .filter(|c| wanted(c.0))
    {
        let g = Geometry::fum(h);
        let base = plain_spec(&g, &limits, mode);
        let with = CellSpec { budget: Some(&budget), ..base };
        let axis = Axis { min: -r, max: r, count: n };
        let plane = Plane { fixed: mode.position(PoseVar::Z).unwrap(), value: 0.2, u: axis, v: axis };
        let plain = Refinement { boundary: false, extremes: false };
        let t0 = best_of(5, || sweep(&base, &plane, plain).unwrap());
        let t = best_of(5, || sweep(&with, &plane, plain).unwrap());
        println!("{name:<56} {:8.1} ms (the sweep alone {:6.1} ms)", t * 1e3, t0 * 1e3);
    }
    let req = r#"{"task": {"sweep": {"threads": 1, "mode": ["x","y","z"], "fixedValue": 0.2,
        "u": {"min": -0.06, "max": 0.06, "count": 201}, "v": {"min": -0.06, "max": 0.06, "count": 201},
        "refineBoundary": false, "refineExtremes": false, "exactChecks": false, "poseSpec": {"x": 1e-5, "y": 1e-5, "z": 1e-5},
        "budget": {"tolerances": [{"name": "actuator", "tolerance": 1e-5}, {"name": "basePoint.radial", "tolerance": 1e-5},
            {"name": "basePoint.tangential", "tolerance": 1e-5}, {"name": "basePoint.axial", "tolerance": 1e-5},
            {"name": "branchDirection.inPlane", "tolerance": 1e-5}, {"name": "tool.x", "tolerance": 1e-5}],
            "free": ["basePoint.radial", "basePoint.tangential"]}}}}"#;
    let name = "(h'') budget map XYZ h = 0 through run_sweep_packed (the page's worker)";
    if !wanted(name) {
        return;
    }
    let t = best_of(5, || {
        let r: psp3::api::Request = serde_json::from_str(req).unwrap();
        psp3::api::run_sweep_packed(&r, &mut |_| {}, None).unwrap()
    });
    println!("{name} {:8.1} ms", t * 1e3);
}

/// Issue 10: the exact checks at one pose, a 10 µm actuator box: a
/// 10 000-sample Monte-Carlo (each sample one exact solve) and the exact
/// worst case, then the whole `specification` task through run_json.
fn exact_checks() {
    use psp3::model::{exact_worst, monte_carlo, solve_branch, Distribution, MonteCarloOptions};
    let tol = Vector3::repeat(1e-5);
    for (name, h, mode, inputs) in [
        ("(e) Zαβ, h = 0, home", 0.0, Mode::ZAB, [0.2, 0.0, 0.0]),
        ("(e') XYZ, h = 0.08 m, (21.4, 37, 200) mm", 0.08, Mode::XYZ, [0.0214, 0.037, 0.2]),
    ] {
        let g = Geometry::fum(h);
        let c = solve_branch(&g, mode, inputs, None).unwrap().solved.config;
        for distribution in [Distribution::Uniform, Distribution::Normal] {
            let opts = MonteCarloOptions { samples: 10_000, seed: 1, distribution, bins: 41 };
            let t = best_of(5, || monte_carlo(&g, &c, &tol, None, &opts));
            println!("{name:<46} Monte-Carlo 10 000 {:<8} {:8.2} ms", distribution.name(), t * 1e3);
        }
        let t = best_of(5, || exact_worst(&g, &c, &tol).unwrap());
        let n = exact_worst(&g, &c, &tol).unwrap().solves;
        println!("{name:<46} exact worst case ({n} solves)  {:8.3} ms", t * 1e3);
    }
    let req = r#"{"task": {"specification": {"mode": ["z","alpha","beta"], "inputs": [0.2, 0, 0],
        "poseSpec": {"z": 1e-5, "alpha": 1e-5, "beta": 1e-5}, "monteCarlo": {"samples": 10000}}}}"#;
    let t = best_of(5, || psp3::run_json(req).unwrap());
    println!("(f) specification, exact + Monte-Carlo 10 000, run_json {:8.2} ms", t * 1e3);
}

/// The sweep requests of scripts/bench-cases.mjs (keep in step).
fn json_sweeps() -> Vec<(&'static str, String)> {
    let sweep = |h: f64, mode: &str, r: f64| {
        format!(
            r#"{{"geometry": {{"h": {h}}}, "task": {{"sweep": {{"threads": 1, "mode": {mode}, "fixedValue": 0.2, "u": {{"min": {}, "max": {r}, "count": 201}}, "v": {{"min": {}, "max": {r}, "count": 201}}}}}}}}"#,
            -r, -r
        )
    };
    let deg30 = 30f64.to_radians();
    vec![
        ("(a) Zαβ, h = 0", sweep(0.0, r#"["z","alpha","beta"]"#, deg30)),
        ("(b) XYZ, h = 0", sweep(0.0, r#"["x","y","z"]"#, 0.06)),
        ("(c) XYZ, h = 0.08 m", sweep(0.08, r#"["x","y","z"]"#, 0.06)),
    ]
}
