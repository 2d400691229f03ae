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

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use serde::de::DeserializeOwned;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::{Clamped, JsCast};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, ImageData};

use crate::api::{check_packed_lengths, ApiError, PACKED_FIELDS};
use crate::plot::{
    self, HeatmapData, HeatmapField, HeatmapOptions, HistogramData, HistogramOptions, PlotBackend, PlotError,
    PlotFrame, RobotData, RobotView, SeriesData, SeriesOptions,
};

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &str = r#"
/** SI units (m, rad) throughout. See src/api/request.rs. */
/** Named Api* so they do not shadow the Fetch API's Request/Response. */
export interface ApiRequest {
  geometry?: { a?: number; legAngles?: [number, number, number];
               branchAngles?: [number, number, number]; h?: number };
  limits?: { stroke?: [number, number]; branchLength?: [number, number | null];
             maxTilt?: number | null };
  task: Task;
}
export type PoseVariable = "x" | "y" | "z" | "alpha" | "beta" | "gamma";
export type Vec3 = [number, number, number];
export type ModeMatrixKind = "poseRates" | "twist";
export type Task =
  | { modes: {} }
  | { analysis: AnalysisTask }
  | { forward: { q: Vec3; initialPose?: [number, number, number, number, number, number] } }
  | { trajectory: TrajectoryTask }
  | { sweep: SweepTask }
  | { specification: SpecificationTask }
  | { describe: {} };
export interface AnalysisTask {
  mode: PoseVariable[]; inputs: Vec3; branch?: string; modeMatrix?: ModeMatrixKind;
  actuatorTolerance?: Vec3; poseTolerance?: Vec3;
  wrench?: [number, number, number, number, number, number];
  inputRates?: Vec3; inputAccelerations?: Vec3; rankTolerance?: number;
}
export type PathInput =
  | { line: { start: Vec3; end: Vec3 } }
  | { circle: { center: Vec3; radius: number; axes?: [number, number]; turns?: number } }
  | { helix: { center: Vec3; radius: number; axes?: [number, number]; pitch: number; turns?: number } }
  | { samples: { times: number[]; inputs: Vec3[] } };
export interface TrajectoryTask {
  mode: PoseVariable[]; path: PathInput; duration?: number; samples?: number;
  timing?: "uniform" | "cycloidal"; branch?: string;
}
export interface AxisInput { min: number; max: number; count: number }
export interface SweepTask {
  mode: PoseVariable[]; fixedIndex?: number; fixedValue: number; u: AxisInput; v: AxisInput;
  branch?: string; modeMatrix?: ModeMatrixKind; actuatorTolerance?: Vec3;
  poseTolerance?: Vec3; refineBoundary?: boolean; refineExtremes?: boolean;
  poseSpec?: PoseSpec; weights?: Vec3; requireReachable?: boolean; exactChecks?: boolean;
}
/** Half-widths, m or rad; omitted or null: not constrained. */
export interface PoseSpec {
  x?: number | null; y?: number | null; z?: number | null;
  alpha?: number | null; beta?: number | null; gamma?: number | null;
}
export type Distribution = "uniform" | "normal";
export interface SpecificationTask {
  mode: PoseVariable[]; inputs: Vec3; branch?: string; poseSpec: PoseSpec; weights?: Vec3;
  actuatorTolerance?: Vec3; exact?: boolean;
  monteCarlo?: { samples?: number; seed?: number; distribution?: Distribution; bins?: number };
}

/** See src/api/response.rs. null = undefined/unbounded there. */
export type ApiResponse =
  | { modes: ModesResult } | { analysis: AnalysisResult } | { forward: ForwardResult }
  | { trajectory: TrajectoryResult } | { sweep: SweepResult } | { describe: DescribeResult }
  | { specification: SpecificationResult };
export interface RobotEcho {
  a: number; legAngles: Vec3; branchAngles: Vec3; h: number; stroke: [number, number];
  branchLength: [number, number | null]; maxTilt: number | null;
}
export interface ModesResult {
  robot: RobotEcho;
  modes: { variables: [string, string, string]; name: string; feasible: boolean; rank: number; reason: string }[];
}
export interface PoseOut { x: number; y: number; z: number; alpha: number; beta: number; gamma: number }
export interface Violation { limit: string; leg: number; value: number; min: number | null; max: number | null }
export interface ConfigurationOut {
  branch: string; pose: PoseOut; q: Vec3; b: Vec3; residual: number; iterations: number;
  inWorkspace: boolean; violations: Violation[];
}
export type Matrix = number[][];
export interface JacobiansOut {
  jac: Matrix; jms: Matrix; jijm: Matrix | null; jc: Matrix; jfijm: Matrix | null;
  jdjm: Matrix | null; jacOverall: Matrix; joijm: Matrix; jodjm: Matrix | null;
  mode: { kind: ModeMatrixKind; rows: [string, string, string]; matrix: Matrix | null;
          inverse: Matrix | null; other: Matrix | null };
}
export interface SingularityOut {
  rankTolerance: number; detJac: number; rankJms: number; rankJc: number; detJfijm: number;
  condJfijm: number | null; sigmaMinJfijm: number; detMode: number; condMode: number | null;
  sigmaMinMode: number; singular: string[]; nearSingular: boolean;
}
export interface DirectSensitivityOut {
  actuatorTolerance: Vec3; maxError: Vec3; planarPair: [string, string]; planarNorm: number;
  volume: number; vertices: Vec3[];
  ballPosition: number | null; ballRotation: number | null;
}
export interface InverseSensitivityOut {
  poseTolerance: Vec3; bounded: boolean; maxActuatorError: Vec3 | null; volume: number | null;
  vertices: Vec3[] | null; ballPosition: number | null; ballRotation: number | null;
}
export interface RobotPointsOut {
  base: [Vec3, Vec3, Vec3]; spherical: [Vec3, Vec3, Vec3]; centre: Vec3; tip: Vec3;
  normal: Vec3; branches: [Vec3, Vec3, Vec3];
}
type Vec6 = [number, number, number, number, number, number];
export interface AnalysisResult {
  robot: RobotEcho; mode: [string, string, string]; inputs: Vec3; solutions: ConfigurationOut[];
  points: RobotPointsOut; chosen: number; jacobians: JacobiansOut; singularity: SingularityOut;
  sensitivity: { direct: DirectSensitivityOut | null; inverse: InverseSensitivityOut };
  statics: { wrench: Vec6; forces: Vec3 } | null;
  velocity: { inputRates: Vec3; qDot: Vec3; twist: Vec6; poseRates: Vec6; bDot: Vec3 } | null;
  acceleration: { inputAccelerations: Vec3; qDdot: Vec3; twistDot: Vec6;
                  poseAccelerations: Vec6; bDdot: Vec3 } | null;
}
export interface ForwardResult { robot: RobotEcho; configuration: ConfigurationOut }
type Series = (number | null)[];
export interface TrajectoryResult {
  robot: RobotEcho; mode: [string, string, string]; times: number[];
  failures: (string | null)[]; inWorkspace: boolean[]; inputs: [number[], number[], number[]];
  q: [Series, Series, Series]; pose: [Series, Series, Series, Series, Series, Series];
  b: [Series, Series, Series]; qDot: [Series, Series, Series]; qDdot: [Series, Series, Series];
  poseRates: [Series, Series, Series, Series, Series, Series];
  poseAccelerations: [Series, Series, Series, Series, Series, Series];
}
export interface Refined { value: number; u: number; v: number; evaluations: number }
export interface Extreme { value: number; u: number; v: number; refined?: Refined }
/** byStatus[code]: cells with that status (DescribeResult.statuses). */
export interface Coverage { cells: number; reachable: number; fraction: number; byStatus: number[] }
type PoseSpecEcho = { x: number | null; y: number | null; z: number | null;
  alpha: number | null; beta: number | null; gamma: number | null };
export interface ExactCheck {
  worst: Vec6; linear: Vec6; ratio: Vec6N; worstAt: Vec3[]; holds: boolean; failedSolves: number;
}
export interface FirstOrderCheck { at: string; u: number; v: number; actuatorTolerance: Vec3; ratio: number | null; reliable: boolean }
export interface Guarantee {
  min: Extreme | null; binding: PoseVariable | null;
  poseSpec: PoseSpecEcho;
  weights: Vec3; actuatorTolerance: Vec3 | null; requireReachable: boolean; regionOk: boolean;
  failure: string | null; exact: ExactCheck | null;
}
/** Cell (iu, iv) is at index iv * u.count + iu. */
export interface SweepResult {
  robot: RobotEcho; mode: [string, string, string]; fixedIndex: number; fixedValue: number;
  axisNames: [string, string]; planarPair: [string, string]; u: AxisInput; v: AxisInput;
  uValues: number[]; vValues: number[];
  /** Codes of DescribeResult.statuses. */
  status: number[];
  det: Series; directMax: [Series, Series, Series]; planarNorm: Series; directVolume: Series;
  inverseMax: [Series, Series, Series]; inverseVolume: Series;
  /** s* per cell, present with a poseSpec. */
  guaranteed?: Series;
  maximax: [Extreme | null, Extreme | null, Extreme | null]; maximaxPlanarNorm: Extreme | null;
  minimax: [Extreme | null, Extreme | null, Extreme | null];
  reachableCount: number; singularCount: number; coverage: Coverage; guarantee: Guarantee | null;
  firstOrderChecks: FirstOrderCheck[];
}
type Vec6N = [number | null, number | null, number | null, number | null, number | null, number | null];
export interface SpecificationResult {
  robot: RobotEcho; mode: [string, string, string]; inputs: Vec3; branch: string; pose: Vec6;
  poseJacobian: Matrix; weights: Vec3;
  poseSpec: PoseSpecEcho;
  guaranteed: {
    scale: number | null; actuatorTolerance: Vec3 | null; binding: PoseVariable | null;
    components: { name: PoseVariable; spec: number | null; perScale: number; linear: number | null;
                  margin: number | null }[];
  };
  paperIndex: { poseTolerance: Vec3; maxActuatorError: Vec3 | null; ratio: Vec3 | null; note: string } | null;
  checked: { actuatorTolerance: Vec3; source: "guaranteed" | "given" } | null;
  uncheckedReason: string | null;
  exact: ExactCheck | null;
  monteCarlo: {
    samples: number; seed: number; distribution: Distribution; sigma: Vec3 | null; failedSolves: number;
    components: { name: PoseVariable; mean: number | null; std: number | null; q95: number | null;
                  q99: number | null; q999: number | null; outside: number | null;
                  histogram: { min: number; max: number; counts: number[] } }[];
  } | null;
}
/** A sweep from run_sweep_packed: the per-cell arrays of `meta` are empty;
 *  `values` holds the fields of DescribeResult.fields one after another
 *  (each status.length long), NaN for null. */
export interface PackedSweep { meta: SweepResult; status: Uint8Array; values: Float64Array }
export interface StatusInfo { code: number; name: string; meaning: string; reachable: boolean }
export type FieldUnit = "none" | "input" | "planarPair" | "inputProduct" | "actuator" | "actuatorProduct";
export interface FieldInfo {
  name: string; key: string; index: number | null; label: string; unit: FieldUnit; meaning: string;
}
export interface UnitInfo { si: string; shown: string; factor: number }
export interface DescribeResult {
  statuses: StatusInfo[]; fields: FieldInfo[];
  variables: { name: PoseVariable; symbol: string; kind: "length" | "angle" }[];
  units: { length: UnitInfo; angle: UnitInfo; force: UnitInfo; moment: UnitInfo };
  limits: { maxGrid: number; maxCells: number; maxSamples: number; firstOrderRatio: number };
  defaults: {
    rankTolerance: number; actuatorTolerance: number; poseTolerance: number; duration: number;
    samples: number; turns: number;
    sweepFixedIndex: { mode: [string, string, string]; fixedIndex: number | null }[];
  };
  branches: { named: string[]; numberedPrefix: string };
  specification: {
    components: PoseVariable[]; units: { length: UnitInfo; angle: UnitInfo };
    distributions: { name: Distribution; meaning: string }[]; normalSigmasPerTolerance: number;
    quantiles: number[];
    defaults: { weight: number; exact: boolean; samples: number; seed: number; distribution: Distribution;
                bins: number };
    limits: { halfWidthRange: [number, number]; maxTolerance: number; weightRange: [number, number];
              maxSamples: number; maxSeed: number; maxBins: number };
    paperIndexNote: string;
  };
}
/** The message of every error thrown by this module, as JSON text. */
export interface ApiError { field: string; message: string }

/** Which sweep grid to show. */
export type HeatmapField =
  | "det" | "planarNorm" | "directVolume" | "inverseVolume"
  | "directMax0" | "directMax1" | "directMax2"
  | "inverseMax0" | "inverseMax1" | "inverseMax2";
export interface HeatmapOptions {
  field: HeatmapField;
  marks?: {
    /** maximax (directMax, planarNorm) / minimax (inverseMax) marker; default true. */
    extreme?: boolean;
    /** Current pose [u, v] in SI units; default none. */
    pose?: [number, number] | null;
    /** det = 0 contour; default true. */
    contour?: boolean;
    /** A level of the field (SI) whose contour is drawn; default none. */ threshold?: number | null;
  };
  /** log10 colour scale (not for det); default false. */
  logScale?: boolean;
  /** Cells pass (value ≥ marks.threshold) or fail, in two colours; default false. */ passFail?: boolean;
  /** Set the canvas backing store to CSS size × devicePixelRatio and pass
   *  devicePixelRatio here: fonts and lines scale by it. Default 1. */
  pixelRatio?: number;
}
/** Returned by draw_heatmap. Pixels are canvas backing-store pixels
 *  (event.offsetX * devicePixelRatio). Plot area: columns left..right,
  *  rows top..bottom (inclusive); heatmap_cell finds the cell under a pixel:
 *  the one whose centre is nearest to pixel (floor(px), floor(py)), a pixel
 *  on a border belonging to the cell right of it / below it
 *  (PlotFrame::cell_at in src/plot/heatmap/frame.rs is the rule).
 *  Shown value = SI value * factor, in unit. */
export interface PlotFrame {
  left: number; right: number; top: number; bottom: number;
  uLeft: number; uRight: number; vTop: number; vBottom: number;
  u: AxisInput; v: AxisInput; uName: string; vName: string;
  uFactor: number; uUnit: string; vFactor: number; vUnit: string;
  valueFactor: number; valueUnit: string; valueLabel: string;
}
/** A grid cell of heatmap_cell: index = iv * u.count + iu. */
export interface HeatmapCell { iu: number; iv: number; index: number }
export interface RobotView {
  /** rad, default 0.6 */ yaw?: number;
  /** rad, default 0.35 */ pitch?: number;
  /** Magnification of errors at the tip (XYZ modes); null/omitted = auto. */
  errorScale?: number | null;
  /** Error parallelepiped in input coordinates, top right; default true. */
  inset?: boolean;
  pixelRatio?: number;
}
export type SeriesQuantity =
  | "inputs" | "q" | "pose" | "parasitic" | "b" | "qDot" | "qDdot" | "poseRates" | "poseAccelerations";
export interface SeriesOptions { quantity: SeriesQuantity; pixelRatio?: number }
export interface HistogramOptions { component: PoseVariable; pixelRatio?: number }
/** draw_histogram's plot area (canvas pixels), shown x at its edges, count at its top; shown = SI × factor. */
export interface HistogramFrame { left: number; right: number; top: number; bottom: number; xLeft: number; xRight: number; yTop: number; factor: number }
"#;

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

/// A `JsError` whose message is the JSON text of `{field, message}`.
fn error(field: &str, message: &str) -> JsError {
    api_error(&ApiError { field: field.to_owned(), message: message.to_owned() })
}

fn api_error(e: &ApiError) -> JsError {
    match serde_json::to_string(e) {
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
    crate::api::from_json(&text).map_err(|e| {
        let field = if e.path.is_empty() { what.to_owned() } else { format!("{what}.{}", e.path) };
        error(&field, &e.message)
    })
}

/// A response part: the bare result, or the `{"<key>": result}` response
/// around it, as an object or as JSON text. `T` is what the plot reads of
/// the result (unknown fields are ignored), so error paths read
/// `sweep.u.count` either way.
fn result_from_js<T: DeserializeOwned>(value: JsValue, key: &str) -> Result<T, JsError> {
    let value = match value.as_string() {
        Some(text) => js_sys::JSON::parse(&text).map_err(|_| error(key, "is not JSON text"))?,
        None => value,
    };
    if value.is_object() {
        if let Ok(inner) = js_sys::Reflect::get(&value, &JsValue::from_str(key)) {
            if inner.is_object() {
                return from_js(&inner, key);
            }
        }
    }
    from_js(&value, key)
}

/// A plain JS object of `value`, through JSON text (`JSON.parse` of
/// serde_json's output), so every type has one `Serialize` instance.
fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    let text = serde_json::to_string(value).map_err(|e| error("", &e.to_string()))?;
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
    let context = canvas
        .get_context("2d")
        .ok()
        .flatten()
        .and_then(|c| c.dyn_into::<CanvasRenderingContext2d>().ok())
        .ok_or_else(|| error("canvas", "has no 2d context"))?;
    let backend = CanvasBackend::with_canvas_object(canvas).ok_or_else(|| error("canvas", "has no 2d context"))?;
    let measurer = context.clone();
    let backend = PlotBackend::new(backend)
        .blit_hook(move |pos, size, rgb| put_rgb(&context, pos, size, rgb))
        .measure_text(move |text, font| measure(&measurer, text, font));
    let root = backend.into_drawing_area();
    let fail = |e: PlotError| error("plot", &e.to_string());
    let out = draw(&root).map_err(fail)?;
    root.present().map_err(|e| fail(e.into()))?;
    Ok(out)
}

/// Text size by the canvas' `measureText` (plotters' own measure builds a
/// styled `<span>`, which the page's CSP forbids). Height: the font size,
/// as the canvas backend lays text out by it. The font is left set: the
/// canvas backend sets its own before every text it draws, and setting a
/// font (parsing CSS) is what a measure costs.
fn measure(context: &CanvasRenderingContext2d, text: &str, font: &str) -> Option<(u32, u32)> {
    context.set_font(font);
    let width = context.measure_text(text).ok().map(|m| m.width());
    Some((width?.ceil() as u32, plot::font_px(font)?))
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

/// Runs a sweep request and returns it packed for transfer without copying
/// per cell: `{meta, status, values}`, where `meta` is the `SweepResult`
/// with its per-cell arrays empty, `status` a `Uint8Array` of the cell
/// statuses and `values` a `Float64Array` of the per-cell fields one
/// after another in the order of [`PACKED_FIELDS`] (the `describe` task's
/// `fields`), NaN where the JSON would hold `null`.
/// A worker can post both arrays as transferables.
///
/// # Errors
///
/// The [`ApiError`] JSON; `task` when the request is not a sweep.
#[wasm_bindgen(unchecked_return_type = "PackedSweep")]
pub fn run_sweep_packed(
    #[wasm_bindgen(unchecked_param_type = "ApiRequest | string")] request: JsValue,
    #[wasm_bindgen(unchecked_param_type = "(fraction: number) => void")] progress: &js_sys::Function,
) -> Result<JsValue, JsError> {
    let req: crate::api::Request = from_js(&request, "request")?;
    let mut report = |f: f64| {
        let _ = progress.call1(&JsValue::NULL, &JsValue::from_f64(f));
    };
    let packed = crate::api::run_sweep_packed(&req, &mut report).map_err(|e| api_error(&e))?;
    let out = js_sys::Object::new();
    let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&out, &JsValue::from_str(k), v).map(|_| ());
    set("meta", &to_js(&packed.meta)?).map_err(|_| error("", "cannot build the result"))?;
    set("status", &js_sys::Uint8Array::from(&packed.status[..])).map_err(|_| error("", "cannot build the result"))?;
    set("values", &js_sys::Float64Array::from(&packed.values[..])).map_err(|_| error("", "cannot build the result"))?;
    Ok(out.into())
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
    let options: HeatmapOptions = from_js(&options, "options")?;
    let sweep = unpack(meta, status, &values, &[options.field, HeatmapField::Det])?;
    let frame = with_canvas(canvas, |area| plot::draw_heatmap(area, &sweep, &options))?;
    to_js(&frame)
}

/// The grids of a packed sweep (see [`PackedSweep`]: [`PACKED_FIELDS`]
/// one after the other, NaN for `null`) that a heatmap of `fields` reads,
/// put into its meta; only those are copied out of JavaScript (the drawn
/// field and det for the IKS contour), the other grids stay empty.
fn unpack(
    mut sweep: HeatmapData,
    status: Vec<u8>,
    values: &js_sys::Float64Array,
    fields: &[HeatmapField],
) -> Result<HeatmapData, JsError> {
    let cells = check_packed_lengths(sweep.u.count, sweep.v.count, status.len(), values.length() as usize)
        .map_err(|e| error(&format!("packed.{}", e.field), &e.message))?;
    sweep.status = status;
    for &field in fields {
        let k = PACKED_FIELDS
            .iter()
            .position(|name| HeatmapField::from_name(name) == Some(field))
            .ok_or_else(|| error("options.field", &format!("{} is not a packed field", field.name())))?;
        let grid = values.subarray((k * cells) as u32, ((k + 1) * cells) as u32).to_vec();
        let into = sweep.grid_mut(field).ok_or_else(|| error("options.field", &format!("no grid {}", field.name())))?;
        *into = grid.into_iter().map(|v| v.is_finite().then_some(v)).collect();
    }
    Ok(sweep)
}

/// The grid cell under pixel (`px`, `py`) of a heatmap drawn with `frame`
/// (what [`draw_heatmap`] returned), by [`PlotFrame::cell_at`]: the same
/// rule the raster is drawn by. `null` outside the grid.
///
/// # Errors
///
/// `{field: "frame.…", message}` when `frame` is not a `PlotFrame`.
#[wasm_bindgen(unchecked_return_type = "HeatmapCell | null")]
pub fn heatmap_cell(
    #[wasm_bindgen(unchecked_param_type = "PlotFrame")] frame: JsValue,
    px: f64,
    py: f64,
) -> Result<JsValue, JsError> {
    let frame: PlotFrame = from_js(&frame, "frame")?;
    match (frame.cell_at(px, py), frame.index_at(px, py)) {
        (Some((iu, iv)), Some(index)) => to_js(&serde_json::json!({ "iu": iu, "iv": iv, "index": index })),
        _ => Ok(JsValue::NULL),
    }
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
