//! The error budget's bar chart, rendered to SVG from a hand-built budget
//! component whose picture is known in advance: the bars ranked largest
//! first from the top, their lengths proportional to the contributions,
//! each labelled with its source and its value in µm or arc-seconds, and
//! the spec and the totals as vertical lines at their values.

mod common;
use common::{attr, hex, vertical_lines};
use plotters::prelude::*;
use psp3::{
    draw_bars, BarsData, BarsFrame, BarsKind, BarsOptions, PlotBackend, BAR_RGB, SPEC_RGB, STATISTICAL_RGB, TOTAL_RGB,
};

const W: u32 = 720;
const H: u32 = 360;

/// One component of a budget response as the api's JSON has it (fields the
/// chart does not read included), its ranking deliberately out of order:
/// δx worst 12 µm, statistical 8 µm, spec ±10 µm; base point tangential
/// 6 µm (50 %), actuators 1.5 µm, tool offset 3 µm, joint offset 0 and one
/// source without a value.
fn component() -> serde_json::Value {
    serde_json::json!({
        "name": "x", "worst": 12e-6, "statistical": 8e-6, "spec": 10e-6, "margin": -2e-6,
        "ranking": [
            {"group": "actuators", "label": "actuators", "contribution": 1.5e-6, "share": 0.125},
            {"group": "basePoint.tangential", "label": "base point, tangential", "contribution": 6e-6, "share": 0.5},
            {"group": "jointOffset.radial", "label": "joint offset, radial", "contribution": 0.0, "share": 0.0},
            {"group": "toolOffset.x", "label": "tool offset, x", "contribution": 3e-6, "share": 0.25},
            {"group": "branch.tilt", "label": "branch direction, tilt", "contribution": null}
        ]
    })
}

fn svg(data: &BarsData, options: &BarsOptions) -> (String, BarsFrame) {
    let mut s = String::new();
    let frame = {
        let root = PlotBackend::vector(SVGBackend::with_string(&mut s, (W, H))).into_drawing_area();
        let frame = draw_bars(&root, data, options).unwrap();
        root.present().unwrap();
        frame
    };
    (s, frame)
}

/// (x, y, width, height) of the filled rectangles of colour `c`.
fn rects(svg: &str, c: [u8; 3]) -> Vec<[f64; 4]> {
    let fill = format!("fill=\"{}\"", hex(c));
    svg.split('<')
        .filter(|e| e.starts_with("rect") && e.contains(&fill))
        .map(|e| [attr(e, "x"), attr(e, "y"), attr(e, "width"), attr(e, "height")])
        .collect()
}

/// (x, y, text) of every text element.
fn texts(svg: &str) -> Vec<(f64, f64, String)> {
    svg.split("<text")
        .skip(1)
        .map(|e| {
            let body = e.split_once('>').unwrap().1.split("</text>").next().unwrap();
            (attr(e, "x"), attr(e, "y"), body.trim().replace("&amp;", "&"))
        })
        .collect()
}

/// The y of the text element whose text is `t`.
fn y_of(svg: &str, t: &str) -> f64 {
    let found: Vec<_> = texts(svg).into_iter().filter(|(_, _, s)| s == t).collect();
    assert_eq!(found.len(), 1, "text {t:?}: {found:?}");
    found[0].1
}

/// The pixel column of shown value `x`.
fn column(f: &BarsFrame, x: f64) -> f64 {
    f64::from(f.left) + (x - f.x_left) / (f.x_right - f.x_left) * f64::from(f.right - f.left)
}

#[test]
fn a_budget_component_deserialises_as_the_api_sends_it() {
    let data: BarsData = serde_json::from_value(component()).unwrap();
    assert_eq!(data.name, "x");
    assert_eq!((data.spec, data.total, data.statistical), (Some(10e-6), Some(12e-6), Some(8e-6)));
    assert_eq!(data.bars.len(), 5);
    assert_eq!(
        (data.bars[1].label.as_str(), data.bars[1].value, data.bars[1].share),
        ("base point, tangential", Some(6e-6), Some(0.5))
    );
    assert_eq!(data.bars[4].value, None);
    // The plain spelling too, with a kind; options refuse typos.
    let plain: BarsData = serde_json::from_str(
        r#"{"name": "q", "kind": "angle", "bars": [{"label": "a", "value": 1e-6}], "total": 1e-6}"#,
    )
    .unwrap();
    assert_eq!(plain.kind, Some(BarsKind::Angle));
    let o: BarsOptions = serde_json::from_str(r#"{"pixelRatio": 2}"#).unwrap();
    assert_eq!(o.pixel_ratio, 2.0);
    assert!(serde_json::from_str::<BarsOptions>(r#"{"pixelRation": 2}"#).is_err());
}

#[test]
fn bars_are_ranked_from_the_top_with_labels_values_and_lines() {
    let data: BarsData = serde_json::from_value(component()).unwrap();
    let (s, f) = svg(&data, &BarsOptions::default());
    assert_eq!(f.factor, 1e6, "x is shown in µm");
    assert_eq!(f.unit, "µm");
    // Largest first; the source without a value last.
    assert_eq!(f.order, vec![1, 3, 0, 2, 4]);
    let ranked =
        ["base point, tangential", "tool offset, x", "actuators", "joint offset, radial", "branch direction, tilt"];
    let ys: Vec<f64> = ranked.iter().map(|l| y_of(&s, l)).collect();
    assert!(ys.windows(2).all(|w| w[0] < w[1]), "labels not top to bottom in rank order: {ys:?}");
    // Each label is left of the plot area.
    for (x, _, t) in texts(&s) {
        if ranked.contains(&t.as_str()) {
            assert!(x < f64::from(f.left), "{t:?} at x = {x}");
        }
    }
    // Values (with shares) on the rows of their labels.
    for (label, value) in [
        ("base point, tangential", "6 µm (50 %)"),
        ("tool offset, x", "3 µm (25 %)"),
        ("actuators", "1.5 µm (12.5 %)"),
        ("joint offset, radial", "0 µm (0 %)"),
        ("branch direction, tilt", "—"),
    ] {
        assert!((y_of(&s, value) - y_of(&s, label)).abs() < 1.0, "{value:?} is not on the row of {label:?}");
    }
    // Three bars with a length, proportional to 6, 3 and 1.5 µm, from the
    // zero line, top to bottom (the legend has no squares).
    let mut bars: Vec<[f64; 4]> = rects(&s, BAR_RGB).into_iter().filter(|b| b[2] > 0.5).collect();
    bars.sort_by(|a, b| a[1].total_cmp(&b[1]));
    assert_eq!(bars.len(), 3, "{bars:?}");
    let zero = column(&f, 0.0);
    for (bar, um) in bars.iter().zip([6.0, 3.0, 1.5]) {
        assert!((bar[0] - zero).abs() <= 1.0, "bar {bar:?} does not start at zero ({zero})");
        assert!((bar[0] + bar[2] - column(&f, um)).abs() <= 1.5, "bar {bar:?} for {um} µm");
    }
    // Each bar is on its label's row.
    for (bar, label) in bars.iter().zip(ranked) {
        let mid = bar[1] + bar[3] / 2.0;
        assert!((mid - y_of(&s, label)).abs() <= 2.0, "bar {bar:?} is not on the row of {label:?}");
    }
    // Spec, worst case and statistical as one vertical line each.
    for (colour, um) in [(SPEC_RGB, 10.0), (TOTAL_RGB, 12.0), (STATISTICAL_RGB, 8.0)] {
        let lines = vertical_lines(&s, colour);
        assert_eq!(lines.len(), 1, "{colour:?}: {lines:?}");
        assert!((lines[0] - column(&f, um)).abs() <= 1.0, "line at {} px for {um} µm", lines[0]);
    }
    for text in ["spec ±10 µm", "worst case 12 µm", "statistical 8 µm", "Error budget of δx", "contribution to δx [µm]"]
    {
        assert!(s.contains(text), "missing {text:?}");
    }
}

#[test]
fn angles_are_in_arcsec_and_lines_are_optional() {
    let arcsec = std::f64::consts::PI / 648_000.0;
    let data: BarsData = serde_json::from_value(serde_json::json!({
        "name": "gamma", "title": "γ at the home pose",
        "ranking": [{"label": "branch direction, in-plane", "contribution": 4.0 * arcsec},
                    {"label": "base point, tangential", "contribution": 2.0 * arcsec}]
    }))
    .unwrap();
    let (s, f) = svg(&data, &BarsOptions { pixel_ratio: 2.0, ..BarsOptions::default() });
    assert!((f.factor - 648_000.0 / std::f64::consts::PI).abs() < 1e-6);
    for text in ["4 ″", "2 ″", "γ at the home pose", "contribution to δγ [″]"] {
        assert!(s.contains(text), "missing {text:?}");
    }
    assert!(y_of(&s, "branch direction, in-plane") < y_of(&s, "base point, tangential"));
    for colour in [SPEC_RGB, TOTAL_RGB, STATISTICAL_RGB] {
        assert!(vertical_lines(&s, colour).is_empty());
    }
}

#[test]
fn no_bars_give_a_note_and_long_labels_are_shortened() {
    let empty: BarsData = serde_json::from_value(serde_json::json!({"name": "z", "ranking": []})).unwrap();
    let (s, f) = svg(&empty, &BarsOptions::default());
    assert!(s.contains("no error sources"));
    assert!(f.order.is_empty());
    let long = "a very long label ".repeat(20);
    let data: BarsData =
        serde_json::from_value(serde_json::json!({"name": "z", "ranking": [{"label": long, "contribution": 1e-6}]}))
            .unwrap();
    let (s, f) = svg(&data, &BarsOptions::default());
    let shortened: Vec<_> =
        texts(&s).into_iter().filter(|(_, _, t)| t.starts_with("a very long") && t.ends_with('…')).collect();
    assert_eq!(shortened.len(), 1, "{shortened:?}");
    assert!(f.left < (W as i32) / 2, "the label area takes at most about half the width: left = {}", f.left);
}

#[test]
fn a_real_budget_draws_its_ranking_for_the_component_asked() {
    // The FUM robot in XYZ at x = 10 mm, z = 200 mm with 10 µm on every
    // length group and 10 µrad on every angle group (the groups from the
    // core's describe), spec ±10 µm on x.
    let describe: serde_json::Value =
        serde_json::from_str(&psp3::run_json(r#"{"task": {"describe": {}}}"#).unwrap()).unwrap();
    let tolerances: Vec<serde_json::Value> = describe["describe"]["budget"]["groups"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| serde_json::json!({"name": g["name"], "tolerance": 1e-5}))
        .collect();
    let request = serde_json::json!({"task": {"budget": {"mode": ["x", "y", "z"], "inputs": [0.01, 0.0, 0.2],
        "tolerances": tolerances, "poseSpec": {"x": 1e-5}, "exact": false}}});
    let text = psp3::run_json(&request.to_string()).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let data: psp3::BudgetBarsData = serde_json::from_value(json["budget"].clone()).unwrap();
    let mut s = String::new();
    let frame = {
        let root = PlotBackend::vector(SVGBackend::with_string(&mut s, (W, 2 * H))).into_drawing_area();
        let options = psp3::BudgetBarsOptions { component: "x".into(), pixel_ratio: 1.0, units: Default::default() };
        let frame = psp3::draw_budget_bars(&root, &data, &options).unwrap();
        root.present().unwrap();
        frame
    };
    let x = &json["budget"]["components"][0];
    assert_eq!(x["name"], "x");
    let ranking = x["ranking"].as_array().unwrap();
    assert!(ranking.len() >= 3, "{ranking:?}");
    // The core's ranking is largest first: the chart keeps its order, top
    // to bottom, one label each.
    assert_eq!(frame.order, (0..ranking.len()).collect::<Vec<_>>());
    let ys: Vec<f64> = ranking.iter().map(|r| y_of(&s, r["label"].as_str().unwrap())).collect();
    assert!(ys.windows(2).all(|w| w[0] < w[1]), "{ys:?}");
    // The worst case and the spec as lines at their values (µm).
    let worst = x["worst"].as_f64().unwrap() * 1e6;
    let lines = vertical_lines(&s, TOTAL_RGB);
    assert_eq!(lines.len(), 1);
    assert!((lines[0] - column(&frame, worst)).abs() <= 1.0);
    assert!((vertical_lines(&s, SPEC_RGB)[0] - column(&frame, 10.0)).abs() <= 1.0);
    // A component the result does not have is an error.
    let bad = psp3::BudgetBarsOptions { component: "q1".into(), pixel_ratio: 1.0, units: Default::default() };
    let mut sink = String::new();
    let root = PlotBackend::vector(SVGBackend::with_string(&mut sink, (W, H))).into_drawing_area();
    assert!(matches!(psp3::draw_budget_bars(&root, &data, &bad), Err(psp3::PlotError::InvalidOption(_))));
}

#[test]
fn chosen_units_relabel_the_bars() {
    // 30″ and 12″ in arc-minutes: 0.5′ and 0.2′ (60″ a minute).
    let arcsec = std::f64::consts::PI / 648_000.0;
    let data: BarsData = serde_json::from_value(serde_json::json!({
        "name": "gamma",
        "ranking": [{"label": "branch direction, in-plane", "contribution": 30.0 * arcsec},
                    {"label": "base point, tangential", "contribution": 12.0 * arcsec}]
    }))
    .unwrap();
    let units = psp3::DisplayUnits::named("µm", "′").unwrap();
    let (s, f) = svg(&data, &BarsOptions { units, ..BarsOptions::default() });
    assert!((f.factor - 10_800.0 / std::f64::consts::PI).abs() < 1e-9);
    for text in ["0.5 ′", "0.2 ′", "contribution to δγ [′]"] {
        assert!(s.contains(text), "missing {text:?}");
    }
    // δx in mm: 12 µm worst case is 0.012 mm.
    let data: BarsData = serde_json::from_value(component()).unwrap();
    let units = psp3::DisplayUnits::named("mm", "″").unwrap();
    let (s, f) = svg(&data, &BarsOptions { units, ..BarsOptions::default() });
    assert_eq!(f.factor, 1e3);
    for text in ["worst case 0.012 mm", "contribution to δx [mm]"] {
        assert!(s.contains(text), "missing {text:?}");
    }
}
