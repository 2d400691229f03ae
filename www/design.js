//! The Design chart section: two design parameters (describe.design's
//! names, kinds and default ranges; the ranges in the page's display
//! units), the index to chart (describe.design.indices) and the chart the
//! core draws of the `design` task's answer. The chart's workspace sweep
//! is the map's (the form's mode, fixed input, region, grid and
//! tolerances). The designs' rows are shared among a pool of workers
//! (pool.js `designPool`); this module only assembles what they answer
//! and hands it to the core to draw; the hover and the click read the
//! core's hit test (design_cell).

import { h, fill, byId as $ } from './dom.js';
import { facts } from './core.js';
import { designPool } from './pool.js';
import * as draw from './draw.js';
import { fillGeometry, readForm, setField } from './form.js';
import { readSweepRequest } from './map.js';
import { reportError } from './marks.js';
import * as U from './units.js';

let chart = null; // the last assembled DesignResult
let frame = null; // the core's PlotFrame of the drawn chart
let runs = 0; // which compute is current (a cancelled one must not touch the page)

const parameter = (name) => facts().design.parameters.find((p) => p.name === name);

/** Fill the pickers from describe.design and give each axis its default range. */
export function setupDesign() {
  const d = facts().design;
  const options = () => d.parameters.map((p) => h('option', { value: p.name, text: p.name }));
  fill($('design-u-param'), options());
  fill($('design-v-param'), options());
  fill($('design-index'), d.indices.map((i) => h('option', { value: i.name, text: i.label, title: i.meaning })));
  $('design-u-param').value = d.parameters[0].name;
  $('design-v-param').value = d.parameters[1].name;
  for (const axis of ['u', 'v']) {
    $(`design-${axis}-count`).value = String(d.defaultCount);
    defaultRange(axis);
  }
  $('design-hint').textContent = `at most ${d.maxGrid} values per axis and ${d.maxCells.toExponential(0)} workspace cells in all; shared among up to ${designPool.size()} workers`;
}

/** Put parameter `axis`'s default range (describe) into its fields, in display units, and label them. */
export function defaultRange(axis) {
  const p = parameter($(`design-${axis}-param`).value);
  setField(`design-${axis}-min`, p.kind, p.defaultRange[0]);
  setField(`design-${axis}-max`, p.kind, p.defaultRange[1]);
  labelUnits();
}

/** Label each axis's range with its parameter's display unit. */
export function labelUnits() {
  for (const axis of ['u', 'v']) {
    const p = parameter($(`design-${axis}-param`).value);
    $(`design-${axis}-unit`).textContent = U.unitOf(p.kind).unit;
    $(`design-${axis}-min`).dataset.kind = p.kind;
    $(`design-${axis}-max`).dataset.kind = p.kind;
  }
}

/** The design request of the chart's controls and the map's sweep (SI), or null. */
function readDesignRequest(r) {
  const base = readSweepRequest(r);
  if (!base) return null;
  // The indices do not read a budget: leave it out of every design's sweep.
  const { budget: _unused, ...sweep } = base.task.sweep;
  const axis = (a) => {
    const p = parameter($(`design-${a}-param`).value);
    return { parameter: p.name, min: r.need(`design-${a}-min`, p.kind), max: r.need(`design-${a}-max`, p.kind), count: r.int(`design-${a}-count`) };
  };
  return { geometry: base.geometry, limits: base.limits, task: { design: { u: axis('u'), v: axis('v'), sweep } } };
}

function showWorkers() {
  $('design').dataset.workers = String(designPool.alive);
}

/** Compute the chart: the rows shared among the pool's workers, progress over them all. */
export function computeChart() {
  const status = $('design-status');
  const req = readForm('design', readDesignRequest, status, 'Some chart or map fields need a number.');
  if (!req) return;
  const run = ++runs;
  const section = $('design');
  // For tests and tools: the chart's request (SI), without the row blocks.
  section.dataset.request = JSON.stringify(req);
  const { u, v } = req.task.design;
  section.dataset.state = 'running';
  section.dataset.progress = '0';
  $('design-progress').hidden = false;
  $('design-progress').max = 1;
  $('design-progress').value = 0;
  $('design-cancel').disabled = false;
  status.textContent = `computing ${u.count} × ${v.count} designs…`;
  const t0 = performance.now();
  const done = designPool.designChart(req, (fraction, workers) => {
    if (run !== runs) return;
    $('design-progress').value = fraction;
    section.dataset.progress = String(fraction);
    status.textContent = `computing ${u.count} × ${v.count} designs on ${workers} workers… ${Math.round(100 * fraction)} %`;
  });
  showWorkers();
  done
    .then((result) => {
      if (run !== runs) return;
      chart = result;
      const ms = Math.round(performance.now() - t0);
      const bad = result.designs.filter((d) => d.error !== null).length;
      status.textContent = `${result.designs.length} designs${bad ? `, ${bad} not a robot` : ''} · ${ms} ms`;
      drawChart();
      section.dataset.state = 'drawn';
    })
    .catch((err) => {
      if (run !== runs) return;
      if (err && err.cancelled) {
        status.textContent = 'cancelled';
        section.dataset.state = chart ? 'drawn' : 'idle';
        return;
      }
      section.dataset.state = 'error';
      reportError(err, 'design', status);
    })
    .finally(() => {
      showWorkers();
      if (run !== runs) return;
      $('design-progress').hidden = true;
      $('design-cancel').disabled = true;
    });
}

/** Stop every worker of the chart; the page keeps the last chart. */
export function cancelChart() {
  designPool.cancel();
  showWorkers();
}

/** Draw the last chart of the chosen index (on the main thread: plotters lays out text through the window). */
export function drawChart() {
  if (!chart) return;
  try {
    frame = draw.designChart($('design-canvas'), chart, { index: $('design-index').value, robust: $('design-robust').checked });
    // For tests and tools: the core's frame (canvas pixels ↔ designs).
    $('design-canvas').dataset.frame = JSON.stringify(frame);
  } catch (err) {
    reportError(err, 'design', $('design-status'));
  }
}

/** The core's read-out of the design under a pointer event, or null. */
function hit(event) {
  return chart && frame ? draw.designCellAt(frame, $('design-canvas'), event, chart) : null;
}

const HINT = 'Hover over the chart to read a design; click it to load that design into the calculator.';

/** Show the design under the pointer: the core's line (the index with its unit, the two parameters). */
export function chartHover(event) {
  const c = hit(event);
  const out = $('design-hover');
  if (!c) {
    out.textContent = HINT;
    return;
  }
  fill(out, h('span', { id: 'design-hover-text', dataset: { index: String(c.index), value: c.value == null ? '' : String(c.value) }, text: c.text }));
}

/**
 * The form field a design parameter sets: the one whose `data-path` is the
 * request field the parameter names (`geometry.<name>` or
 * `limits.<name>`), or null when the form has none.
 */
function formField(name) {
  const paths = [`geometry.${name}`, `limits.${name}`];
  return [...document.querySelectorAll('[data-path]')].find((el) => paths.includes(el.dataset.path)) ?? null;
}

const ANGLE = /^(legAngles|branchAngles)\[/;

/**
 * Load the clicked design into the form and run `analyse`: the chart's
 * base robot as the core echoed it (the form may have changed since the
 * chart was computed), with the design's two parameters. The form then
 * holds the robot the core charted (it varies one angle and keeps the
 * base's others). When a parameter has no form field, nothing is loaded
 * and `#design-loaded` says which.
 */
export function chartClick(event, analyse) {
  const c = hit(event);
  if (!c) return;
  const loaded = $('design-loaded');
  const fields = c.parameters.map(formField);
  const missing = c.parameters.filter((_, k) => !fields[k]);
  loaded.classList.toggle('bad', missing.length > 0);
  if (missing.length) {
    loaded.textContent = `cannot load this design: the form has no field for ${missing.join(', ')}`;
    return;
  }
  fillGeometry(chart.robot);
  if (c.parameters.some((name) => ANGLE.test(name)) && $('geo-branch-same').checked) {
    // The core varies one angle and keeps the base's others (a leg's
    // branch too): the branch angles become fields of their own, holding
    // the base's, which "same" made the legs'.
    for (let i = 0; i < 3; i++) $(`geo-branch-${i}`).value = $(`geo-leg-${i}`).value;
    $('geo-branch-same').checked = false;
    $('geo-branch-same').dispatchEvent(new Event('change', { bubbles: true }));
  }
  fields.forEach((el, k) => setField(el.id, parameter(c.parameters[k]).kind, c.values[k]));
  loaded.textContent = `loaded: ${c.text}`;
  analyse();
}
