//! Plot tests: every plot rendered to an SVG string and to an RGB bitmap,
//! from hand-built results whose pictures are known in advance, then from
//! real results of `psp3::run`.

use std::collections::HashSet;

use plotters::prelude::*;
use psp3::api::{
    AnalysisResult, AnalysisStatusOut, AxisInput, ConditioningOut, ConfigurationOut, DirectSensitivityOut, Extreme,
    InverseSensitivityOut, JacobiansOut, ModeMatrixKind, ModeMatrixOut, PoseOut, RobotEcho, RobotPointsOut,
    SensitivityOut, SingularityOut, SweepMeta, SweepResult, TrajectoryResult,
};
use psp3::{
    draw_heatmap, draw_robot, draw_series, field_value, HeatmapData, HeatmapField, HeatmapOptions, Marks, PlotBackend,
    PlotError, PlotFrame, RobotData, RobotView, SeriesData, SeriesOptions, SeriesQuantity, DIRECT_SINGULAR_RGB,
    EXTREME_RGB, FAIL_RGB, NO_VALUE_RGB, PASS_RGB, POSE_RGB, SINGULAR_RGB, THRESHOLD_RGB, UNREACHABLE_RGB,
};

const W: u32 = 640;
const H: u32 = 480;

fn robot() -> RobotEcho {
    RobotEcho {
        a: 0.181,
        leg_angles: [0.0, 2.0 * std::f64::consts::FRAC_PI_3, 4.0 * std::f64::consts::FRAC_PI_3],
        branch_angles: [0.0, 2.0 * std::f64::consts::FRAC_PI_3, 4.0 * std::f64::consts::FRAC_PI_3],
        h: 0.05,
        stroke: [0.0, 0.4],
        branch_length: (0.0, None),
        max_tilt: None,
        deviations: Vec::new(),
    }
}

/// The unreachable cell of [`sweep`].
const HOLE: (usize, usize) = (4, 3);

/// A 5×4 sweep over (x, y) at z = 0.25 m. u = −20, −10, 0, 10, 20 mm;
/// v = −15, −5, 5, 15 mm. det = (u/10 mm)(v/10 mm), so det = 0 on the
/// column u = 0 (status 1, IKS) and changes sign between the two middle
/// rows. Cell `HOLE` (u = 20 mm, v = 15 mm) is unreachable (status 3).
/// directMax[0] = (1 + |u|/10 mm) mm, largest (3 mm) at u = ±20 mm; the
/// maximax is recorded at (−20 mm, 15 mm). inverseMax is null at IKS.
fn sweep() -> HeatmapData {
    sweep_result().into()
}

/// The [`SweepResult`] that [`sweep`] draws.
fn sweep_result() -> SweepResult {
    let u = AxisInput { min: -0.02, max: 0.02, count: 5 };
    let v = AxisInput { min: -0.015, max: 0.015, count: 4 };
    let mut status = Vec::new();
    let mut det = Vec::new();
    let mut dmax = Vec::new();
    let mut imax = Vec::new();
    for iv in 0..4 {
        for iu in 0..5 {
            let (uu, vv) = (-0.02 + 0.01 * iu as f64, -0.015 + 0.01 * iv as f64);
            let st = if (iu, iv) == HOLE {
                3
            } else if iu == 2 {
                1
            } else {
                0
            };
            status.push(st);
            let reach = st <= 1;
            det.push(reach.then(|| (uu / 0.01) * (vv / 0.01)));
            dmax.push(reach.then(|| (1.0 + (uu / 0.01).abs()) * 1e-3));
            imax.push((st == 0).then_some(1e-5 * (1.0 + iv as f64)));
        }
    }
    let n = status.len();
    SweepResult {
        meta: SweepMeta {
            robot: robot(),
            mode: ["x".into(), "y".into(), "z".into()],
            fixed_index: 2,
            fixed_value: 0.25,
            axis_names: ["x".into(), "y".into()],
            planar_pair: ["x".into(), "y".into()],
            planar_kind: Some("length".into()),
            det_unit: "1".into(),
            u_values: (0..u.count).map(|k| u.min + (u.max - u.min) * k as f64 / (u.count - 1) as f64).collect(),
            v_values: (0..v.count).map(|k| v.min + (v.max - v.min) * k as f64 / (v.count - 1) as f64).collect(),
            u,
            v,
            maximax: [Some(Extreme { value: 3e-3, u: -0.02, v: 0.015, refined: None }), None, None],
            maximax_planar_norm: None,
            minimax: [None, None, None],
            reachable_count: n - 1,
            singular_count: 4,
            coverage: psp3::api::CoverageOut {
                cells: n,
                reachable: status.iter().filter(|&&s| s <= 1).count(),
                fraction: status.iter().filter(|&&s| s <= 1).count() as f64 / n as f64,
                by_status: (0..7).map(|c| status.iter().filter(|&&s| s == c).count()).collect(),
            },
            guarantee: None,
            first_order_checks: Vec::new(),
            budget: None,
        },
        status,
        det,
        direct_max: [dmax.clone(), dmax.clone(), dmax.clone()],
        planar_norm: dmax.clone(),
        direct_volume: dmax.iter().map(|d| d.map(|x| x * x * x)).collect(),
        inverse_max: [imax.clone(), imax.clone(), imax.clone()],
        inverse_volume: vec![None; n],
        guaranteed: Vec::new(),
        budget_cells: None,
    }
}

/// Renders with `f` into an RGB buffer (text measured, not drawn).
fn bitmap<T>(
    (w, h): (u32, u32),
    rects: bool,
    f: impl FnOnce(&DrawingArea<PlotBackend<'_, BitMapBackend<'_>>, plotters::coord::Shift>) -> T,
) -> (Vec<u8>, T) {
    let mut buf = vec![0_u8; (w * h * 3) as usize];
    let out = {
        let mut backend = PlotBackend::without_text(BitMapBackend::with_buffer(&mut buf, (w, h)));
        if rects {
            backend = backend.rects_for_bitmaps();
        }
        let root = backend.into_drawing_area();
        root.fill(&WHITE).unwrap();
        let out = f(&root);
        root.present().unwrap();
        out
    };
    (buf, out)
}

fn svg<T>(f: impl FnOnce(&DrawingArea<PlotBackend<'_, SVGBackend<'_>>, plotters::coord::Shift>) -> T) -> (String, T) {
    let mut s = String::new();
    let out = {
        let root = PlotBackend::vector(SVGBackend::with_string(&mut s, (W, H))).into_drawing_area();
        root.fill(&WHITE).unwrap();
        let out = f(&root);
        root.present().unwrap();
        out
    };
    (s, out)
}

fn pixel(buf: &[u8], x: i32, y: i32) -> [u8; 3] {
    let o = 3 * (y as usize * W as usize + x as usize);
    [buf[o], buf[o + 1], buf[o + 2]]
}

fn centre_of(frame: &PlotFrame, iu: usize, iv: usize) -> (i32, i32) {
    let u = frame.u.min + iu as f64 * (frame.u.max - frame.u.min) / (frame.u.count - 1) as f64;
    let v = frame.v.min + iv as f64 * (frame.v.max - frame.v.min) / (frame.v.count - 1) as f64;
    let (px, py) = frame.pixel_of(u, v);
    (px.round() as i32, py.round() as i32)
}

fn colours_in(buf: &[u8], frame: &PlotFrame) -> HashSet<[u8; 3]> {
    let mut set = HashSet::new();
    for y in frame.top..=frame.bottom {
        for x in frame.left..=frame.right {
            set.insert(pixel(buf, x, y));
        }
    }
    set
}

fn near(buf: &[u8], (x, y): (i32, i32), r: i32, colour: [u8; 3]) -> bool {
    (-r..=r).any(|dy| (-r..=r).any(|dx| pixel(buf, x + dx, y + dy) == colour))
}

#[test]
fn det_heatmap_colours_cells_by_sign_and_status() {
    let sweep = sweep();
    let (buf, frame) =
        bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &HeatmapOptions::new(HeatmapField::Det)).unwrap());
    assert!(frame.left > 0 && frame.right < W as i32 - 1);
    assert!(frame.top > 0 && frame.bottom < H as i32 - 1);
    assert!(frame.right - frame.left > 200 && frame.bottom - frame.top > 200);

    let colours = colours_in(&buf, &frame);
    assert!(colours.len() >= 4, "{} colours", colours.len());

    // The unreachable colour is at the hole and nowhere else.
    for iv in 0..4 {
        for iu in 0..5 {
            let c = centre_of(&frame, iu, iv);
            assert_eq!(frame.cell_at(c.0.into(), c.1.into()), Some((iu, iv)));
            let is_hole = (iu, iv) == HOLE;
            assert_eq!(pixel(&buf, c.0, c.1) == UNREACHABLE_RGB, is_hole, "cell {iu},{iv}");
        }
    }
    // IKS column (u = 0) is marked.
    for iv in 0..4 {
        let c = centre_of(&frame, 2, iv);
        assert_eq!(pixel(&buf, c.0, c.1), SINGULAR_RGB);
    }
    // det > 0 at (u, v) = (−20, −15) mm: red; det < 0 at (20, −15) mm: blue.
    let [r, _, b] = {
        let c = centre_of(&frame, 0, 0);
        pixel(&buf, c.0, c.1)
    };
    assert!(r > 150 && b < 100, "positive det should be red: {r} {b}");
    let [r, _, b] = {
        let c = centre_of(&frame, 4, 0);
        pixel(&buf, c.0, c.1)
    };
    assert!(b > 150 && r < 100, "negative det should be blue: {r} {b}");
    // The det = 0 contour crosses v = 0 at u = 15 mm (between cells 3 and 4).
    let (px, py) = frame.pixel_of(0.015, 0.0);
    assert!(near(&buf, (px.round() as i32, py.round() as i32), 1, SINGULAR_RGB));
    // ... but not in the middle of a cell away from it.
    let c = centre_of(&frame, 3, 0);
    assert!(!near(&buf, c, 2, SINGULAR_RGB));
}

/// On s* (the scale of the box s·w) the threshold is an actuator accuracy
/// a on every leg: the box of a lies inside s*·w iff a ≤ s* w_j for every
/// j, i.e. s* ≥ a / min w. With w = (0.5, 1, 1) and a = half the median
/// s*, the cells at or above the median pass.
#[test]
fn pass_fail_on_the_guaranteed_tolerance_tests_the_accuracy_against_the_weighted_box() {
    let text = psp3::run_json(
        r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2, "refineExtremes": false, "exactChecks": false,
            "u": {"min": -0.4, "max": 0.4, "count": 6}, "v": {"min": -0.4, "max": 0.4, "count": 5},
            "poseSpec": {"z": 1e-5}, "weights": [0.5, 1, 1]}}}"#,
    )
    .unwrap();
    let result: SweepResult =
        serde_json::from_value(serde_json::from_str::<serde_json::Value>(&text).unwrap()["sweep"].take()).unwrap();
    let sweep = HeatmapData::from(&result);
    let mut values: Vec<f64> = sweep.guaranteed.iter().flatten().copied().collect();
    values.sort_by(f64::total_cmp);
    assert!(values.len() > 10, "{} cells with s*", values.len());
    let median = values[values.len() / 2];
    let marks = Marks { threshold: Some(0.5 * median), extreme: false, contour: false, ..Marks::default() };
    let options = HeatmapOptions { marks, pass_fail: true, ..HeatmapOptions::new(HeatmapField::Guaranteed) };
    let (buf, frame) = bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &options).unwrap());
    let (mut pass, mut fail) = (0, 0);
    for iv in 0..5 {
        for iu in 0..6 {
            let Some(x) = sweep.guaranteed[iv * 6 + iu] else { continue };
            let want = if x >= median { PASS_RGB } else { FAIL_RGB };
            *(if x >= median { &mut pass } else { &mut fail }) += 1;
            // Beside the centre: the level's contour runs through the median's.
            let c = centre_of(&frame, iu, iv);
            assert!(near(&buf, c, 4, want), "cell {iu},{iv} s* = {x}: {:?}, want {want:?}", pixel(&buf, c.0, c.1));
            assert!(!near(&buf, c, 4, if x >= median { FAIL_RGB } else { PASS_RGB }), "cell {iu},{iv} s* = {x}");
        }
    }
    assert!(pass > 0 && fail > 0, "{pass} pass, {fail} fail");
}

#[test]
fn pass_fail_colours_cells_by_the_threshold_and_draws_its_contour() {
    // directMax[0] = 3, 2, (IKS), 2, 3 mm across u; at 2.5 mm the columns
    // u = ±20 mm pass, u = ±10 mm fail, and the contour crosses at
    // u = ±15 mm (linear between 3 and 2 mm).
    let sweep = sweep();
    let marks = Marks { threshold: Some(2.5e-3), extreme: false, ..Marks::default() };
    let options = HeatmapOptions { marks, pass_fail: true, ..HeatmapOptions::new(HeatmapField::DirectMax(0)) };
    let (buf, frame) = bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &options).unwrap());
    for iv in 0..4 {
        for (iu, want) in [(0, PASS_RGB), (1, FAIL_RGB), (2, SINGULAR_RGB), (3, FAIL_RGB), (4, PASS_RGB)] {
            let want = if (iu, iv) == HOLE { UNREACHABLE_RGB } else { want };
            let c = centre_of(&frame, iu, iv);
            assert!(near(&buf, c, 0, want), "cell {iu},{iv}: {:?}, want {want:?}", pixel(&buf, c.0, c.1));
        }
    }
    for u in [-0.015, 0.015] {
        let (px, py) = frame.pixel_of(u, 0.0);
        assert!(near(&buf, (px.round() as i32, py.round() as i32), 1, THRESHOLD_RGB), "contour at u = {u}");
    }
    assert!(!near(&buf, centre_of(&frame, 1, 1), 2, THRESHOLD_RGB));
    let (s, _) = svg(|root| draw_heatmap(root, &sweep, &options).unwrap());
    for label in ["≥ 2.5 mm (pass)", "2.5 mm (fail)", "max |δx| = 2.5 mm"] {
        assert!(s.contains(label), "missing {label:?}");
    }
    // Without passFail the cells keep the colour scale; the contour stays.
    let plain = HeatmapOptions { pass_fail: false, ..options };
    let (buf, frame) = bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &plain).unwrap());
    assert!(!near(&buf, centre_of(&frame, 0, 0), 0, PASS_RGB));
    let (px, py) = frame.pixel_of(-0.015, 0.0);
    assert!(near(&buf, (px.round() as i32, py.round() as i32), 1, THRESHOLD_RGB));
    let o: HeatmapOptions =
        serde_json::from_str(r#"{"field": "inverseMax0", "marks": {"threshold": 1e-5}, "passFail": true}"#).unwrap();
    assert_eq!((o.marks.threshold, o.pass_fail), (Some(1e-5), true));
}

#[test]
fn frame_maps_pixels_back_to_the_grid() {
    let sweep = sweep();
    let (_, frame) =
        bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &HeatmapOptions::new(HeatmapField::Det)).unwrap());
    // Edges are half a step outside the first and last grid values.
    assert!((frame.u_left - -0.025).abs() < 1e-12);
    assert!((frame.u_right - 0.025).abs() < 1e-12);
    assert!((frame.v_top - 0.02).abs() < 1e-12);
    assert!((frame.v_bottom - -0.02).abs() < 1e-12);
    assert_eq!(frame.u_factor, 1e3);
    assert_eq!(frame.u_unit, "mm");
    let (l, t) = (f64::from(frame.left), f64::from(frame.top));
    assert_eq!(frame.cell_at(l, t), Some((0, 3)));
    assert_eq!(frame.cell_at(f64::from(frame.right), f64::from(frame.bottom)), Some((4, 0)));
    assert_eq!(frame.cell_at(l - 5.0, t), None);
    assert_eq!(frame.index_at(l, t), Some(15));
    let (u, v) = frame.uv_at(l, t).unwrap();
    assert!((u - frame.u_left).abs() < 1e-12 && (v - frame.v_top).abs() < 1e-12);
    assert_eq!(field_value(&sweep, HeatmapField::Det, 0, 0), Some(3.0));
    assert_eq!(field_value(&sweep, HeatmapField::Det, HOLE.0, HOLE.1), None);
    assert_eq!(field_value(&sweep, HeatmapField::Det, 9, 0), None);
}

#[test]
fn maximax_and_pose_markers_are_where_the_frame_says() {
    let sweep = sweep();
    let options = HeatmapOptions {
        marks: Marks { pose: Some([0.01, -0.005]), ..Marks::default() },
        ..HeatmapOptions::new(HeatmapField::DirectMax(0))
    };
    let (buf, frame) = bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &options).unwrap());
    let (px, py) = frame.pixel_of(-0.02, 0.015);
    assert_eq!(pixel(&buf, px.round() as i32, py.round() as i32), EXTREME_RGB);
    // The pose marker is an outline: its centre shows the cell, its ring
    // is POSE_RGB.
    let (px, py) = frame.pixel_of(0.01, -0.005);
    let (px, py) = (px.round() as i32, py.round() as i32);
    assert_ne!(pixel(&buf, px, py), POSE_RGB);
    assert!(near(&buf, (px, py), 8, POSE_RGB));
    // Not in a cell far from both.
    let c = centre_of(&frame, 4, 1);
    assert!(!near(&buf, c, 3, EXTREME_RGB));

    // Without marks, the maximax point shows its cell's colour.
    let plain = HeatmapOptions { marks: Marks { extreme: false, ..Marks::default() }, ..options };
    let (buf, frame) = bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &plain).unwrap());
    let (px, py) = frame.pixel_of(-0.02, 0.015);
    assert_ne!(pixel(&buf, px.round() as i32, py.round() as i32), EXTREME_RGB);
}

#[test]
fn rectangles_reproduce_the_blit() {
    // The vector path (rectangles per run) paints the same cells as the
    // raster blit.
    let sweep = sweep();
    let options = HeatmapOptions::new(HeatmapField::DirectMax(0));
    let (a, frame) = bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &options).unwrap());
    let (b, frame_b) = bitmap((W, H), true, |root| draw_heatmap(root, &sweep, &options).unwrap());
    assert_eq!(frame, frame_b);
    for y in frame.top..=frame.bottom {
        for x in frame.left..=frame.right {
            assert_eq!(pixel(&a, x, y), pixel(&b, x, y), "pixel {x},{y}");
        }
    }
}

#[test]
fn svg_heatmap_has_units_labels_and_few_rectangles() {
    let sweep = sweep();
    let (s, _) = svg(|root| draw_heatmap(root, &sweep, &HeatmapOptions::new(HeatmapField::DirectMax(0))).unwrap());
    for label in
        ["max |δx| [mm]", "x [mm]", "y [mm]", "unreachable", "IKS (det = 0)", "maximax 3 mm", "XYZ, z = 250 mm"]
    {
        assert!(s.contains(label), "missing {label:?}");
    }
    // One rectangle per cell run, not per pixel.
    let rects = s.matches("<rect").count();
    assert!(rects < 400, "{rects} rectangles");

    let (s, _) = svg(|root| draw_heatmap(root, &sweep, &HeatmapOptions::new(HeatmapField::InverseMax(1))).unwrap());
    assert!(s.contains("max |δq2| [µm]"));
}

#[test]
fn all_null_field_renders_with_no_value_colour() {
    let sweep = sweep();
    let options = HeatmapOptions::new(HeatmapField::InverseVolume);
    let (buf, frame) = bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &options).unwrap());
    let c = centre_of(&frame, 0, 0);
    assert_eq!(pixel(&buf, c.0, c.1), NO_VALUE_RGB);
    let c = centre_of(&frame, HOLE.0, HOLE.1);
    assert_eq!(pixel(&buf, c.0, c.1), UNREACHABLE_RGB);
    let (s, _) = svg(|root| draw_heatmap(root, &sweep, &options).unwrap());
    assert!(s.contains("no data") && s.contains("no value"));
}

#[test]
fn direct_singular_cells_have_their_own_colour() {
    let mut sweep = sweep();
    let i = 5 + 1; // cell (1, 1)
    sweep.status[i] = 6;
    sweep.direct_max[0][i] = None;
    let (buf, frame) = bitmap((W, H), false, |root| {
        draw_heatmap(root, &sweep, &HeatmapOptions::new(HeatmapField::DirectMax(0))).unwrap()
    });
    let c = centre_of(&frame, 1, 1);
    assert_eq!(pixel(&buf, c.0, c.1), DIRECT_SINGULAR_RGB);
    let (s, _) = svg(|root| draw_heatmap(root, &sweep, &HeatmapOptions::new(HeatmapField::DirectMax(0))).unwrap());
    assert!(s.contains("direct singularity"));
}

#[test]
fn degenerate_sweeps_do_not_panic() {
    // Empty grid.
    let mut empty = sweep();
    empty.u.count = 0;
    for g in [&mut empty.det, &mut empty.planar_norm, &mut empty.direct_volume, &mut empty.inverse_volume] {
        g.clear();
    }
    empty.status.clear();
    for g in empty.direct_max.iter_mut().chain(empty.inverse_max.iter_mut()) {
        g.clear();
    }
    let (_, frame) =
        bitmap((W, H), false, |root| draw_heatmap(root, &empty, &HeatmapOptions::new(HeatmapField::Det)).unwrap());
    assert_eq!(frame.cell_at(f64::from(frame.left), f64::from(frame.top)), None);

    // A single cell with a zero range, and a constant field.
    let mut one = sweep();
    one.u = AxisInput { min: 0.0, max: 0.0, count: 1 };
    one.v = one.u;
    one.status = vec![0];
    one.det = vec![Some(0.0)];
    one.direct_max = [vec![Some(1e-3)], vec![Some(1e-3)], vec![Some(1e-3)]];
    one.inverse_max = [vec![None], vec![None], vec![None]];
    one.planar_norm = vec![None];
    one.direct_volume = vec![None];
    one.inverse_volume = vec![None];
    for field in [HeatmapField::Det, HeatmapField::DirectMax(2), HeatmapField::InverseMax(0)] {
        let (buf, frame) = bitmap((W, H), false, |root| draw_heatmap(root, &one, &HeatmapOptions::new(field)).unwrap());
        let c = centre_of_single(&frame);
        assert_ne!(pixel(&buf, c.0, c.1), [255, 255, 255], "{field:?}");
    }

    // Log scale on a field with zeros.
    let mut zeros = sweep();
    zeros.direct_max[0][0] = Some(0.0);
    let options = HeatmapOptions { log_scale: true, ..HeatmapOptions::new(HeatmapField::DirectMax(0)) };
    let (s, _) = svg(|root| draw_heatmap(root, &zeros, &options).unwrap());
    assert!(s.contains("log scale"));

    // A tiny canvas.
    let mut buf = vec![0_u8; 30 * 20 * 3];
    {
        let root = PlotBackend::without_text(BitMapBackend::with_buffer(&mut buf, (30, 20))).into_drawing_area();
        let _ = draw_heatmap(&root, &sweep(), &HeatmapOptions::new(HeatmapField::Det));
    }
}

fn centre_of_single(frame: &PlotFrame) -> (i32, i32) {
    ((frame.left + frame.right) / 2, (frame.top + frame.bottom) / 2)
}

#[test]
fn bad_inputs_are_errors() {
    let mut short = sweep();
    short.det.pop();
    let (_, r) = bitmap((W, H), false, |root| draw_heatmap(root, &short, &HeatmapOptions::new(HeatmapField::Det)));
    assert!(matches!(r, Err(PlotError::Data(_))), "{r:?}");
    let (_, r) =
        bitmap((W, H), false, |root| draw_heatmap(root, &sweep(), &HeatmapOptions::new(HeatmapField::DirectMax(3))));
    assert!(matches!(r, Err(PlotError::InvalidOption(_))), "{r:?}");
}

#[test]
fn options_parse_from_json() {
    let o: HeatmapOptions =
        serde_json::from_str(r#"{"field": "directMax1", "marks": {"pose": [0.01, 0.02]}, "pixelRatio": 2}"#).unwrap();
    assert_eq!(o.field, HeatmapField::DirectMax(1));
    assert!(o.marks.extreme && o.marks.contour);
    assert_eq!(o.marks.pose, Some([0.01, 0.02]));
    assert_eq!(o.pixel_ratio, 2.0);
    let o: HeatmapOptions = serde_json::from_str(r#"{"field": "inverseMax2", "marks": {"pose": [1, 2]}}"#).unwrap();
    assert_eq!(o.field, HeatmapField::InverseMax(2));
    assert_eq!(o.marks.pose, Some([1.0, 2.0]));
    assert_eq!(serde_json::to_string(&o.field).unwrap(), r#""inverseMax2""#);
    // One spelling each: the tagged field and the `current` alias are gone.
    assert!(serde_json::from_str::<HeatmapOptions>(r#"{"field": {"directMax": 1}}"#).is_err());
    assert!(serde_json::from_str::<HeatmapOptions>(r#"{"field": "det", "marks": {"current": [1, 2]}}"#).is_err());
    assert!(serde_json::from_str::<HeatmapOptions>(r#"{"field": "directMax3"}"#).is_err());
    assert!(serde_json::from_str::<HeatmapOptions>(r#"{"field": "directMax"}"#).is_err());
    assert!(serde_json::from_str::<HeatmapOptions>(r#"{"field": "volume"}"#).is_err());
    let o: HeatmapOptions = serde_json::from_str(r#"{"field": "det"}"#).unwrap();
    assert_eq!(o, HeatmapOptions::new(HeatmapField::Det));
    assert!(serde_json::from_str::<HeatmapOptions>(r#"{"field": "det", "colour": 1}"#).is_err());
    let v: RobotView = serde_json::from_str(r#"{"yaw": 1.0, "errorScale": 50}"#).unwrap();
    assert_eq!((v.yaw, v.error_scale, v.inset), (1.0, Some(50.0), true));
    let s: SeriesOptions = serde_json::from_str(r#"{"quantity": "poseRates"}"#).unwrap();
    assert_eq!(s.quantity, SeriesQuantity::PoseRates);
    let s: SeriesOptions = serde_json::from_str(r#"{"quantity": "qDdot"}"#).unwrap();
    assert_eq!(s.quantity, SeriesQuantity::QDdot);
}

// ---------------------------------------------------------------- robot

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The FUM robot at roughly P = (10, 0, 290) mm, with a sheared error box.
fn analysis(mode: [&str; 3], direct: bool) -> RobotData {
    RobotData::from(&analysis_result(mode, direct))
}

/// The [`AnalysisResult`] that [`analysis`] draws.
fn analysis_result(mode: [&str; 3], direct: bool) -> AnalysisResult {
    let a = 0.181;
    let th = [0.0_f64, 2.0 * std::f64::consts::FRAC_PI_3, 4.0 * std::f64::consts::FRAC_PI_3];
    let q = [0.22, 0.25, 0.24];
    let base = [0, 1, 2].map(|i| [a * th[i].cos(), a * th[i].sin(), 0.0]);
    let spherical = [0, 1, 2].map(|i| [base[i][0], base[i][1], q[i]]);
    let centre = [0.01, 0.0, 0.24];
    let normal = unit([0.05, -0.02, 1.0]);
    let tip = [centre[0] + 0.05 * normal[0], centre[1] + 0.05 * normal[1], centre[2] + 0.05 * normal[2]];
    let branches = [0, 1, 2]
        .map(|i| unit([spherical[i][0] - centre[0], spherical[i][1] - centre[1], spherical[i][2] - centre[2]]));
    let e = [[1.2e-3, 0.1e-3, 0.0], [0.2e-3, 0.9e-3, 0.1e-3], [0.0, 0.3e-3, 1.5e-3]];
    let vertices: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            let s = |j: usize| if i & (1 << j) != 0 { 1.0 } else { -1.0 };
            [0, 1, 2].map(|k| (0..3).map(|j| s(j) * e[j][k]).sum())
        })
        .collect();
    let pose = PoseOut { x: tip[0], y: tip[1], z: tip[2], alpha: 0.02, beta: 0.05, gamma: 0.0 };
    let solution = ConfigurationOut {
        branch: "principal".into(),
        pose,
        q,
        b: [0.1, 0.1, 0.1],
        residual: 1e-15,
        iterations: 0,
        in_workspace: true,
        violations: vec![],
    };
    AnalysisResult {
        robot: robot(),
        mode: mode.map(String::from),
        inputs: [0.01, 0.0, 0.29],
        solutions: vec![solution],
        points: RobotPointsOut { base, spherical, centre, tip, normal, branches },
        chosen: 0,
        jacobians: JacobiansOut {
            jac: vec![],
            jms: vec![],
            jijm: None,
            jc: vec![],
            jfijm: None,
            jdjm: None,
            jac_overall: vec![],
            joijm: vec![],
            jodjm: None,
            mode: ModeMatrixOut {
                kind: ModeMatrixKind::PoseRates,
                rows: ["ẋ".into(), "ẏ".into(), "ż".into()],
                matrix: None,
                inverse: None,
                other: None,
            },
        },
        singularity: SingularityOut {
            rank_tolerance: 1e-9,
            det_jac: 0.9,
            rank_jms: 3,
            rank_jc: 3,
            det_jfijm: 1.0,
            cond_jfijm: Some(3.0),
            sigma_min_jfijm: 0.3,
            det_mode: 1.0,
            det_mode_unit: "rad²/m²".into(),
            cond_mode: Some(2.0),
            sigma_min_mode: 0.5,
            singular: vec![],
            near_singular: false,
        },
        sensitivity: SensitivityOut {
            direct: direct.then_some(DirectSensitivityOut {
                actuator_tolerance: [1e-3; 3],
                planar_pair: ["x".into(), "y".into()],
                planar_kind: Some("length".into()),
                max_error: [1.4e-3, 1.3e-3, 1.6e-3],
                planar_norm: Some(1.8e-3),
                volume: 1e-8,
                vertices,
                ball_position: Some(1.0),
                ball_rotation: None,
            }),
            inverse: InverseSensitivityOut {
                pose_tolerance: [1e-5; 3],
                bounded: false,
                max_actuator_error: None,
                volume: None,
                vertices: None,
                ball_position: None,
                ball_rotation: None,
            },
        },
        status: AnalysisStatusOut {
            code: "ok".into(),
            conditioning: ConditioningOut {
                grade: "wellConditioned".into(),
                kappa: Some(1.5),
                nearest: "modeIks".into(),
            },
            rates_undefined: false,
        },
        statics: None,
        velocity: None,
        acceleration: None,
    }
}

#[test]
fn robot_draws_legs_star_and_error_box() {
    let xyz = analysis(["x", "y", "z"], true);
    let (buf, r) = bitmap((W, H), false, |root| draw_robot(root, &xyz, &RobotView::default()));
    r.unwrap();
    let count = |c: [u8; 3]| buf.chunks(3).filter(|p| *p == c).count();
    for leg in [[31, 119, 180], [255, 127, 14], [44, 160, 44]] {
        assert!(count(leg) > 50, "leg colour {leg:?}: {}", count(leg));
    }
    assert!(count([220, 20, 60]) > 50, "error box");
    assert!(count([148, 0, 211]) > 5, "tool");

    let (s, r) = svg(|root| draw_robot(root, &xyz, &RobotView::default()));
    r.unwrap();
    for label in ["X [mm]", "Y [mm]", "Z [mm]", "moving star", "tool", "direct errors ×", "δx [mm]", "principal"] {
        assert!(s.contains(label), "missing {label:?}");
    }
    // A fixed scale is reported.
    let view = RobotView { error_scale: Some(40.0), ..RobotView::default() };
    let (s, _) = svg(|root| draw_robot(root, &xyz, &view));
    assert!(s.contains("direct errors ×40"));
    // The display units label the axes, the inputs, the legs and the inset.
    let view: RobotView = serde_json::from_str(r#"{"units": {"length": "µm"}}"#).unwrap();
    let (s, _) = svg(|root| draw_robot(root, &xyz, &view));
    for label in ["X [µm]", "Y [µm]", "Z [µm]", "δx [µm]"] {
        assert!(s.contains(label), "missing {label:?}");
    }
    assert!(!s.contains("mm"), "a length left in mm");
}

#[test]
fn a_leg_that_violates_a_limit_is_drawn_in_the_error_colour_and_named() {
    // z = 2 m on the flat pose, the stroke ending at 0.4 m: every leg is out
    // (tests/status.rs); at home none is.
    let run = |z: f64| {
        let req = format!(r#"{{"task": {{"analysis": {{"mode": ["z","alpha","beta"], "inputs": [{z}, 0, 0]}}}}}}"#);
        let psp3::api::Response::Analysis(a) = psp3::run(&serde_json::from_str(&req).unwrap()).unwrap() else {
            panic!("analysis")
        };
        RobotData::from(a.as_ref())
    };
    let (out, home) = (run(2.0), run(0.2));
    assert_eq!((out.violating, home.violating), ([true; 3], [false; 3]));
    let no_inset = RobotView { inset: false, ..RobotView::default() };
    let (s, r) = svg(|root| draw_robot(root, &out, &no_inset));
    r.unwrap();
    assert_eq!(s.matches("violates a limit").count(), 3, "each leg named in the legend");
    let (s, _) = svg(|root| draw_robot(root, &home, &no_inset));
    assert!(!s.contains("violates a limit"));
    // In the error colour (no error box in robot space for Zαβ without the
    // inset, so red can only be the legs).
    let (buf, r) = bitmap((W, H), false, |root| draw_robot(root, &out, &no_inset));
    r.unwrap();
    assert!(buf.chunks(3).filter(|p| *p == [220, 20, 60]).count() > 50, "legs in red");
}

#[test]
fn robot_with_angles_uses_the_inset_only() {
    let zab = analysis(["z", "alpha", "beta"], true);
    let no_inset = RobotView { inset: false, ..RobotView::default() };
    let (buf, r) = bitmap((W, H), false, |root| draw_robot(root, &zab, &no_inset));
    r.unwrap();
    let red = buf.chunks(3).filter(|p| *p == [220, 20, 60]).count();
    assert_eq!(red, 0, "no error box in robot space for Zαβ");
    let (buf, r) = bitmap((W, H), false, |root| draw_robot(root, &zab, &RobotView::default()));
    r.unwrap();
    let red = buf.chunks(3).filter(|p| *p == [220, 20, 60]).count();
    assert!(red > 20, "inset box");
    let (s, _) = svg(|root| draw_robot(root, &zab, &RobotView::default()));
    assert!(s.contains("δα [°]") && s.contains("δz [mm]") && s.contains("Zαβ"));

    let singular = analysis(["x", "y", "z"], false);
    let (s, r) = svg(|root| draw_robot(root, &singular, &RobotView::default()));
    r.unwrap();
    assert!(s.contains("direct singularity"));
}

// ---------------------------------------------------------------- series

/// 11 samples over 1 s in the Zαβ mode; q1 is null at t = 0.5 s, b is
/// all null.
fn trajectory() -> SeriesData {
    trajectory_result().into()
}

/// The [`TrajectoryResult`] that [`trajectory`] draws.
fn trajectory_result() -> TrajectoryResult {
    let n = 11;
    let times: Vec<f64> = (0..n).map(|i| i as f64 / 10.0).collect();
    let s = |f: &dyn Fn(f64) -> f64| times.iter().map(|t| Some(f(*t))).collect::<Vec<_>>();
    let mut q1 = s(&|t| 0.2 + 0.05 * t);
    q1[5] = None;
    TrajectoryResult {
        robot: robot(),
        mode: ["z".into(), "alpha".into(), "beta".into()],
        times: times.clone(),
        failures: vec![None; n],
        conditioning: vec![Some("wellConditioned".into()); n],
        in_workspace: vec![true; n],
        inputs: [
            times.iter().map(|t| 0.25 + 0.01 * t).collect(),
            times.iter().map(|t| 0.1 * t).collect(),
            times.iter().map(|t| -0.1 * t).collect(),
        ],
        q: [q1, s(&|t| 0.22 - 0.02 * t), s(&|_| 0.21)],
        pose: [
            s(&|t| 1e-3 * t),
            s(&|t| -2e-3 * t),
            s(&|t| 0.25 + 0.01 * t),
            s(&|t| 0.1 * t),
            s(&|t| -0.1 * t),
            s(&|t| 0.01 * t * t),
        ],
        b: [vec![None; n], vec![None; n], vec![None; n]],
        q_dot: [s(&|_| 0.05), s(&|_| -0.02), s(&|_| 0.0)],
        q_ddot: [s(&|t| 0.1 * t), s(&|_| -0.05), s(&|_| 0.0)],
        pose_rates: [s(&|_| 1e-3), s(&|_| -2e-3), s(&|_| 0.01), s(&|_| 0.1), s(&|_| -0.1), s(&|t| 0.02 * t)],
        pose_accelerations: [s(&|t| 2e-3 * t), s(&|_| 0.0), s(&|_| 0.0), s(&|_| 0.0), s(&|_| 0.0), s(&|_| 0.02)],
    }
}

#[test]
fn series_break_at_nulls_and_label_units() {
    let traj = trajectory();
    let (s, r) = svg(|root| draw_series(root, &traj, &SeriesOptions::new(SeriesQuantity::Q)));
    r.unwrap();
    for label in ["t [s]", "q [mm]", "q1", "q2", "q3", "Actuator coordinates"] {
        assert!(s.contains(label), "missing {label:?}");
    }
    // q1 (first palette colour) is two runs plus its legend line.
    let q1 = s.lines().filter(|l| l.contains("<polyline") && l.contains("#1F77B4")).count();
    assert_eq!(q1, 3, "q1 polylines");

    let (s, r) = svg(|root| draw_series(root, &traj, &SeriesOptions::new(SeriesQuantity::Parasitic)));
    r.unwrap();
    // Zαβ: the parasitic variables are x, y (mm) and γ (°, right axis).
    assert!(s.contains("angles [°]") && s.contains("γ (right)") && s.contains("\nx\n"));
    assert!(!s.contains("\nα\n"));

    let (s, r) = svg(|root| draw_series(root, &traj, &SeriesOptions::new(SeriesQuantity::PoseRates)));
    r.unwrap();
    assert!(s.contains("lengths [mm/s]") && s.contains("angles [°/s]"));
    // Chosen units relabel both axes.
    let units = psp3::DisplayUnits::named("µm", "mrad").unwrap();
    let o = SeriesOptions { units, ..SeriesOptions::new(SeriesQuantity::PoseRates) };
    let (s, r) = svg(|root| draw_series(root, &traj, &o));
    r.unwrap();
    assert!(s.contains("lengths [µm/s]") && s.contains("angles [mrad/s]"));

    let (s, r) = svg(|root| draw_series(root, &traj, &SeriesOptions::new(SeriesQuantity::B)));
    r.unwrap();
    assert!(s.contains("b1 (no data)"));

    for q in [
        SeriesQuantity::Inputs,
        SeriesQuantity::Pose,
        SeriesQuantity::QDot,
        SeriesQuantity::QDdot,
        SeriesQuantity::PoseAccelerations,
    ] {
        let (buf, r) = bitmap((W, H), false, |root| draw_series(root, &traj, &SeriesOptions::new(q)));
        r.unwrap();
        let blue = buf.chunks(3).filter(|p| *p == [31, 119, 180]).count();
        assert!(blue > 50, "{q:?}: first series drawn ({blue} px)");
    }
}

#[test]
fn empty_trajectory_renders() {
    let mut traj = trajectory();
    traj.times.clear();
    let (_, r) = bitmap((W, H), false, |root| draw_series(root, &traj, &SeriesOptions::new(SeriesQuantity::Pose)));
    r.unwrap();
}

// ---------------------------------------------- through the real core

fn run_request(task: serde_json::Value) -> psp3::api::Response {
    let request: psp3::api::Request = serde_json::from_value(serde_json::json!({ "task": task })).unwrap();
    psp3::run(&request).unwrap()
}

fn real_sweep(mode: [&str; 3], fixed: f64, range: f64, count: usize) -> SweepResult {
    let axis = serde_json::json!({"min": -range, "max": range, "count": count});
    let task = serde_json::json!({"sweep": {"mode": mode, "fixedValue": fixed, "u": axis, "v": axis}});
    match run_request(task) {
        psp3::api::Response::Sweep(s) => *s,
        other => panic!("not a sweep: {other:?}"),
    }
}

#[test]
fn real_xyz_sweep_marks_every_unreachable_cell() {
    // The FUM robot's XYZ workspace at z = 250 mm is small: a ±40 mm
    // square holds reachable and unreachable cells.
    let result = real_sweep(["x", "y", "z"], 0.25, 0.04, 21);
    let n = result.status.len();
    assert!(result.meta.reachable_count > 0 && result.meta.reachable_count < n);
    let sweep = HeatmapData::from(result);
    for field in [HeatmapField::Det, HeatmapField::DirectMax(0), HeatmapField::InverseMax(1)] {
        let (buf, frame) =
            bitmap((W, H), false, |root| draw_heatmap(root, &sweep, &HeatmapOptions::new(field)).unwrap());
        assert!(colours_in(&buf, &frame).len() >= 4, "{field:?}");
        // The maximax marker may sit on a boundary cell.
        let marker = match field {
            HeatmapField::DirectMax(k) => sweep.maximax[k].map(|e| frame.pixel_of(e.u, e.v)),
            HeatmapField::InverseMax(k) => sweep.minimax[k].map(|e| frame.pixel_of(e.u, e.v)),
            _ => None,
        };
        for iv in 0..sweep.v.count {
            for iu in 0..sweep.u.count {
                let st = sweep.status[iv * sweep.u.count + iu];
                let c = centre_of(&frame, iu, iv);
                if let Some((mx, my)) = marker {
                    if (f64::from(c.0) - mx).hypot(f64::from(c.1) - my) < 10.0 {
                        continue;
                    }
                }
                let is_grey = pixel(&buf, c.0, c.1) == UNREACHABLE_RGB;
                assert_eq!(is_grey, (2..=5).contains(&st), "{field:?} cell {iu},{iv} status {st}");
            }
        }
        if let HeatmapField::DirectMax(k) = field {
            let e = sweep.maximax[k].expect("a sweep with reachable cells has a maximax");
            let (px, py) = frame.pixel_of(e.u, e.v);
            assert_eq!(pixel(&buf, px.round() as i32, py.round() as i32), EXTREME_RGB);
        }
    }
}

#[test]
fn real_zab_sweep_labels_angles_in_degrees() {
    let sweep = HeatmapData::from(real_sweep(["z", "alpha", "beta"], 0.25, 0.5, 15));
    assert_eq!(sweep.axis_names, ["alpha".to_owned(), "beta".to_owned()]);
    let (s, frame) = svg(|root| draw_heatmap(root, &sweep, &HeatmapOptions::new(HeatmapField::PlanarNorm)).unwrap());
    assert!((frame.u_factor - 180.0 / std::f64::consts::PI).abs() < 1e-12);
    for label in ["α [°]", "β [°]", "max |(δα, δβ)| [°]", "Zαβ, z = 250 mm"] {
        assert!(s.contains(label), "missing {label:?}");
    }
}

#[test]
fn a_planar_pair_of_a_length_and_an_angle_has_no_norm_to_draw() {
    // XZα: its pair is x and α. Every cell's planar norm is null, the map
    // has no colour range, and its label carries no unit.
    let task = serde_json::json!({"sweep": {"mode": ["x", "z", "alpha"], "fixedIndex": 1, "fixedValue": 0.2,
        "u": {"min": -0.02, "max": 0.02, "count": 9}, "v": {"min": -0.2, "max": 0.2, "count": 9}}});
    let psp3::api::Response::Sweep(s) = run_request(task) else { panic!("not a sweep") };
    assert!(s.planar_norm.iter().all(Option::is_none) && s.meta.reachable_count > 0);
    let sweep = HeatmapData::from(*s);
    let (_, frame) = svg(|root| draw_heatmap(root, &sweep, &HeatmapOptions::new(HeatmapField::PlanarNorm)).unwrap());
    assert_eq!(frame.value_unit, "");
    assert!(frame.colour_range.is_none(), "{:?}", frame.colour_range);
}

#[test]
fn real_analysis_and_trajectory_render() {
    for (mode, inputs) in [(["x", "y", "z"], [0.01, -0.01, 0.25]), (["z", "alpha", "beta"], [0.25, 0.1, -0.1])] {
        let task = serde_json::json!({"analysis": {"mode": mode, "inputs": inputs}});
        let psp3::api::Response::Analysis(result) = run_request(task) else { panic!("not an analysis") };
        let a = RobotData::from(&*result);
        let (buf, r) = bitmap((W, H), false, |root| draw_robot(root, &a, &RobotView::default()));
        r.unwrap();
        let red = buf.chunks(3).filter(|p| *p == [220, 20, 60]).count();
        assert!(red > 20, "{mode:?}: error box drawn");
        let (s, r) = svg(|root| draw_robot(root, &a, &RobotView::default()));
        r.unwrap();
        // The legend shows q1 of the chosen solution in mm, at four
        // significant digits (0.05 mm for 100..1000 mm).
        let q1 = result.solutions[result.chosen].q[0];
        let label = s.split("q1 = ").nth(1).and_then(|t| t.split(" mm").next()).expect("a q1 label in mm");
        let shown: f64 = label.parse().unwrap_or_else(|_| panic!("{mode:?}: q1 label {label:?}"));
        assert!((shown - q1 * 1e3).abs() <= 0.05, "{mode:?}: label {shown} mm, q1 = {q1} m");
        // q1 is where spherical joint 1 sits on its vertical rail: an
        // independent route to the same number, from the drawn points.
        let p = &result.points;
        let rail = p.spherical[0][2] - p.base[0][2];
        assert!((rail - q1).abs() < 1e-9, "{mode:?}: rail {rail} m, q1 {q1} m");
        let [lo, hi] = result.robot.stroke;
        assert!((lo..=hi).contains(&q1), "{mode:?}: q1 = {q1} m outside the stroke");
    }
    let task = serde_json::json!({"trajectory": {"mode": ["z", "alpha", "beta"],
        "path": {"line": {"start": [0.25, 0.0, 0.0], "end": [0.27, 0.1, -0.1]}}, "samples": 21}});
    let psp3::api::Response::Trajectory(t) = run_request(task) else { panic!("not a trajectory") };
    let t = SeriesData::from(*t);
    for q in [SeriesQuantity::Parasitic, SeriesQuantity::Q, SeriesQuantity::PoseRates] {
        let (s, r) = svg(|root| draw_series(root, &t, &SeriesOptions::new(q)));
        r.unwrap();
        assert!(s.contains("t [s]"), "{q:?}");
    }
    let (s, _) = svg(|root| draw_series(root, &t, &SeriesOptions::new(SeriesQuantity::Parasitic)));
    assert!(s.contains("γ (right)") && s.contains("\nx\n") && s.contains("\ny\n"));
}

// ------------------------------------- the plot inputs read response JSON

/// What the wasm face does: the response's JSON, deserialised into what
/// the plot reads (the other fields ignored), equals the conversion from
/// the response type read from the same JSON (serde_json's float parsing
/// may differ from the original in the last bit, so the original is not
/// the reference).
fn same_as_response<R, D>(response: &R) -> D
where
    R: serde::Serialize + serde::de::DeserializeOwned,
    D: serde::de::DeserializeOwned + for<'a> From<&'a R> + PartialEq + std::fmt::Debug,
{
    let json = serde_json::to_string(response).unwrap();
    let data: D = serde_json::from_str(&json).unwrap();
    assert_eq!(data, D::from(&serde_json::from_str::<R>(&json).unwrap()));
    data
}

#[test]
fn plot_data_deserialise_from_response_json() {
    let _: HeatmapData = same_as_response(&sweep_result());
    for direct in [true, false] {
        let data: RobotData = same_as_response(&analysis_result(["x", "y", "z"], direct));
        assert_eq!(data.chosen, Some(("principal".to_owned(), [0.22, 0.25, 0.24])));
        assert_eq!(data.error_box.is_some(), direct);
    }
    let mut none_chosen = analysis_result(["x", "y", "z"], true);
    none_chosen.chosen = 3;
    let data: RobotData = same_as_response(&none_chosen);
    assert_eq!(data.chosen, None);
    let _: SeriesData = same_as_response(&trajectory_result());

    // A real response of each kind, as the page hands it over.
    let task = serde_json::json!({"analysis": {"mode": ["x", "y", "z"], "inputs": [0.01, -0.01, 0.25]}});
    let psp3::api::Response::Analysis(a) = run_request(task) else { panic!("not an analysis") };
    let _: RobotData = same_as_response(&*a);
    let _: HeatmapData = same_as_response(&real_sweep(["z", "alpha", "beta"], 0.25, 0.5, 5));
    let task = serde_json::json!({"trajectory": {"mode": ["z", "alpha", "beta"],
        "path": {"line": {"start": [0.25, 0.0, 0.0], "end": [0.27, 0.1, -0.1]}}, "samples": 5}});
    let psp3::api::Response::Trajectory(t) = run_request(task) else { panic!("not a trajectory") };
    let _: SeriesData = same_as_response(&*t);
}

#[test]
fn plot_data_errors_name_the_json_field() {
    let mut json: serde_json::Value = serde_json::to_value(sweep_result()).unwrap();
    json["u"]["count"] = serde_json::json!("five");
    let e = psp3::api::from_json::<HeatmapData>(&json.to_string()).unwrap_err();
    assert_eq!(e.path, "u.count");
    let mut json: serde_json::Value = serde_json::to_value(analysis_result(["x", "y", "z"], true)).unwrap();
    json["points"]["tip"] = serde_json::json!([0, 0]);
    let e = psp3::api::from_json::<RobotData>(&json.to_string()).unwrap_err();
    assert_eq!(e.path, "points.tip");
}
