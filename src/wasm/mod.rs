//! The WebAssembly face: JSON requests in, JSON responses out, and the
//! plots drawn on a `<canvas>`. Compiled only for `wasm32`.
//!
//! Everything that comes from JavaScript goes through `JSON.stringify` and
//! [`from_json`](crate::api::from_json), so a wrong field is reported by
//! its path. Every error is a `JsError` whose message is the JSON text of
//! an [`ApiError`]: `{"field": "task.sweep.u.count", "message": "..."}`.
//! Draw on the main thread: plotters measures text through the DOM, which
//! a worker does not have.

// wasm-bindgen exports must be `pub`; JavaScript reaches them, Rust does not.
#![allow(unreachable_pub)]

mod packed;
mod types;

use packed::{packed_field_names, unpack};
pub use packed::{run_sweep_assembled, run_sweep_packed, run_sweep_part};

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_2;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::{Clamped, JsCast};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, ImageData};

use crate::api::{to_json_with_nulls, ApiError};
use crate::api::{DesignResult, DesignRowOut};
use crate::plot::{
    self, BudgetBarsData, BudgetBarsOptions, DesignChartOptions, HeatmapData, HeatmapField, HeatmapOptions,
    HistogramData, HistogramOptions, PlotBackend, PlotError, PlotFrame, RobotData, RobotView, SeriesData,
    SeriesOptions,
};

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

/// A `JsError` whose message is the JSON text of `{field, message}`.
fn error(field: &str, message: &str) -> JsError {
    api_error(&ApiError::new(field, message))
}

fn api_error(e: &ApiError) -> JsError {
    match to_json_with_nulls(e) {
        Ok(text) => JsError::new(&text),
        Err(_) => JsError::new(&e.message),
    }
}

/// JSON text of a JS value: a string is taken as JSON text already.
fn json_of(value: &JsValue, what: &str) -> Result<String, JsError> {
    if let Some(text) = value.as_string() {
        return Ok(text);
    }
    js_sys::JSON::stringify(value)
        .ok()
        .and_then(|s| s.as_string())
        .ok_or_else(|| error(what, "is missing or not JSON-serialisable"))
}

/// Deserialises `value` (an object or JSON text), naming the failing field
/// as `what.path`.
fn from_js<T: DeserializeOwned>(value: &JsValue, what: &str) -> Result<T, JsError> {
    let text = json_of(value, what)?;
    crate::api::from_json(&text).map_err(|e| json_error(what, &e))
}

/// The `JsError` of `e`, a JSON error in the value named `what`. Out of
/// line: inlined, it would be copied into every type's [`from_js`].
#[inline(never)]
fn json_error(what: &str, e: &crate::api::JsonError) -> JsError {
    let field = if e.path.is_empty() { what.to_owned() } else { format!("{what}.{}", e.path) };
    error(&field, &e.message)
}

/// A response part: the bare result, or the `{"<key>": result}` response
/// around it, as an object or as JSON text. `T` is what the plot reads of
/// the result (unknown fields are ignored), so error paths read
/// `sweep.u.count` either way.
fn result_from_js<T: DeserializeOwned>(value: JsValue, key: &str) -> Result<T, JsError> {
    from_js(&result_of(value, key)?, key)
}

/// The result in `value` (see [`result_from_js`]): `value[key]` if that
/// is an object, else `value`, JSON text parsed first. Not generic, so
/// not copied into every type's [`result_from_js`].
fn result_of(value: JsValue, key: &str) -> Result<JsValue, JsError> {
    let value = match value.as_string() {
        Some(text) => js_sys::JSON::parse(&text).map_err(|_| error(key, "is not JSON text"))?,
        None => value,
    };
    if value.is_object() {
        if let Ok(inner) = js_sys::Reflect::get(&value, &JsValue::from_str(key)) {
            if inner.is_object() {
                return Ok(inner);
            }
        }
    }
    Ok(value)
}

/// A plain JS object of `value`, through JSON text (`JSON.parse` of
/// serde_json's output, by [`to_json_with_nulls`]: the serializer that
/// writes the responses, so every type has one `Serialize` instance).
fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    js_of(to_json_with_nulls(value))
}

/// The JS value of JSON text, or the error that gave none. Not generic,
/// so not copied into every type's [`to_js`].
fn js_of(text: Result<String, serde_json::Error>) -> Result<JsValue, JsError> {
    let text = text.map_err(|e| error("", &e.to_string()))?;
    js_sys::JSON::parse(&text).map_err(|_| error("", "result is not JSON"))
}

/// Runs a request and returns the response as plain objects.
///
/// # Errors
///
/// The [`ApiError`] JSON of `run_json`.
#[wasm_bindgen(unchecked_return_type = "ApiResponse")]
pub fn run(#[wasm_bindgen(unchecked_param_type = "ApiRequest | string")] request: JsValue) -> Result<JsValue, JsError> {
    let text = json_of(&request, "request")?;
    let response = crate::run_json(&text).map_err(|e| api_error(&e))?;
    js_sys::JSON::parse(&response).map_err(|_| error("", "response is not JSON"))
}

/// Runs a request given as JSON text; returns the response as JSON text.
///
/// # Errors
///
/// The [`ApiError`] JSON, e.g. `{"field": "task.sweep.u", "message": ...}`.
#[wasm_bindgen]
pub fn run_json(request: &str) -> Result<String, JsError> {
    crate::run_json(request).map_err(|e| api_error(&e))
}

/// Draws on a canvas through plotters; heatmap cells go through one
/// `putImageData`.
fn with_canvas<T>(
    canvas: HtmlCanvasElement,
    draw: impl FnOnce(&DrawingArea<PlotBackend<'_, CanvasBackend>, Shift>) -> Result<T, PlotError>,
) -> Result<T, JsError> {
    let root = canvas_area(canvas)?;
    let fail = |e: PlotError| error("plot", &e.to_string());
    let out = draw(&root).map_err(fail)?;
    root.present().map_err(|e| fail(e.into()))?;
    Ok(out)
}

/// The drawing area of [`with_canvas`]. Not generic, so not copied into
/// every draw export. Public for `tests/wasm_browser.rs`, which holds its
/// text drawing to plotters' canvas backend; not part of the api.
#[doc(hidden)]
pub fn canvas_area(
    canvas: HtmlCanvasElement,
) -> Result<DrawingArea<PlotBackend<'static, CanvasBackend>, Shift>, JsError> {
    let context = canvas
        .get_context("2d")
        .ok()
        .flatten()
        .and_then(|c| c.dyn_into::<CanvasRenderingContext2d>().ok())
        .ok_or_else(|| error("canvas", "has no 2d context"))?;
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or_else(|| error("canvas", "has no 2d context"))?;
    // What the canvas's text state is, as far as this drawing knows.
    let text_state = std::rc::Rc::new(RefCell::new(TextState::default()));
    let (measurer, writer, state) = (context.clone(), context.clone(), text_state.clone());
    let backend = PlotBackend::new(backend)
        .blit_hook(move |pos, size, rgb| put_rgb(&context, pos, size, rgb))
        .measure_text(move |text, font| measure(&measurer, text, font, &state))
        .text_hook(move |t| fill_text(&writer, t, &text_state));
    Ok(backend.into_drawing_area())
}

/// The canvas's font, `textBaseline` and `textAlign` as last set by this
/// drawing (empty: not known).
#[derive(Default, Clone)]
struct TextState {
    font: String,
    baseline: &'static str,
    align: &'static str,
}

/// Draws `t` as plotters' canvas backend does (rotated about its anchor,
/// `rgba(…)` fill), setting the font, baseline and alignment only when
/// they differ from `state`: setting a font parses CSS, and plotters sets
/// all three before every label (1.5 ms of a map's redraw).
fn fill_text(context: &CanvasRenderingContext2d, t: &plot::CanvasText<'_>, state: &RefCell<TextState>) -> bool {
    if t.color.alpha == 0.0 {
        return true;
    }
    let (x, y) = (f64::from(t.pos.0), f64::from(t.pos.1));
    // Rotated about the anchor between a save and a restore, which brings
    // back the text state of the save: `before`.
    let before = (t.quarter_turns != 0).then(|| state.borrow().clone());
    let at = if before.is_some() {
        context.save();
        if context.translate(x, y).and_then(|_| context.rotate(f64::from(t.quarter_turns) * FRAC_PI_2)).is_err() {
            context.restore();
            return false;
        }
        (0.0, 0.0)
    } else {
        (x, y)
    };
    {
        let mut s = state.borrow_mut();
        if s.baseline != t.baseline {
            context.set_text_baseline(t.baseline);
            s.baseline = t.baseline;
        }
        if s.align != t.align {
            context.set_text_align(t.align);
            s.align = t.align;
        }
        if s.font != t.font {
            context.set_font(t.font);
            t.font.clone_into(&mut s.font);
        }
    }
    let (r, g, b) = t.color.rgb;
    context.set_fill_style_str(&format!("rgba({r},{g},{b},{})", t.color.alpha));
    let drawn = context.fill_text(t.text, at.0, at.1).is_ok();
    if let Some(before) = before {
        context.restore();
        *state.borrow_mut() = before;
    }
    drawn
}

/// Text size by the canvas' `measureText` (plotters' own measure builds a
/// styled `<span>`, which the page's CSP forbids). Height: the font size,
/// as the canvas backend lays text out by it.
///
/// Setting a font (parsing CSS) is what a measure costs, and a redraw
/// measures the same labels again (2 ms of a map's redraw), so sizes are
/// kept by (font, text): the plots use the generic CSS families, whose
/// metrics do not change while the page lives. A text not measured
/// before (a colour bar's new values) sets the font only when `state`
/// says it differs, and leaves it set for [`fill_text`].
fn measure(
    context: &CanvasRenderingContext2d,
    text: &str,
    font: &str,
    state: &RefCell<TextState>,
) -> Option<(u32, u32)> {
    /// Sizes kept at most; the cache starts over when full.
    const KEPT: usize = 4096;
    thread_local! {
        static MEASURED: RefCell<BTreeMap<(String, String), (u32, u32)>> = const { RefCell::new(BTreeMap::new()) };
    }
    let key = (font.to_owned(), text.to_owned());
    if let Some(size) = MEASURED.with(|m| m.borrow().get(&key).copied()) {
        return Some(size);
    }
    {
        let mut s = state.borrow_mut();
        if s.font != font {
            context.set_font(font);
            font.clone_into(&mut s.font);
        }
    }
    let width = context.measure_text(text).ok().map(|m| m.width());
    let size = (width?.ceil() as u32, plot::font_px(font)?);
    MEASURED.with(|m| {
        let mut m = m.borrow_mut();
        if m.len() >= KEPT {
            m.clear();
        }
        m.insert(key, size);
    });
    Some(size)
}

/// Puts an RGB image on the canvas at `pos`; false if the browser refuses.
fn put_rgb(context: &CanvasRenderingContext2d, (x, y): (i32, i32), (w, h): (u32, u32), rgb: &[u8]) -> bool {
    let n = w as usize * h as usize;
    if n == 0 || rgb.len() < 3 * n {
        return n == 0;
    }
    let mut rgba = Vec::with_capacity(4 * n);
    for p in rgb[..3 * n].chunks_exact(3) {
        rgba.extend_from_slice(&[p[0], p[1], p[2], 255]);
    }
    match ImageData::new_with_u8_clamped_array_and_sh(Clamped(&rgba), w, h) {
        Ok(image) => context.put_image_data(&image, f64::from(x), f64::from(y)).is_ok(),
        Err(_) => false,
    }
}

/// Draws a sweep heatmap on `canvas`; returns where the cells are.
///
/// `sweep`: a `SweepResult` or the `{sweep: ...}` response around it, as
/// an object or as JSON text (e.g. straight from `run_json`).
///
/// # Errors
///
/// `{field: "sweep.…" | "options.…" | "canvas" | "plot", message}`.
#[wasm_bindgen(unchecked_return_type = "PlotFrame")]
pub fn draw_heatmap(
    canvas: HtmlCanvasElement,
    #[wasm_bindgen(unchecked_param_type = "SweepResult | { sweep: SweepResult } | string")] sweep: JsValue,
    #[wasm_bindgen(unchecked_param_type = "HeatmapOptions")] options: JsValue,
) -> Result<JsValue, JsError> {
    let sweep: HeatmapData = result_from_js(sweep, "sweep")?;
    let options: HeatmapOptions = from_js(&options, "options")?;
    let frame = with_canvas(canvas, |area| plot::draw_heatmap(area, &sweep, &options))?;
    to_js(&frame)
}

/// [`draw_heatmap`] for a sweep packed by [`run_sweep_packed`].
///
/// # Errors
///
/// As [`draw_heatmap`]; `packed.status` / `packed.values` when the arrays
/// do not fit the grid.
#[wasm_bindgen(unchecked_return_type = "PlotFrame")]
pub fn draw_heatmap_packed(
    canvas: HtmlCanvasElement,
    #[wasm_bindgen(unchecked_param_type = "PackedSweep")] packed: JsValue,
    #[wasm_bindgen(unchecked_param_type = "HeatmapOptions")] options: JsValue,
) -> Result<JsValue, JsError> {
    let get = |k: &str| js_sys::Reflect::get(&packed, &JsValue::from_str(k)).unwrap_or(JsValue::UNDEFINED);
    let meta: HeatmapData = from_js(&get("meta"), "packed.meta")?;
    let status = get("status")
        .dyn_into::<js_sys::Uint8Array>()
        .map_err(|_| error("packed.status", "must be a Uint8Array"))?
        .to_vec();
    let values = get("values")
        .dyn_into::<js_sys::Float64Array>()
        .map_err(|_| error("packed.values", "must be a Float64Array"))?;
    let fields = packed_field_names(&get("fields"))?;
    let options: HeatmapOptions = from_js(&options, "options")?;
    let sweep = unpack(meta, status, &values, &fields, &[options.field, HeatmapField::Det])?;
    let frame = with_canvas(canvas, |area| plot::draw_heatmap(area, &sweep, &options))?;
    to_js(&frame)
}

/// The grid cell under pixel (`px`, `py`) of a heatmap drawn with `frame`
/// (what [`draw_heatmap`] returned), by [`PlotFrame::cell_at`]: the same
/// rule the raster is drawn by; `null` outside the grid. With `sweep`, the
/// data the map was drawn from (the `PackedSweep`, or the `SweepResult` or
/// `{sweep}` response), the read-out has the cell's status, its meaning
/// and the drawn field's value in the map's units
/// ([`PlotFrame::readout_at`]), so the hover says what the colour bar
/// says.
///
/// # Errors
///
/// `{field: "frame.…", message}` when `frame` is not a `PlotFrame`.
#[wasm_bindgen(unchecked_return_type = "HeatmapCell | null")]
pub fn heatmap_cell(
    #[wasm_bindgen(unchecked_param_type = "PlotFrame")] frame: JsValue,
    px: f64,
    py: f64,
    #[wasm_bindgen(unchecked_optional_param_type = "PackedSweep | SweepResult | { sweep: SweepResult }")]
    sweep: JsValue,
) -> Result<JsValue, JsError> {
    let frame: PlotFrame = from_js(&frame, "frame")?;
    let readout = if sweep.is_object() {
        let inner = get(&sweep, "sweep").filter(JsValue::is_object).unwrap_or(sweep);
        frame.readout_at(px, py, |i| cell_of(&inner, frame.field.as_deref(), i))
    } else {
        frame.readout_at(px, py, |_| None)
    };
    match readout {
        Some(r) => to_js(&r),
        None => Ok(JsValue::NULL),
    }
}

/// Where grid cell (`iu`, `iv`) of a heatmap drawn with `frame` lies, in
/// canvas pixels: `[left, top, width, height]` by
/// [`PlotFrame::cell_rect`], the inverse of the rule `heatmap_cell` finds
/// cells by; `null` outside the grid. For a cell cursor.
///
/// # Errors
///
/// `{field: "frame.…", message}` when `frame` is not a `PlotFrame`.
#[wasm_bindgen(unchecked_return_type = "[number, number, number, number] | null")]
pub fn heatmap_cell_rect(
    #[wasm_bindgen(unchecked_param_type = "PlotFrame")] frame: JsValue,
    iu: usize,
    iv: usize,
) -> Result<JsValue, JsError> {
    let frame: PlotFrame = from_js(&frame, "frame")?;
    match frame.cell_rect(iu, iv) {
        Some(r) => to_js(&r),
        None => Ok(JsValue::NULL),
    }
}

/// Draws a design chart (a `design` task's answer: the `DesignResult`, the
/// `{design}` response around it, or its JSON text; the rows of several
/// `rows` blocks concatenated in order are one chart) on `canvas`: the
/// index `options.index` over the two parameters, by
/// [`plot::draw_design_chart`]. Returns its `PlotFrame` (`field` is the
/// index's name).
///
/// # Errors
///
/// `{field: "design.…" | "options.…" | "canvas" | "plot", message}`.
#[wasm_bindgen(unchecked_return_type = "PlotFrame")]
pub fn draw_design_chart(
    canvas: HtmlCanvasElement,
    #[wasm_bindgen(unchecked_param_type = "DesignResult | { design: DesignResult } | string")] chart: JsValue,
    #[wasm_bindgen(unchecked_param_type = "DesignChartOptions")] options: JsValue,
) -> Result<JsValue, JsError> {
    let chart: DesignResult = result_from_js(chart, "design")?;
    let options: DesignChartOptions = from_js(&options, "options")?;
    let frame = with_canvas(canvas, |area| plot::draw_design_chart(area, &chart, &options))?;
    to_js(&frame)
}

/// The design under pixel (`px`, `py`) of a chart drawn with `frame` (what
/// [`draw_design_chart`] returned), by the frame's cell rule (the one the
/// raster is painted by): its parameter values (SI, to load it), the
/// index's value in the chart's units and why it has none
/// ([`plot::design_cell`]); `null` outside the grid. `chart` is the
/// `DesignResult` the chart was drawn from; only the row under the pixel
/// is read.
///
/// # Errors
///
/// `{field: "frame.…" | "design.designs[i].…", message}`.
#[wasm_bindgen(unchecked_return_type = "DesignCell | null")]
pub fn design_cell(
    #[wasm_bindgen(unchecked_param_type = "PlotFrame")] frame: JsValue,
    px: f64,
    py: f64,
    #[wasm_bindgen(unchecked_param_type = "DesignResult")] chart: JsValue,
) -> Result<JsValue, JsError> {
    let frame: PlotFrame = from_js(&frame, "frame")?;
    let designs = get(&chart, "designs").ok_or_else(|| error("design.designs", "is missing"))?;
    let Some((iu, iv)) = frame.cell_at(px, py) else {
        return Ok(JsValue::NULL);
    };
    let i = iv * frame.u.count + iu;
    let row = match js_sys::Reflect::get_u32(&designs, i as u32) {
        Ok(r) if r.is_object() => Some(from_js::<DesignRowOut>(&r, &format!("design.designs[{i}]"))?),
        _ => None,
    };
    match plot::design_cell(&frame, px, py, |_| row) {
        Some(c) => to_js(&c),
        None => Ok(JsValue::NULL),
    }
}

/// `object[key]`, if it is neither `undefined` nor `null`.
fn get(object: &JsValue, key: &str) -> Option<JsValue> {
    js_sys::Reflect::get(object, &JsValue::from_str(key)).ok().filter(|v| !v.is_undefined() && !v.is_null())
}

/// Cell `i`'s status and SI value of `field` in a packed sweep
/// (`{meta, fields, status, values}`; no value where it has no such
/// field) or a `SweepResult` (the field at describe's key path); `None`
/// without a status.
fn cell_of(sweep: &JsValue, field: Option<&str>, i: usize) -> Option<(u8, Option<f64>)> {
    let at = |array: &JsValue, k: usize| js_sys::Reflect::get_u32(array, k as u32).ok().and_then(|v| v.as_f64());
    let status_array = get(sweep, "status")?;
    let status = at(&status_array, i)?;
    let value = field.and_then(|name| match get(sweep, "values") {
        Some(values) => {
            let k = packed_field_names(&get(sweep, "fields")?).ok()?.iter().position(|n| *n == name)?;
            let cells = js_sys::Reflect::get(&status_array, &JsValue::from_str("length")).ok()?.as_f64()? as usize;
            at(&values, k * cells + i)
        }
        None => {
            let info = crate::api::field_info(name)?;
            let grid = info.key.split('.').try_fold(sweep.clone(), |o, k| get(&o, k))?;
            let grid = match info.index {
                Some(k) => js_sys::Reflect::get_u32(&grid, k as u32).ok()?,
                None => grid,
            };
            at(&grid, i)
        }
    });
    Some((status as u8, value))
}

/// Draws the robot of an analysis on `canvas`.
///
/// # Errors
///
/// `{field: "analysis.…" | "view.…" | "canvas" | "plot", message}`.
#[wasm_bindgen]
pub fn draw_robot(
    canvas: HtmlCanvasElement,
    #[wasm_bindgen(unchecked_param_type = "AnalysisResult | { analysis: AnalysisResult } | string")] analysis: JsValue,
    #[wasm_bindgen(unchecked_optional_param_type = "RobotView")] view: JsValue,
) -> Result<(), JsError> {
    let analysis: RobotData = result_from_js(analysis, "analysis")?;
    let view: RobotView =
        if view.is_undefined() || view.is_null() { RobotView::default() } else { from_js(&view, "view")? };
    with_canvas(canvas, |area| plot::draw_robot(area, &analysis, &view))
}

/// Draws trajectory series on `canvas`.
///
/// # Errors
///
/// `{field: "trajectory.…" | "options.…" | "canvas" | "plot", message}`.
#[wasm_bindgen]
pub fn draw_series(
    canvas: HtmlCanvasElement,
    #[wasm_bindgen(unchecked_param_type = "TrajectoryResult | { trajectory: TrajectoryResult } | string")]
    trajectory: JsValue,
    #[wasm_bindgen(unchecked_param_type = "SeriesOptions")] options: JsValue,
) -> Result<(), JsError> {
    let traj: SeriesData = result_from_js(trajectory, "trajectory")?;
    let options: SeriesOptions = from_js(&options, "options")?;
    with_canvas(canvas, |area| plot::draw_series(area, &traj, &options))
}

/// Draws a pose component's Monte-Carlo histogram (`null`: no run to draw).
///
/// # Errors
///
/// `{field: "specification.…" | "options.…" | "canvas" | "plot", message}`.
#[wasm_bindgen(unchecked_return_type = "HistogramFrame | null")]
pub fn draw_histogram(
    canvas: HtmlCanvasElement,
    #[wasm_bindgen(unchecked_param_type = "SpecificationResult | string")] specification: JsValue,
    #[wasm_bindgen(unchecked_param_type = "HistogramOptions")] options: JsValue,
) -> Result<JsValue, JsError> {
    let data: HistogramData = result_from_js(specification, "specification")?;
    let options: HistogramOptions = from_js(&options, "options")?;
    to_js(&with_canvas(canvas, |area| plot::draw_histogram(area, &data, &options))?)
}

/// Draws the ranked contributions of the error sources to one pose
/// component of a budget result (the core ranks them; the chart shows the
/// spec and the worst-case and statistical totals as lines).
///
/// # Errors
///
/// `{field: "budget.…" | "options.…" | "canvas" | "plot", message}`.
#[wasm_bindgen(unchecked_return_type = "BarsFrame")]
pub fn draw_budget_bars(
    canvas: HtmlCanvasElement,
    #[wasm_bindgen(unchecked_param_type = "BudgetResult | { budget: BudgetResult } | string")] budget: JsValue,
    #[wasm_bindgen(unchecked_param_type = "BudgetBarsOptions")] options: JsValue,
) -> Result<JsValue, JsError> {
    let data: BudgetBarsData = result_from_js(budget, "budget")?;
    let options: BudgetBarsOptions = from_js(&options, "options")?;
    to_js(&with_canvas(canvas, |area| plot::draw_budget_bars(area, &data, &options))?)
}
