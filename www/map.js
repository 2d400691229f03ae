//! The workspace map: its controls, the sweep request built from the
//! current form (sweep.js runs it), the heatmap, the hover read-out
//! and click (through the core's hit test), the extremes, the status
//! legend and the exports. Fields, statuses and limits come from the
//! core's describe facts. The Specification panel's spec and the Error
//! budget panel's tolerances go with the sweep (the budget's fields; a
//! dominant-source field is drawn as a categorical map, its hover naming
//! the group), and the actuator accuracy is the pass/fail threshold.

import * as draw from './draw.js';
import { h, fill, byId as $, table, download } from './dom.js';
import { describe } from './errors.js';
import { facts, fieldInfo, statusMeaning, defaultFixedIndex } from './core.js';
import { readBase, setField, currentMode } from './form.js';
import * as spec from './spec.js';
import * as budget from './budget.js';
import { state } from './state.js';
import * as U from './units.js';
import * as controls from './controls.js';

/** The label of a sweep field for `mode`, naming its variable. */
function fieldLabel(f, mode) {
  if (f.unit === 'input') return `${f.label} δ${U.symbol(mode[f.index])}`;
  if (f.unit === 'actuator' && f.index !== null) return `${f.label} δq${f.index + 1}`;
  return f.label;
}

/** The map's field list (from describe), labelled for `mode`. */
export function labelFields(mode) {
  const sel = $('map-field');
  const current = sel.value;
  fill(sel, facts().fields.map((f) => h('option', { value: f.name, text: fieldLabel(f, mode), title: f.meaning })));
  if (current) sel.value = current;
}

/** The status legend, the grid limits and the rank tolerance's default, from describe. */
export function setupLimitsAndLegend() {
  const d = facts();
  for (const axis of ['u', 'v']) $(`map-${axis}-count`).max = String(d.limits.maxGrid);
  $('rank-tol').placeholder = String(d.defaults.rankTolerance);
  fill($('map-statuses'), d.statuses.flatMap((s) => [
    h('dt', { text: `${s.code} ${s.name}` }),
    h('dd', { text: s.meaning, dataset: { code: String(s.code) } }),
  ]));
}

/** Indices of the two swept inputs: the ones that are not fixed. */
function sweptIndices() {
  const fixed = Number($('map-fixed').value) || 0;
  return [0, 1, 2].filter((i) => i !== fixed);
}

/** The range a map over `name` starts with (the core's describe.variables[].mapRange), SI. */
function defaultExtent(name) {
  return facts().variables.find((v) => v.name === name).mapRange;
}

/** Label the map's axis fields with their variables and units. */
export function labelMapAxes(mode) {
  const [iu, iv] = sweptIndices();
  ['u', 'v'].forEach((axis, k) => {
    const name = mode[k === 0 ? iu : iv];
    fill($(`map-${axis}-name`), U.symbol(name), ' ', h('small', { text: U.unitOf(name).unit }));
  });
}

/** Set the map's fixed-input select and axis fields for `mode`. */
export function setupMapAxes(mode, { fixed = defaultFixedIndex(mode) ?? 0, keepCounts = true } = {}) {
  const sel = $('map-fixed');
  fill(sel, mode.map((v, i) => h('option', { value: String(i), text: U.symbol(v) })));
  sel.value = String(fixed);
  const [iu, iv] = sweptIndices();
  ['u', 'v'].forEach((axis, k) => {
    const name = mode[k === 0 ? iu : iv];
    const [lo, hi] = defaultExtent(name);
    setField(`map-${axis}-min`, name, lo);
    setField(`map-${axis}-max`, name, hi);
    if (!keepCounts || !$(`map-${axis}-count`).value) $(`map-${axis}-count`).value = String(facts().defaults.mapCount);
  });
  labelMapAxes(mode);
  // The axes' extents are the page's for this fixed input; the fixed
  // input's default is the mode's (a chosen one goes into the link).
  controls.markDefault(['u', 'v'].flatMap((a) => [`map-${a}-min`, `map-${a}-max`]));
  sel.value = String(defaultFixedIndex(mode) ?? 0);
  controls.markDefault('map-fixed');
  sel.value = String(fixed);
}

/** The sweep request of the current form and map controls (SI), or null. */
export function readSweepRequest(r) {
  const base = readBase();
  if (!base) return null;
  const a = base.task.analysis;
  const mode = a.mode;
  const fixedIndex = Number($('map-fixed').value) || 0;
  const [iu, iv] = sweptIndices();
  const axis = (name, k) => ({
    min: r.need(`map-${name}-min`, mode[k]),
    max: r.need(`map-${name}-max`, mode[k]),
    count: r.int(`map-${name}-count`),
  });
  const task = {
    mode,
    fixedIndex,
    fixedValue: a.inputs[fixedIndex],
    u: axis('u', iu),
    v: axis('v', iv),
    modeMatrix: a.modeMatrix,
    actuatorTolerance: a.actuatorTolerance,
    poseTolerance: a.poseTolerance,
    // The map's exact checks are computed once it rests (checks.js), off
    // every change's critical path (1–4 ms of the worker's 8–11).
    exactChecks: false,
  };
  if (a.branch) task.branch = a.branch;
  Object.assign(task, spec.sweepPart(), budget.sweepPart());
  return { geometry: base.geometry, limits: base.limits, task: { sweep: task } };
}

/**
 * The pass/fail threshold of map field `name` (SI): the user's actuator
 * accuracy (every leg) on an actuator field, else null; and what the test
 * means. On a weighted field (describe: s*, the scale of the box s·w) the
 * core draws it at accuracy / min w, a sufficient test that `title` states
 * (null: the control's own title).
 */
function passThreshold(s, name) {
  const info = fieldInfo(name);
  const a = info?.unit === 'actuator' ? spec.accuracy() : null;
  if (a === null || !info.weighted) return { threshold: a, title: null };
  const w = s.packed?.meta?.guarantee?.weights;
  if (!Array.isArray(w)) return { threshold: null, title: null };
  return {
    threshold: a,
    title: `Green where the guaranteed box s*·w holds your actuator accuracy on every leg (s* ≥ accuracy / min w, weights ${w.map((x) => U.fmt(x)).join(', ')}), so the spec holds to first order; red where it does not, which is not a failure when the weights differ (a sufficient test).`,
  };
}

/** A per-cell value, or null where the sweep has none (NaN). */
const cellValue = (x) => (typeof x === 'number' && Number.isFinite(x) ? x : null);

/** Draw the last sweep's map of the selected field; false when it could not be drawn (the status says why). */
export function drawMap() {
  const s = state.sweep;
  if (!s) return false;
  const a = state.analysis;
  let current = null;
  if (a && a.mode.join(',') === s.mode.join(',') && a.inputs[s.fixedIndex] === s.fixedValue) {
    const idx = [0, 1, 2].filter((i) => i !== s.fixedIndex);
    current = [a.inputs[idx[0]], a.inputs[idx[1]]];
  }
  const { threshold: accuracy, title } = passThreshold(s, $('map-field').value);
  if ($('map-passfail').disabled !== (accuracy === null)) $('map-passfail').disabled = accuracy === null;
  const passLabel = $('map-passfail').closest('label');
  passLabel.dataset.title ??= passLabel.title;
  passLabel.title = title ?? passLabel.dataset.title;
  let drawn = true;
  try {
    state.sweepFrame = draw.heatmap($('map-canvas'), s, {
      field: $('map-field').value,
      extreme: $('map-extreme').checked,
      current,
      logScale: $('map-log').checked,
      threshold: accuracy,
      passFail: accuracy !== null && $('map-passfail').checked,
      robust: $('map-robust').checked,
    });
    // For tests and tools: where the plot area is (canvas pixels, axis values).
    const f = state.sweepFrame;
    $('map-canvas').dataset.frame = JSON.stringify({ left: f.left, right: f.right, top: f.top, bottom: f.bottom, uLeft: f.uLeft, uRight: f.uRight, vTop: f.vTop, vBottom: f.vBottom, valueFactor: f.valueFactor, valueUnit: f.valueUnit, uUnit: f.uUnit, vUnit: f.vUnit, constant: f.constant, colourRange: f.colourRange });
    $('map-canvas').dataset.constant = String(Boolean(f.constant));
    $('map-png').disabled = false;
    $('map-csv').disabled = false;
    if (document.activeElement === $('map-canvas')) showCursor();
    else {
      // A cell's read-out shown: the same cell read again, in this map's field and units.
      if (cursor && document.getElementById('map-hover-text')) {
        cursor = cellOf(cursor.iu, cursor.iv);
        readout(readCell(cursor.iu, cursor.iv));
      }
      showCell();
    }
    // A draw error shown before, or a complaint the form cleared: this
    // draw succeeded, the sweep's summary is back.
    const st = $('map-status');
    if (st.dataset.drawError !== undefined || !st.textContent) {
      delete st.dataset.drawError;
      st.classList.remove('error');
      st.textContent = s.summary ?? '';
    }
  } catch (err) {
    // No frame: hover, click and keys must not read this sweep through the
    // last map's, and what they showed of it goes.
    state.sweepFrame = null;
    $('map-hover').textContent = HOVER_HINT;
    $('map-cell').hidden = true;
    $('map-cursor').hidden = true;
    $('map-status').textContent = `could not draw the map: ${describe(err).message}`;
    $('map-status').classList.add('error');
    $('map-status').dataset.drawError = '';
    drawn = false;
  }
  renderExtremes(s, state.sweepFrame);
  return drawn;
}

/** The tolerances a sweep assumed (its request's, else the core's defaults), SI. */
function sweepTolerances(s) {
  const d = facts().defaults;
  const t = s.request ?? {};
  return {
    actuator: t.actuatorTolerance ?? [0, 1, 2].map(() => d.actuatorTolerance),
    pose: t.poseTolerance ?? [0, 1, 2].map(() => d.poseTolerance),
  };
}

/**
 * The extremes over the map, each in plain words with the tolerance it
 * assumes (the actuator box for the maximax, the pose box for the paper's
 * minimax) and over which cells.
 */
function renderExtremes(s, frame) {
  const [nu, nv] = s.axisNames;
  const place = (e) => (e ? `at ${U.symbol(nu)} = ${U.show(nu, e.u)} ${U.unitOf(nu).unit}, ${U.symbol(nv)} = ${U.show(nv, e.v)} ${U.unitOf(nv).unit}` : '');
  // The drawn field is constant (the core's PlotFrame): its extreme has no place.
  const drawn = frame?.constant ? fieldInfo(frame.field) : null;
  const isDrawn = (unit, index) => drawn !== null && drawn.unit === unit && drawn.index === index;
  const constantNote = 'the same at every reachable cell (a constant field: no place is its extreme)';
  const tol = sweepTolerances(s);
  const len = U.unitOf('length').unit;
  const same = tol.actuator.every((t) => t === tol.actuator[0]);
  const box = same ? `±${U.show('length', tol.actuator[0])} ${len}` : `±(${tol.actuator.map((t) => U.show('length', t)).join(', ')}) ${len}`;
  const over = `over ${s.reachableCount} reachable of ${s.status.length} cells`;
  const maximax = (what) => `maximax of ${what} ${over}, under the actuator box ${box} (the paper's Algorithm 1)`;
  const poseBox = s.mode.map((v, k) => `δ${U.symbol(v)} ${U.show(v, tol.pose[k])} ${U.unitOf(v).unit}`).join(', ');
  const minimax = (what) => `minimax of ${what} ${over}, for the pose box ±(${poseBox}) (the paper's Algorithm 2; not a guarantee)`;
  const rows = [];
  s.maximax.forEach((e, k) => {
    const d = `|δ${U.symbol(s.mode[k])}|`;
    const at = isDrawn('input', k) ? () => constantNote : place;
    rows.push([`Largest pose error ${d} if the actuators err`, maximax(d), e ? `${U.show(s.mode[k], e.value)} ${U.unitOf(s.mode[k]).unit}` : '—', at(e)]);
  });
  const pu = U.planarUnit(s.planarKind);
  const pn = s.maximaxPlanarNorm;
  const planar = `‖(δ${U.symbol(s.planarPair[0])}, δ${U.symbol(s.planarPair[1])})‖`;
  // No unit: a length and an angle, which no norm adds (the core's planar norm is null).
  if (!pu) rows.push([`Largest planar error ${planar} if the actuators err`, '', 'not defined', 'a length and an angle: no norm adds them']);
  else rows.push([`Largest planar error ${planar} if the actuators err`, maximax(planar), pn ? `${U.showIn(pu, pn.value)} ${pu.unit}` : '—', isDrawn('planarPair', null) ? constantNote : place(pn)]);
  s.minimax.forEach((e, i) => {
    const d = `|δq${i + 1}|`;
    const at = isDrawn('actuator', i) ? () => constantNote : place;
    rows.push([`Actuator ${i + 1} accuracy the pose box needs (the smallest over the map of the largest ${d})`, minimax(d), e ? `${U.show('length', e.value)} ${len}` : '—', at(e)]);
  });
  rows.push(...specRows(s.packed.meta, place).map(([a, b, c]) => [a, '', b, c]));
  const fixed = s.mode[s.fixedIndex];
  fill($('map-extremes'), table({
    rows: rows.map(([what, assumes, value, where]) => [
      { text: '', th: true, node: h('span', {}, what, assumes ? h('small', { class: 'assumes', text: assumes }) : null) },
      { text: '', node: h('span', {}, h('span', { class: 'value', text: value }), where ? h('small', { class: 'where', text: where }) : null) },
    ]),
    className: 'kv extremes',
    caption: `Extremes over the ${s.reachableCount} reachable cells of ${s.status.length} (${U.symbol(fixed)} = ${U.show(fixed, s.fixedValue)} ${U.unitOf(fixed).unit})`,
  }));
}

/** The rows of a sweep's spec and budget answers: the guaranteed tolerance, the budget's maximax and synthesis over the map, and the coverage. */
function specRows(meta, at) {
  const rows = [];
  const acc = U.toleranceKind('length');
  const small = (si) => `${U.show(acc, si)} ${U.unitOf(acc).unit}`;
  const g = meta.guarantee;
  if (g) {
    const binding = g.binding ? ` (binding δ${U.symbol(g.binding)})` : '';
    rows.push(['guaranteed tolerance s* (min)', g.min ? `${small(g.min.value)}${binding}` : '—', at(g.min)]);
    const r = g.min?.refined;
    if (r && typeof r.value === 'number') rows.push(['refined between cells', small(r.value), at(r)]);
    if (g.failure) rows.push(['region', g.failure, '']);
  }
  const b = meta.budget;
  if (b) {
    const names = U.variableNames();
    const smallOf = (k, si) => `${U.show(U.toleranceKind(names[k]), si)} ${U.unitOf(U.toleranceKind(names[k])).unit}`;
    b.maximax.forEach((e, k) => e && rows.push([`budget: max worst δ${U.symbol(names[k])}`, smallOf(k, e.value), at(e)]));
    const w = b.synthesis?.worstCase;
    if (w) {
      const binding = w.binding ? ` (binding δ${U.symbol(w.binding)})` : '';
      rows.push(['synthesis scale over the map', w.scale == null ? 'unbounded' : `${U.fmt(w.scale, { digits: 4 })}${w.feasible ? '' : ', infeasible'}${binding}`, at(w.at)]);
    }
  }
  const c = meta.coverage;
  if (c) {
    const why = (c.byStatus ?? []).map((n, code) => [n, code]).filter(([n, code]) => n > 0 && !facts().statuses[code]?.reachable)
      .map(([n, code]) => `${n} ${statusMeaning(code)}`).join('; ');
    rows.push(['reachable', `${U.fmt(100 * c.fraction, { digits: 4 })} % of ${c.cells} cells`, why]);
  }
  return rows;
}

/** The cell under a mouse event, by the core's hit test, with its read-out; null outside. */
function hit(event) {
  if (!state.sweep || !state.sweepFrame) return null;
  return draw.cellAt(state.sweepFrame, $('map-canvas'), event, state.sweep);
}

/** The core's read-out of grid cell (iu, iv), at its centre pixel; null if the core finds another cell there. */
function readCell(iu, iv) {
  const { px, py } = draw.cellCentre(state.sweepFrame, $('map-canvas'), iu, iv);
  const c = draw.cellAtPixel(state.sweepFrame, px, py, state.sweep);
  return c && c.iu === iu && c.iv === iv ? c : null;
}

const HOVER_HINT = 'Hover over the map (or focus it and use the arrow keys) to read a value; click (tap, Enter) to move the robot there.';

/**
 * Show the core's read-out of cell `c` (heatmap_cell with the sweep: its
 * line of text, in the colour bar's units, and the status's reason), or
 * the hint without a cell.
 */
function readout(c) {
  const s = state.sweep;
  const frame = state.sweepFrame;
  const out = $('map-hover');
  if (!s || !frame) return;
  if (!c) {
    out.textContent = HOVER_HINT;
    return;
  }
  // A non-regular cell's line ends with its reason already.
  const reason = c.reason && !c.text.endsWith(c.reason) ? c.reason : '';
  fill(out,
    h('span', { id: 'map-hover-text', dataset: { code: String(c.status), u: String(c.u), v: String(c.v), value: c.value == null ? '' : String(c.value), category: c.category ?? '' }, text: c.text }),
    reason ? ' ' : null,
    reason ? h('span', { class: 'hint', id: 'map-hover-status', dataset: { code: String(c.status) }, text: `(${reason})` }) : null);
}

/** Show the value under the mouse (or a finger), in the units the map's colour bar uses. */
export function mapHover(event) {
  const c = hit(event);
  if (c) cursor = c;
  hovered = c ? { c, x: event.clientX, y: event.clientY, frame: state.sweepFrame } : null;
  readout(c);
}

/** The pointer left the map: the hint again, unless the keyboard's cursor reads a cell. */
export function mapLeave() {
  hovered = null;
  if (document.activeElement !== $('map-canvas')) readout(null);
}

let cursor = null; // the keyboard's cell {iu, iv, index}, or the last one hovered
let hovered = null; // the cell the read-out shows {c, x, y, frame}: the pointer's client position then, the map it read
let selected = null; // the cell the robot was moved to {iu, iv, index}, for the summary

/** Move the form's inputs to cell `c` of the sweep and run `analyse`. */
function moveTo(c, analyse) {
  const s = state.sweep;
  const idx = [0, 1, 2].filter((i) => i !== s.fixedIndex);
  if (currentMode().join(',') !== s.mode.join(',')) return;
  setField(`input-${idx[0]}`, s.mode[idx[0]], s.uValues[c.iu]);
  setField(`input-${idx[1]}`, s.mode[idx[1]], s.vValues[c.iv]);
  setField(`input-${s.fixedIndex}`, s.mode[s.fixedIndex], s.fixedValue);
  selected = { ...c, sweep: s };
  analyse();
}

/** Move the form's inputs to the clicked (tapped) cell and run `analyse`. */
export function mapClick(event, analyse) {
  // The cell the read-out names: a click's position may be rounded to
  // whole pixels where the hover's was not, and fall in the next cell.
  const still = hovered && hovered.frame === state.sweepFrame && Math.abs(event.clientX - hovered.x) <= 1 && Math.abs(event.clientY - hovered.y) <= 1;
  const c = still ? hovered.c : hit(event);
  if (!c) return;
  cursor = c;
  moveTo(c, analyse);
}

/** The cell {iu, iv, index} of grid indices (iu, iv), clamped to the grid. */
function cellOf(iu, iv) {
  const s = state.sweep;
  const cu = Math.min(Math.max(iu, 0), s.u.count - 1);
  const cv = Math.min(Math.max(iv, 0), s.v.count - 1);
  return { iu: cu, iv: cv, index: cv * s.u.count + cu };
}

/**
 * The map read by keyboard: the arrow keys move a cell cursor (with
 * Shift ten cells), Home/End go to the row's ends, Enter or Space moves
 * the robot to the cursor's cell.
 */
export function mapKey(event, analyse) {
  const s = state.sweep;
  if (!s || !state.sweepFrame) return;
  const step = event.shiftKey ? 10 : 1;
  // Arrows move on the screen: right is the direction u is drawn in, up is v's.
  const du = s.u.min <= s.u.max ? 1 : -1;
  const dv = s.v.min <= s.v.max ? 1 : -1;
  const c = cursor ?? cellOf(Math.floor(s.u.count / 2), Math.floor(s.v.count / 2));
  const moves = {
    ArrowRight: [du * step, 0], ArrowLeft: [-du * step, 0], ArrowUp: [0, dv * step], ArrowDown: [0, -dv * step],
    Home: [-s.u.count * du, 0], End: [s.u.count * du, 0],
  };
  if (event.key in moves) {
    const [mu, mv] = moves[event.key];
    cursor = cellOf(c.iu + mu, c.iv + mv);
  } else if (event.key === 'Enter' || event.key === ' ') {
    cursor = c;
    moveTo(c, analyse);
  } else return;
  event.preventDefault();
  showCursor();
}

/** Draw the keyboard's cell cursor on the map, and read its cell. */
export function showCursor() {
  const s = state.sweep;
  const box = $('map-cursor');
  if (!s || !state.sweepFrame) {
    box.hidden = true;
    return;
  }
  cursor = cursor ? cellOf(cursor.iu, cursor.iv) : cellOf(Math.floor(s.u.count / 2), Math.floor(s.v.count / 2));
  const r = draw.cellBox(state.sweepFrame, $('map-canvas'), cursor.iu, cursor.iv);
  Object.assign(box.style, { left: `${r.left}px`, top: `${r.top}px`, width: `${r.width}px`, height: `${r.height}px` });
  box.hidden = false;
  readout(readCell(cursor.iu, cursor.iv));
  showCell(cursor);
}

/** Hide the cell cursor (the map lost the focus). */
export function hideCursor() {
  $('map-cursor').hidden = true;
  // Enter no longer reaches the map: the summary of the robot's cell, if any.
  showCell();
}

/**
 * The summary at the map of a cell (the cursor's, else the one the robot
 * was moved to): where it is, its status, and its direct and inverse
 * figures from the sweep.
 */
export function showCell(c = null) {
  const s = state.sweep;
  const out = $('map-cell');
  const cell = c ?? (selected && selected.sweep === s ? selected : null);
  if (!s || !cell) {
    out.hidden = true;
    return;
  }
  const [nu, nv] = s.axisNames;
  const code = s.status[cell.index];
  const shown = (f) => {
    const v = cellValue(s.cells[f.name]?.[cell.index]);
    const u = U.fieldUnit(f, s);
    return v == null ? '—' : `${U.showIn(u, v)} ${u.unit}`.trim();
  };
  const picked = facts().fields.filter((f, k) => k === 0 || (f.index !== null && (f.unit === 'input' || f.unit === 'actuator')));
  fill(out,
    h('p', {}, h('strong', { text: `${c ? 'Cursor' : 'Robot moved to'} ${U.symbol(nu)} = ${U.show(nu, s.uValues[cell.iu])} ${U.unitOf(nu).unit}, ${U.symbol(nv)} = ${U.show(nv, s.vValues[cell.iv])} ${U.unitOf(nv).unit}` }),
      ' ', h('span', { id: 'map-cell-status', dataset: { code: String(code) }, class: facts().statuses[code]?.reachable ? 'ok' : 'bad', text: statusMeaning(code) })),
    table({ rows: picked.map((f) => [{ text: fieldLabel(f, s.mode), th: true }, { text: shown(f) }]), className: 'kv cell-summary' }),
    c ? h('p', { class: 'hint', text: 'Enter moves the robot here.' }) : null);
  out.hidden = false;
}

/** The CSV column of a field: its key and variable (an input's, an actuator's; else the field's name: budgetWorstX), and its SI unit. */
function csvHead(f, s) {
  const which = f.unit === 'input' ? ` ${s.mode[f.index]}` : f.unit === 'actuator' ? ` q${f.index + 1}` : '';
  const key = f.index !== null && !which ? f.name : f.key;
  const si = U.fieldUnit(f, s).si;
  return `${key}${which}${si ? ` (${si})` : ''}`;
}

/** Download the whole sweep as CSV, in SI units: a column per field the sweep computed. */
export function exportCsv() {
  const s = state.sweep;
  if (!s) return;
  const [nu, nv] = s.axisNames;
  // The fields the sweep computed (its packed ones), in describe's order.
  const fields = facts().fields.filter((f) => s.cells[f.name]);
  const head = [`${nu} (${U.unitOf(nu).si})`, `${nv} (${U.unitOf(nv).si})`, 'status', ...fields.map((f) => csvHead(f, s))];
  const legend = facts().statuses.map((st) => `${st.code} ${st.name}: ${st.meaning}`).join('; ');
  // A dominant-source column holds indices into the budget's groups.
  const groups = fields.some((f) => f.unit === 'group') && s.budget ? `; dominant groups: ${s.budget.groups.map((g, k) => `${k} ${g}`).join(', ')}` : '';
  const lines = [`# psp3 sweep: ${s.mode.join(' ')}, ${s.mode[s.fixedIndex]} = ${s.fixedValue}; status: ${legend}${groups}`, head.join(',')];
  const cols = fields.map((f) => s.cells[f.name]);
  for (let iv = 0; iv < s.v.count; iv++) {
    for (let iu = 0; iu < s.u.count; iu++) {
      const i = iv * s.u.count + iu;
      lines.push([s.uValues[iu], s.vValues[iv], s.status[i], ...cols.map((c) => cellValue(c[i]) ?? '')].join(','));
    }
  }
  download(`psp3-sweep-${s.mode.join('')}-${$('map-field').value}.csv`, new Blob([`${lines.join('\n')}\n`], { type: 'text/csv' }));
}

/** Download the map as PNG. */
export function exportPng() {
  $('map-canvas').toBlob((blob) => blob && download(`psp3-map-${$('map-field').value}.png`, blob), 'image/png');
}

/** The map part of a link: field, fixed input and axes, or null. */
export function mapLinkPart(r) {
  const sweep = readSweepRequest(r);
  if (!sweep || r.problems.length) return null;
  const { fixedIndex, u, v } = sweep.task.sweep;
  return { field: $('map-field').value, fixedIndex, u, v, passFail: $('map-passfail').checked };
}

/** Apply a link's map part to the map controls (the core validates the values). */
export function applyMapLink(map, mode) {
  if (!map) return;
  if (fieldInfo(map.field)) $('map-field').value = map.field;
  if (typeof map.passFail === 'boolean') $('map-passfail').checked = map.passFail;
  if ([0, 1, 2].includes(map.fixedIndex)) setupMapAxes(mode, { fixed: map.fixedIndex });
  const [iu, iv] = sweptIndices();
  const isNum = (x) => typeof x === 'number' && Number.isFinite(x);
  for (const [axis, k] of [['u', iu], ['v', iv]]) {
    const a = map[axis];
    if (!a || typeof a !== 'object') continue;
    if (isNum(a.min)) setField(`map-${axis}-min`, mode[k], a.min);
    if (isNum(a.max)) setField(`map-${axis}-max`, mode[k], a.max);
    if (Number.isInteger(a.count) && a.count <= facts().limits.maxGrid) $(`map-${axis}-count`).value = String(a.count);
  }
}
