//! The `describe` task: what the page reads of the core (statuses, the
//! packed fields and their keys, limits, defaults, units, variables),
//! checked against the core's own types and the sweep response it
//! describes.

use psp3::api::{DescribeResult, FieldUnit, Request, Response, UnitInfo, PACKED_FIELDS};
use psp3::model::{CellStatus, MAX_CELLS};

fn described() -> DescribeResult {
    let req: Request = serde_json::from_str(r#"{"task": {"describe": {}}}"#).unwrap();
    match psp3::api::run(&req) {
        Ok(Response::Describe(d)) => *d,
        other => panic!("describe answered {other:?}"),
    }
}

#[test]
fn every_status_code_round_trips() {
    let d = described();
    assert_eq!(d.statuses.len(), CellStatus::ALL.len());
    for (k, s) in d.statuses.iter().enumerate() {
        assert_eq!(usize::from(s.code), k, "statuses are in code order");
        let status = CellStatus::ALL[k];
        assert_eq!((s.name.as_str(), s.meaning.as_str()), (status.name(), status.meaning()));
    }
    // Codes 0 and 1 carry metrics, the rest do not (MODEL §9).
    assert_eq!(
        d.statuses.iter().map(|s| s.reachable).collect::<Vec<_>>(),
        [true, true, false, false, false, false, false]
    );
}

#[test]
fn the_fields_are_the_packed_fields_in_order() {
    let d = described();
    let names: Vec<&str> = d.fields.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, PACKED_FIELDS);
    // The key and index spell the field back (the budget's: a path
    // into `budgetCells` and the component's index).
    for f in d.fields.iter().filter(|f| !f.key.starts_with("budgetCells.")) {
        assert_eq!(format!("{}{}", f.key, f.index.map(|k| k.to_string()).unwrap_or_default()), f.name);
    }
    let budget: Vec<_> = d.fields.iter().filter(|f| f.key.starts_with("budgetCells.")).collect();
    assert_eq!(budget.len(), 20);
    assert_eq!(
        (budget[4].key.as_str(), budget[4].index, budget[4].unit),
        ("budgetCells.worst", Some(4), FieldUnit::Component)
    );
    assert_eq!((budget[13].key.as_str(), budget[13].index), ("budgetCells.dominant", Some(1)));
    assert_eq!((budget[19].key.as_str(), budget[19].index), ("budgetCells.scale", Some(1)));
    let unit = |name: &str| d.fields.iter().find(|f| f.name == name).unwrap().unit;
    assert_eq!(unit("directMax2"), FieldUnit::Input);
    assert_eq!(unit("inverseMax0"), FieldUnit::Actuator);
    assert_eq!(unit("det"), FieldUnit::ModeDet);
    // Only s* is a scale of the weighted box s·w (MODEL §11).
    let weighted: Vec<&str> = d.fields.iter().filter(|f| f.weighted).map(|f| f.name.as_str()).collect();
    assert_eq!(weighted, ["guaranteed"]);
}

#[test]
fn the_field_keys_are_keys_of_the_sweep_response() {
    let req: Request = serde_json::from_str(
        r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2, "poseSpec": {"z": 1e-5},
            "u": {"min": -0.1, "max": 0.1, "count": 3}, "v": {"min": -0.1, "max": 0.1, "count": 3},
            "budget": {"tolerances": [{"name": "actuator", "tolerance": 1e-5}, {"name": "basePoint.radial", "tolerance": 1e-5}],
                       "free": ["basePoint.radial"]}}}}"#,
    )
    .unwrap();
    let json = serde_json::to_value(psp3::api::run(&req).unwrap()).unwrap();
    for f in described().fields {
        let v = f.key.split('.').fold(&json["sweep"], |v, k| &v[k]);
        let cells = match f.index {
            Some(k) => &v[k],
            None => v,
        };
        assert_eq!(cells.as_array().map(Vec::len), Some(9), "sweep.{}[{:?}]", f.key, f.index);
    }
}

#[test]
fn limits_defaults_and_units() {
    let d = described();
    assert_eq!(d.limits.max_grid, 1000);
    assert_eq!(d.limits.max_cells, MAX_CELLS);
    assert_eq!(d.defaults.actuator_tolerance, 1e-3, "the paper's δq = 1 mm");
    // 20 modes; the fixed input is z wherever z is one.
    assert_eq!(d.defaults.sweep_fixed_index.len(), 20);
    for m in &d.defaults.sweep_fixed_index {
        assert_eq!(m.fixed_index, m.mode.iter().position(|v| v == "z"), "{:?}", m.mode);
    }
    // 1 rad = 57.2958°, 1 m = 1000 mm.
    assert!((d.units.angle.factor - 57.295_779_513).abs() < 1e-8);
    assert_eq!(d.units.length.factor, 1000.0);
    let choices = |u: &UnitInfo| u.choices.iter().map(|c| c.shown.clone()).collect::<Vec<_>>();
    assert_eq!(choices(&d.units.length), ["mm", "µm"]);
    assert_eq!(choices(&d.units.angle), ["°", "′", "″", "mrad"]);
    assert_eq!((d.units.angle.shown.as_str(), d.specification.units.angle.shown.as_str()), ("°", "″"));
    // 1″ = 1°/3600.
    assert!((d.units.angle.choices[2].factor / d.units.angle.factor - 3600.0).abs() < 1e-9);
    let kinds: Vec<&str> = d.variables.iter().map(|v| v.kind.as_str()).collect();
    assert_eq!(kinds, ["length", "length", "length", "angle", "angle", "angle"]);
    assert_eq!(d.variables[3].symbol, "α");
    assert_eq!(d.variables[0].symbol, "x");
}

#[test]
fn the_default_map_of_every_mode_is_a_valid_sweep() {
    // What the page starts a map with: each swept variable's mapRange and
    // mapCount values per axis; the core must accept it for every feasible
    // mode with z fixed.
    let d = described();
    let range = |name: &str| d.variables.iter().find(|v| v.name == name).unwrap().map_range;
    assert_eq!(range("z"), [0.05, 0.35]);
    assert_eq!(range("beta"), [-40f64.to_radians(), 40f64.to_radians()]);
    assert!(d.defaults.map_count >= 2 && d.defaults.map_count <= d.limits.max_grid);
    for mode in [["x", "y", "z"], ["z", "alpha", "beta"], ["x", "z", "beta"]] {
        let swept: Vec<&str> = mode.iter().copied().filter(|&v| v != "z").collect();
        let axis = |v: &str| {
            let [min, max] = range(v);
            serde_json::json!({"min": min, "max": max, "count": d.defaults.map_count})
        };
        let req = serde_json::json!({"task": {"sweep": {"mode": mode, "fixedValue": 0.2,
            "u": axis(swept[0]), "v": axis(swept[1]), "refineExtremes": false}}});
        let out = psp3::run_json(&req.to_string());
        assert!(out.is_ok(), "{mode:?}: {:?}", out.err());
    }
}

#[test]
fn the_default_trajectories_around_the_home_pose_are_solved() {
    // What the page starts a trajectory with: a helix of pathRadius along
    // the first two inputs and pathPitch along the third, around the home
    // pose, in Zαβ and XYZ; every sample must be solved (no failure).
    let d = described();
    let var = |name: &str| d.variables.iter().find(|v| v.name == name).unwrap().clone();
    assert!(var("x").path_radius > 0.0 && var("alpha").path_pitch > 0.0);
    for (mode, centre, axes) in
        [(["z", "alpha", "beta"], [0.2, 0.0, 0.0], [1, 2]), (["x", "y", "z"], [0.0, 0.0, 0.2], [0, 1])]
    {
        let third = mode[3 - axes[0] - axes[1]];
        let req = serde_json::json!({"task": {"trajectory": {"mode": mode, "samples": 21,
            "path": {"helix": {"center": centre, "radius": var(mode[axes[0]]).path_radius, "axes": axes,
                               "pitch": var(third).path_pitch}}}}});
        let out: serde_json::Value = serde_json::from_str(&psp3::run_json(&req.to_string()).unwrap()).unwrap();
        let failures = out["trajectory"]["failures"].as_array().expect("failures");
        assert_eq!(failures.len(), 21, "{mode:?}");
        assert!(failures.iter().all(|f| f.is_null()), "{mode:?}: {failures:?}");
    }
}
