//! The Monte-Carlo histogram of a specification check, rendered to SVG
//! from a hand-built result whose picture is known in advance: the bars'
//! heights follow the counts, the spec ±t and the linear bound ±L are
//! vertical lines at their values, and the axes are labelled in µm or
//! arc-seconds (″).

mod common;
use common::{attr, hex, vertical_lines};
use plotters::prelude::*;
use psp3::{
    draw_histogram, HistogramData, HistogramFrame, HistogramOptions, PlotBackend, PlotError, BAR_RGB, LINEAR_RGB,
    SPEC_RGB,
};

const W: u32 = 640;
const H: u32 = 400;

/// A specification result, as the api's JSON has it (fields the plot does
/// not read included): z has a spec of ±10 µm, a linear bound of ±8 µm
/// over the checked box, and 1000 samples in 5 bins over −10 … 10 µm
/// counted 100, 200, 400, 200, 100; α has a spec of ±5 arcsec and 4 bins.
fn result() -> HistogramData {
    let arcsec = std::f64::consts::PI / 648_000.0;
    let comp = |name: &str, spec: Option<f64>, linear: f64| serde_json::json!({"name": name, "spec": spec, "perScale": 1.0, "linear": linear, "margin": null});
    let (zeros3, zeros6) = ([0.0; 3], [0.0; 6]);
    let json = serde_json::json!({
        "robot": {}, "mode": ["z", "alpha", "beta"], "inputs": [0.2, 0.0, 0.0], "branch": "principal",
        "weights": [1.0, 1.0, 1.0],
        "guaranteed": {"scale": 5e-6, "actuatorTolerance": [5e-6, 5e-6, 5e-6], "binding": "z", "components": [
            comp("x", None, 1e-6), comp("y", None, 1e-6), comp("z", Some(10e-6), 10e-6),
            comp("alpha", Some(5.0 * arcsec), 4.0 * arcsec), comp("beta", None, 1.0 * arcsec), comp("gamma", None, 0.0),
        ]},
        "exact": {"worst": zeros6, "linear": [1e-6, 1e-6, 8e-6, 4.0 * arcsec, 1.0 * arcsec, 0.0],
                  "ratio": zeros6, "worstAt": [zeros3, zeros3, zeros3, zeros3, zeros3, zeros3], "holds": true, "failedSolves": 0},
        "monteCarlo": {"samples": 1000, "seed": 1, "distribution": "uniform", "sigma": null, "failedSolves": 0,
            "components": [
                {"name": "z", "mean": 0.0, "std": 1e-6, "q95": 0.0, "q99": 0.0, "q999": 0.0, "outside": 0.0,
                 "histogram": {"min": -10e-6, "max": 10e-6, "counts": [100, 200, 400, 200, 100]}},
                {"name": "alpha", "mean": 0.0, "std": 1e-6, "q95": 0.0, "q99": 0.0, "q999": 0.0, "outside": 0.01,
                 "histogram": {"min": -6.0 * arcsec, "max": 6.0 * arcsec, "counts": [0, 500, 490, 10]}}
            ]}
    });
    serde_json::from_value(json).unwrap()
}

fn svg(data: &HistogramData, options: &HistogramOptions) -> (String, Result<Option<HistogramFrame>, PlotError>) {
    let mut s = String::new();
    let out = {
        let root = PlotBackend::vector(SVGBackend::with_string(&mut s, (W, H))).into_drawing_area();
        let out = draw_histogram(&root, data, options);
        root.present().unwrap();
        out
    };
    (s, out)
}

/// (x, y, width, height) of the filled rectangles of colour `c`.
fn rects(svg: &str, c: [u8; 3]) -> Vec<[f64; 4]> {
    let fill = format!("fill=\"{}\"", hex(c));
    svg.split('<')
        .filter(|e| e.starts_with("rect") && e.contains(&fill))
        .map(|e| [attr(e, "x"), attr(e, "y"), attr(e, "width"), attr(e, "height")])
        .collect()
}

/// The pixel column of shown value `x`.
fn column(f: &HistogramFrame, x: f64) -> f64 {
    f64::from(f.left) + (x - f.x_left) / (f.x_right - f.x_left) * f64::from(f.right - f.left)
}

#[test]
fn bars_follow_the_counts_and_the_marks_are_at_their_values() {
    let (s, frame) = svg(&result(), &HistogramOptions::new("z"));
    let f = frame.unwrap().expect("a frame");
    assert_eq!(f.factor, 1e6, "z is shown in µm");
    let bars = rects(&s, BAR_RGB);
    // One bar per bin (the legend swatch has the bar colour too, and a
    // black border; it is the one not standing on the zero line).
    let mut bars: Vec<[f64; 4]> =
        bars.into_iter().filter(|b| (b[1] + b[3] - f64::from(f.bottom)).abs() <= 1.0).collect();
    bars.sort_by(|a, b| a[0].total_cmp(&b[0]));
    assert_eq!(bars.len(), 5, "{bars:?}");
    // Height in pixels = count × (plot height / y at the top).
    let per_count = f64::from(f.bottom - f.top) / f.y_top;
    for (bar, count) in bars.iter().zip([100.0, 200.0, 400.0, 200.0, 100.0]) {
        assert!((bar[3] - count * per_count).abs() <= 1.5, "bar {bar:?} for count {count}");
    }
    // The bins tile −10 … 10 µm left to right.
    for (k, bar) in bars.iter().enumerate() {
        let a = -10.0 + 4.0 * k as f64;
        assert!((bar[0] - column(&f, a)).abs() <= 1.5, "bin {k} starts at {} px, want {}", bar[0], column(&f, a));
    }
    // Spec ±10 µm and linear bound ±8 µm.
    let mut spec = vertical_lines(&s, SPEC_RGB);
    let mut linear = vertical_lines(&s, LINEAR_RGB);
    spec.sort_by(f64::total_cmp);
    linear.sort_by(f64::total_cmp);
    assert_eq!(spec.len(), 2, "spec lines {spec:?}");
    assert_eq!(linear.len(), 2, "linear lines {linear:?}");
    for (got, want) in spec.iter().zip([-10.0, 10.0]).chain(linear.iter().zip([-8.0, 8.0])) {
        assert!((got - column(&f, want)).abs() <= 1.0, "line at {got} px, want {} ({want} µm)", column(&f, want));
    }
    for label in ["δz [µm]", "samples", "spec ±10 µm", "linear bound ±8 µm", "1000 samples", "uniform"] {
        assert!(s.contains(label), "missing {label:?}");
    }
}

#[test]
fn angles_are_in_arcsec_and_without_an_exact_check_the_guaranteed_bound_is_marked() {
    let mut data = result();
    data.exact = None;
    let (s, frame) = svg(&data, &HistogramOptions::new("alpha"));
    let f = frame.unwrap().unwrap();
    assert!((f.factor - 648_000.0 / std::f64::consts::PI).abs() < 1e-6);
    for label in ["δα [″]", "spec ±5 ″, 1 % outside", "linear bound ±4 ″"] {
        assert!(s.contains(label), "missing {label:?}");
    }
    // An empty bin draws no bar: 3 bars on the zero line.
    let on_zero = rects(&s, BAR_RGB).into_iter().filter(|b| (b[1] + b[3] - f64::from(f.bottom)).abs() <= 1.0).count();
    assert_eq!(on_zero, 3);
}

#[test]
fn without_a_run_a_note_and_a_wrong_component_is_an_error() {
    let mut data = result();
    let (s, frame) = svg(&data, &HistogramOptions::new("x"));
    assert_eq!(frame.unwrap(), None);
    assert!(s.contains("no Monte-Carlo run for δx"));
    data.monte_carlo = None;
    assert_eq!(svg(&data, &HistogramOptions::new("z")).1.unwrap(), None);
    assert!(matches!(svg(&data, &HistogramOptions::new("q1")).1, Err(PlotError::InvalidOption(_))));
    let mut bad = result();
    bad.monte_carlo.as_mut().unwrap().components[0].histogram.min = f64::NAN;
    assert!(matches!(svg(&bad, &HistogramOptions::new("z")).1, Err(PlotError::Data(_))));
    // Options parse from the page's JSON and refuse typos.
    let o: HistogramOptions = serde_json::from_str(r#"{"component": "beta", "pixelRatio": 2}"#).unwrap();
    assert_eq!((o.component.as_str(), o.pixel_ratio), ("beta", 2.0));
    assert!(serde_json::from_str::<HistogramOptions>(r#"{"componnet": "z"}"#).is_err());
}

#[test]
fn chosen_units_relabel_the_histogram() {
    // z in mm: the spec ±10 µm is ±0.01 mm, the factor 1e3; α in
    // arc-minutes: the spec ±5″ is ±5/60 = 0.08333′.
    let mm = psp3::DisplayUnits::named("mm", "′").unwrap();
    let (s, frame) = svg(&result(), &HistogramOptions { units: mm, ..HistogramOptions::new("z") });
    assert_eq!(frame.unwrap().unwrap().factor, 1e3);
    for label in ["δz [mm]", "spec ±0.01 mm", "linear bound ±0.008 mm"] {
        assert!(s.contains(label), "missing {label:?}");
    }
    let (s, frame) = svg(&result(), &HistogramOptions { units: mm, ..HistogramOptions::new("alpha") });
    assert!((frame.unwrap().unwrap().factor - 10_800.0 / std::f64::consts::PI).abs() < 1e-9);
    for label in ["δα [′]", "spec ±0.08333 ′"] {
        assert!(s.contains(label), "missing {label:?}");
    }
    let o: HistogramOptions = serde_json::from_str(r#"{"component": "z", "units": {"length": "mm"}}"#).unwrap();
    assert_eq!((o.units.length.map(|u| u.name), o.units.angle), (Some("mm"), None));
}
