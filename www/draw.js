//! The one place that calls the wasm drawing exports (draw_heatmap_packed,
//! heatmap_cell, heatmap_cell_rect, draw_design_chart, design_cell, draw_robot, draw_series, draw_histogram, draw_budget_bars). If their names or options
//! change, fix them here.
//! Drawing runs on the main thread: plotters lays out text through the
//! window's canvas, which a worker does not have. Every plot with units
//! gets the page's unit choice (`options.units`, units.js), so a kind has
//! one unit in the tables, the plots and the hover.

import * as wasm from './pkg/psp3.js';
import * as U from './units.js';

function exported(name) {
  const f = wasm[name];
  if (typeof f !== 'function') {
    throw new Error(`the wasm module has no export ${name}() — rebuild www/pkg (scripts/build-wasm.sh)`);
  }
  return f;
}

// The canvases' CSS border boxes, kept current by one ResizeObserver:
// reading getBoundingClientRect right after the page's tables were rebuilt
// forces a synchronous layout (10–20 ms), once per plot.
const boxes = new WeakMap();
const resized = new Set();
const sizes = new ResizeObserver((entries) => {
  for (const e of entries) {
    const b = e.borderBoxSize && e.borderBoxSize[0];
    if (b) boxes.set(e.target, { width: b.inlineSize, height: b.blockSize });
  }
  for (const f of resized) f();
});

/**
 * Watch `canvases` and call `onResize` after any of them changes size (the
 * sizes `fitCanvas` uses are updated first).
 */
export function watchSizes(canvases, onResize) {
  resized.add(onResize);
  for (const c of canvases) sizes.observe(c);
}

/** A canvas's CSS box: the observed one, or measured once to start. */
function cssBox(canvas) {
  let box = boxes.get(canvas);
  if (!box) {
    const r = canvas.getBoundingClientRect();
    box = { width: r.width, height: r.height };
    boxes.set(canvas, box);
    sizes.observe(canvas);
  }
  return box;
}

/**
 * Size the canvas backing store to its CSS box times devicePixelRatio, so
 * plots are sharp on HiDPI screens. Returns the ratio used.
 */
export function fitCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const rect = cssBox(canvas);
  const w = Math.max(1, Math.round(rect.width * dpr));
  const hgt = Math.max(1, Math.round(rect.height * dpr));
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== hgt) canvas.height = hgt;
  return dpr;
}

/**
 * Draw a heatmap of one sweep field (a packed name of describe's
 * `fields`); `extreme`: mark the maximax/minimax cell; `current`: [u, v]
 * in SI or null; `logScale`: log10 colours (the core ignores it for det);
 * `threshold`: a level of the field (SI) whose contour is drawn, or null;
 * `passFail`: colour the cells by whether they reach it.
 * `sweep` is what the worker answered (its `packed` arrays are drawn).
 * Returns the core's PlotFrame (see pkg/psp3.d.ts).
 */
export function heatmap(canvas, sweep, { field, extreme = true, current = null, logScale = false, threshold = null, passFail = false, robust = false }) {
  const pixelRatio = fitCanvas(canvas);
  const options = { field, marks: { extreme, pose: current, threshold }, logScale, passFail, pixelRatio, units: U.displayUnits(), range: robust ? 'robust' : 'full' };
  return exported('draw_heatmap_packed')(canvas, sweep.packed, options);
}

/**
 * The grid cell `{iu, iv, index}` under a mouse event on the heatmap
 * canvas, or null outside the grid, by the core's hit test
 * (PlotFrame::cell_at, the rule the raster is drawn by).
 */
export function cellAt(frame, canvas, event, sweep = null) {
  const rect = canvas.getBoundingClientRect();
  const px = ((event.clientX - rect.left) * canvas.width) / rect.width;
  const py = ((event.clientY - rect.top) * canvas.height) / rect.height;
  return cellAtPixel(frame, px, py, sweep);
}

/**
 * The core's read-out of the cell under canvas pixel (px, py) of a
 * heatmap drawn with `frame`: `{iu, iv, index, u, v, value, text, …}`
 * (with `sweep`, the worker's answer the map was drawn from: its status,
 * reason and value), or null outside the grid.
 */
export function cellAtPixel(frame, px, py, sweep = null) {
  return sweep ? exported('heatmap_cell')(frame, px, py, sweep.packed) : exported('heatmap_cell')(frame, px, py);
}

/** The canvas pixel at the centre of grid cell (iu, iv) (for the keyboard's cursor), from cellBox. */
export function cellCentre(frame, canvas, iu, iv) {
  const r = cellBox(frame, canvas, iu, iv);
  const box = cssBox(canvas);
  return { px: ((r.left + r.width / 2) * canvas.width) / box.width, py: ((r.top + r.height / 2) * canvas.height) / box.height };
}

/**
 * Where grid cell (iu, iv) of a heatmap lies on its canvas, in CSS
 * pixels from the canvas's top left: `{left, top, width, height}`. The
 * core's rectangle (heatmap_cell_rect, the inverse of the rule
 * heatmap_cell finds cells by), scaled from canvas to CSS pixels. For the
 * page's cell cursor.
 */
export function cellBox(frame, canvas, iu, iv) {
  const [left, top, width, height] = exported('heatmap_cell_rect')(frame, iu, iv);
  const box = cssBox(canvas);
  const sx = box.width / canvas.width;
  const sy = box.height / canvas.height;
  return { left: left * sx, top: top * sy, width: width * sx, height: height * sy };
}

/**
 * Draw a design chart (a DesignResult, every row block put together) of
 * index `index` (a name of describe.design.indices); `robust`: the robust
 * colour range. Returns the core's PlotFrame (its `field` is the index).
 */
export function designChart(canvas, chart, { index, robust = false }) {
  const pixelRatio = fitCanvas(canvas);
  const options = { index, pixelRatio, units: U.displayUnits(), range: robust ? 'robust' : 'full' };
  return exported('draw_design_chart')(canvas, chart, options);
}

/**
 * The core's read-out of the design under a mouse event on a design
 * chart drawn with `frame` (design_cell: the frame's cell rule), or null
 * outside the grid.
 */
export function designCellAt(frame, canvas, event, chart) {
  const rect = canvas.getBoundingClientRect();
  const px = ((event.clientX - rect.left) * canvas.width) / rect.width;
  const py = ((event.clientY - rect.top) * canvas.height) / rect.height;
  return exported('design_cell')(frame, px, py, chart);
}

/** Blank a plot's canvas (its panel has nothing to show any more). */
export function clear(canvas) {
  canvas.getContext('2d').clearRect(0, 0, canvas.width, canvas.height);
  delete canvas.dataset.drawn;
}

/** Draw the robot at an analysis result; yaw and pitch in rad; errorScale null = auto. */
export function robot(canvas, analysis, { yaw, pitch, errorScale }) {
  const pixelRatio = fitCanvas(canvas);
  const draw = exported('draw_robot');
  draw(canvas, analysis, { yaw, pitch, errorScale, pixelRatio, units: U.displayUnits() });
}

/** Plot one quantity of a trajectory result (`q`, `qDot`, `pose`, …). */
export function series(canvas, trajectory, { quantity }) {
  const pixelRatio = fitCanvas(canvas);
  const draw = exported('draw_series');
  draw(canvas, trajectory, { quantity, pixelRatio, units: U.displayUnits() });
}

/**
 * Draw the Monte-Carlo histogram of pose component `component` of a
 * specification result; returns the core's HistogramFrame, or null when
 * the result has no Monte-Carlo run (the core draws a note).
 */
export function histogram(canvas, specification, { component }) {
  const pixelRatio = fitCanvas(canvas);
  return exported('draw_histogram')(canvas, specification, { component, pixelRatio, units: U.displayUnits() });
}

/**
 * Draw the ranked contributions of the error sources to pose component
 * `component` of a budget result; returns the core's BarsFrame.
 */
export function budgetBars(canvas, budget, { component }) {
  const pixelRatio = fitCanvas(canvas);
  return exported('draw_budget_bars')(canvas, budget, { component, pixelRatio, units: U.displayUnits() });
}
