//! The one place that calls the wasm drawing exports (draw_heatmap,
//! draw_robot, draw_series). If their names or options change, fix them here.
//! Drawing runs on the main thread: plotters lays out text through the
//! window's canvas, which a worker does not have.

import * as wasm from './pkg/psp3.js';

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

/** Plain object from whatever the wasm side returned (object or Map). */
function plain(value) {
  if (value instanceof Map) return Object.fromEntries(value);
  return value ?? {};
}

const finite = (x) => typeof x === 'number' && Number.isFinite(x);

/**
 * The heatmap's PlotFrame (see PlotFrame in pkg/psp3.d.ts): the plot area
 * in canvas backing-store pixels (left..right, top..bottom) and the axis
 * values at its edges (uLeft, uRight, vTop, vBottom), plus display units.
 * Falls back to "the whole canvas spans [u.min, u.max] × [v.max, v.min]".
 */
function normalizeFrame(raw, canvas, sweep) {
  const f = { ...plain(raw) };
  if (![f.left, f.right, f.top, f.bottom].every(finite)) {
    Object.assign(f, { left: 0, top: 0, right: canvas.width, bottom: canvas.height, guessed: true });
  }
  if (![f.uLeft, f.uRight, f.vTop, f.vBottom].every(finite)) {
    Object.assign(f, { uLeft: sweep.u.min, uRight: sweep.u.max, vTop: sweep.v.max, vBottom: sweep.v.min });
  }
  return f;
}

/**
 * Draw a heatmap of one sweep field. `field`: det | directMax0..2 |
 * planarNorm | directVolume | inverseMax0..2 | inverseVolume; `extreme`:
 * mark the maximax/minimax cell; `current`: [u, v] in SI or null;
 * `logScale`: log10 colours. Returns the PlotFrame for mouse mapping.
 */
export function heatmap(canvas, sweep, { field, extreme = true, current = null, logScale = false }) {
  const pixelRatio = fitCanvas(canvas);
  const options = { field, marks: { extreme, pose: current }, logScale, pixelRatio };
  // A sweep from the worker arrives packed (typed arrays): draw from those.
  const frame = sweep.packed
    ? exported('draw_heatmap_packed')(canvas, sweep.packed, options)
    : exported('draw_heatmap')(canvas, sweep, options);
  return normalizeFrame(frame, canvas, sweep);
}

/**
 * The grid cell under a mouse event on the heatmap canvas, or null when
 * the pointer is outside the grid: pixel → axis value by the frame, value →
 * nearest grid index (the PlotFrame recipe).
 */
export function cellAt(frame, sweep, canvas, event) {
  const rect = canvas.getBoundingClientRect();
  const px = ((event.clientX - rect.left) * canvas.width) / rect.width;
  const py = ((event.clientY - rect.top) * canvas.height) / rect.height;
  if (px < frame.left || px > frame.right || py < frame.top || py > frame.bottom) return null;
  const u = frame.uLeft + ((px - frame.left) / (frame.right - frame.left)) * (frame.uRight - frame.uLeft);
  const v = frame.vTop + ((py - frame.top) / (frame.bottom - frame.top)) * (frame.vBottom - frame.vTop);
  const index = (value, axis) => (axis.max === axis.min ? 0 : Math.round(((value - axis.min) / (axis.max - axis.min)) * (axis.count - 1)));
  const iu = index(u, sweep.u);
  const iv = index(v, sweep.v);
  if (iu < 0 || iu >= sweep.u.count || iv < 0 || iv >= sweep.v.count) return null;
  return { iu, iv, index: iv * sweep.u.count + iu };
}

/** Draw the robot at an analysis result; yaw and pitch in rad; errorScale null = auto. */
export function robot(canvas, analysis, { yaw, pitch, errorScale }) {
  const pixelRatio = fitCanvas(canvas);
  const draw = exported('draw_robot');
  draw(canvas, analysis, { yaw, pitch, errorScale, pixelRatio });
}

/** Plot one quantity of a trajectory result (`q`, `qDot`, `pose`, …). */
export function series(canvas, trajectory, { quantity }) {
  const pixelRatio = fitCanvas(canvas);
  const draw = exported('draw_series');
  draw(canvas, trajectory, { quantity, pixelRatio });
}
