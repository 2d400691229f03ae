//! The wasm draw functions on a real canvas in headless Chromium
//! (`wasm_bindgen_test_configure!(run_in_browser)`; scripts/test.sh runs it
//! through chromedriver): a heatmap of a real sweep, the robot and a
//! trajectory plot leave pixels of several colours, so do an error
//! budget's bars and a packed sweep's dominant-source map, `heatmap_cell` finds
//! the cell under a pixel, bad options are JSON errors that name the
//! option, and labels are drawn as plotters' canvas backend draws them,
//! whatever text state a canvas was left in.

#![cfg(target_arch = "wasm32")]

use std::collections::HashSet;

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{wasm_bindgen_test, wasm_bindgen_test_configure};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

wasm_bindgen_test_configure!(run_in_browser);

fn canvas(w: u32, h: u32) -> HtmlCanvasElement {
    let doc = web_sys::window().unwrap().document().unwrap();
    let c: HtmlCanvasElement = doc.create_element("canvas").unwrap().dyn_into().unwrap();
    c.set_width(w);
    c.set_height(h);
    doc.body().unwrap().append_child(&c).unwrap();
    c
}

fn colours(c: &HtmlCanvasElement) -> usize {
    let ctx: CanvasRenderingContext2d = c.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
    let data = ctx.get_image_data(0.0, 0.0, f64::from(c.width()), f64::from(c.height())).unwrap().data();
    data.chunks_exact(4).map(|p| (p[0], p[1], p[2])).collect::<HashSet<_>>().len()
}

fn js(json: &str) -> JsValue {
    js_sys::JSON::parse(json).unwrap()
}

fn response(request: &str) -> JsValue {
    js(&psp3::run_json(request).unwrap())
}

#[wasm_bindgen_test]
fn heatmap_of_a_real_sweep_draws_many_colours() {
    let sweep = response(
        r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2,
            "u": {"min": -0.07, "max": 0.07, "count": 41}, "v": {"min": -0.07, "max": 0.07, "count": 41}}}}"#,
    );
    let c = canvas(640, 480);
    let frame = psp3::wasm::draw_heatmap(c.clone(), sweep, js(r#"{"field": "directMax0"}"#)).unwrap();
    let left = js_sys::Reflect::get(&frame, &"left".into()).unwrap().as_f64().unwrap();
    let right = js_sys::Reflect::get(&frame, &"right".into()).unwrap().as_f64().unwrap();
    assert!(left > 0.0 && right > left && right < 640.0, "plot area {left}..{right}");
    // A colour map, the unreachable grey, axes, labels: many colours.
    assert!(colours(&c) >= 20, "only {} colours", colours(&c));
}

#[wasm_bindgen_test]
fn robot_and_trajectory_are_drawn() {
    let analysis = response(r#"{"task": {"analysis": {"mode": ["x","y","z"], "inputs": [0.0128, 0.0221, 0.2]}}}"#);
    let c = canvas(500, 400);
    psp3::wasm::draw_robot(c.clone(), analysis, JsValue::UNDEFINED).unwrap();
    assert!(colours(&c) >= 5);
    let traj = response(
        r#"{"task": {"trajectory": {"mode": ["z","alpha","beta"],
            "path": {"circle": {"center": [0.2, 0, 0], "radius": 0.2, "axes": [1, 2]}}, "samples": 41}}}"#,
    );
    let c = canvas(500, 300);
    psp3::wasm::draw_series(c.clone(), traj, js(r#"{"quantity": "q"}"#)).unwrap();
    assert!(colours(&c) >= 5);
}

#[wasm_bindgen_test]
fn bad_options_name_the_option() {
    let sweep = response(
        r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2,
            "u": {"min": -0.3, "max": 0.3, "count": 5}, "v": {"min": -0.3, "max": 0.3, "count": 5}}}}"#,
    );
    let err = psp3::wasm::draw_heatmap(canvas(200, 200), sweep, js(r#"{"field": "nope"}"#)).unwrap_err();
    let message = JsValue::from(err);
    let text = js_sys::Reflect::get(&message, &"message".into()).unwrap().as_string().unwrap();
    let e: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert!(e["field"].as_str().unwrap().starts_with("options"), "{text}");
    // An unknown display unit names its key and the accepted names.
    let bad = js(r#"{"field": "det", "units": {"angle": "deg"}}"#);
    let sweep = response(
        r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2,
            "u": {"min": -0.3, "max": 0.3, "count": 5}, "v": {"min": -0.3, "max": 0.3, "count": 5}}}}"#,
    );
    let err = psp3::wasm::draw_heatmap(canvas(200, 200), sweep, bad).unwrap_err();
    let text = js_sys::Reflect::get(&JsValue::from(err), &"message".into()).unwrap().as_string().unwrap();
    let e: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(e["field"], "options.units.angle", "{text}");
    assert!(e["message"].as_str().unwrap().contains("°, ′, ″, mrad"), "{text}");
}

#[wasm_bindgen_test]
fn heatmap_cell_finds_the_cell_under_a_pixel() {
    // 5 × 3 grid over u = x ∈ [−0.04, 0.04] (step 0.02), v = y ∈ [−0.02, 0.02].
    let sweep = response(
        r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2,
            "u": {"min": -0.04, "max": 0.04, "count": 5}, "v": {"min": -0.02, "max": 0.02, "count": 3}}}}"#,
    );
    let frame = psp3::wasm::draw_heatmap(canvas(400, 300), sweep, js(r#"{"field": "det"}"#)).unwrap();
    let get = |k: &str| js_sys::Reflect::get(&frame, &k.into()).unwrap().as_f64().unwrap();
    // The pixel of (u, v) = (0.02, −0.02), by the frame's linear maps.
    let px = get("left") + (0.02 - get("uLeft")) / (get("uRight") - get("uLeft")) * (get("right") - get("left"));
    let py = get("top") + (-0.02 - get("vTop")) / (get("vBottom") - get("vTop")) * (get("bottom") - get("top"));
    let cell = psp3::wasm::heatmap_cell(frame.clone(), px, py, JsValue::UNDEFINED).unwrap();
    let at = |k: &str| js_sys::Reflect::get(&cell, &k.into()).unwrap().as_f64().unwrap();
    // iu = (0.02 + 0.04) / 0.02 = 3, iv = 0, index = 0 · 5 + 3.
    assert_eq!((at("iu"), at("iv"), at("index")), (3.0, 0.0, 3.0));
    // The cell's grid values in mm: (20, −20).
    assert!((at("u") - 20.0).abs() < 1e-9 && (at("v") + 20.0).abs() < 1e-9, "{} {}", at("u"), at("v"));
    // Far outside the plot area: no cell.
    assert!(psp3::wasm::heatmap_cell(frame.clone(), -50.0, -50.0, JsValue::UNDEFINED).unwrap().is_null());

    // With the sweep: the status, its meaning as describe states it, and
    // directMax[0] of cell 3 in mm.
    let request = r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2,
            "u": {"min": -0.04, "max": 0.04, "count": 5}, "v": {"min": -0.02, "max": 0.02, "count": 3}}}}"#;
    let json: serde_json::Value = serde_json::from_str(&psp3::run_json(request).unwrap()).unwrap();
    let describe: serde_json::Value =
        serde_json::from_str(&psp3::run_json(r#"{"task": {"describe": {}}}"#).unwrap()).unwrap();
    let sweep = response(request);
    let frame = psp3::wasm::draw_heatmap(canvas(400, 300), sweep.clone(), js(r#"{"field": "directMax0"}"#)).unwrap();
    let cell = psp3::wasm::heatmap_cell(frame.clone(), px, py, sweep).unwrap();
    let cell: serde_json::Value =
        serde_json::from_str(&js_sys::JSON::stringify(&cell).unwrap().as_string().unwrap()).unwrap();
    let status = json["sweep"]["status"][3].as_u64().unwrap();
    assert_eq!(cell["status"], status);
    assert_eq!(cell["reason"], describe["describe"]["statuses"][status as usize]["meaning"]);
    match json["sweep"]["directMax"][0][3].as_f64() {
        Some(si) => assert!((cell["value"].as_f64().unwrap() - si * 1e3).abs() <= 1e-9 * si.abs() * 1e3, "{cell}"),
        None => assert!(cell["value"].is_null(), "{cell}"),
    }
    assert!(cell["text"].as_str().unwrap().starts_with("x = 20 mm, y = -20 mm"), "{cell}");

    // Not a frame: an error naming it.
    let err = psp3::wasm::heatmap_cell(js(r#"{"left": "x"}"#), 0.0, 0.0, JsValue::UNDEFINED).unwrap_err();
    let text = js_sys::Reflect::get(&JsValue::from(err), &"message".into()).unwrap().as_string().unwrap();
    assert!(text.contains("frame"), "{text}");
}

#[wasm_bindgen_test]
fn budget_bars_and_the_dominant_source_map_are_drawn() {
    let budget = response(
        r#"{"task": {"budget": {"mode": ["x","y","z"], "inputs": [0.01, 0, 0.2],
            "tolerances": [{"name": "actuator", "tolerance": 1e-5}, {"name": "basePoint.tangential", "tolerance": 1e-5},
                           {"name": "tool.x", "tolerance": 5e-6}], "poseSpec": {"x": 1e-5}, "exact": false}}}"#,
    );
    let c = canvas(600, 400);
    let frame = psp3::wasm::draw_budget_bars(c.clone(), budget.clone(), js(r#"{"component": "x"}"#)).unwrap();
    let order = js_sys::Reflect::get(&frame, &"order".into()).unwrap();
    assert!(js_sys::Array::from(&order).length() >= 2, "the δx ranking has its sources");
    assert!(colours(&c) >= 5, "only {} colours", colours(&c));
    // A component the budget does not have names the option.
    let err = psp3::wasm::draw_budget_bars(canvas(200, 200), budget, js(r#"{"component": "q"}"#)).unwrap_err();
    let text = js_sys::Reflect::get(&JsValue::from(err), &"message".into()).unwrap().as_string().unwrap();
    assert!(text.contains("component"), "{text}");

    // A packed sweep with a budget: its dominant source per cell as
    // categories named by the core's group labels.
    let request = js(r#"{"task": {"sweep": {"mode": ["x","y","z"], "fixedValue": 0.2,
        "u": {"min": -0.03, "max": 0.03, "count": 9}, "v": {"min": -0.03, "max": 0.03, "count": 9},
        "budget": {"tolerances": [{"name": "actuator", "tolerance": 1e-5}, {"name": "tool.x", "tolerance": 5e-5}]}}}}"#);
    let packed = psp3::wasm::run_sweep_packed(
        request,
        &js_sys::Function::new_no_args(""),
        JsValue::UNDEFINED,
        JsValue::UNDEFINED,
    )
    .unwrap();
    let c = canvas(640, 480);
    let frame = psp3::wasm::draw_heatmap_packed(c.clone(), packed, js(r#"{"field": "dominantX"}"#)).unwrap();
    let categories = js_sys::Array::from(&js_sys::Reflect::get(&frame, &"categories".into()).unwrap());
    let describe = response(r#"{"task": {"describe": {}}}"#);
    let groups = js_sys::Reflect::get(&js_sys::Reflect::get(&describe, &"describe".into()).unwrap(), &"budget".into())
        .and_then(|b| js_sys::Reflect::get(&b, &"groups".into()))
        .unwrap();
    let groups = js_sys::Array::from(&groups);
    assert_eq!(categories.length(), groups.length());
    let label = |k: u32| js_sys::Reflect::get(&groups.get(k), &"label".into()).unwrap().as_string().unwrap();
    assert_eq!(categories.get(0).as_string().unwrap(), label(0));
    assert!(colours(&c) >= 4, "only {} colours", colours(&c));
}

/// The canvas text drawer sets the font, baseline and alignment only when
/// they change: a canvas whose text state was left otherwise (by other
/// code, or by the last drawing) gets the same pixels as a fresh one.
#[wasm_bindgen_test]
fn labels_do_not_depend_on_the_canvas_text_state_left_before() {
    let sweep = response(
        r#"{"task": {"sweep": {"mode": ["z","alpha","beta"], "fixedValue": 0.2,
            "u": {"min": -0.5, "max": 0.5, "count": 21}, "v": {"min": -0.5, "max": 0.5, "count": 21}}}}"#,
    );
    let pixels = |c: &HtmlCanvasElement| {
        let ctx: CanvasRenderingContext2d = c.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
        ctx.get_image_data(0.0, 0.0, f64::from(c.width()), f64::from(c.height())).unwrap().data().0
    };
    let options = js(r#"{"field": "det"}"#);
    let fresh = canvas(500, 400);
    psp3::wasm::draw_heatmap(fresh.clone(), sweep.clone(), options.clone()).unwrap();
    let left = canvas(500, 400);
    let ctx: CanvasRenderingContext2d = left.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
    ctx.set_font("bold 40px serif");
    ctx.set_text_baseline("hanging");
    ctx.set_text_align("right");
    psp3::wasm::draw_heatmap(left.clone(), sweep.clone(), options.clone()).unwrap();
    assert!(pixels(&left) == pixels(&fresh), "another text state left on the canvas changed the drawing");
    // Drawn again over the last drawing (its text state left, the sizes measured).
    psp3::wasm::draw_heatmap(fresh.clone(), sweep, options).unwrap();
    assert!(pixels(&left) == pixels(&fresh), "a second drawing differs from the first");
}

/// The page's canvas text ([`psp3::wasm::canvas_area`]: the font, baseline
/// and alignment set only when they change) draws every anchor, rotation
/// and colour as plotters' canvas backend does, pixel for pixel, with
/// measures of other fonts in between.
#[wasm_bindgen_test]
fn labels_are_drawn_as_plotters_draws_them() {
    use plotters::prelude::*;
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    use plotters_canvas::CanvasBackend;

    let (w, h) = (640, 480);
    let (ours, theirs) = (canvas(w, h), canvas(w, h));
    let hooked = psp3::wasm::canvas_area(ours.clone()).unwrap();
    let plain = psp3::PlotBackend::new(CanvasBackend::with_canvas_object(theirs.clone()).unwrap()).into_drawing_area();
    let rotations = [FontTransform::None, FontTransform::Rotate90, FontTransform::Rotate180, FontTransform::Rotate270];
    let mut k = 0;
    for (ih, hp) in [HPos::Left, HPos::Center, HPos::Right].into_iter().enumerate() {
        for (iv, vp) in [VPos::Top, VPos::Center, VPos::Bottom].into_iter().enumerate() {
            for (ir, rot) in rotations.iter().enumerate() {
                let size = if k % 3 == 0 { 15 } else { 12 };
                let colour = RGBColor(40 * ih as u8, 60 * iv as u8, 50 * ir as u8);
                let style = TextStyle::from(("sans-serif", size).into_font())
                    .pos(Pos::new(hp, vp))
                    .transform(rot.clone())
                    .color(&colour);
                let at = (40 + 150 * (k % 4), 40 + 40 * (k / 4));
                // A measure of another font between two labels.
                let other = TextStyle::from(("serif", 20).into_font());
                hooked.estimate_text_size(&format!("m{k}"), &other).unwrap();
                hooked.draw_text(&format!("Ag {k} µm"), &style, at).unwrap();
                plain.draw_text(&format!("Ag {k} µm"), &style, at).unwrap();
                k += 1;
            }
        }
    }
    hooked.present().unwrap();
    plain.present().unwrap();
    let pixels = |c: &HtmlCanvasElement| {
        let ctx: CanvasRenderingContext2d = c.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
        ctx.get_image_data(0.0, 0.0, f64::from(w), f64::from(h)).unwrap().data().0
    };
    assert!(colours(&ours) > 10, "no labels drawn");
    assert!(pixels(&ours) == pixels(&theirs), "the labels differ from plotters' canvas backend's");
}
