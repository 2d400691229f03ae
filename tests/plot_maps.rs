//! Heatmaps that explain themselves (issue 12): a constant field drawn
//! flat and labelled, the robust colour range against percentiles worked
//! out by hand, log ticks at decades, the chosen display units on labels
//! and in the hit test, the pose marker over a singular cell, the hover's
//! status and reason, and a narrow canvas.

use std::collections::HashSet;

use plotters::prelude::*;
use psp3::api::{from_json, AxisInput, Extreme, SweepMeta, SweepResult};
use psp3::model::CellStatus;
use psp3::{
    draw_heatmap, DisplayUnits, HeatmapData, HeatmapField, HeatmapOptions, Marks, PlotBackend, PlotFrame, ValueRange,
    SINGULAR_RGB, UNREACHABLE_RGB,
};

const W: u32 = 640;
const H: u32 = 480;

/// A 4 × 3 sweep of `mode` with u, v in −1.5..1.5 (u) and −1..1 (v) times
/// `step`, every cell status 0 but those in `statuses`, det = 1 (no
/// contour), and `values` (SI) as directMax[0..3], planarNorm and
/// inverseMax[0].
fn sweep(mode: [&str; 3], step: f64, values: &[f64], statuses: &[(usize, u8)]) -> HeatmapData {
    let (nu, nv) = (4, 3);
    let n = nu * nv;
    assert_eq!(values.len(), n);
    let mut status = vec![0_u8; n];
    for &(i, s) in statuses {
        status[i] = s;
    }
    let grid: Vec<Option<f64>> = (0..n).map(|i| (status[i] <= 1).then_some(values[i])).collect();
    let u = AxisInput { min: -1.5 * step, max: 1.5 * step, count: nu };
    let v = AxisInput { min: -step, max: step, count: nv };
    let fixed = mode.iter().position(|m| *m == "z").unwrap_or(2);
    let axes: Vec<String> = (0..3).filter(|k| *k != fixed).map(|k| mode[k].to_owned()).collect();
    let result = SweepResult {
        meta: SweepMeta {
            robot: psp3::api::RobotEcho {
                a: 0.181,
                leg_angles: [0.0, 2.094, 4.189],
                branch_angles: [0.0, 2.094, 4.189],
                h: 0.05,
                stroke: [0.0, 0.4],
                branch_length: (0.0, None),
                max_tilt: None,
                deviations: Vec::new(),
            },
            mode: mode.map(str::to_owned),
            fixed_index: fixed,
            fixed_value: 0.25,
            axis_names: [axes[0].clone(), axes[1].clone()],
            planar_pair: [axes[0].clone(), axes[1].clone()],
            // The tests' modes are XYZ and Zαβ.
            planar_kind: Some(if mode[0] == "x" { "length" } else { "angle" }.to_owned()),
            det_unit: if mode[0] == "x" { "1" } else { "rad²/m²" }.to_owned(),
            u_values: (0..nu).map(|k| u.min + k as f64 * step).collect(),
            v_values: (0..nv).map(|k| v.min + k as f64 * step).collect(),
            u,
            v,
            maximax: [Some(Extreme { value: values[0], u: u.min, v: v.min, refined: None }), None, None],
            maximax_planar_norm: None,
            minimax: [None, None, None],
            reachable_count: n,
            singular_count: 0,
            coverage: psp3::api::CoverageOut { cells: n, reachable: n, fraction: 1.0, by_status: vec![n] },
            guarantee: None,
            first_order_checks: Vec::new(),
            budget: None,
        },
        det: vec![Some(1.0); n],
        direct_max: [grid.clone(), grid.clone(), grid.clone()],
        planar_norm: grid.clone(),
        direct_volume: vec![None; n],
        inverse_max: [grid.clone(), grid.clone(), grid.clone()],
        inverse_volume: vec![None; n],
        guaranteed: Vec::new(),
        budget_cells: None,
        status,
    };
    result.into()
}

fn bitmap(data: &HeatmapData, options: &HeatmapOptions) -> (Vec<u8>, PlotFrame) {
    let mut buf = vec![0_u8; (W * H * 3) as usize];
    let frame = {
        let root = PlotBackend::without_text(BitMapBackend::with_buffer(&mut buf, (W, H))).into_drawing_area();
        let frame = draw_heatmap(&root, data, options).unwrap();
        root.present().unwrap();
        frame
    };
    (buf, frame)
}

fn svg_sized(data: &HeatmapData, options: &HeatmapOptions, (w, h): (u32, u32)) -> (String, PlotFrame) {
    let mut s = String::new();
    let frame = {
        let root = PlotBackend::vector(SVGBackend::with_string(&mut s, (w, h))).into_drawing_area();
        let frame = draw_heatmap(&root, data, options).unwrap();
        root.present().unwrap();
        frame
    };
    (s, frame)
}

fn svg(data: &HeatmapData, options: &HeatmapOptions) -> (String, PlotFrame) {
    svg_sized(data, options, (W, H))
}

fn pixel(buf: &[u8], x: i32, y: i32) -> [u8; 3] {
    let o = 3 * (y as usize * W as usize + x as usize);
    [buf[o], buf[o + 1], buf[o + 2]]
}

/// The pixel at the centre of cell (iu, iv).
fn centre(frame: &PlotFrame, iu: usize, iv: usize) -> (i32, i32) {
    let at = |a: &AxisInput, i: usize| a.min + i as f64 * (a.max - a.min) / (a.count - 1) as f64;
    let (px, py) = frame.pixel_of(at(&frame.u, iu), at(&frame.v, iv));
    (px.round() as i32, py.round() as i32)
}

/// The texts of the SVG's `<text>` elements.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| Some(t.split_once('>')?.1.split_once("</text>")?.0.trim().to_owned()))
        .collect()
}

fn options(field: HeatmapField) -> HeatmapOptions {
    HeatmapOptions::new(field)
}

#[test]
fn a_constant_field_is_one_colour_and_says_so() {
    // δz = 1 mm everywhere (one cell off by a relative 1e-13: still equal).
    let mut values = vec![1e-3; 12];
    values[5] = 1e-3 * (1.0 + 1e-13);
    let data = sweep(["x", "y", "z"], 0.01, &values, &[]);
    let (buf, frame) = bitmap(&data, &options(HeatmapField::DirectMax(2)));
    assert!(frame.constant);
    let colours: HashSet<[u8; 3]> = (frame.top..=frame.bottom)
        .flat_map(|y| (frame.left..=frame.right).map(move |x| (x, y)))
        .map(|(x, y)| pixel(&buf, x, y))
        .collect();
    // One colour: no extreme marker (the sweep records a maximax), no noise.
    assert_eq!(colours.len(), 1, "{colours:?}");
    let (s, _) = svg(&data, &options(HeatmapField::DirectMax(2)));
    assert!(texts(&s).iter().any(|t| t == "constant: 1 mm"), "{:?}", texts(&s));
    assert!(!s.contains("maximax"), "a constant field has no extreme to mark");
    // One value differing by 1e-9 relative is not constant.
    values[5] = 1e-3 * (1.0 + 1e-9);
    let (_, frame) = bitmap(&sweep(["x", "y", "z"], 0.01, &values, &[]), &options(HeatmapField::DirectMax(2)));
    assert!(!frame.constant);
    let json = serde_json::to_value(&frame).unwrap();
    assert_eq!(json["constant"], false);
    assert_eq!(json["field"], "directMax2");
}

#[test]
fn the_robust_range_clips_at_the_percentiles() {
    // Values 0, 1, …, 10 mm and one of 100 mm. Sorted, n = 12: the 2nd
    // percentile is at h = 11 · 0.02 = 0.22, 0 + 0.22 · (1 − 0) = 0.22 mm;
    // the 98th at h = 10.78, 10 + 0.78 · (100 − 10) = 80.2 mm.
    let mm: Vec<f64> = (0..11).map(f64::from).chain([100.0]).collect();
    let data = sweep(["x", "y", "z"], 0.01, &mm.iter().map(|x| x * 1e-3).collect::<Vec<_>>(), &[]);
    let full =
        HeatmapOptions { marks: Marks { extreme: false, ..Marks::default() }, ..options(HeatmapField::DirectMax(0)) };
    let robust = HeatmapOptions { range: ValueRange::Robust, ..full };
    let (_, frame) = bitmap(&data, &full);
    let r = frame.colour_range.unwrap();
    assert!(r.min == 0.0 && (r.max - 100.0).abs() < 1e-9 && !r.clipped_low && !r.clipped_high, "{r:?}");
    let (buf, frame) = bitmap(&data, &robust);
    let r = frame.colour_range.unwrap();
    assert!((r.min - 0.22).abs() < 1e-9 && (r.max - 80.2).abs() < 1e-9, "{r:?}");
    assert!(r.clipped_low && r.clipped_high);
    // The 100 mm cell (index 11) has the top colour of viridis; 0 mm the
    // bottom; 10 mm (index 10) is below the top.
    let at = |i: usize| {
        let (x, y) = centre(&frame, i % 4, i / 4);
        pixel(&buf, x, y)
    };
    assert_eq!(at(11), [253, 231, 37]);
    assert_eq!(at(0), [68, 1, 84]);
    assert_ne!(at(10), at(11));
    let (s, _) = svg(&data, &robust);
    let t = texts(&s);
    assert!(t.iter().any(|x| x == "≤ 0.22") && t.iter().any(|x| x == "≥ 80.2"), "{t:?}");
    assert!(
        serde_json::from_str::<HeatmapOptions>(r#"{"field": "det", "range": "robust"}"#).unwrap().range
            == ValueRange::Robust
    );
    assert!(from_json::<HeatmapOptions>(r#"{"field": "det", "range": "clip"}"#).unwrap_err().path == "range");
}

#[test]
fn log_ticks_are_decades() {
    // 1e-6 … 1e-1 mm over the cells: decades on the bar.
    let values: Vec<f64> = (0..12).map(|k| 10_f64.powf(-9.0 + 5.0 * k as f64 / 11.0)).collect();
    let data = sweep(["x", "y", "z"], 0.01, &values, &[]);
    let o = HeatmapOptions { log_scale: true, ..options(HeatmapField::DirectMax(0)) };
    let (s, _) = svg(&data, &o);
    let t = texts(&s);
    for decade in ["10⁻⁶", "10⁻⁵", "10⁻⁴", "0.001", "0.01", "0.1"] {
        assert!(t.iter().any(|x| x == decade), "no tick {decade}: {t:?}");
    }
    assert!(t.iter().any(|x| x.starts_with("log scale: max |δx| [mm]")));
    // Two decades: 2· and 5· as well.
    let values: Vec<f64> = (0..12).map(|k| 10_f64.powf(-6.0 + 2.0 * k as f64 / 11.0)).collect();
    let (s, _) = svg(&sweep(["x", "y", "z"], 0.01, &values, &[]), &o);
    let t = texts(&s);
    for tick in ["0.001", "0.002", "0.005", "0.01", "0.02", "0.05", "0.1"] {
        assert!(t.iter().any(|x| x == tick), "no tick {tick}: {t:?}");
    }
}

#[test]
fn chosen_units_change_labels_and_the_hit_test_by_the_factor() {
    let values: Vec<f64> = (0..12).map(|k| 1e-4 * (1.0 + k as f64)).collect();
    let data = sweep(["x", "y", "z"], 0.01, &values, &[]);
    let mm = options(HeatmapField::DirectMax(0));
    let um = HeatmapOptions { units: DisplayUnits::named("µm", "°").unwrap(), ..mm };
    let (_, fmm) = bitmap(&data, &mm);
    let (_, fum) = bitmap(&data, &um);
    assert_eq!((fmm.value_unit.as_str(), fum.value_unit.as_str(), fum.u_unit.as_str()), ("mm", "µm", "µm"));
    let (x, y) = centre(&fum, 2, 1);
    let a = fmm.readout(&data, x.into(), y.into()).unwrap();
    let b = fum.readout(&data, x.into(), y.into()).unwrap();
    assert_eq!((a.index, b.index), (6, 6));
    // 0.7 mm = 700 µm: the factor 1e3 exactly (to rounding).
    assert!((a.value.unwrap() - 0.7).abs() < 1e-12 && (b.value.unwrap() / a.value.unwrap() - 1e3).abs() < 1e-9);
    assert!((b.u / a.u - 1e3).abs() < 1e-9);
    assert!(b.text.contains("max |δx| = 700 µm") && b.text.starts_with("x = 5000 µm"), "{}", b.text);
    let (s, _) = svg(&data, &um);
    let t = texts(&s);
    assert!(t.iter().any(|x| x == "x [µm]") && t.iter().any(|x| x == "max |δx| [µm]"), "{t:?}");
    // det of XYZ is a plain number: `1` labels its bar, not its value.
    let mut plain = data.clone();
    plain.det = (0..12).map(|_| Some(0.25)).collect();
    let (_, f) = bitmap(&plain, &options(HeatmapField::Det));
    assert_eq!(f.value_unit, "1");
    let text = f.readout(&plain, x.into(), y.into()).unwrap().text;
    assert!(text.contains("det = 0.25") && !text.contains("0.25 1"), "{text}");

    // Angles: α, β in arc-seconds; the hover says ″ (and ° by default,
    // never "deg").
    let data = sweep(["z", "alpha", "beta"], 1e-3, &values, &[]);
    let sec = HeatmapOptions { units: DisplayUnits::named("mm", "″").unwrap(), ..mm };
    let (_, f) = bitmap(&data, &sec);
    assert_eq!(f.u_unit, "″");
    assert!((f.u_factor - 648_000.0 / std::f64::consts::PI).abs() < 1e-9);
    let (x, y) = centre(&f, 0, 0);
    assert!(f.readout(&data, x.into(), y.into()).unwrap().text.contains("″"));
    let (_, f) = bitmap(&data, &mm);
    let text = f.readout(&data, x.into(), y.into()).unwrap().text;
    assert!(text.contains("α = ") && text.contains(" °") && !text.contains("deg"), "{text}");
    // det of Zαβ: rad²/m², stated on the bar (det = 1 everywhere: the bar
    // says the constant).
    let (s, f) = svg(&data, &options(HeatmapField::Det));
    assert_eq!(f.value_unit, "rad²/m²");
    assert!(texts(&s).iter().any(|t| t == "constant: 1 rad²/m²"), "{:?}", texts(&s));
    let mut data = data;
    data.det = (0..12).map(|k| Some(k as f64 - 5.5)).collect();
    let (s, _) = svg(&data, &options(HeatmapField::Det));
    assert!(texts(&s).iter().any(|t| t == "det [rad²/m²]"), "{:?}", texts(&s));
    // The axis ticks say 0, not the residue of their steps.
    assert!(texts(&s).iter().all(|t| !t.contains("e-1")), "{:?}", texts(&s));
}

#[test]
fn an_unknown_unit_is_an_error_naming_the_field() {
    for (json, path, name) in [
        (r#"{"field": "det", "units": {"angle": "deg"}}"#, "units.angle", "deg"),
        (r#"{"field": "det", "units": {"length": "um"}}"#, "units.length", "um"),
    ] {
        let e = from_json::<HeatmapOptions>(json).unwrap_err();
        assert_eq!(e.path, path);
        assert!(e.message.contains(&format!("{name:?}")) && e.message.contains("expected one of"), "{}", e.message);
    }
    let e = from_json::<psp3::HistogramOptions>(r#"{"component": "x", "units": {"angle": "grad"}}"#).unwrap_err();
    assert_eq!(e.path, "units.angle");
    let ok: HeatmapOptions = from_json(r#"{"field": "det", "units": {"length": "µm", "angle": "′"}}"#).unwrap();
    assert_eq!(ok.units, DisplayUnits::named("µm", "′").unwrap());
}

#[test]
fn a_singular_cell_under_the_pose_marker_shows_its_colour() {
    let values = vec![1e-3; 12];
    let mut values = values;
    values[0] = 2e-3;
    // Cell 6 (iu = 2, iv = 1) is singular, cell 1 unreachable.
    let data = sweep(["x", "y", "z"], 0.01, &values, &[(6, 1), (1, 3)]);
    let at = [data.u.min + 2.0 * 0.01, data.v.min + 0.01];
    let o =
        HeatmapOptions { marks: Marks { pose: Some(at), ..Marks::default() }, ..options(HeatmapField::DirectMax(0)) };
    let (buf, frame) = bitmap(&data, &o);
    let (x, y) = centre(&frame, 2, 1);
    for (dx, dy) in [(0, 0), (2, 2), (-2, 2), (2, -2), (-2, -2)] {
        assert_eq!(pixel(&buf, x + dx, y + dy), SINGULAR_RGB, "({dx}, {dy})");
    }
    // The hover names the status and its meaning, from the core.
    let r = frame.readout(&data, x.into(), y.into()).unwrap();
    assert_eq!((r.status, r.reachable), (Some(1), Some(true)));
    assert_eq!(r.reason.as_deref(), Some(CellStatus::ALL[1].meaning()));
    let (x, y) = centre(&frame, 1, 0);
    assert_eq!(pixel(&buf, x, y), UNREACHABLE_RGB);
    let r = frame.readout(&data, x.into(), y.into()).unwrap();
    assert_eq!((r.status, r.value, r.status_name.as_deref()), (Some(3), None, Some(CellStatus::ALL[3].name())));
    assert!(r.text.ends_with(CellStatus::ALL[3].meaning()), "{}", r.text);
    let (s, _) = svg(&data, &o);
    let t = texts(&s);
    assert!(t.iter().any(|x| x == "unreachable") && t.iter().any(|x| x == "IKS (det = 0)"), "{t:?}");
}

/// A measurer like a browser's sans-serif: 0.6 em a character (wider than
/// the 0.55 em of an average sans-serif text, so what fits here fits
/// there), 1.2 em high.
fn sans(text: &str, font: &str) -> Option<(u32, u32)> {
    let px: f64 = font.split("px").next()?.rsplit(' ').next()?.parse().ok()?;
    Some(((0.6 * px * text.chars().count() as f64).ceil() as u32, (1.2 * px).ceil() as u32))
}

/// (left, right, y, text) of every unrotated `<text>`: its extent by
/// [`sans`] and its `text-anchor`.
fn extents(svg: &str) -> Vec<(f64, f64, f64, String)> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let (attrs, rest) = t.split_once('>')?;
            if attrs.contains("rotate") {
                return None;
            }
            let attr = |k: &str| attrs.split(&format!(" {k}=\"")).nth(1)?.split('"').next();
            let (x, y): (f64, f64) = (attr("x")?.parse().ok()?, attr("y")?.parse().ok()?);
            let size = attr("font-size")?.trim_end_matches("px");
            let text = rest.split_once("</text>")?.0.trim().to_owned();
            let w = f64::from(sans(&text, &format!("normal {size}px sans-serif"))?.0);
            let left = match attr("text-anchor") {
                Some("middle") => x - w / 2.0,
                Some("end") => x - w,
                _ => x,
            };
            Some((left, left + w, y, text))
        })
        .collect()
}

#[test]
fn a_narrow_canvas_wraps_the_title_and_thins_the_ticks() {
    let values: Vec<f64> = (0..12).map(|k| 1e-4 * (1.0 + k as f64)).collect();
    let data = sweep(["x", "y", "z"], 0.01, &values, &[]);
    let o = options(HeatmapField::InverseMax(0));
    let draw = |(w, h): (u32, u32)| {
        let mut s = String::new();
        let frame = {
            let root =
                PlotBackend::vector(SVGBackend::with_string(&mut s, (w, h))).measure_text(sans).into_drawing_area();
            let frame = draw_heatmap(&root, &data, &o).unwrap();
            root.present().unwrap();
            frame
        };
        (s, frame)
    };
    let title = "Inverse sensitivity: max |δq1| (XYZ, z = 250 mm)";
    // 49 characters at 16 px: 470 px, on one line at 640 px.
    let (wide, _) = draw((W, H));
    assert!(texts(&wide).iter().any(|t| t == title));
    let (narrow, frame) = draw((400, 320));
    let t = texts(&narrow);
    assert!(!t.iter().any(|x| x == title) && t.iter().any(|x| x.ends_with("(XYZ, z = 250 mm)")), "not wrapped: {t:?}");
    assert!(frame.right < 400 && frame.right - frame.left > 150, "{frame:?}");
    // No text leaves the canvas.
    for (left, right, _, text) in extents(&narrow) {
        assert!(left >= 0.0 && right <= 400.0, "{text:?} spans {left}..{right}");
    }
    // The x tick labels (the texts in the row below the plot area) keep
    // apart.
    let mut row: Vec<(f64, f64, f64, String)> = extents(&narrow)
        .into_iter()
        .filter(|(_, _, y, _)| *y > f64::from(frame.bottom) && *y < f64::from(frame.bottom) + 20.0)
        .collect();
    row.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert!(row.len() >= 2, "{row:?}");
    for pair in row.windows(2) {
        assert!(pair[1].0 - pair[0].1 >= 4.0, "x ticks collide: {row:?}");
    }
}
