//! The Specification panel: a pose spec (half-widths on any of the six
//! pose components, typed in the core's units for small errors, µm and
//! arcsec, through units.js) and actuator weights → the core's
//! `specification` task, run in a worker of its own (its Monte-Carlo
//! solves thousands of poses). Shows the required actuator accuracy s*·w,
//! its binding component and the other components' margins, the paper's
//! index beside it (labelled as the paper's: not a guarantee), the exact
//! check and the Monte-Carlo histogram, which the core draws. The same
//! spec goes with the map's sweeps (`sweepPart`).

import * as draw from './draw.js';
import { h, fill, byId as $, table } from './dom.js';
import { describe } from './errors.js';
import { facts, specifier } from './core.js';
import { Reader, readForm, readBase, setField } from './form.js';
import { reportError, clearMarks } from './marks.js';
import { state } from './state.js';
import * as U from './units.js';
import * as controls from './controls.js';
import { outsideLimitsNote } from './status.js';

const fmt = U.fmt;
/** The units key of an actuator accuracy (a small length). */
const ACC = () => U.toleranceKind('length');
const HINT = 'Type a half-width to see the actuator accuracy it needs.';

/** Label the spec fields with the core's symbols and small-error units. */
export function labelSpec() {
  for (const v of U.variableNames()) {
    fill($(`spec-label-${v}`), `±${U.symbol(v)} `, h('small', { text: U.unitOf(U.toleranceKind(v)).unit, dataset: { unit: U.toleranceKind(v) } }));
  }
  $('spec-accuracy-unit').textContent = U.unitOf(ACC()).unit;
  fill($('spec-hist-component'), U.variableNames().map((v) => h('option', { value: v, text: `δ${U.symbol(v)}` })));
  // The core's distributions and defaults.
  const sp = facts().specification;
  fill($('spec-mc-distribution'), h('option', { value: '', text: `default (${sp.defaults.distribution})` }),
    sp.distributions.map((d) => h('option', { value: d.name, text: d.name, title: d.meaning })));
  for (let i = 0; i < 3; i++) $(`spec-w-${i}`).placeholder = String(sp.defaults.weight);
  $('spec-mc-samples').placeholder = String(sp.defaults.samples);
  $('spec-mc-samples').max = String(sp.limits.maxSamples);
  $('spec-mc-seed').placeholder = String(sp.defaults.seed);
  $('spec-exact').checked = sp.defaults.exact;
}

/** The spec part of a request (SI): `{poseSpec, weights?}`, or null while no half-width is typed. */
export function readSpecPart(r) {
  const poseSpec = {};
  for (const v of U.variableNames()) {
    const t = r.opt(`spec-${v}`, U.toleranceKind(v));
    if (t !== null) poseSpec[v] = t;
  }
  if (!Object.keys(poseSpec).length) return null;
  const part = { poseSpec };
  // A weight left empty is the core's default (its placeholder), as when all are.
  const w = [0, 1, 2].map((i) => r.opt(`spec-w-${i}`));
  if (w.some((x) => x !== null)) part.weights = w.map((x) => x ?? facts().specification.defaults.weight);
  return part;
}

/** The actuator accuracy the user has (SI, every leg), or null when empty or not a number. */
export function accuracy() {
  const r = new Reader();
  const a = r.opt('spec-accuracy', ACC());
  return r.problems.length ? null : a;
}

/** The spec of the panel for a sweep request (`poseSpec`, `weights`), or {} (no spec, or one with a typo). */
export function sweepPart() {
  if (!state.sweepTakesSpec) return {};
  const r = new Reader();
  const part = readSpecPart(r);
  return part && !r.problems.length ? part : {};
}

/** The specification request of the form and the panel (SI), or null. */
function readSpecRequest(r) {
  const base = readBase();
  if (!base) return null;
  const part = readSpecPart(r);
  if (!part) return null;
  const a = base.task.analysis;
  const task = { mode: a.mode, inputs: a.inputs, ...part, exact: $('spec-exact').checked };
  if (a.branch) task.branch = a.branch;
  const acc = r.opt('spec-accuracy', ACC());
  if (acc !== null) task.actuatorTolerance = [acc, acc, acc];
  if ($('spec-mc').checked) {
    const mc = {};
    const samples = r.opt('spec-mc-samples');
    if (samples !== null) mc.samples = samples;
    const seed = r.opt('spec-mc-seed');
    if (seed !== null) mc.seed = seed;
    if ($('spec-mc-distribution').value) mc.distribution = $('spec-mc-distribution').value;
    task.monteCarlo = mc;
  }
  return { geometry: base.geometry, limits: base.limits, task: { specification: task } };
}

let specTimer = 0;
let specRuns = 0;

/** Check the spec (debounced unless `now`) if its request changed. */
export function maybeSpec({ now = false } = {}) {
  clearTimeout(specTimer);
  $('spec-mc-controls').hidden = !$('spec-mc').checked;
  if (now) runSpec();
  else {
    // "drawn" means the check of the current panel: not while one waits.
    if (state.formOk) $('spec').dataset.state = 'pending';
    specTimer = setTimeout(runSpec, 250);
  }
}

function runSpec() {
  // While the form's analysis fails, the analysis marks the fields.
  if (!state.formOk) return;
  const panel = $('spec');
  const status = $('spec-status');
  const req = readForm('specification', readSpecRequest, status, 'Some spec fields need a number.');
  if (!req) {
    // A check still running is of the fields before: cancelled, so that
    // its answer does not show over this; the same request later runs anew.
    specifier.cancel();
    state.specKey = '';
    if (status.classList.contains('error')) panel.dataset.state = 'error';
    else {
      clearMarks('specification');
      state.spec = null;
      status.textContent = HINT;
      panel.dataset.state = 'idle';
      for (const id of ['spec-required', 'spec-paper', 'spec-exact-out', 'spec-components', 'spec-mc-out']) fill($(id));
      draw.clear($('spec-hist'));
    }
    return;
  }
  const key = JSON.stringify(req);
  if (key === state.specKey) {
    if (panel.dataset.state === 'pending') panel.dataset.state = specifier.busy ? 'running' : state.spec ? 'drawn' : 'idle';
    return;
  }
  state.specKey = key;
  const run = ++specRuns;
  panel.dataset.state = 'running';
  status.classList.remove('error');
  status.textContent = req.task.specification.monteCarlo ? 'checking, with a Monte-Carlo run in the worker…' : 'checking…';
  const t0 = performance.now();
  specifier
    .run(req)
    .then((res) => {
      if (run !== specRuns) return;
      state.spec = res;
      status.textContent = `checked in ${Math.round(performance.now() - t0)} ms${outsideLimitsNote(res)}`;
      render(res);
      panel.dataset.state = 'drawn';
    })
    .catch((err) => {
      if (err && err.cancelled) return;
      if (run !== specRuns) return;
      state.specKey = '';
      panel.dataset.state = 'error';
      reportError(err, 'specification', status);
    });
}

/** `value unit` of a small error of kind or variable `name` (SI in). */
const small = (name, si) => `${U.show(U.toleranceKind(name), si)} ${U.unitOf(U.toleranceKind(name)).unit}`;

function kv(rows) {
  return table({ rows: rows.map(([k, v, extra = {}]) => [{ text: k, th: true, title: extra.title }, { text: v, id: extra.id, class: extra.class }]), className: 'kv' });
}

function renderRequired(res) {
  const g = res.guaranteed;
  if (g.scale == null || !g.actuatorTolerance) {
    fill($('spec-required'), h('p', { class: 'ok', id: 'spec-unbounded', text: 'Any actuator accuracy meets this spec here: the constrained components do not depend on the actuators at this pose.' }));
    return;
  }
  const rows = g.actuatorTolerance.map((t, i) => [`required accuracy δq${i + 1}`, small('length', t), { id: `spec-required-${i}`, class: 'value' }]);
  rows.push(['binding component', g.binding ? `δ${U.symbol(g.binding)}` : '—', { id: 'spec-binding', title: 'The component that reaches its half-width first as the actuator box grows' }]);
  rows.push(['guaranteed scale s*', small('length', g.scale), { id: 'spec-scale', title: 's*: the largest box s·w whose first-order pose errors all stay within the spec' }]);
  fill($('spec-required'), h('h3', {}, 'Guaranteed ', h('small', { text: '(first order: every actuator error inside s*·w keeps every pose error within the spec)' })), kv(rows));
}

function renderComponents(res) {
  const rows = res.guaranteed.components.map((c) => [
    { text: `δ${U.symbol(c.name)}`, th: true, class: c.name === res.guaranteed.binding ? 'chosen' : '' },
    { text: c.spec == null ? 'free' : `±${small(c.name, c.spec)}` },
    { text: c.linear == null ? '—' : small(c.name, c.linear), title: 'first-order worst error over the guaranteed box' },
    { text: c.margin == null ? '—' : small(c.name, c.margin), id: `spec-margin-${c.name}`, title: 'how far the first-order worst error stays inside the half-width' },
  ]);
  fill($('spec-components'), table({ head: ['', 'spec', 'linear worst', 'margin'], rows, className: 'grid', caption: 'Components at the guaranteed box' }));
}

function renderPaper(res) {
  const p = res.paperIndex;
  if (!p) {
    const inputs = res.mode.map((v) => U.symbol(v)).join(', ');
    fill($('spec-paper'), h('p', { class: 'hint', text: `The paper’s index (Algorithm 2) is shown when each of the mode’s inputs (${inputs}) has a half-width.` }));
    return;
  }
  const rows = [['pose box used', p.poseTolerance.map((t, i) => `±${small(res.mode[i], t)}`).join(', ')]];
  if (p.maxActuatorError) {
    p.maxActuatorError.forEach((t, i) => rows.push([`max |δq${i + 1}|`, small('length', t), { id: `spec-paper-${i}` }]));
  } else rows.push(['max |δq|', 'unbounded (an IKS of the mode)']);
  if (p.ratio) rows.push(['paper / guaranteed', p.ratio.map((x) => `${fmt(x, { digits: 3 })}×`).join(', '), { id: 'spec-paper-ratio' }]);
  fill($('spec-paper'),
    h('h3', {}, 'The paper\u2019s index ', h('small', { text: '(Algorithm 2, inverse sensitivity of the mode\u2019s inputs)' })),
    kv(rows),
    h('p', { class: 'hint', text: 'Not a guarantee: it bounds the image of the pose box under J⁻¹, and actuators that accurate can still push the tool past the spec.' }),
    p.note ? h('p', { class: 'hint', text: p.note }) : null);
}

/**
 * What an exact check `e` says of the spec: holds; fails to first order
 * already; not shown (solves failed); or fails exactly where first order
 * holds — by how much (the core's `excess`), and that the box divided by
 * 1 + excess keeps it to second order.
 */
export function holdsText(e) {
  if (e.holds) return 'The spec holds exactly.';
  if (!e.linearHolds) return 'The spec fails, to first order already: this box is too large for it.';
  if (e.failedSolves) return 'The spec is not shown to hold: some exact solves failed (the box leaves the branch).';
  const by = fmt(100 * e.excess, { digits: 3 });
  return `The spec fails exactly: the exact worst error goes ${by} % past a half-width, where first order keeps within it; the box divided by ${fmt(1 + e.excess, { digits: 4 })} keeps the spec to second order.`;
}

function renderExact(res) {
  const e = res.exact;
  const c = res.checked;
  if (!c) {
    fill($('spec-exact-out'), h('p', { class: 'hint', id: 'spec-unchecked', text: `Nothing checked: ${res.uncheckedReason ?? 'no actuator box'}.` }));
    return;
  }
  const box = c.source === 'given' ? `your accuracy, δq = ${c.actuatorTolerance.map((t) => small('length', t)).join(', ')}` : 'the guaranteed box';
  if (!e) {
    const mc = res.monteCarlo ? `; the Monte-Carlo uses ${box}` : '';
    fill($('spec-exact-out'), h('p', { class: 'hint', text: `Exact check off${mc}.` }));
    return;
  }
  const constrained = res.guaranteed.components.map((x, k) => [x, k]).filter(([x]) => x.spec != null);
  const rows = constrained.map(([x, k]) => [
    { text: `δ${U.symbol(x.name)}`, th: true },
    small(x.name, e.worst[k]),
    small(x.name, e.linear[k]),
    { text: e.ratio[k] == null ? '—' : fmt(e.ratio[k], { digits: 4 }), id: `spec-ratio-${x.name}` },
  ]);
  fill($('spec-exact-out'),
    h('h3', {}, 'Exact check ', h('small', { text: `(nonlinear kinematics over ${box})` })),
    h('p', { id: 'spec-holds', class: e.holds ? 'ok' : 'bad', text: holdsText(e) }),
    table({ head: ['', 'exact worst', 'linear', 'exact / linear'], rows, className: 'grid' }),
    e.failedSolves ? h('p', { class: 'bad', text: `${e.failedSolves} exact solves failed.` }) : null);
}

function renderMonteCarlo(res) {
  const mc = res.monteCarlo;
  if (!mc) {
    fill($('spec-mc-out'));
    return;
  }
  const rows = mc.components.map((c) => [
    { text: `δ${U.symbol(c.name)}`, th: true },
    small(c.name, c.mean), small(c.name, c.std), small(c.name, c.q99),
    { text: c.outside == null ? '—' : `${fmt(100 * c.outside, { digits: 3 })} %`, id: `spec-outside-${c.name}` },
  ]);
  const sigma = Array.isArray(mc.sigma) ? `, σ = ${mc.sigma.map((t) => small('length', t)).join(', ')}` : '';
  fill($('spec-mc-out'), table({
    head: ['', 'mean', 'std', '99 %', 'outside'],
    rows,
    className: 'grid',
    caption: `${mc.samples} samples, ${mc.distribution}${sigma}, seed ${mc.seed}${mc.failedSolves ? `, ${mc.failedSolves} failed solves` : ''}`,
  }));
}

let histChosen = false; // whether the user picked the histogram's component

function render(res) {
  renderRequired(res);
  renderPaper(res);
  renderExact(res);
  renderComponents(res);
  renderMonteCarlo(res);
  if (!histChosen) {
    const first = res.guaranteed.binding ?? res.guaranteed.components.find((c) => c.spec != null)?.name;
    if (first) $('spec-hist-component').value = first;
    controls.markDefault('spec-hist-component');
  }
  drawHistogram();
}

/** The user chose the histogram's component: keep it. */
export function chooseHistogram() {
  histChosen = true;
  controls.markChosen('spec-hist-component');
  drawHistogram();
}

/** Draw the chosen component's Monte-Carlo histogram of the last check. */
export function drawHistogram() {
  const canvas = $('spec-hist');
  if (!state.spec) return;
  try {
    const frame = draw.histogram(canvas, state.spec, { component: $('spec-hist-component').value });
    canvas.dataset.drawn = frame ? 'histogram' : 'note';
  } catch (err) {
    $('spec-status').textContent = `could not draw the histogram: ${describe(err).message}`;
    $('spec-status').classList.add('error');
  }
}

/** The panel's part of a link (SI), or null while no spec is typed. */
export function specLinkPart() {
  const r = new Reader();
  const part = readSpecPart(r);
  if (!part || r.problems.length) return null;
  const out = { ...part, exact: $('spec-exact').checked, monteCarlo: $('spec-mc').checked, histogram: $('spec-hist-component').value };
  const acc = accuracy();
  if (acc !== null) out.accuracy = acc;
  for (const [key, id] of [['samples', 'spec-mc-samples'], ['seed', 'spec-mc-seed']]) {
    const v = r.opt(id);
    if (v !== null) out[key] = v;
  }
  if ($('spec-mc-distribution').value) out.distribution = $('spec-mc-distribution').value;
  return out;
}

/** Fill the panel from a link's part (the core validates the values when it checks them). */
export function applySpecLink(spec) {
  for (const el of $('spec-inputs').querySelectorAll('input[type="number"]')) el.value = '';
  if (!spec || typeof spec !== 'object') {
    histChosen = false;
    return;
  }
  const isNum = (x) => typeof x === 'number' && Number.isFinite(x);
  const ps = spec.poseSpec && typeof spec.poseSpec === 'object' ? spec.poseSpec : {};
  for (const v of U.variableNames()) if (isNum(ps[v])) setField(`spec-${v}`, U.toleranceKind(v), ps[v]);
  if (Array.isArray(spec.weights)) spec.weights.slice(0, 3).forEach((w, i) => isNum(w) && setField(`spec-w-${i}`, 'none', w));
  if (isNum(spec.accuracy)) setField('spec-accuracy', ACC(), spec.accuracy);
  if (isNum(spec.samples)) $('spec-mc-samples').value = String(spec.samples);
  if (isNum(spec.seed)) $('spec-mc-seed').value = String(spec.seed);
  if (typeof spec.exact === 'boolean') $('spec-exact').checked = spec.exact;
  if (typeof spec.monteCarlo === 'boolean') $('spec-mc').checked = spec.monteCarlo;
  const sel = $('spec-mc-distribution');
  if ([...sel.options].some((o) => o.value === spec.distribution)) sel.value = spec.distribution;
  if (U.variableNames().includes(spec.histogram)) {
    $('spec-hist-component').value = spec.histogram;
    chooseHistogram();
  }
  state.specKey = '';
}
