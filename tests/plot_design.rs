//! Design charts drawn by the heatmap's code (issue 13): cells coloured in
//! the order of their values, a design without a value in the no-value
//! colour with its reason in the hover, the hit test at a cell's centre
//! naming that design, labels in the chosen units, and a real chart's
//! hover equal to the core's rows.

use plotters::prelude::*;
use psp3::api::{DesignIndex, DesignResult, DesignRowOut, RobotEcho};
use psp3::{design_cell, draw_design_chart, DesignChartOptions, DisplayUnits, PlotBackend, PlotFrame, NO_VALUE_RGB};
use serde_json::json;

const W: u32 = 640;
const H: u32 = 480;

fn robot() -> RobotEcho {
    RobotEcho {
        a: 0.181,
        leg_angles: [0.0, 2.094, 4.189],
        branch_angles: [0.0, 2.094, 4.189],
        h: 0.0,
        stroke: [0.0, 0.4],
        branch_length: (0.0, None),
        max_tilt: None,
        deviations: Vec::new(),
    }
}

/// A row with only a reachable fraction (`None`: a design that is not a
/// robot).
fn row(u: f64, v: f64, fraction: Option<f64>) -> DesignRowOut {
    DesignRowOut {
        u,
        v,
        error: fraction.is_none().then(|| "geometry.a: the base radius must be at least 1 mm".to_owned()),
        cells: if fraction.is_some() { 100 } else { 0 },
        reachable: fraction.map_or(0, |f| (f * 100.0) as usize),
        reachable_fraction: fraction,
        maximax: [None; 3],
        minimax: [None; 3],
        guaranteed_tolerance: None,
        binding: None,
        guarantee_failure: None,
        min_abs_det: None,
        conditioning_index: None,
    }
}

/// 3 × 2 designs, a ∈ {0.1, 0.2, 0.3} m × h ∈ {0, 0.05} m, u fastest, with
/// the fractions below; the design (0.2, 0.05) is not a robot.
const FRACTIONS: [Option<f64>; 6] = [Some(0.1), Some(0.5), Some(0.9), Some(0.3), None, Some(0.7)];

fn chart() -> DesignResult {
    let (a, h) = ([0.1, 0.2, 0.3], [0.0, 0.05]);
    DesignResult {
        robot: robot(),
        mode: ["z", "alpha", "beta"].map(str::to_owned),
        parameters: ["a".into(), "h".into()],
        units: ["length".into(), "length".into()],
        u: a.to_vec(),
        v: h.to_vec(),
        designs: (0..6).map(|k| row(a[k % 3], h[k / 3], FRACTIONS[k])).collect(),
    }
}

fn bitmap(
    f: impl FnOnce(&DrawingArea<PlotBackend<'_, BitMapBackend<'_>>, plotters::coord::Shift>) -> PlotFrame,
) -> (Vec<u8>, PlotFrame) {
    let mut buf = vec![0_u8; (W * H * 3) as usize];
    let frame = {
        let root = PlotBackend::without_text(BitMapBackend::with_buffer(&mut buf, (W, H))).into_drawing_area();
        let frame = f(&root);
        root.present().unwrap();
        frame
    };
    (buf, frame)
}

fn svg(chart: &DesignResult, options: &DesignChartOptions) -> (String, PlotFrame) {
    let mut s = String::new();
    let frame = {
        let root = PlotBackend::vector(SVGBackend::with_string(&mut s, (W, H))).into_drawing_area();
        let frame = draw_design_chart(&root, chart, options).unwrap();
        root.present().unwrap();
        frame
    };
    (s, frame)
}

fn pixel(buf: &[u8], (x, y): (i32, i32)) -> [u8; 3] {
    let o = 3 * (y as usize * W as usize + x as usize);
    [buf[o], buf[o + 1], buf[o + 2]]
}

/// The centre of cell (iu, iv) in pixels, from the frame's own rectangle of
/// the cell.
fn centre(frame: &PlotFrame, iu: usize, iv: usize) -> (f64, f64) {
    let [l, t, w, h] = frame.cell_rect(iu, iv).unwrap();
    (l + w / 2.0, t + h / 2.0)
}

/// Relative luminance (Rec. 601 weights): viridis, the heatmap's ramp,
/// brightens monotonically from its low end to its high end.
fn luminance([r, g, b]: [u8; 3]) -> f64 {
    0.299 * f64::from(r) + 0.587 * f64::from(g) + 0.114 * f64::from(b)
}

#[test]
fn cells_are_coloured_in_the_order_of_their_values_and_a_bad_design_has_no_value() {
    let c = chart();
    let options = DesignChartOptions::new(DesignIndex::ReachableFraction);
    let (buf, frame) = bitmap(|area| draw_design_chart(area, &c, &options).unwrap());
    assert_eq!((frame.u.count, frame.v.count), (3, 2));
    let colour = |k: usize| {
        let (x, y) = centre(&frame, k % 3, k / 3);
        pixel(&buf, (x as i32, y as i32))
    };
    assert_eq!(colour(4), NO_VALUE_RGB, "the design that is not a robot");
    let mut by_value: Vec<(f64, f64)> =
        (0..6).filter_map(|k| FRACTIONS[k].map(|f| (f, luminance(colour(k))))).collect();
    by_value.sort_by(|a, b| a.0.total_cmp(&b.0));
    for pair in by_value.windows(2) {
        assert!(pair[0].1 < pair[1].1, "fraction {} is not darker than {}: {by_value:?}", pair[0].0, pair[1].0);
    }
    let range = frame.colour_range.expect("a colour bar");
    assert_eq!((range.min, range.max), (0.1, 0.9));
    assert_eq!(frame.field.as_deref(), Some("reachableFraction"));
}

#[test]
fn the_hit_test_at_a_cells_centre_is_that_design() {
    let c = chart();
    let (_, frame) = svg(&c, &DesignChartOptions::new(DesignIndex::ReachableFraction));
    for (k, fraction) in FRACTIONS.into_iter().enumerate() {
        let (iu, iv) = (k % 3, k / 3);
        let (px, py) = centre(&frame, iu, iv);
        let cell = design_cell(&frame, px, py, |i| c.designs.get(i).cloned()).unwrap();
        assert_eq!((cell.iu, cell.iv, cell.index), (iu, iv, k));
        assert_eq!(cell.values, [c.designs[k].u, c.designs[k].v], "design {k}");
        assert_eq!(cell.parameters, ["a".to_owned(), "h".to_owned()]);
        // Shown in mm (the default length unit): 0.1 m is 100 mm.
        assert!((cell.u - c.designs[k].u * 1e3).abs() < 1e-9 && (cell.v - c.designs[k].v * 1e3).abs() < 1e-9);
        assert_eq!(cell.value, fraction, "design {k}");
        match fraction {
            Some(_) => assert!(cell.reason.is_none() && cell.text.contains("reachable fraction ="), "{}", cell.text),
            None => {
                let why = cell.reason.unwrap();
                assert!(why.contains("base radius"), "{why}");
                assert!(cell.text.contains("no value") && cell.text.contains("base radius"), "{}", cell.text);
            }
        }
    }
    assert!(design_cell(&frame, f64::from(frame.right) + 1.0, f64::from(frame.top), |i| c.designs.get(i).cloned())
        .is_none());
}

#[test]
fn a_design_whose_region_fails_the_spec_says_why_its_guaranteed_tolerance_has_no_value() {
    let mut c = chart();
    for (k, d) in c.designs.iter_mut().enumerate() {
        if d.error.is_none() {
            d.guaranteed_tolerance = (k != 1).then_some([1e-5 * (k + 1) as f64; 3]);
        }
    }
    let why = "the region is not all reachable: 50 of 100 cells are not (50 outsideStroke)";
    c.designs[1].guarantee_failure = Some(why.into());
    let (_, frame) = svg(&c, &DesignChartOptions::new(DesignIndex::GuaranteedTolerance(0)));
    let (px, py) = centre(&frame, 1, 0);
    let cell = design_cell(&frame, px, py, |i| c.designs.get(i).cloned()).unwrap();
    assert_eq!(cell.value, None);
    assert_eq!(cell.reason.as_deref(), Some(why));
    assert!(cell.text.contains("no value") && cell.text.contains("not all reachable"), "{}", cell.text);
    // Another index of the same design has its value.
    let (_, frame) = svg(&c, &DesignChartOptions::new(DesignIndex::ReachableFraction));
    let (px, py) = centre(&frame, 1, 0);
    let cell = design_cell(&frame, px, py, |i| c.designs.get(i).cloned()).unwrap();
    assert_eq!(cell.value, Some(0.5));
}

#[test]
fn labels_name_the_parameters_and_index_in_the_chosen_units() {
    let c = chart();
    let mut options = DesignChartOptions::new(DesignIndex::ReachableFraction);
    let (text, _) = svg(&c, &options);
    assert!(text.contains("Design chart: reachable fraction"), "title");
    assert!(text.contains("a [mm]") && text.contains("h [mm]"), "axis labels in mm");
    assert!(text.contains("no value"), "legend entry for the bad design");
    options.units = DisplayUnits::named("µm", "°").unwrap();
    let (text, frame) = svg(&c, &options);
    assert!(text.contains("a [µm]"), "axis label in µm");
    assert_eq!(frame.u_unit, "µm");
    // A chart whose rows do not fit its axes is an error, not a panic.
    let mut short = c.clone();
    short.designs.pop();
    let mut sink = String::new();
    let root = PlotBackend::vector(SVGBackend::with_string(&mut sink, (W, H))).into_drawing_area();
    assert!(draw_design_chart(&root, &short, &DesignChartOptions::new(DesignIndex::MinAbsDet)).is_err());
}

#[test]
fn a_real_charts_hover_reads_the_cores_rows() {
    let request = json!({"task": {"design": {
        "u": {"parameter": "a", "min": 0.15, "max": 0.25, "count": 3},
        "v": {"parameter": "h", "min": 0.0, "max": 0.1, "count": 3},
        "sweep": {"mode": ["z", "alpha", "beta"], "fixedValue": 0.2,
            "u": {"min": -0.4, "max": 0.4, "count": 9}, "v": {"min": -0.4, "max": 0.4, "count": 9},
            "poseSpec": {"alpha": 1e-4, "beta": 1e-4}}}}});
    let text = psp3::run_json(&request.to_string()).unwrap();
    let response: serde_json::Value = serde_json::from_str(&text).unwrap();
    let c: DesignResult = serde_json::from_value(response["design"].clone()).unwrap();
    for index in [DesignIndex::ConditioningIndex, DesignIndex::GuaranteedTolerance(0), DesignIndex::MinAbsDet] {
        let (_, frame) = svg(&c, &DesignChartOptions::new(index));
        for k in 0..9 {
            let (px, py) = centre(&frame, k % 3, k / 3);
            let cell = design_cell(&frame, px, py, |i| c.designs.get(i).cloned()).unwrap();
            let want = index.value(&c.designs[k]).map(|x| x * frame.value_factor);
            assert_eq!(cell.value, want, "{} design {k}", index.name());
            assert!(want.is_some(), "{} design {k}", index.name());
        }
    }
    // The tolerance is shown in µm: ¾ · 10⁻⁴ · a (tests/design.rs), 11.25 µm at a = 150 mm.
    let (_, frame) = svg(&c, &DesignChartOptions::new(DesignIndex::GuaranteedTolerance(0)));
    assert_eq!(frame.value_unit, "µm");
}
