//! The categorical heatmap (e.g. the dominant error source per cell),
//! rendered to an RGB bitmap and to SVG from a hand-built sweep whose
//! picture is known in advance: each reachable cell in its category's
//! colour, unreachable, singular and value-less cells in their own, the
//! legend naming exactly the categories that occur, and no colour bar.

use plotters::prelude::*;
use psp3::{
    draw_categorical_heatmap, draw_heatmap, CategoricalField, CategoricalOptions, HeatmapData, HeatmapField,
    HeatmapOptions, Marks, PlotBackend, PlotError, PlotFrame, CATEGORY_RGB, NO_VALUE_RGB, POSE_RGB, SINGULAR_RGB,
    UNREACHABLE_RGB,
};

const W: u32 = 640;
const H: u32 = 480;

/// A 4 × 3 sweep over (x, y) at z = 0.2 m: u = −15, −5, 5, 15 mm, v = −10,
/// 0, 10 mm; det = 1 everywhere (no det = 0 contour). Cell (3, 2) is
/// unreachable (status 3), cell (0, 2) an IKS (status 1).
fn sweep() -> HeatmapData {
    let mut status = vec![0_u8; 12];
    status[2 * 4 + 3] = 3;
    status[2 * 4] = 1;
    serde_json::from_value(serde_json::json!({
        "mode": ["x", "y", "z"], "fixedIndex": 2, "fixedValue": 0.2, "axisNames": ["x", "y"],
        "u": {"min": -0.015, "max": 0.015, "count": 4}, "v": {"min": -0.01, "max": 0.01, "count": 3},
        "status": status, "det": vec![1.0; 12],
        "maximax": [null, null, null], "maximaxPlanarNorm": null, "minimax": [null, null, null]
    }))
    .unwrap()
}

const NAMES: [&str; 4] = ["actuators", "base point, tangential", "tool offset, x", "branch direction, tilt"];

/// The expected category of cell (iu, iv): the two left columns 0, the two
/// right 1, cell (1, 1) 2; category 3 never occurs. Cell (2, 0) has no
/// value; the unreachable cell has a value (which must not show).
fn category(iu: usize, iv: usize) -> Option<usize> {
    match (iu, iv) {
        (2, 0) => None,
        (1, 1) => Some(2),
        (0 | 1, _) => Some(0),
        _ => Some(1),
    }
}

fn field() -> CategoricalField {
    let values: Vec<Option<f64>> = (0..12).map(|i| category(i % 4, i / 4).map(|k| k as f64)).collect();
    serde_json::from_value(serde_json::json!({"title": "dominant error source", "names": NAMES, "values": values}))
        .unwrap()
}

fn bitmap(sweep: &HeatmapData, field: &CategoricalField, options: &CategoricalOptions) -> (Vec<u8>, PlotFrame) {
    let mut buf = vec![0_u8; (W * H * 3) as usize];
    let frame = {
        let root = PlotBackend::without_text(BitMapBackend::with_buffer(&mut buf, (W, H))).into_drawing_area();
        let frame = draw_categorical_heatmap(&root, sweep, field, options).unwrap();
        root.present().unwrap();
        frame
    };
    (buf, frame)
}

fn svg(sweep: &HeatmapData, field: &CategoricalField) -> Result<String, PlotError> {
    let mut s = String::new();
    {
        let root = PlotBackend::vector(SVGBackend::with_string(&mut s, (W, H))).into_drawing_area();
        draw_categorical_heatmap(&root, sweep, field, &CategoricalOptions::default())?;
        root.present().unwrap();
    }
    Ok(s)
}

fn pixel(buf: &[u8], (x, y): (i32, i32)) -> [u8; 3] {
    let o = 3 * (y as usize * W as usize + x as usize);
    [buf[o], buf[o + 1], buf[o + 2]]
}

/// The pixel at the centre of cell (iu, iv), by the frame's map from
/// (u, v) to pixels, checked against its cell rule.
fn centre_of(frame: &PlotFrame, iu: usize, iv: usize) -> (i32, i32) {
    let u = frame.u.min + iu as f64 * (frame.u.max - frame.u.min) / (frame.u.count - 1) as f64;
    let v = frame.v.min + iv as f64 * (frame.v.max - frame.v.min) / (frame.v.count - 1) as f64;
    let (px, py) = frame.pixel_of(u, v);
    let c = (px.round() as i32, py.round() as i32);
    assert_eq!(frame.cell_at(c.0.into(), c.1.into()), Some((iu, iv)));
    c
}

#[test]
fn cells_take_their_category_colour_and_statuses_win() {
    let (buf, frame) = bitmap(&sweep(), &field(), &CategoricalOptions::default());
    for iv in 0..3 {
        for iu in 0..4 {
            let want = match (iu, iv) {
                (3, 2) => UNREACHABLE_RGB,
                (0, 2) => SINGULAR_RGB,
                _ => category(iu, iv).map_or(NO_VALUE_RGB, |k| CATEGORY_RGB[k]),
            };
            assert_eq!(pixel(&buf, centre_of(&frame, iu, iv)), want, "cell ({iu}, {iv})");
        }
    }
    // No colour bar: the cells reach close to the right edge (a
    // continuous map keeps 120 px for its bar).
    assert!(frame.right > W as i32 - 40, "right = {}", frame.right);
    assert_eq!(
        (frame.value_factor, frame.value_unit.as_str(), frame.value_label.as_str()),
        (1.0, "", "dominant error source")
    );
}

#[test]
fn the_legend_names_the_categories_that_occur() {
    let s = svg(&sweep(), &field()).unwrap();
    for text in [
        "actuators",
        "base point, tangential",
        "tool offset, x",
        "unreachable",
        "no value",
        "IKS (det = 0)",
        "dominant error source (XYZ, z = 200 mm)",
    ] {
        assert!(s.contains(text), "missing {text:?}");
    }
    assert!(!s.contains("branch direction, tilt"), "a category that no reachable cell has is not in the legend");
    // Only the unreachable cell has category 3: still not in the legend.
    let mut f = field();
    f.values[2 * 4 + 3] = Some(3.0);
    assert!(!svg(&sweep(), &f).unwrap().contains("branch direction, tilt"));
    // A reachable cell with it: in the legend.
    f.values[0] = Some(3.0);
    assert!(svg(&sweep(), &f).unwrap().contains("branch direction, tilt"));
    // Legend swatches in the category colours.
    let hex = |c: [u8; 3]| format!("#{:02X}{:02X}{:02X}", c[0], c[1], c[2]);
    for (k, c) in CATEGORY_RGB.iter().enumerate().take(3) {
        assert!(s.contains(&format!("fill=\"{}\"", hex(*c))), "no swatch for category {k}");
    }
}

#[test]
fn pose_marker_and_bad_values() {
    let options = CategoricalOptions {
        marks: Marks { pose: Some([0.005, 0.0]), ..Marks::default() },
        ..CategoricalOptions::default()
    };
    let (buf, frame) = bitmap(&sweep(), &field(), &options);
    // The marker is an outline: the centre keeps the cell's colour, the
    // ring around it is POSE_RGB.
    let (x, y) = centre_of(&frame, 2, 1);
    assert_ne!(pixel(&buf, (x, y)), POSE_RGB);
    assert!((-8..=8).any(|d| pixel(&buf, (x + d, y - 6)) == POSE_RGB || pixel(&buf, (x + d, y + 6)) == POSE_RGB));
    // Not an index of a name, or the wrong number of cells: errors.
    for bad in [4.0, 0.5, -1.0] {
        let mut f = field();
        f.values[5] = Some(bad);
        assert!(matches!(svg(&sweep(), &f), Err(PlotError::Data(_))), "{bad}");
    }
    let mut short = field();
    short.values.pop();
    assert!(matches!(svg(&sweep(), &short), Err(PlotError::Data(_))));
    // Options parse from JSON and refuse typos.
    let o: CategoricalOptions =
        serde_json::from_str(r#"{"marks": {"pose": [0, 0], "contour": false}, "pixelRatio": 2}"#).unwrap();
    assert_eq!((o.marks.pose, o.marks.contour, o.pixel_ratio), (Some([0.0, 0.0]), false, 2.0));
    assert!(serde_json::from_str::<CategoricalOptions>(r#"{"mark": {}}"#).is_err());
}

#[test]
fn the_continuous_heatmap_keeps_its_layout() {
    // The shared layout still leaves the colour bar's room for a
    // continuous field: at least its narrowest, 56 px (strip, ticks'
    // gap, description), beyond the plot's 8 px margin.
    let (mut buf, sweep) = (vec![0_u8; (W * H * 3) as usize], sweep());
    let frame = {
        let root = PlotBackend::without_text(BitMapBackend::with_buffer(&mut buf, (W, H))).into_drawing_area();
        draw_heatmap(&root, &sweep, &HeatmapOptions::new(HeatmapField::Det)).unwrap()
    };
    assert!(frame.right < W as i32 - 64, "right = {}", frame.right);
    assert_eq!(frame.value_label, "det");
}

#[test]
fn a_real_sweep_draws_its_dominant_source_by_the_core_s_group_labels() {
    // XYZ at z = 200 mm, ±30 mm, every group at 10 µm / 10 µrad but the
    // tool's x at 50 µm, which then dominates δx wherever the actuators do
    // not.
    let describe: serde_json::Value =
        serde_json::from_str(&psp3::run_json(r#"{"task": {"describe": {}}}"#).unwrap()).unwrap();
    let groups = describe["describe"]["budget"]["groups"].as_array().unwrap().clone();
    let tolerances: Vec<serde_json::Value> = groups
        .iter()
        .map(|g| serde_json::json!({"name": g["name"], "tolerance": if g["name"] == "tool.x" { 5e-5 } else { 1e-5 }}))
        .collect();
    let axis = serde_json::json!({"min": -0.03, "max": 0.03, "count": 7});
    let request = serde_json::json!({"task": {"sweep": {"mode": ["x", "y", "z"], "fixedValue": 0.2, "u": axis, "v": axis,
        "budget": {"tolerances": tolerances}}}});
    let json: serde_json::Value = serde_json::from_str(&psp3::run_json(&request.to_string()).unwrap()).unwrap();
    let sweep: HeatmapData = serde_json::from_value(json["sweep"].clone()).unwrap();
    let dominant = json["sweep"]["budgetCells"]["dominant"][0].as_array().unwrap().clone();
    let status = json["sweep"]["status"].as_array().unwrap().clone();

    let mut buf = vec![0_u8; (W * H * 3) as usize];
    let frame = {
        let root = PlotBackend::without_text(BitMapBackend::with_buffer(&mut buf, (W, H))).into_drawing_area();
        draw_heatmap(&root, &sweep, &HeatmapOptions::new(HeatmapField::Dominant(0))).unwrap()
    };
    // The categories are the core's group labels, in the sweep's order.
    let names: Vec<String> =
        json["sweep"]["budget"]["groups"].as_array().unwrap().iter().map(|n| n.as_str().unwrap().to_owned()).collect();
    let label = |name: &str| groups.iter().find(|g| g["name"] == name).unwrap()["label"].as_str().unwrap().to_owned();
    assert_eq!(frame.categories, Some(names.iter().map(|n| label(n)).collect()));
    let mut seen = std::collections::BTreeSet::new();
    for iv in 0..7 {
        for iu in 0..7 {
            let i = iv * 7 + iu;
            if status[i] != 0 {
                continue;
            }
            let k = dominant[i].as_u64().expect("a dominant group in a reachable cell") as usize;
            seen.insert(k);
            assert_eq!(pixel(&buf, centre_of(&frame, iu, iv)), CATEGORY_RGB[k], "cell ({iu}, {iv})");
        }
    }
    assert!(
        seen.contains(&names.iter().position(|n| n == "tool.x").unwrap()),
        "tool.x dominates δx somewhere: {seen:?}"
    );
    // The legend names exactly the groups that occur.
    let mut s = String::new();
    {
        let root = PlotBackend::vector(SVGBackend::with_string(&mut s, (W, H))).into_drawing_area();
        draw_heatmap(&root, &sweep, &HeatmapOptions::new(HeatmapField::Dominant(0))).unwrap();
    }
    assert!(s.contains("Dominant error source of δx"));
    for (k, name) in names.iter().enumerate() {
        let shown =
            s.contains(&format!(">\n{}\n</text>", label(name))) || s.contains(&format!(">{}</text>", label(name)));
        assert_eq!(shown, seen.contains(&k), "legend entry of {name}");
    }
}
