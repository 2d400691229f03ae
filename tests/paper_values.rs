//! The paper's published numbers (MODEL.md §10, Tables 3–8 and the
//! workspace-wide maximax/minimax), read from `tests/data/paper_tables.json`
//! (decoded from the paper's text; see `paper_tables.md`) and compared
//! through the public JSON api, each with its own printed value and a band
//! that says where the paper's number can lie.
//!
//! The band of a table cell is built from what the paper printed, not sized
//! to pass:
//!
//! - the value is rounded to its last printed digit: ±½ unit of that digit
//!   (`ulpSi`), or, for the cells listed in [`TRUNCATED`], cut off after
//!   it: 0 to 1 unit above the printed value;
//! - the paper's point is the printed point only to the precision its
//!   coordinates are printed at (see [`INPUT_HALF_UNIT`]), so the band
//!   widens by how much each value moves when each input moves by that
//!   much (computed here, one input at a time, through the same api);
//! - where the paper disagrees with the model beyond that, the offset is
//!   asserted explicitly ([`KNOWN_OFFSETS`]), with its size and source.

use serde_json::{json, Value};

fn tables() -> Value {
    serde_json::from_str(include_str!("data/paper_tables.json")).expect("paper_tables.json parses")
}

fn run(request: Value) -> Value {
    let out = psp3::run_json(&request.to_string()).unwrap_or_else(|e| panic!("{request}: {e}"));
    serde_json::from_str(&out).unwrap()
}

fn analysis(mode: &str, h: f64, inputs: &[f64; 3], dq: f64, dx: f64) -> Value {
    let mode = if mode == "xyz" { json!(["x", "y", "z"]) } else { json!(["z", "alpha", "beta"]) };
    let r = run(json!({
        "geometry": {"h": h},
        "task": {"analysis": {"mode": mode, "inputs": inputs, "actuatorTolerance": [dq, dq, dq], "poseTolerance": [dx, dx, dx]}}
    }));
    r["analysis"].clone()
}

#[test]
fn home_jacobian_of_eq_47() {
    // MODEL.md §10: JDJM at x = y = 0, z = 0.2 m, h = 0, printed there to
    // 4 decimals: ±½ unit of the 4th decimal.
    let want = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.3333, 0.3333, 0.3333],
        [0.0, 3.1898, -3.1898],
        [-3.6832, 1.8416, 1.8416],
        [0.0, 0.0, 0.0],
    ];
    let a = analysis("zab", 0.0, &[0.2, 0.0, 0.0], 1e-3, 1e-5);
    let jdjm = &a["jacobians"]["jdjm"];
    for (r, row) in want.iter().enumerate() {
        for (c, w) in row.iter().enumerate() {
            let v = jdjm[r][c].as_f64().unwrap();
            assert!((v - w).abs() <= 5e-5, "JDJM[{r}][{c}] = {v}, MODEL.md {w}");
        }
    }
    // det of the Zαβ mode matrix, 11.75 (Table 5/8 row 1, 2 decimals), and
    // |det JFIJM| = 0.040 (MODEL.md §10, 3 decimals): ±½ unit each.
    assert!((a["singularity"]["detMode"].as_f64().unwrap() - 11.75).abs() <= 5e-3);
    assert!((a["singularity"]["detJfijm"].as_f64().unwrap().abs() - 0.040).abs() <= 5e-4);
}

/// Cells (row id, column) that the paper cuts off after the last printed
/// digit instead of rounding (paper_tables.md §1 "Tolerance" and §6
/// "Rounding": 4.1596 → 4.15, 0.36553° → 0.365, 3.0855 → 3.085, 7.5756 →
/// 7.57, 11.553 printed 11.55 in row 6 but 11.5 in its mirror row 8, and
/// 1.3555 printed 1.36 as q2 but 1.355 as q3 of Table 8 row 2, §3).
const TRUNCATED: &[(&str, &str)] = &[
    ("t3-r2", "maxX"),
    ("t5-r1", "maxAlpha"),
    ("t5-r1", "volume"),
    ("t5-r2", "maxBeta"),
    ("t5-r2", "angleNorm"),
    ("t6-r4", "maxQ3"),
    ("t6-r6", "maxQ2"),
    ("t7-r8", "maxQ3"),
    ("t8-r2", "maxQ3"),
];

/// Cells where the paper's printed value is off the model by more than its
/// printed precision: (row id, column, printed − model in SI, half-width of
/// that offset's own uncertainty, why).
const KNOWN_OFFSETS: &[(&str, &str, f64, f64, &str)] = &[
    (
        "t4-r2-F",
        "maxX",
        0.0043e-4,
        0.00005e-4,
        "paper_tables.md §6: Table 4 prints 5.678e-4 m for F's max x, the model (an independent reproduction) gives \
         5.6737e-4 at the printed F, which reproduces Table 7's F to 5 digits",
    ),
    ("t4-r2-F", "xyNorm", 0.0043e-4, 0.00005e-4, "as maxX: on the x axis the xy error segment is along x"),
];

/// Half a unit of the precision the tables print their coordinates at:
/// x, y to 4 decimals of a metre (the 120° images of the axis points, e.g.
/// (0.0214, 0.0370), are rounded there), α, β to 2 decimals of a degree
/// (±17.41°, 30.15°). A coordinate printed as 0 is exact (the x axis, the
/// home pose) and so is z = 0.2 m, the plane all tables are in.
const INPUT_HALF_UNIT: [f64; 2] = [0.5e-4, 0.005 * std::f64::consts::PI / 180.0];

/// Rows whose inputs are known to another precision than the rule above
/// says: (row id, half-width per input). F lies 7e-6 m from det = 0 and
/// its values change by 1/(x − x₀): the printed x = −0.0645 reproduces
/// Table 7's 15960 to 5 digits, so it is the paper's point, exactly
/// (paper_tables.md §3 Table 7 F). Table 7 row 7 prints x = −0.0427 where
/// Table 4 prints the same point as −0.0428 (the exact 120° image of
/// (0.0214, 0.0370) is −0.04274, paper_tables.md §6): its x is known only
/// to within both printings, ±1e-4 m about −0.0427.
const INPUT_OVERRIDES: &[(&str, [f64; 3])] =
    &[("t4-r2-F", [0.0, 0.0, 0.0]), ("t7-r2-F", [0.0, 0.0, 0.0]), ("t7-r7", [1e-4, 0.0, 0.0])];

/// Our value of column `name` in an analysis `a`, or `None` for a column
/// this test does not know.
fn column(a: &Value, mode: &str, direct: bool, name: &str) -> Option<f64> {
    let d = &a["sensitivity"]["direct"];
    let inv = &a["sensitivity"]["inverse"];
    let v = match (name, direct) {
        ("absDet", _) => return a["singularity"]["detMode"].as_f64().map(f64::abs),
        ("maxZ", true) if mode == "zab" => &d["maxError"][0],
        ("maxX", true) => &d["maxError"][0],
        ("maxY", true) => &d["maxError"][1],
        ("maxZ", true) => &d["maxError"][2],
        ("maxAlpha", true) => &d["maxError"][1],
        ("maxBeta", true) => &d["maxError"][2],
        ("xyNorm", true) | ("angleNorm", true) => &d["planarNorm"],
        ("volume", true) => &d["volume"],
        ("maxQ1", false) => &inv["maxActuatorError"][0],
        ("maxQ2", false) => &inv["maxActuatorError"][1],
        ("maxQ3", false) | ("maxQ3Corrected", false) => &inv["maxActuatorError"][2],
        ("volume", false) => &inv["volume"],
        _ => return None,
    };
    v.as_f64()
}

/// Half-widths by which the paper's point may differ from the printed
/// inputs of row `id` ([`INPUT_HALF_UNIT`], [`INPUT_OVERRIDES`]).
fn input_half_widths(id: &str, mode: &str, inputs: &[f64; 3]) -> [f64; 3] {
    if let Some((_, half)) = INPUT_OVERRIDES.iter().find(|(r, _)| *r == id) {
        return *half;
    }
    // Which of INPUT_HALF_UNIT applies to each input; None for z = 0.2 m.
    let unit = if mode == "xyz" { [Some(0), Some(0), None] } else { [None, Some(1), Some(1)] };
    [0, 1, 2].map(|i| match unit[i] {
        Some(k) if inputs[i] != 0.0 => INPUT_HALF_UNIT[k],
        _ => 0.0,
    })
}

/// One printed row against the model; returns the number of cells checked.
fn check_row(table: &Value, row: &Value) -> usize {
    let mode = table["mode"].as_str().unwrap();
    let h = table["h"].as_f64().unwrap();
    let direct = table["kind"] == "direct";
    let dq = table["actuatorTolerance"].as_f64().unwrap_or(1e-3);
    let dx = table["poseTolerance"][0].as_f64().unwrap_or(1e-5);
    let id = row["id"].as_str().unwrap();
    let inputs: Vec<f64> = row["inputs"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let inputs: [f64; 3] = inputs.try_into().unwrap();
    let a = analysis(mode, h, &inputs, dq, dx);

    // The analyses at each input moved down and up by its half-width.
    let half = input_half_widths(id, mode, &inputs);
    let moved: Vec<[Value; 2]> = (0..3)
        .filter(|&i| half[i] > 0.0)
        .map(|i| {
            [-1.0, 1.0].map(|sign| {
                let mut p = inputs;
                p[i] += sign * half[i];
                analysis(mode, h, &p, dq, dx)
            })
        })
        .collect();

    let mut checked = 0;
    for (name, cell) in row["values"].as_object().unwrap() {
        if cell["usable"] != true {
            continue;
        }
        let what = format!("{id} {name}");
        let inv = &a["sensitivity"]["inverse"];
        if cell["infinite"] == true {
            assert_eq!(inv["bounded"], false, "{what}: the paper prints infinity");
            assert!(inv["maxActuatorError"].is_null() && inv["volume"].is_null(), "{what}");
            checked += 1;
            continue;
        }
        let value = |a: &Value| column(a, mode, direct, name).unwrap_or_else(|| panic!("{what}: no value"));
        let ours = value(&a);
        let printed = cell["si"].as_f64().unwrap();
        let ulp = cell["ulpSi"].as_f64().unwrap();
        // Per input the larger move of its two directions, summed: a
        // first-order bound over the box of possible inputs.
        let spread: f64 =
            moved.iter().map(|pair| pair.iter().map(|b| (value(b) - ours).abs()).fold(0.0, f64::max)).sum();
        // Rounding noise of our own arithmetic.
        let noise = 1e-12 * printed.abs();
        let (lo, hi) = if name == "maxZ" && direct {
            // Exact: a common actuator shift is a pure z translation, so
            // the z row of the Jacobian sums to 1, and it is non-negative
            // here, so max z = δq (the text says so, l.811: 1e-3 m "the
            // same for all points in the workspace").
            (dq - noise, dq + noise)
        } else if let Some((.., offset, width, why)) =
            KNOWN_OFFSETS.iter().find(|(r, c, ..)| *r == id && *c == name.as_str())
        {
            // printed = model + offset, the offset known to ±width.
            eprintln!("{what}: known offset of the paper: {why}");
            let model = printed - offset;
            (model - width - spread - noise, model + width + spread + noise)
        } else if TRUNCATED.contains(&(id, name.as_str())) {
            (printed - spread - noise, printed + ulp + spread + noise)
        } else {
            (printed - 0.5 * ulp - spread - noise, printed + 0.5 * ulp + spread + noise)
        };
        assert!(
            (lo..=hi).contains(&ours),
            "{what}: ours {ours:.6e}, paper {printed:.6e} ({:+.2} units of its last digit), band {lo:.6e}..{hi:.6e} \
             (inputs move it by {:.2} units)",
            (ours - printed) / ulp,
            spread / ulp
        );
        checked += 1;
    }
    checked
}

#[test]
fn tables_3_to_8_at_printed_precision() {
    let t = tables();
    let mut cells = 0;
    let mut rows = 0;
    for table in t["tables"].as_array().unwrap() {
        for row in table["rows"].as_array().unwrap() {
            if row["usable"] == true {
                cells += check_row(table, row);
                rows += 1;
            }
        }
    }
    // Guard against the data file silently losing rows.
    assert!(rows >= 35 && cells >= 170, "only {rows} rows / {cells} cells checked");
}

/// The workspace-wide values against their printed cells: (extreme, cell,
/// the known offset (model − printed) / printed, the half-width of the
/// band about printed · (1 + offset), as a fraction). The model's values are those of an independent
/// reproduction (paper_tables.md, "Workspace-wide values"): maximax X
/// 5.393e-4 and Y 5.583e-4 m at interior points, 0.43 % and 1.14 % above
/// the printed 5.37 and 5.52 (the paper's grid was presumably coarser);
/// minimax q1 3.055e-5 m on the stroke boundary (which the paper does not
/// state; MODEL.md §9 infers [0, 0.4] m), 0.16 % below the printed 0.306;
/// q2 and q3 3.146e-5 m at an interior minimum, 2.8 % above the same
/// printed 0.306 (the pose box is not invariant under the 120° rotation, so
/// the paper's one value for all three is q1's). Widths: both the
/// reproduction and this sweep are grid searches. An interior maximum or a
/// bisected boundary point is found to a few 0.01 % (a 0.1 mm search about
/// this sweep's maximax moves X by 0.009 %, Y by 0.007 %, q1 by 0.00 %),
/// and the reproduction's 4 digits are ±0.01 %: ±0.1 %. The q2/q3 minimum
/// sits on a kink of a maximum over the box's vertices, where a grid value
/// misses it by its slope times half a cell: the 0.1 mm search finds it
/// 0.21 % below this 2 mm grid's value: ±0.3 %.
const WORKSPACE_OFFSETS: [(&str, &str, f64, f64); 5] = [
    ("maximax", "maxX", 0.0043, 0.001),
    ("maximax", "maxY", 0.0114, 0.001),
    ("minimax", "maxQ1", -0.0016, 0.001),
    ("minimax", "maxQ2", 0.0281, 0.003),
    ("minimax", "maxQ3", 0.0281, 0.003),
];

#[test]
fn workspace_maximax_and_minimax_xyz_h0() {
    // Fig. 10 and §8.2: XYZ, h = 0, z = 0.2 m, δq = 1 mm, δX = 1e-5 m, with
    // the stroke [0, 0.4] m inferred in MODEL.md §9.
    let r = run(json!({"task": {"sweep": {
        "mode": ["x", "y", "z"], "fixedValue": 0.2,
        "u": {"min": -0.07, "max": 0.07, "count": 71}, "v": {"min": -0.07, "max": 0.07, "count": 71}
    }}}));
    let s = &r["sweep"];
    let t = tables();
    let ws = t["workspace"].as_array().unwrap();
    let printed = |quantity: &str, name: &str| {
        let w = ws.iter().find(|w| w["id"] == format!("ws-xyz-h0-{quantity}")).unwrap();
        w["values"][name]["si"].as_f64().unwrap()
    };
    let ours = |quantity: &str, name: &str| {
        let k = ["maxX", "maxY", "maxZ", "maxQ1", "maxQ2", "maxQ3"].iter().position(|n| *n == name).unwrap() % 3;
        s[quantity][k]["value"].as_f64().unwrap()
    };
    for (quantity, name, offset, width) in WORKSPACE_OFFSETS {
        let (want, got) = (printed(quantity, name), ours(quantity, name));
        let model = want * (1.0 + offset);
        assert!(
            (got / model - 1.0).abs() <= width,
            "{quantity} {name}: ours {got:.5e}, paper {want:.4e}, expected {model:.5e} ± {:.1} %",
            width * 100.0
        );
    }
    // max z is δq exactly everywhere (see `check_row`; the text, l.811).
    let z = ours("maximax", "maxZ");
    assert!((z - printed("maximax", "maxZ")).abs() <= 1e-15, "maximax z = {z}");
}
